"""Linearised two-body dynamics: the gravity-gradient matrix G and the Jacobian F.

65-EG-11 Appendix A: for r̈ = −μ r / |r|³ the first-order perturbation equations are
δṙ = δv, δv̇ = G δr with G = μ r⁻⁵ (3 r rᵀ − r² I₃), so δẋ = F δx, F = [[0, I₃], [G, 0]].
Positions in m, velocities in m/s, in an inertial frame (MCI in this project).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["gravity_gradient", "two_body_jacobian", "symplectic_inverse"]


def gravity_gradient(r_m: ArrayLike, mu_m3_s2: float) -> NDArray:
    """∂(−μ r/|r|³)/∂r (1/s²), shape ``r.shape[:-1] + (3, 3)``; r (…, 3) in m, inertial."""
    r = np.asarray(r_m, dtype=float)
    rn2 = np.einsum("...i,...i->...", r, r)
    rn = np.sqrt(rn2)
    # G = μ r⁻⁵ (3 r rᵀ − r² I₃)
    outer = 3.0 * r[..., :, None] * r[..., None, :]
    G = outer - rn2[..., None, None] * np.eye(3)
    return mu_m3_s2 / rn[..., None, None] ** 5 * G


def two_body_jacobian(r_m: ArrayLike, mu_m3_s2: float) -> NDArray:
    """F = [[0, I₃], [G, 0]] (6, 6) at position ``r_m`` (3,), m, inertial (Appendix A)."""
    F = np.zeros((6, 6))
    F[:3, 3:] = np.eye(3)
    F[3:, :3] = gravity_gradient(r_m, mu_m3_s2)
    return F


def symplectic_inverse(phi: ArrayLike) -> NDArray:
    """Inverse of a two-body state transition matrix (…, 6, 6) without a linear solve.

    F is Hamiltonian (G is symmetric), so Φ is symplectic and
    Φ⁻¹ = [[Φ₄ᵀ, −Φ₂ᵀ], [−Φ₃ᵀ, Φ₁ᵀ]] with Φ = [[Φ₁, Φ₂], [Φ₃, Φ₄]] in 3×3 blocks.
    """
    p = np.asarray(phi, dtype=float)
    out = np.empty_like(p)
    t = np.swapaxes
    out[..., :3, :3] = t(p[..., 3:, 3:], -1, -2)
    out[..., :3, 3:] = -t(p[..., :3, 3:], -1, -2)
    out[..., 3:, :3] = -t(p[..., 3:, :3], -1, -2)
    out[..., 3:, 3:] = t(p[..., :3, :3], -1, -2)
    return out
