"""Rotation primitives and the 68-FM-125 attitude state F = (α1, α2, α3).

All matrices here are *passive* (frame) rotations: they map the components of a fixed
vector in the old frame to its components in the rotated frame.  ``R1(a)`` rotates the
frame by ``a`` about its first axis, and so on.

The attitude of the LM body (navigation base, NB) relative to the moon-centred local
vertical (LV) frame is three positive rotations about LV (α1), then about the displaced
east axis (α2), then about the displaced north axis (α3) (68-FM-125, "State vector")::

    ρ_B = F(α) ρ_L,   F(α) = R3(α3) R2(α2) R1(α1)   (C_BL in this code base)

Angle ranges returned by :func:`alpha_from_C_BL`: α1 in [0, 2π), α2 in [−π/2, π/2],
α3 in (−π, π].
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "R1",
    "R2",
    "R3",
    "wrap_pi",
    "wrap_2pi",
    "C_BL_from_alpha",
    "alpha_from_C_BL",
    "rotation_angle",
    "GIMBAL_LOCK_COS",
]

#: Below this value of cos α2 the attitude is treated as gimbal-locked (α2 = ±90°): α1 and
#: α3 are then not separable and α3 is set to zero.
GIMBAL_LOCK_COS = 1e-12


def _axis_rotation(a: ArrayLike, i: int, j: int) -> NDArray[np.float64]:
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a), np.sin(a)
    m = np.zeros(a.shape + (3, 3))
    k = 3 - i - j
    m[..., k, k] = 1.0
    m[..., i, i] = c
    m[..., j, j] = c
    m[..., i, j] = s
    m[..., j, i] = -s
    return m


def R1(a: ArrayLike) -> NDArray[np.float64]:
    """Passive rotation about axis 1: ``[[1,0,0],[0,c,s],[0,-s,c]]``. Shape ``a.shape + (3, 3)``."""
    return _axis_rotation(a, 1, 2)


def R2(a: ArrayLike) -> NDArray[np.float64]:
    """Passive rotation about axis 2: ``[[c,0,-s],[0,1,0],[s,0,c]]``. Shape ``a.shape + (3, 3)``."""
    return _axis_rotation(a, 2, 0)


def R3(a: ArrayLike) -> NDArray[np.float64]:
    """Passive rotation about axis 3: ``[[c,s,0],[-s,c,0],[0,0,1]]``. Shape ``a.shape + (3, 3)``."""
    return _axis_rotation(a, 0, 1)


def wrap_pi(x: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles (rad) to the half-open interval (−π, π]."""
    x = np.asarray(x, dtype=float)
    # x − 2π ⌈(x − π) / 2π⌉ lies in (−π, π]
    return x - 2.0 * np.pi * np.ceil((x - np.pi) / (2.0 * np.pi))


def wrap_2pi(x: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles (rad) to [0, 2π)."""
    y = np.mod(np.asarray(x, dtype=float), 2.0 * np.pi)
    return np.where(y >= 2.0 * np.pi, 0.0, y)


def C_BL_from_alpha(alpha: ArrayLike) -> NDArray[np.float64]:
    """LV → NB rotation matrix F(α) = R3(α3) R2(α2) R1(α1) of 68-FM-125.

    Parameters
    ----------
    alpha : (..., 3) array, rad
        (α1, α2, α3).

    Returns
    -------
    (..., 3, 3) array: ``u_B = C_BL @ u_L``.
    """
    alpha = np.asarray(alpha, dtype=float)
    if alpha.shape[-1:] != (3,):
        raise ValueError(f"alpha must have shape (..., 3), got {alpha.shape}")
    if alpha.ndim == 1:
        # One attitude: the product written out (the note's F11..F33), scalar trigonometry.
        c1, s1 = math.cos(alpha[0]), math.sin(alpha[0])
        c2, s2 = math.cos(alpha[1]), math.sin(alpha[1])
        c3, s3 = math.cos(alpha[2]), math.sin(alpha[2])
        return np.array([[c3 * c2, s3 * c1 + c3 * s2 * s1, s3 * s1 - c3 * s2 * c1],
                         [-s3 * c2, c3 * c1 - s3 * s2 * s1, c3 * s1 + s3 * s2 * c1],
                         [s2, -c2 * s1, c2 * c1]])
    return R3(alpha[..., 2]) @ (R2(alpha[..., 1]) @ R1(alpha[..., 0]))


def alpha_from_C_BL(C_BL: ArrayLike) -> NDArray[np.float64]:
    """Invert :func:`C_BL_from_alpha`.

    From the note's elements: F31 = sin α2, F32 = −cos α2 sin α1, F33 = cos α2 cos α1,
    F11 = cos α3 cos α2, F21 = −sin α3 cos α2.  At gimbal lock (cos α2 = 0, α2 = ±90°)
    only α1 ± α3 is defined; then α3 = 0 and α1 = atan2(F23, F22) (for either sign of α2,
    F22 = cos(α1 ± α3) and F23 = sin(α1 ± α3)).

    Parameters
    ----------
    C_BL : (..., 3, 3) array, a proper rotation.

    Returns
    -------
    (..., 3) array, rad: α1 in [0, 2π), α2 in [−π/2, π/2], α3 in (−π, π].
    """
    F = np.asarray(C_BL, dtype=float)
    if F.shape[-2:] != (3, 3):
        raise ValueError(f"C_BL must have shape (..., 3, 3), got {F.shape}")
    if F.ndim == 2:  # one matrix: scalar arithmetic, same formulas
        (F11, _, _), (F21, F22, F23), (F31, F32, F33) = F.tolist()
        cos_a2 = math.hypot(F32, F33)
        a2 = math.atan2(F31, cos_a2)
        if cos_a2 < GIMBAL_LOCK_COS:
            a1, a3 = math.atan2(F23, F22), 0.0
        else:
            a1, a3 = math.atan2(-F32, F33), math.atan2(-F21, F11)
        return np.array([float(wrap_2pi(a1)), a2, float(wrap_pi(a3))])
    # cos α2 = sqrt(F32² + F33²) ≥ 0 picks α2 in [−π/2, π/2]
    cos_a2 = np.hypot(F[..., 2, 1], F[..., 2, 2])
    a2 = np.arctan2(F[..., 2, 0], cos_a2)
    locked = cos_a2 < GIMBAL_LOCK_COS
    a1 = np.where(locked, np.arctan2(F[..., 1, 2], F[..., 1, 1]),
                  np.arctan2(-F[..., 2, 1], F[..., 2, 2]))
    a3 = np.where(locked, 0.0, np.arctan2(-F[..., 1, 0], F[..., 0, 0]))
    return np.stack([wrap_2pi(a1), a2, wrap_pi(a3)], axis=-1)


def rotation_angle(C_a: ArrayLike, C_b: ArrayLike) -> NDArray[np.float64]:
    """Angle (rad, in [0, π]) of the rotation ``C_a C_bᵀ`` between two attitudes.

    Uses ``atan2(|axis part|, (tr − 1)/2)``, accurate for small angles as well as large.
    """
    D = np.asarray(C_a, dtype=float) @ np.swapaxes(np.asarray(C_b, dtype=float), -1, -2)
    cos_t = (np.trace(D, axis1=-2, axis2=-1) - 1.0) / 2.0
    v = np.stack([D[..., 2, 1] - D[..., 1, 2], D[..., 0, 2] - D[..., 2, 0],
                  D[..., 1, 0] - D[..., 0, 1]], axis=-1)
    sin_t = np.linalg.norm(v, axis=-1) / 2.0
    return np.arctan2(sin_t, cos_t)
