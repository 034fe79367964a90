"""Observation computations, weights and partials (68-FM-125, "Observation computations",
"Observation weights", "Partials").

For every frame: the CSM position from the interpolated selenographic ephemeris at the
observation time; the LM at R_LM = (r, 0, 0) in its local vertical; the unit LOS
``u_L = (R_CM − R_LM)/|R_CM − R_LM|``; the body LOS ``u_B = F(α) u_L``; computed shaft and
trunnion on the branch of the observation; residuals observed − computed wrapped to
(−π, π]; weights ``W_S = C1/σ_S²``, ``σ_S = k1 + |k2 Ṡ|`` (and T alike) with Ṡ the
difference of consecutive *computed* angles over their time difference.

Everything is vectorised over frames; nothing here loops over frames in Python.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..conventions.frames import C_LV_SG
from ..conventions.radar import angle_partials, branch_of
from ..conventions.rotations import C_BL_from_alpha, wrap_pi
from ..ephemeris import Ephemeris
from .preprocess import WorkingBatch

__all__ = ["LmVector", "WeightModel", "Observations", "Evaluation", "build_observations",
           "evaluate"]


@dataclass(frozen=True)
class LmVector:
    """LM position: selenographic latitude, longitude (rad) and radius (m)."""

    latitude_rad: float
    longitude_rad: float
    radius_m: float


@dataclass(frozen=True)
class WeightModel:
    """σ_S = k1 + |k2 Ṡ|, σ_T = k3 + |k4 Ṫ| (rad, with k2, k4 in s); W = C/σ²."""

    k1_rad: float
    k2_s: float
    k3_rad: float
    k4_s: float
    c1: float = 1.0
    c2: float = 1.0

    def __post_init__(self):
        if not (self.k1_rad > 0 and self.k3_rad > 0 and self.k2_s >= 0 and self.k4_s >= 0
                and self.c1 > 0 and self.c2 > 0):
            raise ValueError(f"weight model needs k1, k3, c1, c2 > 0 and k2, k4 >= 0: {self}")


@dataclass(frozen=True)
class Observations:
    """All frames of the processed batches, concatenated in time order.

    ``t_s`` (N,) observation times; ``shaft_rad``, ``trunnion_rad`` (N,) observed;
    ``branch`` (N,) ±1 from the observed trunnion; ``u_los_L`` (N, 3) unit LOS in LV;
    ``seed`` (N,) True for the first frame of each batch (seeds the rates only);
    ``batch`` (N,) index of the batch.
    """

    t_s: NDArray[np.float64]
    shaft_rad: NDArray[np.float64]
    trunnion_rad: NDArray[np.float64]
    branch: NDArray[np.float64]
    u_los_L: NDArray[np.float64]
    seed: NDArray[np.bool_]
    batch: NDArray[np.int64]

    @property
    def n(self) -> int:
        return int(self.t_s.size)


def build_observations(batches: list[WorkingBatch], ephemeris: Ephemeris,
                       lm: LmVector) -> Observations:
    """Interpolate the CSM and form the unit LOS in LV for every frame of ``batches``."""
    t = np.concatenate([b.t_s for b in batches])
    S = np.concatenate([b.shaft_rad for b in batches])
    T = np.concatenate([b.trunnion_rad for b in batches])
    seed = np.zeros(t.size, dtype=bool)
    starts = np.cumsum([0] + [b.t_s.size for b in batches[:-1]])
    seed[starts] = True
    batch = np.repeat(np.arange(len(batches)), [b.t_s.size for b in batches])
    r_cm_SG = ephemeris.position(t)
    # R_CM in LV: C_LV_SG(φ, λ) R_SG ; R_LM = (r, 0, 0)
    rho_L = r_cm_SG @ C_LV_SG(lm.latitude_rad, lm.longitude_rad).T
    rho_L[:, 0] -= lm.radius_m
    u_L = rho_L / np.linalg.norm(rho_L, axis=1, keepdims=True)
    return Observations(t, S, T, branch_of(T).astype(float), u_L, seed, batch)


@dataclass(frozen=True)
class Evaluation:
    """Model evaluated at one attitude (all arrays (N,) unless noted).

    ``shaft_rad``, ``trunnion_rad`` computed on each observation's branch;
    ``r_shaft``, ``r_trunnion`` residuals observed − computed in (−π, π];
    ``cos_trunnion`` |cos T| of the computed LOS (the singularity guard);
    ``A_shaft``, ``A_trunnion`` (N, 3) rows of ∂(S, T)/∂α, or None;
    ``sigma_shaft``, ``sigma_trunnion`` σ from the computed rates (inf at seed frames), or None.
    """

    shaft_rad: NDArray
    trunnion_rad: NDArray
    r_shaft: NDArray
    r_trunnion: NDArray
    cos_trunnion: NDArray
    A_shaft: NDArray | None = None
    A_trunnion: NDArray | None = None
    sigma_shaft: NDArray | None = None
    sigma_trunnion: NDArray | None = None


def evaluate(obs: Observations, alpha: NDArray, weights: WeightModel | None = None,
             partials: bool = True) -> Evaluation:
    """Computed angles, residuals and (optionally) partials and σ at attitude ``alpha``."""
    u_B = obs.u_los_L @ C_BL_from_alpha(alpha).T
    X, Y, Z = u_B[:, 0], u_B[:, 1], u_B[:, 2]
    rxz = np.hypot(X, Z)
    c = obs.branch
    # S = atan2(cX, cZ), T = atan2(−Y, c √(X² + Z²)) on the observation's branch c
    S = np.arctan2(c * X, c * Z)
    T = np.arctan2(-Y, c * rxz)
    r_S = wrap_pi(obs.shaft_rad - S)
    r_T = wrap_pi(obs.trunnion_rad - T)
    A_S = A_T = sig_S = sig_T = None
    if partials:
        A = angle_partials(S, T, alpha)
        A_S, A_T = A[:, 0, :], A[:, 1, :]
    if weights is not None:
        # Ṡ_i = (S_i − S_{i−1}) / (t_i − t_{i−1}), from computed angles; the first frame
        # of each batch only seeds the differences.
        # Rates are taken on branch +1 (S1 = S − π, T1 = −(T − π) on branch −1), so a
        # change of branch between frames cannot fake a jump; |Ṡ| and |Ṫ| are the same
        # on both branches.
        dt = np.diff(obs.t_s, prepend=obs.t_s[0])
        dt[obs.seed] = 1.0
        neg_pi = np.where(c < 0, np.pi, 0.0)
        S1 = S - neg_pi
        T1 = c * (T - neg_pi)
        dS = wrap_pi(np.diff(S1, prepend=S1[0]))
        dT = wrap_pi(np.diff(T1, prepend=T1[0]))
        # σ_S = k1 + |k2 Ṡ|,  σ_T = k3 + |k4 Ṫ|
        sig_S = weights.k1_rad + np.abs(weights.k2_s * dS / dt)
        sig_T = weights.k3_rad + np.abs(weights.k4_s * dT / dt)
        sig_S[obs.seed] = np.inf
        sig_T[obs.seed] = np.inf
    return Evaluation(S, T, r_S, r_T, rxz, A_S, A_T, sig_S, sig_T)
