"""One covariance run: dispersions X and uncertainties C along a timeline (65-EG-11 §§I–III).

Between events both propagate as P ← Φ P Φᵀ (bias states constant).  At an event the
scalar measurements reduce C (Joseph form); X, the dispersion of the true state, is
untouched by measurements.  Guidance then acts on the estimated dispersion X̂ = X − C:

* midcourse check: D = B X̂ Bᵀ; correct when t ≥ ``earliest_s``, √tr D > deadband and
  δv / √tr D < ratio, where δv is the RMS velocity uncertainty √tr C_vv (``"velocity"``,
  65-EG-11's wording) or the RMS uncertainty of the correction itself √tr(B C Bᵀ)
  (``"correction"``); the measure adds √tr D;
* terminal checkpoint: D = B X̂ Bᵀ + Δv_ref Δv_refᵀ, always corrected; the measure adds
  √tr D − |Δv_ref| (the RMS increment beyond the reference braking, ``"excess"``) or
  √tr(B X̂ Bᵀ) (``"dispersion"``).

Execution errors of each correction come from :mod:`~estimators.covariance.execution`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .execution import implementation_error_covariance, unsensed_imu_error_covariance
from .guidance import apply_correction
from .timeline import MIDCOURSE, TERMINAL, Timeline
from .update import joseph_update

__all__ = ["SystemErrors", "CorrectionCriteria", "Correction", "CovarianceRun",
           "run_covariance", "propagate_covariance", "TERMINAL_MEASURES", "RATIO_UNCERTAINTIES"]

TERMINAL_MEASURES = ("excess", "dispersion")
RATIO_UNCERTAINTIES = ("velocity", "correction")


@dataclass(frozen=True)
class SystemErrors:
    """1σ errors effective during corrections (65-EG-11 Table I), SI: tail-off (m/s),
    pointing / dynamic misalignment (rad), accelerometer scale factor (–), platform (rad)."""

    tailoff_m_s: float
    pointing_rad: float
    accel_scale_factor: float
    platform_rad: float


@dataclass(frozen=True)
class CorrectionCriteria:
    """Midcourse criteria: ratio (–), deadband (m/s), no correction before ``earliest_s``;
    ``terminal_measure`` one of :data:`TERMINAL_MEASURES`, ``ratio_uncertainty`` one of
    :data:`RATIO_UNCERTAINTIES` (see the module docstring)."""

    ratio: float
    deadband_m_s: float
    earliest_s: float = 600.0
    terminal_measure: str = "excess"
    ratio_uncertainty: str = "velocity"

    def __post_init__(self):
        if self.terminal_measure not in TERMINAL_MEASURES:
            raise ValueError(f"terminal_measure must be one of {TERMINAL_MEASURES}")
        if self.ratio_uncertainty not in RATIO_UNCERTAINTIES:
            raise ValueError(f"ratio_uncertainty must be one of {RATIO_UNCERTAINTIES}")


@dataclass(frozen=True)
class Correction:
    """A correction made: time (s), phase (``"midcourse"``/``"terminal"``), RMS Δv √tr D
    (m/s), its contribution to the measure (m/s), |Δv_ref| (m/s, 0 in midcourse), and the
    ratio (RMS velocity uncertainty)/(RMS Δv) at the time."""

    t_s: float
    phase: str
    dv_rms_m_s: float
    measure_m_s: float
    dv_ref_m_s: float
    ratio: float


@dataclass(frozen=True)
class CovarianceRun:
    """Result of :func:`run_covariance`.

    ``X_event``/``C_event`` (K, n, n) after each event; ``X_out``/``C_out`` (L, n, n) at the
    timeline's output times; ``dv_mid_m_s`` the summed midcourse RMS Δv, ``dv_total_m_s``
    that plus the terminal measures.
    """

    corrections: tuple[Correction, ...]
    X_event: NDArray
    C_event: NDArray
    X_out: NDArray
    C_out: NDArray
    t_out: NDArray

    @property
    def midcourse_corrections(self) -> int:
        return sum(c.phase == "midcourse" for c in self.corrections)

    @property
    def dv_mid_m_s(self) -> float:
        return float(sum(c.measure_m_s for c in self.corrections if c.phase == "midcourse"))

    @property
    def dv_total_m_s(self) -> float:
        return float(sum(c.measure_m_s for c in self.corrections))


def propagate_covariance(P: ArrayLike, phi: ArrayLike) -> NDArray:
    """Φ P Φᵀ for P (…, n, n) and a 6-state Φ (…, 6, 6); bias states are constant."""
    P = np.asarray(P, dtype=float)
    phi = np.asarray(phi, dtype=float)
    n = P.shape[-1]
    A = np.broadcast_to(np.eye(n), phi.shape[:-2] + (n, n)).copy()
    A[..., :6, :6] = phi
    # P(t) = Φ P(t₀) Φᵀ
    out = A @ P @ np.swapaxes(A, -1, -2)
    return 0.5 * (out + np.swapaxes(out, -1, -2))


def run_covariance(X0: ArrayLike, C0: ArrayLike, timeline: Timeline,
                   criteria: CorrectionCriteria, errors: SystemErrors) -> CovarianceRun:
    """Run the linear covariance analysis from t = 0 with X(0) = X0, C(0) = C0 (n, n).

    State order: δr (m, inertial), δv (m/s, inertial), then the bias states of the
    timeline's measurement rows.
    """
    X = np.array(X0, dtype=float)
    C = np.array(C0, dtype=float)
    n = timeline.n_states
    if X.shape != (n, n) or C.shape != (n, n):
        raise ValueError(f"X0 and C0 must be ({n}, {n}) for this timeline, got {X.shape}, {C.shape}")
    K = timeline.t_s.size
    X_ev = np.empty((K, n, n))
    C_ev = np.empty((K, n, n))
    corrections: list[Correction] = []
    tl = timeline
    for k in range(K):
        X = propagate_covariance(X, tl.phi_step[k])
        C = propagate_covariance(C, tl.phi_step[k])
        for i in range(tl.meas_ptr[k], tl.meas_ptr[k + 1]):
            C = joseph_update(C, tl.H[i], tl.variance[i])
        act = tl.action[k]
        if act:
            B = tl.B[k]
            Xh = (X - C)[:6, :6]
            # D = B X̂ Bᵀ  (terminal: + Δv_ref Δv_refᵀ)
            D = B @ Xh @ B.T
            # δv = √tr C_vv, or √tr(B C Bᵀ) for the uncertainty of the correction itself
            unc = C[3:6, 3:6] if criteria.ratio_uncertainty == "velocity" else B @ C[:6, :6] @ B.T
            dv_unc = float(np.sqrt(max(np.trace(unc), 0.0)))
            if act == MIDCOURSE:
                dv = float(np.sqrt(max(np.trace(D), 0.0)))
                ratio = dv_unc / dv if dv > 0 else np.inf
                # correct if t ≥ t_earliest, √tr D > deadband and δv/√tr D < ratio
                do = (tl.t_s[k] >= criteria.earliest_s and dv > criteria.deadband_m_s
                      and ratio < criteria.ratio)
                measure, dv_ref_n, phase = dv, 0.0, "midcourse"
            else:
                d_disp = float(np.sqrt(max(np.trace(D), 0.0)))
                dvr = tl.dv_ref[k]
                D = D + np.outer(dvr, dvr)
                dv = float(np.sqrt(max(np.trace(D), 0.0)))
                dv_ref_n = float(np.linalg.norm(dvr))
                ratio = dv_unc / dv if dv > 0 else np.inf
                do = True
                # measure: √tr D − |Δv_ref| ("excess") or √tr(B X̂ Bᵀ) ("dispersion")
                measure = dv - dv_ref_n if criteria.terminal_measure == "excess" else d_disp
                phase = "terminal"
            if do:
                dX = implementation_error_covariance(D, errors.tailoff_m_s, errors.pointing_rad)
                Q = unsensed_imu_error_covariance(D, errors.accel_scale_factor, errors.platform_rad)
                X, C = apply_correction(X, C, B, dX, Q)
                corrections.append(Correction(float(tl.t_s[k]), phase, dv, measure, dv_ref_n, ratio))
        X_ev[k] = X
        C_ev[k] = C
    e = tl.event_of_out
    X_out = propagate_covariance(X_ev[e], tl.phi_out)
    C_out = propagate_covariance(C_ev[e], tl.phi_out)
    return CovarianceRun(tuple(corrections), X_ev, C_ev, X_out, C_out, tl.t_out)
