"""Reference frames: selenographic (SG), Moon-centred inertial (MCI), local vertical (LV).

| frame | origin | axes |
|---|---|---|
| SG  | Moon centre | x: prime meridian on the equator, z: north pole, y completes (Moon-fixed) |
| MCI | Moon centre | z: lunar spin pole, x: SG x at t = 0 (inertial) |
| LV  | Moon centre (68-FM-125 "moon-centred local vertical") | X: up through the site, Y: east, Z: north |
| ENU | landing site (MuJoCo world) | x: east, y: north, z: up |

Transformations (all passive):

* ``r_SG = C_SG_MCI(t) r_MCI`` with ``C_SG_MCI(t) = R3(ω_moon t)`` — the Moon turns east
  about z at ``OMEGA_MOON_RAD_S``.
* ``r_LV = C_LV_SG(φ, λ) r_SG`` with rows up, east, north (68-FM-125, "Observation
  computations", step 2)::

      [[ cφ cλ,  cφ sλ, sφ],
       [   −sλ,     cλ,  0],
       [−sφ cλ, −sφ sλ, cφ]]

* ``r_LV = C_LV_ENU r_ENU`` is the permutation (east, north, up) → (up, east, north).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .constants import OMEGA_MOON_RAD_S
from .rotations import R3

__all__ = [
    "C_LV_SG",
    "C_SG_MCI",
    "C_LV_ENU",
    "sg_from_mci",
    "mci_from_sg",
    "site_position_sg",
    "latitude_longitude_radius",
]

#: ENU (x east, y north, z up) → LV (X up, Y east, Z north).
C_LV_ENU = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
C_LV_ENU.setflags(write=False)


def C_LV_SG(latitude_rad: ArrayLike, longitude_rad: ArrayLike) -> NDArray[np.float64]:
    """SG → LV rotation at selenographic latitude φ and longitude λ (rad). Shape ``(..., 3, 3)``."""
    if np.ndim(latitude_rad) == 0 and np.ndim(longitude_rad) == 0:
        cp, sp = math.cos(latitude_rad), math.sin(latitude_rad)
        cl, sl = math.cos(longitude_rad), math.sin(longitude_rad)
        return np.array([[cp * cl, cp * sl, sp], [-sl, cl, 0.0], [-sp * cl, -sp * sl, cp]])
    phi = np.asarray(latitude_rad, dtype=float)
    lam = np.asarray(longitude_rad, dtype=float)
    cp, sp, cl, sl = np.cos(phi), np.sin(phi), np.cos(lam), np.sin(lam)
    zero = np.zeros_like(cp * cl)
    rows = [
        [cp * cl, cp * sl, sp + zero],
        [-sl + zero, cl + zero, zero],
        [-sp * cl, -sp * sl, cp + zero],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def C_SG_MCI(t_s: ArrayLike) -> NDArray[np.float64]:
    """MCI → SG rotation at time ``t_s`` (s from the MCI epoch). Shape ``t.shape + (3, 3)``."""
    # SG = R3(ω_moon t) · MCI
    return R3(OMEGA_MOON_RAD_S * np.asarray(t_s, dtype=float))


def sg_from_mci(r_MCI: ArrayLike, t_s: ArrayLike) -> NDArray[np.float64]:
    """Vectors (…, 3) in MCI at times ``t_s`` (…) → SG components (…, 3)."""
    return np.einsum("...ij,...j->...i", C_SG_MCI(t_s), np.asarray(r_MCI, dtype=float))


def mci_from_sg(r_SG: ArrayLike, t_s: ArrayLike) -> NDArray[np.float64]:
    """Vectors (…, 3) in SG at times ``t_s`` (…) → MCI components (…, 3)."""
    return np.einsum("...ji,...j->...i", C_SG_MCI(t_s), np.asarray(r_SG, dtype=float))


def site_position_sg(latitude_rad: ArrayLike, longitude_rad: ArrayLike,
                     radius_m: ArrayLike) -> NDArray[np.float64]:
    """SG position (…, 3) in m of a point at latitude, longitude (rad) and radius (m)."""
    phi = np.asarray(latitude_rad, dtype=float)
    lam = np.asarray(longitude_rad, dtype=float)
    r = np.asarray(radius_m, dtype=float)
    return np.stack([r * np.cos(phi) * np.cos(lam), r * np.cos(phi) * np.sin(lam),
                     r * np.sin(phi)], axis=-1)


def latitude_longitude_radius(r_SG: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
    """Inverse of :func:`site_position_sg`: (latitude rad, longitude rad in (−π, π], radius m)."""
    r_SG = np.asarray(r_SG, dtype=float)
    radius = np.linalg.norm(r_SG, axis=-1)
    lat = np.arctan2(r_SG[..., 2], np.hypot(r_SG[..., 0], r_SG[..., 1]))
    lon = np.arctan2(r_SG[..., 1], r_SG[..., 0])
    return lat, lon, radius
