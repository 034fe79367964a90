"""The batched EKF steps against the linear covariance study's update and exact Bayes.

Authorities: :func:`estimators.covariance.joseph_update` (the linear study's scalar update,
itself tested against the batch form), the closed-form Gaussian posterior of a linear
measurement (information form), and χ² statistics for the NEES.
"""

import numpy as np
import pytest

from estimators.covariance import joseph_update, propagate_covariance
from estimators.filters import nees, predict_covariance, scalar_update


def _random_P(rng, n, scales):
    A = rng.standard_normal((n, n)) * scales[:, None]
    return A @ A.T + np.diag(scales**2) * 1e-3


def test_scalar_update_equals_the_linear_study_update():
    """For a linear measurement the EKF covariance update is the covariance study's Joseph
    update (to 1e-12 relative, in SI mixing m², (m/s)² and rad²), for every case of a batch."""
    rng = np.random.default_rng(1965)
    N, n = 7, 9
    scales = np.r_[np.full(3, 1e3), np.full(3, 1.0), np.full(3, 1e-3)]
    P = np.array([_random_P(rng, n, scales) for _ in range(N)])
    h = rng.standard_normal((N, n)) / scales
    var = rng.uniform(0.1, 2.0, N)
    x = rng.standard_normal((N, n)) * scales
    nu = rng.standard_normal(N)
    x1, P1 = scalar_update(x, P, nu, h, var)
    d = np.sqrt(np.einsum("kii->ki", P))
    for i in range(N):
        ref = joseph_update(P[i], h[i], var[i])
        assert np.abs((P1[i] - ref) / np.outer(d[i], d[i])).max() < 1e-12
        k = P[i] @ h[i] / (h[i] @ P[i] @ h[i] + var[i])
        assert np.allclose(x1[i], x[i] + k * nu[i], rtol=1e-13, atol=0)


def test_linear_measurement_gives_the_exact_gaussian_posterior():
    """Prior N(m, P), z = hᵀx + w: mean and covariance equal the information-form posterior
    P⁺ = (P⁻¹ + h hᵀ/σ²)⁻¹, m⁺ = P⁺ (P⁻¹ m + h z/σ²)."""
    rng = np.random.default_rng(11)
    n = 6
    P = _random_P(rng, n, np.r_[np.full(3, 100.0), np.full(3, 0.1)])
    m = rng.standard_normal(n)
    h = rng.standard_normal(n)
    var = 4.0
    z = 3.0
    x1, P1 = scalar_update(m[None], P[None], np.array([z - h @ m]), h[None], np.array([var]))
    Pi = np.linalg.inv(np.linalg.inv(P) + np.outer(h, h) / var)
    mi = Pi @ (np.linalg.solve(P, m) + h * z / var)
    assert np.allclose(P1[0], Pi, rtol=1e-9, atol=1e-12 * np.abs(Pi).max())
    assert np.allclose(x1[0], mi, rtol=1e-10, atol=1e-12)


def test_inactive_cases_are_untouched():
    rng = np.random.default_rng(3)
    P = np.array([np.eye(4) * 2.0] * 3)
    x = rng.standard_normal((3, 4))
    x1, P1 = scalar_update(x, P, np.ones(3), np.ones((3, 4)), np.ones(3), active=[True, False, True])
    assert np.array_equal(x1[1], x[1]) and np.array_equal(P1[1], P[1])
    assert not np.array_equal(x1[0], x[0])


def test_prediction_leaves_bias_states_constant():
    rng = np.random.default_rng(5)
    P = np.array([_random_P(rng, 8, np.ones(8))])
    phi = np.eye(6)[None] + 0.1 * rng.standard_normal((1, 6, 6))
    out = predict_covariance(P, phi)
    assert np.array_equal(out, propagate_covariance(P, phi))
    assert np.allclose(out[0, 6:, 6:], P[0, 6:, 6:])


def test_nees_of_consistent_errors_is_chi_square():
    """Errors drawn from P: the mean NEES is m within 4σ of its sampling error √(2m/N)."""
    rng = np.random.default_rng(7)
    N, m = 4000, 3
    P = np.array([_random_P(rng, m, np.r_[1e3, 1.0, 1e-3])] * N)
    L = np.linalg.cholesky(P[0])
    e = rng.standard_normal((N, m)) @ L.T
    q = nees(e, P)
    assert abs(q.mean() - m) < 4 * np.sqrt(2 * m / N)
