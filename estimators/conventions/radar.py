"""LM rendezvous-radar (RR) gimbal angles: line of sight ↔ (shaft S, trunnion T).

Line of sight (unit vector toward the CSM) in NB axes (AGC routine RRNB, Luminary; the
same as 68-FM-125's tan S = X_b / Z_b, sin T = −Y_b)::

    u_B = (cos T sin S, −sin T, cos T cos S)

Every LOS has two gimbal solutions (AGC RRANGLES): (S, T) and (S + π, π − T).  This code
calls them *branches*: ``branch = +1`` where cos T > 0 (RR mode 1) and ``branch = −1``
where cos T < 0 (RR mode 2, the mode used on the lunar surface; the AGC designates
T = 180°, S = −90° there, which points the antenna along +X_B, up).

The model is singular where cos T = 0 (LOS along ±Y_B): S is undefined and ∂S/∂α
contains tan T.  Callers must reject such frames (see ``min_cos_trunnion`` in the
attitude processor); :func:`angles_from_los` itself never returns NaN.

Coverage (AGC RRLIMCHK): mode 1 — |T| < 55° and S in (−70°, +59°); mode 2 — |T| > 125°
and S in (−139°, −25°), all angles wrapped to (−180°, 180°].
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .rotations import wrap_pi

__all__ = [
    "los_from_angles",
    "angles_from_los",
    "branch_of",
    "other_branch",
    "in_mode1_coverage",
    "in_mode2_coverage",
    "angle_partials",
    "partials_from_trig",
    "MODE1_LIMITS_DEG",
    "MODE2_LIMITS_DEG",
]

#: RRLIMCHK mode-1 limits: (|T| upper bound, S lower, S upper), degrees.
MODE1_LIMITS_DEG = (55.0, -70.0, 59.0)
#: RRLIMCHK mode-2 limits: (|T| lower bound, S lower, S upper), degrees.
MODE2_LIMITS_DEG = (125.0, -139.0, -25.0)


def los_from_angles(shaft_rad: ArrayLike, trunnion_rad: ArrayLike) -> NDArray[np.float64]:
    """Unit LOS in NB, shape ``(..., 3)``: ``(cos T sin S, −sin T, cos T cos S)`` (AGC RRNB)."""
    S = np.asarray(shaft_rad, dtype=float)
    T = np.asarray(trunnion_rad, dtype=float)
    cT = np.cos(T)
    return np.stack([cT * np.sin(S), -np.sin(T), cT * np.cos(S)], axis=-1)


def angles_from_los(u_B: ArrayLike, branch: ArrayLike = 1) -> tuple[NDArray, NDArray]:
    """Shaft and trunnion (rad, each in (−π, π]) of LOS ``u_B`` (…, 3) on ``branch`` (±1).

    With c = branch: ``S = atan2(c X, c Z)``, ``T = atan2(−Y, c √(X² + Z²))``.  The LOS
    need not be unit length.  On the singular line X = Z = 0 this returns S = 0 (or π)
    and T = ±π/2, finite.
    """
    u = np.asarray(u_B, dtype=float)
    c = np.where(np.asarray(branch) < 0, -1.0, 1.0)
    X, Y, Z = u[..., 0], u[..., 1], u[..., 2]
    S = np.arctan2(c * X, c * Z)
    T = np.arctan2(-Y, c * np.hypot(X, Z))
    return wrap_pi(S), wrap_pi(T)


def branch_of(trunnion_rad: ArrayLike) -> NDArray[np.int8]:
    """Branch of an observation: +1 where cos T ≥ 0 (mode 1), −1 where cos T < 0 (mode 2)."""
    return np.where(np.cos(np.asarray(trunnion_rad, dtype=float)) < 0.0, -1, 1).astype(np.int8)


def other_branch(shaft_rad: ArrayLike, trunnion_rad: ArrayLike) -> tuple[NDArray, NDArray]:
    """The second gimbal solution of the same LOS: (S + π, π − T), wrapped to (−π, π] (RRANGLES)."""
    S = np.asarray(shaft_rad, dtype=float)
    T = np.asarray(trunnion_rad, dtype=float)
    return wrap_pi(S + np.pi), wrap_pi(np.pi - T)


def _within(shaft_rad, trunnion_rad, limits_deg, mode2: bool) -> NDArray[np.bool_]:
    S = np.degrees(wrap_pi(shaft_rad))
    T = np.degrees(np.abs(wrap_pi(trunnion_rad)))
    t_lim, s_lo, s_hi = limits_deg
    t_ok = (T > t_lim) if mode2 else (T < t_lim)
    return t_ok & (S > s_lo) & (S < s_hi)


def in_mode1_coverage(shaft_rad: ArrayLike, trunnion_rad: ArrayLike) -> NDArray[np.bool_]:
    """RRLIMCHK mode 1: |T| < 55° and −70° < S < 59°."""
    return _within(shaft_rad, trunnion_rad, MODE1_LIMITS_DEG, mode2=False)


def in_mode2_coverage(shaft_rad: ArrayLike, trunnion_rad: ArrayLike) -> NDArray[np.bool_]:
    """RRLIMCHK mode 2: |T| > 125° and −139° < S < −25°."""
    return _within(shaft_rad, trunnion_rad, MODE2_LIMITS_DEG, mode2=True)


def angle_partials(shaft_rad: ArrayLike, trunnion_rad: ArrayLike,
                   alpha: ArrayLike) -> NDArray[np.float64]:
    """The six partials ∂(S, T)/∂(α1, α2, α3) of 68-FM-125, shape ``(..., 2, 3)``.

    S, T are the *computed* angles (either branch), α the attitude (rad)::

        ∂S/∂α1 = sin α3 cos α2 − tan T cos S sin α2 − tan T cos α3 cos α2 sin S
        ∂S/∂α2 = −cos α3 − sin S sin α3 tan T
        ∂S/∂α3 = −tan T cos S
        ∂T/∂α1 = sin S sin α2 − cos S cos α3 cos α2
        ∂T/∂α2 = −sin α3 cos S
        ∂T/∂α3 = sin S

    Singular (tan T) where cos T = 0.
    """
    S = np.asarray(shaft_rad, dtype=float)
    T = np.asarray(trunnion_rad, dtype=float)
    A_S, A_T = partials_from_trig(np.sin(S), np.cos(S), np.tan(T), alpha)
    return np.moveaxis(np.stack([A_S, A_T]), (0, 1), (-2, -1))


def partials_from_trig(sin_S: ArrayLike, cos_S: ArrayLike, tan_T: ArrayLike,
                       alpha: ArrayLike, out: NDArray | None = None) -> tuple[NDArray, NDArray]:
    """The partials of :func:`angle_partials` from sin S, cos S, tan T.

    Returns ``(A_S, A_T)``, each of shape ``(3,) + shape``: ``A_S[j] = ∂S/∂α_j``.  For a
    body LOS (X, Y, Z) on branch c, sin S = cX/ρ, cos S = cZ/ρ and tan T = −cY/ρ with
    ρ = √(X² + Z²), so a caller holding the LOS needs no trigonometry of S and T.
    ``out``, if given, is a (2, 3) + shape array that receives (A_S, A_T).
    """
    a = alpha if type(alpha) is np.ndarray and alpha.dtype == float else np.asarray(alpha, dtype=float)
    if (a.ndim == 1 and type(sin_S) is np.ndarray and sin_S.ndim == 1
            and np.shape(cos_S) == sin_S.shape == np.shape(tan_T)):
        shape, sS, cS, tT = sin_S.shape, sin_S, cos_S, tan_T  # the hot path: frames × one α
    else:
        shape = np.broadcast_shapes(np.shape(sin_S), np.shape(cos_S), np.shape(tan_T),
                                    a.shape[:-1])
        sS, cS, tT = (np.broadcast_to(np.asarray(x, dtype=float), shape).reshape(shape or (1,))
                      for x in (sin_S, cos_S, tan_T))
    if a.ndim == 1:  # one attitude: scalar trigonometry
        s2, c2, s3, c3 = math.sin(a[1]), math.cos(a[1]), math.sin(a[2]), math.cos(a[2])
    else:
        s2, c2, s3, c3 = np.sin(a[..., 1]), np.cos(a[..., 1]), np.sin(a[..., 2]), np.cos(a[..., 2])
    if out is None:
        A = np.empty((2, 3) + sS.shape)
    elif out.shape == (2, 3) + sS.shape:
        A = out
    else:
        raise ValueError(f"out must have shape {(2, 3) + sS.shape}, got {out.shape}")
    A_S, A_T = A[0], A[1]
    tT_cS = tT * cS
    np.multiply(tT, sS, out=A_S[1])
    # ∂S/∂α1 = sin α3 cos α2 − tan T cos S sin α2 − tan T cos α3 cos α2 sin S
    np.multiply(A_S[1], -(c3 * c2), out=A_S[0])
    A_S[0] += s3 * c2
    A_S[0] -= s2 * tT_cS
    # ∂S/∂α2 = −cos α3 − sin S sin α3 tan T
    A_S[1] *= -s3
    A_S[1] -= c3
    # ∂S/∂α3 = −tan T cos S
    np.negative(tT_cS, out=A_S[2])
    # ∂T/∂α1 = sin S sin α2 − cos S cos α3 cos α2
    np.multiply(sS, s2, out=A_T[0])
    A_T[0] -= (c3 * c2) * cS
    # ∂T/∂α2 = −sin α3 cos S
    np.multiply(cS, -s3, out=A_T[1])
    # ∂T/∂α3 = sin S
    A_T[2] = sS
    if out is None and sS.shape != shape:
        return A_S.reshape((3,) + shape), A_T.reshape((3,) + shape)
    return A_S, A_T
