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

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..conventions.frames import C_LV_SG
from ..conventions.radar import branch_of, partials_from_trig
from ..conventions.rotations import C_BL_from_alpha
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

    _rate_coeff: NDArray = field(init=False, repr=False, compare=False)
    _floor: NDArray = field(init=False, repr=False, compare=False)
    _coeff: NDArray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if not (self.k1_rad > 0 and self.k3_rad > 0 and self.k2_s >= 0 and self.k4_s >= 0
                and self.c1 > 0 and self.c2 > 0):
            raise ValueError(f"weight model needs k1, k3, c1, c2 > 0 and k2, k4 >= 0: {self}")
        # (shaft, trunnion) columns for the vectorised σ and W of ``evaluate``
        object.__setattr__(self, "_rate_coeff", np.array([[self.k2_s], [self.k4_s]]))
        object.__setattr__(self, "_floor", np.array([[self.k1_rad], [self.k3_rad]]))
        object.__setattr__(self, "_coeff", np.array([[self.c1], [self.c2]]))


@dataclass(frozen=True)
class Observations:
    """All frames of the processed batches, concatenated in time order.

    ``t_s`` (N,) observation times; ``shaft_rad``, ``trunnion_rad`` (N,) observed;
    ``branch`` (N,) ±1 from the observed trunnion; ``u_los_L`` (N, 3) unit LOS in LV;
    ``seed`` (N,) True for the first frame of each batch (seeds the rates only);
    ``batch`` (N,) index of the batch; ``range_m`` (N,) range to the CSM (m), or None.
    ``inv_dt`` (N,) is 1/(t_i − t_{i−1}) within a
    batch (0 at seeds), ``u_los_L_T`` (3, N) the LOS components for the hot loop, and
    ``cos_trunnion_obs`` (N,) |cos T| of the observed angles.
    """

    t_s: NDArray[np.float64]
    shaft_rad: NDArray[np.float64]
    trunnion_rad: NDArray[np.float64]
    branch: NDArray[np.float64]
    u_los_L: NDArray[np.float64]
    seed: NDArray[np.bool_]
    batch: NDArray[np.int64]
    range_m: NDArray[np.float64] | None = None
    inv_dt: NDArray[np.float64] = field(init=False, repr=False)
    u_los_L_T: NDArray[np.float64] = field(init=False, repr=False)
    _branch_pi: NDArray[np.float64] = field(init=False, repr=False)
    _seed2: NDArray[np.bool_] = field(init=False, repr=False)
    _observed: NDArray[np.float64] = field(init=False, repr=False)
    cos_trunnion_obs: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self):
        inv_dt = np.zeros(self.t_s.size)
        inv_dt[1:] = 1.0 / np.diff(self.t_s)
        inv_dt[self.seed] = 0.0
        object.__setattr__(self, "inv_dt", inv_dt)
        object.__setattr__(self, "u_los_L_T", np.ascontiguousarray(self.u_los_L.T))
        object.__setattr__(self, "_branch_pi", np.where(self.branch < 0, np.pi, 0.0))
        object.__setattr__(self, "_seed2", np.concatenate([self.seed, self.seed]))
        object.__setattr__(self, "_observed", np.concatenate([self.shaft_rad, self.trunnion_rad]))
        object.__setattr__(self, "cos_trunnion_obs", np.abs(np.cos(self.trunnion_rad)))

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
    range_m = np.linalg.norm(rho_L, axis=1)
    u_L = rho_L / range_m[:, None]
    return Observations(t, S, T, branch_of(T).astype(float), u_L, seed, batch, range_m)


class Evaluation:
    """Model evaluated at one attitude, shaft and trunnion stacked: N frames give 2N rows.

    ``shaft_rad``, ``trunnion_rad`` (N,) computed on each observation's branch;
    ``residual`` (2N,) observed − computed in (−π, π], shaft rows then trunnion rows;
    ``cos_trunnion`` (N,) |cos T| of the computed LOS (the singularity guard);
    ``A`` (3, 2N): row j is ∂y/∂α_j for every row y of ``residual``'s model, or None;
    ``sigma`` (2N,) σ from the computed rates (inf at seed frames), or None;
    ``weight`` (2N,) W = C/σ² (C1 on shaft rows, C2 on trunnion rows; 0 at seeds), or None.
    The ``r_``, ``A_`` and ``sigma_`` properties are views of the shaft and trunnion halves.
    (A plain slotted class: it is created several times per solve.)
    """

    __slots__ = ("shaft_rad", "trunnion_rad", "residual", "cos_trunnion", "A", "sigma", "weight")

    def __init__(self, shaft_rad, trunnion_rad, residual, cos_trunnion, A=None, sigma=None,
                 weight=None):
        self.shaft_rad = shaft_rad
        self.trunnion_rad = trunnion_rad
        self.residual = residual
        self.cos_trunnion = cos_trunnion
        self.A = A
        self.sigma = sigma
        self.weight = weight

    @property
    def n(self) -> int:
        return self.shaft_rad.size

    @property
    def r_shaft(self) -> NDArray:
        return self.residual[: self.n]

    @property
    def r_trunnion(self) -> NDArray:
        return self.residual[self.n:]

    @property
    def A_shaft(self) -> NDArray | None:
        return None if self.A is None else self.A[:, : self.n]

    @property
    def A_trunnion(self) -> NDArray | None:
        return None if self.A is None else self.A[:, self.n:]

    @property
    def sigma_shaft(self) -> NDArray | None:
        return None if self.sigma is None else self.sigma[: self.n]

    @property
    def sigma_trunnion(self) -> NDArray | None:
        return None if self.sigma is None else self.sigma[self.n:]


_TWO_PI = 2.0 * math.pi
_INV_TWO_PI = 1.0 / _TWO_PI


def _wrap(x: NDArray) -> NDArray:
    # x − 2π ⌈(x − π)/2π⌉ ∈ (−π, π]  (conventions.wrap_pi, in place for the hot loop)
    y = x - math.pi
    y *= _INV_TWO_PI
    np.ceil(y, out=y)
    y *= -_TWO_PI
    y += x
    return y


def evaluate(obs: Observations, alpha: NDArray, weights: WeightModel | None = None,
             partials: bool = True) -> Evaluation:
    """Computed angles, residuals and (optionally) partials and σ at attitude ``alpha``.

    Vectorised over frames; the only trigonometry per frame is two atan2.
    """
    # u_B = F(α) u_L
    X, Y, Z = C_BL_from_alpha(alpha) @ obs.u_los_L_T
    n = X.size
    c = obs.branch
    cX = c * X
    cZ = c * Z
    rxz = np.sqrt(X * X + Z * Z)
    # S = atan2(cX, cZ), T = atan2(−Y, c √(X² + Z²)) on the observation's branch c
    ST = np.empty((2, n))
    np.arctan2(cX, cZ, out=ST[0])
    np.arctan2(-Y, c * rxz, out=ST[1])
    # Δy = observed − computed, wrapped to (−π, π] (a no-op unless some |Δy| ≥ π)
    residual = obs._observed - ST.reshape(2 * n)
    if residual.max() >= math.pi or residual.min() <= -math.pi:
        residual = _wrap(residual)
    A = sigma = None
    if partials:
        # sin S = cX/ρ, cos S = cZ/ρ, tan T = −cY/ρ  (ρ = √(X² + Z²) > 0 off the singular line)
        inv = 1.0 / np.maximum(rxz, 1e-300)
        buf = np.empty((3, 2, n))
        partials_from_trig(cX * inv, cZ * inv, (-inv) * (c * Y), alpha, out=buf.transpose(1, 0, 2))
        A = buf.reshape(3, 2 * n)
    if weights is not None:
        # Rates on branch +1 (S1 = S − π, T1 = −(T − π) on branch −1): a change of branch
        # between frames cannot fake a jump, and |Ṡ|, |Ṫ| are the same on both branches.
        # Differences of angles are wrapped: |wrap(Δ)| = min(|Δ|, 2π − |Δ|) for |Δ| < 2π.
        ST1 = ST - obs._branch_pi
        ST1[1] *= c
        d = np.abs(ST1[:, 1:] - ST1[:, :-1])
        np.minimum(d, _TWO_PI - d, out=d)
        # σ_S = k1 + |k2 Ṡ|,  σ_T = k3 + |k4 Ṫ|,  Ṡ_i = (S_i − S_{i−1}) / (t_i − t_{i−1})
        sigma = np.empty(2 * n)
        sigma2 = sigma.reshape(2, n)
        np.multiply(d, obs.inv_dt[1:], out=sigma2[:, 1:])
        sigma2[:, 1:] *= weights._rate_coeff
        sigma2[:, 1:] += weights._floor
        # the first frame of each batch only seeds the differences
        sigma[obs._seed2] = np.inf
        # W_S = C1/σ_S², W_T = C2/σ_T²
        weight = sigma * sigma
        np.divide(weights._coeff, weight.reshape(2, n), out=weight.reshape(2, n))
        return Evaluation(ST[0], ST[1], residual, rxz, A, sigma, weight)
    return Evaluation(ST[0], ST[1], residual, rxz, A)
