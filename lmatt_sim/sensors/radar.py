"""Rendezvous-radar shaft and trunnion frames from the true geometry.

Truth: the CSM on its Keplerian orbit, the LM at its true site with true attitude C_BL.
The measured angles are the true angles on the requested gimbal branch plus white noise
with σ_S = k1 + |k2 Ṡ|, σ_T = k3 + |k4 Ṫ| (Ṡ, Ṫ the true rates), optional gross errors,
quantised to CDU counts (``counts = round((angle mod 2π) / granularity)``).  Frames can be
marked invalid (a minus sign on both counts).  Time tags are ``t_obs − time_tag_offset``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from estimators.attitude import LmVector, RawBatch
from estimators.conventions import C_LV_SG, angles_from_los, site_position_sg, wrap_2pi, wrap_pi

from ..orbit import CsmOrbit

__all__ = ["RadarNoise", "RadarFrames", "true_los_lv", "simulate_rr_batch",
           "SHAFT_RAD_PER_COUNT", "TRUNNION_RAD_PER_COUNT"]

#: LM RR CDU shaft step, 2π/2¹⁵ rad (conventions §3).
SHAFT_RAD_PER_COUNT = 2.0 * np.pi / 2**15
#: Trunnion step 2π/2¹⁷ rad as modelled by NASSP (conventions §3; configurable).
TRUNNION_RAD_PER_COUNT = 2.0 * np.pi / 2**17


@dataclass(frozen=True)
class RadarNoise:
    """Angle noise σ = k1 + |k2 · rate| (rad, s) for shaft and trunnion, plus gross errors."""

    k1_rad: float = 1e-3
    k2_s: float = 0.0
    k3_rad: float = 1e-3
    k4_s: float = 0.0
    gross_fraction: float = 0.0
    gross_error_rad: float = 0.0


@dataclass(frozen=True)
class RadarFrames:
    """A simulated batch and its truth: ``raw`` counts, the true angles (rad, (N,)) and the
    indices of frames given gross errors or marked invalid."""

    raw: RawBatch
    shaft_true_rad: NDArray
    trunnion_true_rad: NDArray
    gross: NDArray
    invalid: NDArray


def true_los_lv(orbit: CsmOrbit, t_obs_s: NDArray, site: LmVector) -> NDArray:
    """Unit LOS LM → CSM in the site's LV frame (N, 3) at observation times."""
    rho_SG = orbit.position_sg(t_obs_s) - site_position_sg(site.latitude_rad,
                                                            site.longitude_rad, site.radius_m)
    rho_L = rho_SG @ C_LV_SG(site.latitude_rad, site.longitude_rad).T
    return rho_L / np.linalg.norm(rho_L, axis=1, keepdims=True)


def simulate_rr_batch(batch_id: str, orbit: CsmOrbit, t_obs_s: NDArray, site: LmVector,
                      C_BL: NDArray, rng: np.random.Generator, *, branch: int = -1,
                      noise: RadarNoise | None = None, time_tag_offset_s: float = 0.05,
                      shaft_rad_per_count: float = SHAFT_RAD_PER_COUNT,
                      trunnion_rad_per_count: float = TRUNNION_RAD_PER_COUNT,
                      invalid_fraction: float = 0.0) -> RadarFrames:
    """Simulate one RR batch observed at ``t_obs_s`` (N,) from the LM at ``site``.

    ``branch`` −1 gives RR mode-2 angles (cos T < 0), +1 mode 1.  ``noise=None`` gives
    exact angles (then only quantisation remains; pass a tiny granularity for exact data).
    """
    t_obs_s = np.asarray(t_obs_s, dtype=float)
    u_B = true_los_lv(orbit, t_obs_s, site) @ np.asarray(C_BL).T
    S0, T0 = angles_from_los(u_B, branch)
    S, T = S0.copy(), T0.copy()
    n = t_obs_s.size
    gross = np.zeros(0, dtype=int)
    if noise is not None:
        dS = np.gradient(np.unwrap(S0), t_obs_s)
        dT = np.gradient(np.unwrap(T0), t_obs_s)
        S = S + rng.normal(size=n) * (noise.k1_rad + np.abs(noise.k2_s * dS))
        T = T + rng.normal(size=n) * (noise.k3_rad + np.abs(noise.k4_s * dT))
        if noise.gross_fraction > 0:
            gross = np.sort(rng.choice(n, size=int(round(noise.gross_fraction * n)), replace=False))
            which = rng.integers(0, 3, gross.size)  # 0 shaft, 1 trunnion, 2 both
            sign = rng.choice([-1.0, 1.0], size=(gross.size, 2))
            S[gross] += np.where(which != 1, sign[:, 0] * noise.gross_error_rad, 0.0)
            T[gross] += np.where(which != 0, sign[:, 1] * noise.gross_error_rad, 0.0)
    # counts = round((angle mod 2π) / granularity), kept in [0, 2π / granularity)
    n_s = int(round(2 * np.pi / shaft_rad_per_count))
    n_t = int(round(2 * np.pi / trunnion_rad_per_count))
    cs = np.mod(np.rint(wrap_2pi(S) / shaft_rad_per_count).astype(np.int64), n_s)
    ct = np.mod(np.rint(wrap_2pi(T) / trunnion_rad_per_count).astype(np.int64), n_t)
    invalid = np.zeros(0, dtype=int)
    mask = np.zeros(n, dtype=bool)
    if invalid_fraction > 0:
        invalid = np.sort(rng.choice(np.arange(1, n), size=int(round(invalid_fraction * n)),
                                     replace=False))
        mask[invalid] = True
        cs[invalid] *= -1
        ct[invalid] *= -1
    raw = RawBatch(batch_id, t_obs_s - time_tag_offset_s, cs, ct, mask)
    return RadarFrames(raw, wrap_pi(S0), wrap_pi(T0), gross, invalid)
