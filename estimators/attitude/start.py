"""Closed-form starting attitudes (the note's default start for mode I is lost; this is ours).

Mode I: the weighted Wahba problem — find the rotation C_BL minimising
Σ w_i |u_B,i − C_BL u_L,i|² over the observed body LOS u_B (from the observed S, T) and
the computed LV LOS u_L — solved by SVD (Markley 1988): with B = Σ w u_B u_Lᵀ = U Σ Vᵀ,
C_BL = U diag(1, 1, det U det V) Vᵀ.  It needs no initial guess, so mode I converges for
any true attitude (any azimuth, any tilt).

Mode II: α2, α3 come from gravity; α1 is the rotation about LV X that best aligns
v = (R3(α3) R2(α2))ᵀ u_B with u_L:  α1 = atan2(Σ w (v_y u_z − v_z u_y), Σ w (v_y u_y + v_z u_z)).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..conventions.rotations import R2, R3

__all__ = ["wahba_C_BL", "azimuth_given_tilt"]


def wahba_C_BL(u_B: NDArray, u_L: NDArray, w: NDArray) -> NDArray:
    """Proper rotation (3, 3) with ``u_B ≈ C_BL u_L``, weights ``w`` (N,)."""
    # B = Σ w u_B u_Lᵀ
    B = (u_B * w[:, None]).T @ u_L
    U, _, Vt = np.linalg.svd(B)
    d = np.linalg.det(U) * np.linalg.det(Vt)
    return U @ np.diag([1.0, 1.0, d]) @ Vt


def azimuth_given_tilt(u_B: NDArray, u_L: NDArray, w: NDArray, alpha2: float,
                       alpha3: float) -> float:
    """α1 (rad) that best aligns ``u_B`` (N, 3) with ``F(α1, α2, α3) u_L``."""
    # v = (R3(α3) R2(α2))ᵀ u_B = R1(α1) u_L
    v = u_B @ (R3(alpha3) @ R2(alpha2))
    num = np.sum(w * (v[:, 1] * u_L[:, 2] - v[:, 2] * u_L[:, 1]))
    den = np.sum(w * (v[:, 1] * u_L[:, 1] + v[:, 2] * u_L[:, 2]))
    return float(np.arctan2(num, den))
