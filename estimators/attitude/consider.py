"""The LM position vector's uncertainty as a consider parameter of the attitude covariance.

The processor takes the LM position from an LM vector (LSD, PGNS, AGS) that is itself
uncertain; the note's covariance (Σ AᵀWA)⁻¹ ignores that.  An error δ (3,) of the LM
vector, in the local vertical axes (up, east, north, m), changes the computed angles in
two ways: the line of sight from a displaced LM, and the local vertical frame — to which
α is referred — turned by the displacement along the surface:

    δu_L = [u_L×] M δ − (I − u_L u_Lᵀ) δ / ρ
    M = [[0, tan φ / r, 0], [0, 0, −1/r], [0, 1/r, 0]]      (δθ of the LV frame)

with ρ the range to the CSM and φ, r the LM vector's latitude and radius.  With the
gradients of S and T with respect to the body LOS, ∇y_B, and ∇y_L = ∇y_B F(α):

    H = ∂y/∂δ = (∇y_L × u_L) M − (∇y_L − (∇y_L · u_L) u_L) / ρ          (2N, 3)

and the estimate error α̂ − α = N⁻¹ AᵀW (noise − H δ).  For δ ~ N(0, P_r) the consider
covariance is S P_r Sᵀ with the sensitivity S = N⁻¹ AᵀW H.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..conventions.rotations import C_BL_from_alpha
from .model import LmVector, Observations

__all__ = ["lm_position_partials", "consider_sensitivity"]


def lm_position_partials(obs: Observations, alpha: NDArray, lm: LmVector) -> NDArray:
    """∂(S, T)/∂δ (2N, 3), rad/m: shaft rows then trunnion rows, δ in LV (up, east, north).

    ``obs`` must come from :func:`~estimators.attitude.build_observations` (it carries the
    range to the CSM).  Frames on the gimbal singularity give large but finite rows.
    """
    if obs.range_m is None:
        raise ValueError("observations without ranges: build them with build_observations()")
    C = C_BL_from_alpha(alpha)
    u_L = obs.u_los_L
    X, Y, Z = C @ obs.u_los_L_T
    c = obs.branch
    rxz = np.maximum(np.sqrt(X * X + Z * Z), 1e-12)
    # ∇S = (Z, 0, −X)/ρxz², ∇T = c (XY/ρxz, −ρxz, ZY/ρxz) for S = atan2(cX, cZ),
    # T = atan2(−Y, c ρxz) and a unit LOS
    g_B = np.empty((2 * obs.n, 3))
    n = obs.n
    g_B[:n, 0], g_B[:n, 1], g_B[:n, 2] = Z / rxz**2, 0.0, -X / rxz**2
    g_B[n:, 0], g_B[n:, 1], g_B[n:, 2] = c * X * Y / rxz, -c * rxz, c * Z * Y / rxz
    # ∇y_L = ∇y_B F(α)
    g_L = g_B @ C
    u = np.concatenate([u_L, u_L])
    rho = np.concatenate([obs.range_m, obs.range_m])
    r, tan_phi = lm.radius_m, math.tan(lm.latitude_rad)
    M = np.array([[0.0, tan_phi / r, 0.0], [0.0, 0.0, -1.0 / r], [0.0, 1.0 / r, 0.0]])
    # H = (∇y_L × u_L) M − (∇y_L − (∇y_L·u_L) u_L)/ρ
    along = np.sum(g_L * u, axis=1, keepdims=True)
    return np.cross(g_L, u) @ M - (g_L - along * u) / rho[:, None]


def consider_sensitivity(A: NDArray, w: NDArray, H: NDArray, free: tuple[int, ...]) -> NDArray:
    """S = N⁻¹ AᵀW H for the ``free`` states: (len(free), 3), rad/m.

    ``A`` (3, 2N) the partials, ``w`` (2N,) the weights (zero for unused rows).
    """
    Af = A[list(free)]
    N = (Af * w) @ Af.T
    return np.linalg.solve(N, Af @ (w[:, None] * H))
