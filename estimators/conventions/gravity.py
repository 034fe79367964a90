"""Gravity vector in NB ↔ the tilt rotations (α2, α3).

``g_B`` is the unit gravity vector in NB, pointing from the LM toward the lunar centre
(68-FM-125, "Attitude start routine").  In LV that direction is (−1, 0, 0), hence::

    g_B = F(α) (−1, 0, 0)ᵀ = (−cos α3 cos α2, sin α3 cos α2, −sin α2)
    α2 = asin(−g_z),   α3 = atan2(g_y, −g_x)

**Erratum.** The note prints α3 = tan⁻¹(g_y / g_x).  With the note's own F(α), g_x < 0
for an upright LM and that expression returns −α3.  This code follows F(α); the test
``test_gravity_erratum_note_formula_gives_minus_alpha3`` pins the difference.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .rotations import C_BL_from_alpha

__all__ = ["tilt_from_gravity", "gravity_from_alpha", "angle_between"]


def tilt_from_gravity(g_B: ArrayLike) -> tuple[NDArray, NDArray]:
    """(α2, α3) in rad from gravity ``g_B`` (…, 3) in NB (normalised here; must be non-zero).

    α2 in [−π/2, π/2], α3 in (−π, π].
    """
    g = np.asarray(g_B, dtype=float)
    n = np.linalg.norm(g, axis=-1, keepdims=True)
    if np.any(n == 0.0) or not np.all(np.isfinite(n)):
        raise ValueError("gravity vector must be finite and non-zero")
    g = g / n
    # α2 = asin(−g_z), written as atan2 for accuracy near ±90°
    a2 = np.arctan2(-g[..., 2], np.hypot(g[..., 0], g[..., 1]))
    # α3 = atan2(g_y, −g_x)   (erratum: not atan(g_y / g_x))
    a3 = np.arctan2(g[..., 1], -g[..., 0])
    return a2, a3


def gravity_from_alpha(alpha: ArrayLike) -> NDArray[np.float64]:
    """Unit gravity (…, 3) in NB for attitude α (…, 3), rad: ``F(α) · (−1, 0, 0)``."""
    return -C_BL_from_alpha(alpha)[..., :, 0]


def angle_between(u: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
    """Angle (rad) between vectors (…, 3), accurate at small angles (atan2 of |u×v|, u·v)."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), np.sum(u * v, axis=-1))
