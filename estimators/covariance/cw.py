"""Clohessy–Wiltshire relative motion about a circular orbit, and the LVLH frame it uses.

LVLH here: origin at the CSM, x radial (up), y along-track (completing the triad, the
direction of motion for a circular orbit), z along the orbit angular momentum.  The relative
state is p = C_LI (r_LEM − r_CSM), ṗ = C_LI (ρ̇ − ω × ρ), with ω = (r × v)/|r|² the frame's
inertial rate.  65-EG-11 Appendix C uses the same solution (its reference 5, Levine,
"The transition matrix for a circular orbit") in a different axis order; the form below is
the standard one (e.g. Vallado, *Fundamentals of Astrodynamics*, 4th ed., eq. 6-66) and is
checked against numerical propagation about the circular orbit in the tests.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["lvlh_dcm", "inertial_to_lvlh", "cw_transition", "skew"]


def skew(w: ArrayLike) -> NDArray:
    """[w×] (3, 3): skew(w) @ x == cross(w, x)."""
    x, y, z = np.asarray(w, dtype=float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def lvlh_dcm(r_C_I: ArrayLike, v_C_I: ArrayLike) -> NDArray:
    """C_LI (3, 3): rows are the LVLH axes (radial, along-track, normal) in the inertial frame."""
    r = np.asarray(r_C_I, dtype=float)
    h = np.cross(r, np.asarray(v_C_I, dtype=float))
    x = r / np.linalg.norm(r)
    z = h / np.linalg.norm(h)
    return np.vstack([x, np.cross(z, x), z])


def inertial_to_lvlh(r_C_I: ArrayLike, v_C_I: ArrayLike) -> NDArray:
    """T (6, 6) with (p, ṗ)_LVLH = T (ρ, ρ̇)_inertial for a relative state ρ about the CSM."""
    r = np.asarray(r_C_I, dtype=float)
    C = lvlh_dcm(r, v_C_I)
    # ω = (r × v) / |r|²  (the LVLH frame's inertial angular velocity)
    omega_I = np.cross(r, np.asarray(v_C_I, dtype=float)) / (r @ r)
    T = np.zeros((6, 6))
    T[:3, :3] = C
    T[3:, 3:] = C
    # ṗ = C (ρ̇ − ω × ρ)
    T[3:, :3] = -C @ skew(omega_I)
    return T


def cw_transition(n_rad_s: float, t_s: float) -> NDArray:
    """Clohessy–Wiltshire transition matrix Φ(t) (6, 6) in LVLH for mean motion n (rad/s).

    Maps (p, ṗ) at 0 to (p, ṗ) at ``t_s``; p in m, ṗ in m/s; axes radial, along-track, normal.
    """
    n = float(n_rad_s)
    nt = n * t_s
    s, c = np.sin(nt), np.cos(nt)
    return np.array([
        # x = (4 − 3c) x0 + (s/n) ẋ0 + (2/n)(1 − c) ẏ0
        [4 - 3 * c, 0, 0, s / n, 2 * (1 - c) / n, 0],
        # y = 6(s − nt) x0 + y0 − (2/n)(1 − c) ẋ0 + (4s − 3nt)/n ẏ0
        [6 * (s - nt), 1, 0, -2 * (1 - c) / n, (4 * s - 3 * nt) / n, 0],
        # z = c z0 + (s/n) ż0
        [0, 0, c, 0, 0, s / n],
        # ẋ = 3ns x0 + c ẋ0 + 2s ẏ0
        [3 * n * s, 0, 0, c, 2 * s, 0],
        # ẏ = −6n(1 − c) x0 − 2s ẋ0 + (4c − 3) ẏ0
        [-6 * n * (1 - c), 0, 0, -2 * s, 4 * c - 3, 0],
        # ż = −ns z0 + c ż0
        [0, 0, -n * s, 0, 0, c],
    ])
