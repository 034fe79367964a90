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
import numbers
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..conventions.frames import C_LV_SG
from ..conventions.radar import branch_of
from ..ephemeris import Ephemeris
from .preprocess import WorkingBatch
from .sums import CHUNK, rotate

__all__ = ["LmVector", "WeightModel", "Observations", "Evaluation", "build_observations",
           "evaluate"]


@dataclass(frozen=True)
class LmVector:
    """LM position: selenographic latitude, longitude (rad) and radius (m)."""

    latitude_rad: float
    longitude_rad: float
    radius_m: float


#: Largest and smallest weight C/k² (1/rad²) a weight model may imply; beyond them the
#: normal matrix could not be represented in double precision however it is scaled.
MAX_WEIGHT = 1e300
MIN_WEIGHT = 1e-300
#: Largest rate factor k/(s Δt) per row (see :meth:`Observations.weight_rows`).
_MAX_RATE_FACTOR = 1e300


@dataclass(frozen=True)
class WeightModel:
    """σ_S = k1 + |k2 Ṡ|, σ_T = k3 + |k4 Ṫ| (rad, with k2, k4 in s); W = C/σ².

    Internally the weights are scaled so that the largest possible one is 1: the processor
    works with w̃ = W / ``scale`` (``scale`` = max(C1, C2) / min(k1, k3)², 1/rad²), so the
    normal matrix neither under- nor overflows for any weights that are representable
    numbers.  ``ValueError`` for values that are not finite, of the wrong sign, or whose
    weights C/k² fall outside [1e-300, 1e300].
    """

    k1_rad: float
    k2_s: float
    k3_rad: float
    k4_s: float
    c1: float = 1.0
    c2: float = 1.0

    sigma_unit_rad: float = field(init=False, repr=False, compare=False)
    scale: float = field(init=False, repr=False, compare=False)
    _rate_coeff: NDArray = field(init=False, repr=False, compare=False)
    _floor: NDArray = field(init=False, repr=False, compare=False)
    _coeff: NDArray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        values = [self.k1_rad, self.k2_s, self.k3_rad, self.k4_s, self.c1, self.c2]
        if not all(isinstance(v, numbers.Real) and math.isfinite(v) for v in values):
            raise ValueError(f"weight model needs finite numbers: {self}")
        if not (self.k1_rad > 0 and self.k3_rad > 0 and self.k2_s >= 0 and self.k4_s >= 0
                and self.c1 > 0 and self.c2 > 0):
            raise ValueError(f"weight model needs k1, k3, c1, c2 > 0 and k2, k4 >= 0: {self}")
        for name, c, k in [("shaft", self.c1, self.k1_rad), ("trunnion", self.c2, self.k3_rad)]:
            # W = C/k² must be a representable number (k and C may each be, their ratio not)
            if not (MIN_WEIGHT <= c / k / k <= MAX_WEIGHT):
                raise ValueError(f"weight model: the {name} weight C/k^2 = {c / k / k:.3g} "
                                 f"1/rad^2 is outside [{MIN_WEIGHT:g}, {MAX_WEIGHT:g}]")
        s = min(self.k1_rad, self.k3_rad)
        c_max = max(self.c1, self.c2)
        object.__setattr__(self, "sigma_unit_rad", float(s))
        object.__setattr__(self, "scale", float(c_max / s / s))
        # (shaft, trunnion) columns for the vectorised σ̃ = σ/s and w̃ = (C/C_max)/σ̃²
        object.__setattr__(self, "_rate_coeff", np.minimum(
            np.array([[self.k2_s / s], [self.k4_s / s]]), _MAX_RATE_FACTOR))
        object.__setattr__(self, "_floor", np.array([[self.k1_rad / s], [self.k3_rad / s]]))
        object.__setattr__(self, "_coeff", np.array([[self.c1 / c_max], [self.c2 / c_max]]))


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
    _branch_pi2: NDArray[np.float64] = field(init=False, repr=False)
    _cache: dict = field(init=False, repr=False, compare=False)
    _cu_T: NDArray[np.float64] = field(init=False, repr=False)
    _neg_c: NDArray[np.float64] = field(init=False, repr=False)
    _seed_rows: NDArray[np.int64] = field(init=False, repr=False)
    _V_template: NDArray[np.float64] = field(init=False, repr=False)
    _one_branch: bool = field(init=False, repr=False)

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
        object.__setattr__(self, "_branch_pi2", np.concatenate([self._branch_pi, self._branch_pi]))
        object.__setattr__(self, "_cache", {})
        # c·u_L (the branch folded into the LOS: c X, c Y, c Z come out of one rotation)
        object.__setattr__(self, "_cu_T", np.ascontiguousarray(self.u_los_L_T * self.branch))
        object.__setattr__(self, "_neg_c", -self.branch)
        object.__setattr__(self, "_seed_rows", np.flatnonzero(self._seed2))
        V = np.zeros((3, 2 * self.n))
        V[1, : self.n] = -1.0
        object.__setattr__(self, "_V_template", V)
        object.__setattr__(self, "_one_branch", bool(np.all(self.branch == self.branch[:1])))

    def weight_rows(self, weights: "WeightModel") -> tuple[NDArray, NDArray, NDArray]:
        """Per-row coefficients (2N,) of a weight model for these frames: the rate factor
        k/(s Δt) (0 at seeds), the floor k/s and C/C_max, shaft rows then trunnion rows
        (cached: the hot loop multiplies contiguous arrays, no broadcasting)."""
        hit = self._cache.get(id(weights))
        rows = hit[1] if hit is not None and hit[0] is weights else None
        if rows is None:
            n = self.n
            with np.errstate(over="ignore"):
                rate = np.concatenate([self.inv_dt * weights._rate_coeff[0, 0],
                                       self.inv_dt * weights._rate_coeff[1, 0]])
            # a rate factor beyond 1e300 (k2/k1 of 1e300 and more) gives σ of 1e300 rad:
            # no weight either way, and never inf · 0 = nan for a frame at rest
            np.minimum(rate, _MAX_RATE_FACTOR, out=rate)
            floor = np.repeat(weights._floor[:, 0], n)
            coeff = np.repeat(weights._coeff[:, 0], n)
            rows = (rate, floor, coeff)
            if len(self._cache) > 8:
                self._cache.clear()
            self._cache[id(weights)] = (weights, rows)
        return rows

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
    ``AR`` (4, 2N) the rows of ``A`` and then ``residual`` in one array (``A`` and
    ``residual`` are views of it), or None;
    ``w`` (2N,) the scaled weights w̃ = W / ``WeightModel.scale`` (0 at seeds), or None;
    ``sigma`` (2N,) σ from the computed rates (inf at seed frames) and ``weight`` (2N,)
    W = C/σ² in 1/rad², computed on demand from the scaled values.
    The ``r_``, ``A_`` and ``sigma_`` properties are views of the shaft and trunnion halves.
    (A plain slotted class: it is created several times per solve.)
    """

    __slots__ = ("shaft_rad", "trunnion_rad", "residual", "cos_trunnion", "A", "AR", "w",
                 "_sigma_scaled", "_weights")

    def __init__(self, shaft_rad, trunnion_rad, residual, cos_trunnion, AR=None,
                 sigma_scaled=None, w=None, weights=None):
        self.shaft_rad = shaft_rad
        self.trunnion_rad = trunnion_rad
        self.residual = residual
        self.cos_trunnion = cos_trunnion
        self.AR = AR
        self.A = None if AR is None else AR[:3]
        self._sigma_scaled = sigma_scaled
        self.w = w
        self._weights = weights

    @property
    def n(self) -> int:
        return self.shaft_rad.size

    @property
    def sigma(self) -> NDArray | None:
        """σ (2N,), rad: σ_S = k1 + |k2 Ṡ| on shaft rows, σ_T on trunnion rows (inf at seeds)."""
        if self._sigma_scaled is None:
            return None
        return self._sigma_scaled * self._weights.sigma_unit_rad

    @property
    def weight(self) -> NDArray | None:
        """W = C/σ² (2N,), 1/rad² (0 at seeds)."""
        return None if self.w is None else self.w * self._weights.scale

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
        s = self.sigma
        return None if s is None else s[: self.n]

    @property
    def sigma_trunnion(self) -> NDArray | None:
        s = self.sigma
        return None if s is None else s[self.n:]


_TWO_PI = 2.0 * math.pi
# the reductions themselves (ndarray.max and .min add a Python-level wrapper per call)
_max = np.maximum.reduce
_min = np.minimum.reduce
_INV_TWO_PI = 1.0 / _TWO_PI


def _wrap(x: NDArray) -> NDArray:
    # x − 2π ⌈(x − π)/2π⌉ ∈ (−π, π]  (conventions.wrap_pi, in place for the hot loop)
    y = x - math.pi
    y *= _INV_TWO_PI
    np.ceil(y, out=y)
    y *= -_TWO_PI
    x += y
    return x


def _rotations(alpha: NDArray) -> NDArray:
    """F(α) = R3(α3) R2(α2) R1(α1) (the note's F11..F33) and the rotation axes
    E = (e1; e2; e3) in NB, (2, 3, 3), from one set of scalar sines and cosines."""
    a1, a2, a3 = alpha.tolist() if isinstance(alpha, np.ndarray) else alpha
    c1, s1 = math.cos(a1), math.sin(a1)
    c2, s2 = math.cos(a2), math.sin(a2)
    c3, s3 = math.cos(a3), math.sin(a3)
    return np.array([c3 * c2, s3 * c1 + c3 * s2 * s1, s3 * s1 - c3 * s2 * c1,
                     -s3 * c2, c3 * c1 - s3 * s2 * s1, c3 * s1 + s3 * s2 * c1,
                     s2, -c2 * s1, c2 * c1,
                     c3 * c2, -s3 * c2, s2, s3, c3, 0.0, 0.0, 0.0, 1.0]).reshape(2, 3, 3)


#: (−1, +1) down a column: the signs of the trunnion partials' X and Z components.
_SIGNS = np.array([[-1.0], [1.0]])


def evaluate(obs: Observations, alpha: NDArray, weights: WeightModel | None = None,
             partials: bool = True) -> Evaluation:
    """Computed angles, residuals and (optionally) partials and σ at attitude ``alpha``.

    Vectorised over frames; the only trigonometry per frame is two atan2.  The rotation
    of the LOS is a BLAS product kept on the calling thread (:mod:`.sums`).
    """
    CE = _rotations(alpha)
    n = obs.t_s.size
    small = n <= CHUNK            # one BLAS call on the calling thread (:mod:`.sums`)
    # c u_B = F(α) (c u_L): the body LOS on the observation's branch c
    cu = np.matmul(CE[0], obs._cu_T) if small else rotate(CE[0], obs._cu_T)
    cX, cY, cZ = cu
    c = obs.branch
    # ρ² = X² + Z²,  ρ = √(X² + Z²)
    xz2 = cu[::2] * cu[::2]
    rxz = np.add(xz2[0], xz2[1], out=xz2[0])
    np.sqrt(rxz, out=rxz)
    # S = atan2(cX, cZ), T = atan2(−Y, c ρ)
    ST = np.empty((2, n))
    np.arctan2(cX, cZ, out=ST[0])
    np.arctan2(np.multiply(cY, obs._neg_c), c * rxz, out=ST[1])
    AR = None
    if partials:
        AR = np.empty((4, 2 * n))
        residual = AR[3]
        np.subtract(obs._observed, ST.reshape(2 * n), out=residual)
    else:
        residual = obs._observed - ST.reshape(2 * n)
    # Δy = observed − computed, wrapped to (−π, π] (a no-op unless some |Δy| ≥ π)
    if _max(np.abs(residual)) >= math.pi:
        _wrap(residual)
    if partials:
        # The note's partials (conventions.radar.angle_partials) from the body LOS: a turn
        # δα_j about the rotation axis e_j (NB components) moves u_B by u_B × e_j δα_j, so
        # ∂y/∂α_j = e_j · (∇y_B × u_B) with
        #   ∇S × u = (XY/ρ², −1, ZY/ρ²),   ∇T × u = c (−Z, 0, X)/ρ      (ρ² = X² + Z²)
        # and e1 = (c3 c2, −s3 c2, s2), e2 = (s3, c3, 0), e3 = (0, 0, 1):  A = E V.
        # (XY = cX cY and ZY = cZ cY since c² = 1.)  Rows 0 and 2 of V are written as
        # pairs from c u_B/ρ = (sin S, t, cos S), t = cY/ρ: (sin S, cos S) t on the shaft
        # rows, (−cos S, sin S) on the trunnion rows; V[1] = (−1 on shaft rows, 0 on
        # trunnion rows).
        V = np.empty((3, 2 * n))
        V[1] = obs._V_template[1]
        inv = np.maximum(rxz, 1e-300)
        np.divide(1.0, inv, out=inv)
        u = cu * inv
        np.multiply(u[::2], u[1], out=V[::2, :n])
        np.multiply(u[2::-2], _SIGNS, out=V[::2, n:])
        if small:
            np.matmul(CE[1], V, out=AR[:3])
        else:
            rotate(CE[1], V, out=AR[:3])
    if weights is None:
        return Evaluation(ST[0], ST[1], residual, rxz, AR)
    # Rates on branch +1 (S1 = S − π, T1 = −(T − π) on branch −1): a change of branch
    # between frames cannot fake a jump, and |Ṡ|, |Ṫ| are the same on both branches
    # (so frames all on one branch difference S and T as they are).
    # Differences of angles are wrapped: |wrap(Δ)| = min(|Δ|, 2π − |Δ|) for |Δ| < 2π.
    # The shaft and trunnion rows are differenced as one array: the difference across
    # the two halves lands on a seed row (the first frame), which is overwritten.
    rate, floor, coeff = obs.weight_rows(weights)
    rate1, floor1 = rate[1:], floor[1:]
    D = ST.reshape(2 * n)
    if not obs._one_branch:
        D = D - obs._branch_pi2
        D[n:] *= c
    # σ̃ = σ/s:  σ_S = k1 + |k2 Ṡ|,  σ_T = k3 + |k4 Ṫ|,  Ṡ_i = (S_i − S_{i−1}) / (t_i − t_{i−1})
    sigma = np.empty(2 * n)
    d = sigma[1:]
    np.subtract(D[1:], D[:-1], out=d)
    np.abs(d, out=d)
    if _max(d) > math.pi:                      # (min(|Δ|, 2π − |Δ|) is |Δ| up to π)
        np.minimum(d, _TWO_PI - d, out=d)
    d *= rate1
    d += floor1
    # the first frame of each batch only seeds the differences
    sigma[obs._seed_rows] = np.inf
    # w̃ = (C/C_max)/σ̃² = W / scale  (W_S = C1/σ_S², W_T = C2/σ_T²), divided twice so
    # that σ̃ up to 1e301 underflows to zero weight rather than overflowing σ̃²
    w = coeff / sigma
    w /= sigma
    return Evaluation(ST[0], ST[1], residual, rxz, AR, sigma, w, weights)
