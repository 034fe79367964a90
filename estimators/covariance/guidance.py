"""Linearised guidance: the correction matrix B and its effect on X and C (65-EG-11 §III, App. C).

A correction at time t commands Δv = B δx̂ on the LEM's estimated state deviation δx̂.

* Midcourse (fixed time, fixed target; linearised Lambert): with the guidance transition
  matrix Ψ(t_f, t) = Φ(t_f, 0) Φ(t, 0)⁻¹ in 3×3 blocks [[Ψ₁, Ψ₂], [Ψ₃, Ψ₄]], nulling the
  position deviation at t_f needs δv_req = −Ψ₂⁻¹ Ψ₁ δr, so B = [−Ψ₂⁻¹Ψ₁, −I₃].
* Terminal: the same construction with Ψ the Clohessy–Wiltshire matrix about the circular
  CSM orbit over t_go = R / Ṙ_equivalent, expressed in the inertial frame.

With J = [0; I₃] (state → velocity), δx⁺ = (I + J B) δx̂ + e, and since the optimal estimate
is orthogonal to its error, X⁺ = (I + JB)(X − C)(I + JB)ᵀ + C + J(ΔX_impl + Q)Jᵀ and
C⁺ = C + J Q Jᵀ (conventions §7).  Bias states (beyond the first six) are carried through
unchanged: B has zero columns for them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .cw import cw_transition, lvlh_dcm, skew

__all__ = ["midcourse_guidance_matrix", "terminal_guidance_matrix", "apply_correction"]


def midcourse_guidance_matrix(psi: ArrayLike) -> NDArray:
    """B = [−Ψ₂⁻¹Ψ₁, −I₃] (…, 3, 6) from Ψ(t_f, t) (…, 6, 6)."""
    psi = np.asarray(psi, dtype=float)
    B = np.empty(psi.shape[:-2] + (3, 6))
    # δv_req = −Ψ₂⁻¹ Ψ₁ δr
    B[..., :, :3] = -np.linalg.solve(psi[..., :3, 3:], psi[..., :3, :3])
    B[..., :, 3:] = -np.eye(3)
    return B


def terminal_guidance_matrix(r_C_I: ArrayLike, v_C_I: ArrayLike, n_rad_s: float,
                             t_go_s: float) -> NDArray:
    """Inertial B (3, 6) acting on the LEM deviation (δr, δv) (or on ρ = r_LEM − r_CSM, ρ̇).

    With p = C ρ, ṗ = C(ρ̇ − ω×ρ) (LVLH) and the CW blocks Φ_rr, Φ_rv over t_go, the
    required relative velocity is ṗ_req = −Φ_rv⁻¹ Φ_rr p, so the inertial increment is
    Δv = Cᵀ(ṗ_req − ṗ) = (−Cᵀ Φ_rv⁻¹ Φ_rr C + [ω×]) ρ − ρ̇.
    """
    r = np.asarray(r_C_I, dtype=float)
    v = np.asarray(v_C_I, dtype=float)
    C = lvlh_dcm(r, v)
    omega_I = np.cross(r, v) / (r @ r)
    phi = cw_transition(n_rad_s, t_go_s)
    B = np.empty((3, 6))
    # Δv = (−Cᵀ Φ_rv⁻¹ Φ_rr C + [ω×]) ρ − ρ̇
    B[:, :3] = -C.T @ np.linalg.solve(phi[:3, 3:], phi[:3, :3]) @ C + skew(omega_I)
    B[:, 3:] = -np.eye(3)
    return B


def apply_correction(X: ArrayLike, C: ArrayLike, B: ArrayLike, dX_impl: ArrayLike,
                     Q: ArrayLike) -> tuple[NDArray, NDArray]:
    """X⁺, C⁺ (n, n) after a correction Δv = B δx̂; B (3, 6), ΔX_impl and Q (3, 3), n ≥ 6."""
    X = np.asarray(X, dtype=float)
    C = np.asarray(C, dtype=float)
    n = X.shape[0]
    M = np.eye(n)
    # I + J B with J = [0; I₃; 0]: the velocity rows gain B (bias columns stay zero)
    M[3:6, :6] += np.asarray(B, dtype=float)
    Xh = X - C
    # X⁺ = (I + JB)(X − C)(I + JB)ᵀ + C + J(ΔX_impl + Q)Jᵀ
    Xp = M @ Xh @ M.T + C
    Xp[3:6, 3:6] += np.asarray(dX_impl, dtype=float) + np.asarray(Q, dtype=float)
    # C⁺ = C + J Q Jᵀ
    Cp = C.copy()
    Cp[3:6, 3:6] += np.asarray(Q, dtype=float)
    return 0.5 * (Xp + Xp.T), 0.5 * (Cp + Cp.T)
