"""The fit gate's statistic is well conditioned: the minimum of the weighted cost over the
attitude and the considered parameters, computed from the weighted rows and an explicit
residual (estimators only).

Reference: ``numpy.linalg.lstsq`` (an SVD) on the stacked system [√W Aᵀ, √W H; 0, √P⁻¹]
against [√W r; 0], the squared length of its residual vector.  The inputs are never
exactly at the minimum (a Gauss–Newton iterate stops at a tolerance: AᵀWr ≠ 0)."""

import numpy as np
import pytest

from estimators.attitude import WeightModel, build_observations, evaluate
from estimators.attitude.fit import explained_chi2, fit_cost, residual_chi2
from rr_cases import make_case


def lstsq_chi2(r, w, A, H=None, p_var=None, scale=1.0):
    """χ² (true units) from an SVD least-squares solve of the stacked weighted system."""
    s = np.sqrt(w * scale)
    B, y = (A * s).T, s * r
    if H is not None:
        prior = np.zeros((H.shape[1], A.shape[0] + H.shape[1]))
        if p_var is not None:
            prior[:, A.shape[0]:] = np.diag(1.0 / np.sqrt(p_var))
        B = np.vstack([np.hstack([B, H * s[:, None]]), prior])
        y = np.concatenate([y, np.zeros(H.shape[1])])
    d = np.linalg.norm(B, axis=0)
    x = np.linalg.lstsq(B / d, y, rcond=None)[0]
    e = y - (B / d) @ x
    return float(e @ e)


def random_problem(rng, n_p):
    """m rows, 1..3 states correlated with each other (condition of N up to ~1e4), n_p
    parameters partly in the states' span, weights over six decades, residuals = noise +
    a part along the states (not at the minimum) + a part along H; prior σ from 1e-3 to
    1e3 times what the data alone give."""
    m, n = int(rng.integers(100, 600)), int(rng.integers(1, 4))
    t = np.linspace(-1.0, 1.0, m)
    A = np.vstack([np.cos(t * (1 + k)) + 0.01 * rng.normal(size=m) for k in range(n)])
    H = rng.normal(size=(m, n_p)) + A.T @ rng.normal(size=(n, n_p))
    w = 10.0 ** rng.uniform(-6, 0, size=m)
    w[rng.random(m) < 0.1] = 0.0                                  # rows not used
    r = (rng.normal(size=m) / np.sqrt(np.maximum(w, 1e-6)) * 1e-3
         + A.T @ rng.normal(size=n) * 1e-4 + H @ rng.normal(size=n_p) * 1e-3)
    data_var = 1.0 / np.einsum("ki,k,ki->i", H, w, H)
    p_var = data_var * 10.0 ** rng.uniform(-6, 6, size=n_p)
    return r, w, A, H, p_var


def test_the_statistic_equals_an_independent_least_squares_solve():
    """200 random problems: consider parameters with priors, freely estimated ones, none —
    all within 1e-10 of the SVD solve (rounding alone gives ~1e-14 here)."""
    rng = np.random.default_rng(90)
    worst = 0.0
    for _ in range(200):
        n_p = int(rng.integers(0, 7))
        r, w, A, H, p_var = random_problem(rng, n_p)
        scale = 10.0 ** rng.uniform(-50, 50)
        if n_p == 0:
            # and at an iterate within 1e-6 of its own correction (AᵀW r small, not zero)
            N, b = (A * w) @ A.T, (A * w) @ r
            near = r - (1 - 1e-6) * A.T @ np.linalg.solve(N, b)
            pairs = [(residual_chi2(x, w, A, None, None, scale), lstsq_chi2(x, w, A, scale=scale))
                     for x in (r, near)]
        else:
            pairs = [(residual_chi2(r, w, A, H, p_var, scale),
                      lstsq_chi2(r, w, A, H, p_var, scale)),
                     (explained_chi2(r, w, A, H, scale), lstsq_chi2(r, w, A, H, None, scale))]
        for ours, ref in pairs:
            assert ours >= 0.0
            worst = max(worst, abs(ours - ref) / ref)
    assert worst < 1e-10, worst


def test_residuals_the_model_explains_leave_no_chi2_and_never_a_negative_one():
    rng = np.random.default_rng(91)
    r, w, A, H, p_var = random_problem(rng, 4)
    explained = A.T @ rng.normal(size=A.shape[0]) + H @ rng.normal(size=4)
    J = float(np.sum(w * explained**2))
    chi2 = fit_cost(explained, w, A, H, np.zeros(4))
    assert 0.0 <= chi2 < 1e-24 * J


def absurd_problem(alpha_offset_rad=1e-7):
    """Mode II's statistic on the model's own rows with C1 = 1e-290, C2 = 1e290: α1
    adjusted, α2 and α3 considered with the gravity σ, radar biases considered (5e-4 rad),
    at an attitude ``alpha_offset_rad`` off the truth (a Gauss–Newton iterate's residuals
    are not orthogonal to A).  Returns (r, w̃, A, H, p_var, scale)."""
    rng = np.random.default_rng(25)
    alpha = np.radians([55.0, 9.0, 3.0])
    case = make_case(alpha, rng)
    weights = WeightModel(1e-3, 0.05, 1e-3, 0.05, c1=1e-290, c2=1e290)
    obs = build_observations(case.batches, case.ephemeris, case.lm_used)
    ev = evaluate(obs, alpha + alpha_offset_rad, weights)
    n = obs.n
    w = ev.w.copy()
    w[[0, n]] = 0.0                                     # the rate seed
    bias = np.zeros((2 * n, 2))
    bias[:n, 0] = bias[n:, 1] = 1.0
    H = np.hstack([ev.A[1:3].T, bias])
    p_var = np.array([2e-4**2, 2e-4**2, 5e-4**2, 5e-4**2])
    return ev.residual, w, ev.A[[0]], H, p_var, weights.scale


@pytest.mark.parametrize("offset", [1e-7, 3e-9])
def test_the_statistic_is_invariant_under_a_common_scaling_of_the_weights(offset):
    """Every weight and prior weight times c = 1e±100: the minimum times c, to 1e-12 —
    with absurd C1, C2 and with ordinary ones (every used row weight 1..2); and the
    parameters' partials times 1e±100 (their units) change nothing."""
    r, w, A, H, p_var, scale = absurd_problem(offset)
    ordinary = np.where(w > 0, 1.0 + w, 0.0)
    for ww, sc in [(w, scale), (ordinary, 1e6)]:
        p_inv = 1.0 / (p_var * sc)
        ref = fit_cost(r, ww, A, H, p_inv)
        assert ref > 0
        for c in (1e100, 1e-100):
            assert fit_cost(r, ww * c, A, H, p_inv * c) / c == pytest.approx(ref, rel=1e-12)
        # nor do the parameters' units: H → k H, p → p / k, the prior weights × k² (with
        # C2 = 1e290 they are 1e-289 already: only k > 1 keeps them representable)
        for k in ((1e100, 1e-100) if sc < 1e100 else (1e100,)):
            assert fit_cost(r, ww, A, H * k, p_inv * k**2) == pytest.approx(ref, rel=1e-12)
    # in true units: C1, C2 → C1·c, C2·c is w̃ unchanged and the scale times c
    ref = residual_chi2(r, w, A, H, p_var, scale)
    assert residual_chi2(r, w * 1e100, A, H, p_var, scale * 1e-100) == pytest.approx(ref, rel=1e-12)


@pytest.mark.parametrize("offset", [0.0, 1e-10, 1e-7])
def test_the_statistic_does_not_move_with_the_last_bits_of_the_residuals(offset):
    """With C1 = 1e-290, C2 = 1e290, at the truth or an iterate near it, the statistic is
    the SVD solve's (χ² ≈ 3e292, where a difference J − gᵀM⁻¹g of the scaled sums came out
    as 0 at some of these attitudes and not at others), and residuals changed by 1e-15
    relative (the rounding of the model evaluation) move it by no more than 1e-12."""
    r, w, A, H, p_var, scale = absurd_problem(offset)
    ref = residual_chi2(r, w, A, H, p_var, scale)
    assert ref == pytest.approx(lstsq_chi2(r, w, A, H, p_var, scale), rel=1e-10)
    rng = np.random.default_rng(92)
    for _ in range(20):
        r2 = r * (1.0 + 1e-15 * rng.normal(size=r.size))
        assert residual_chi2(r2, w, A, H, p_var, scale) == pytest.approx(ref, rel=1e-12)


@pytest.mark.parametrize("c", [1.0, 1e-2, 1e4, 1e6])
def test_the_fused_statistic_is_the_minimum_of_its_stacked_rows(c):
    """The fused mode's χ² (from its last normal equations: at convergence the last
    correction explains ~1e-12 of the cost) and the explicit residual computation on the
    same rows both equal the SVD solve on its stacked RR, gravity and prior rows, for
    RR weights from 1e-2 to 1e6 times the declared ones."""
    from estimators.attitude import GravityRows, Systematics, solve_fused, start_attitude
    from estimators.attitude.uncertainty import Uncertainty
    rng = np.random.default_rng(93)
    unc = Uncertainty(rr_bias_rad=(5e-4, 5e-4), time_tag_s=0.02,
                      csm_position_m=(200.0, 600.0, 200.0), gravity_rad=2e-4,
                      lm_vector_m=(50.0, 50.0, 50.0))
    case = make_case(np.radians([200.0, -5.0, 7.0]), rng, unc=unc)
    weights = WeightModel(1e-3, 0.05, 1e-3, 0.05, c1=c, c2=c)
    obs = build_observations(case.batches, case.ephemeris, case.lm_used)
    g = GravityRows(case.gravity[0].g_B[None, :], unc.gravity_sigma_rad, 1.0)
    syst = Systematics(obs, case.ephemeris, case.lm_used, unc)
    sol, ffit = solve_fused(obs, weights, start_attitude(obs, "fused", g.g_B[0]), g, syst)
    assert ffit is not None, sol.message
    ref = lstsq_chi2(ffit.r, ffit.w, ffit.J, scale=ffit.G)
    assert ffit.chi2 == pytest.approx(ref, rel=1e-10)
    assert fit_cost(ffit.r, ffit.w, ffit.J) * ffit.G == pytest.approx(ref, rel=1e-10)


def test_the_shortcut_from_the_normal_equations_is_taken_only_when_it_is_exact():
    from estimators.attitude.fit import converged_minimum
    assert converged_minimum(1.0, 1e-4, 446.0) == 1.0 - 1e-4
    assert converged_minimum(1.0, 1e-4, 1e8) is None          # error up to 1e-12 of J
    assert converged_minimum(1.0, 0.5, 1.0) is None           # a difference, not a tiny part
    assert converged_minimum(1.0, -1e-20, 1.0) is None
