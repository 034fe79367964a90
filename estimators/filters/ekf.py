"""Extended Kalman filter steps for N independent cases at once.

Every array carries a leading case axis: state estimates x̂ (N, n), covariances P (N, n, n).
The dynamic states come first (the LEM's r, v in m, m/s, MCI in this project) and constant
states (measurement biases) after them; a transition matrix Φ (N, 6, 6) acts on the first
six only.  The extended filter linearises about its own estimate: the caller evaluates the
predicted measurement h(x̂) and its gradient H = ∂h/∂x at x̂ and passes the innovation
z − h(x̂) (angles already wrapped).

Scalar measurements are processed one at a time, as 65-EG-11 assumption (b) does and with
the same Joseph form as :func:`estimators.covariance.joseph_update`:
k = P h / (hᵀ P h + σ²), x̂⁺ = x̂ + k ν, P⁺ = (I − k hᵀ) P (I − k hᵀ)ᵀ + σ² k kᵀ.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..covariance.engine import propagate_covariance

__all__ = ["predict_covariance", "scalar_update", "nees"]


def predict_covariance(P: ArrayLike, phi: ArrayLike) -> NDArray:
    """P⁻ = Φ P Φᵀ (N, n, n) with Φ (N, 6, 6) on the dynamic states (biases constant)."""
    return propagate_covariance(P, phi)


def scalar_update(x: ArrayLike, P: ArrayLike, innovation: ArrayLike, h: ArrayLike,
                  variance: ArrayLike, active: ArrayLike | None = None) -> tuple[NDArray, NDArray]:
    """One scalar measurement per case: x̂⁺ (N, n), P⁺ (N, n, n).

    ``innovation`` ν = z − h(x̂) (N,) in the measurement's SI unit; ``h`` (N, n) its gradient
    at x̂; ``variance`` σ² (N,); ``active`` (N,) bool, False where the case has no such
    measurement (its x̂ and P are returned unchanged).
    """
    x = np.asarray(x, dtype=float)
    P = np.asarray(P, dtype=float)
    h = np.asarray(h, dtype=float)
    nu = np.asarray(innovation, dtype=float)
    Ph = np.einsum("kij,kj->ki", P, h)
    # s = hᵀ P h + σ²
    s = np.einsum("ki,ki->k", h, Ph) + np.asarray(variance, dtype=float)
    # k = P h / s
    k = Ph / s[:, None]
    # x̂⁺ = x̂ + k ν
    x_new = x + k * nu[:, None]
    # P⁺ = (I − k hᵀ) P (I − k hᵀ)ᵀ + σ² k kᵀ = P − k (Ph)ᵀ − (Ph) kᵀ + s k kᵀ
    kk = k[:, :, None] * k[:, None, :]
    P_new = P - k[:, :, None] * Ph[:, None, :] - Ph[:, :, None] * k[:, None, :] + s[:, None, None] * kk
    P_new = 0.5 * (P_new + np.swapaxes(P_new, 1, 2))
    if active is not None:
        a = np.asarray(active, dtype=bool)
        x_new = np.where(a[:, None], x_new, x)
        P_new = np.where(a[:, None, None], P_new, P)
    return x_new, P_new


def nees(error: ArrayLike, P: ArrayLike) -> NDArray:
    """Normalised estimation error squared εᵀ P⁻¹ ε (N,) for errors ε (N, m), P (N, m, m);
    χ²(m)-distributed for a consistent filter."""
    e = np.asarray(error, dtype=float)
    return np.einsum("ki,ki->k", e, np.linalg.solve(np.asarray(P, dtype=float), e[..., None])[..., 0])
