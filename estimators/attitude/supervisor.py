"""Program supervisor (68-FM-125 flow chart 1, lost; this is the design).

Given up to two working batches, the LM vector, the CSM ephemeris and a mode:

* two batches are combined only if the gravity vectors before, between and after them
  agree within ``ProcessorOptions.gravity_tolerance_rad``; otherwise the result is
  ``lm_moved`` (with the measured angle) or ``lm_motion_unverified`` (a vector missing);
* mode I starts from the closed-form Wahba solution and solves α1, α2, α3;
* mode II takes α2, α3 from the named gravity vector and solves α1 only.  The covariance
  of α1 then includes the effect of the gravity angles' uncertainty as consider
  parameters: with Σ AᵀWA = [[N11, N1g], [Ng1, Ngg]] and P_g the covariance of (α2, α3),
  P11 = N11⁻¹ + N11⁻¹ N1g P_g Ng1 N11⁻¹ and P1g = −N11⁻¹ N1g P_g.  ``gravity_sigma_rad``
  (isotropic direction error of g, default 0: the gravity angles are treated as exact)
  gives P_g = σ² diag(1, 1/cos² α2);
* ``lm_position_sigma_m`` > 0 adds the LM vector's uncertainty to the covariance of the
  adjusted states as a consider parameter (:mod:`~estimators.attitude.consider`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..conventions.gravity import tilt_from_gravity
from ..conventions.radar import los_from_angles
from ..conventions.rotations import alpha_from_C_BL, wrap_2pi, wrap_pi
from ..ephemeris import Ephemeris
from .consider import consider_sensitivity, lm_position_partials
from .gravity_check import GravityCheck, GravityVector, check_lm_stationary
from .model import LmVector, Observations, WeightModel, build_observations
from .preprocess import WorkingBatch
from .processor import ProcessorOptions, Solution, Status, solve
from .start import azimuth_given_tilt, wahba_C_BL

__all__ = ["AttitudeResult", "estimate_attitude", "start_attitude"]


@dataclass(frozen=True)
class AttitudeResult:
    """Everything the processor tells about one determination.

    ``alpha_rad`` (3,) and ``covariance_rad2`` (3, 3) are None unless ``status`` is
    ``converged``.  ``observations`` and ``solution`` carry the per-frame detail
    (residuals, σ, used/edited/singular masks, iterates) for reports and recordings.
    """

    status: Status
    mode: str
    batches: tuple[str, ...]
    alpha_rad: NDArray | None
    covariance_rad2: NDArray | None
    iterations: int
    frames_used: int
    frames_rejected: int
    frames_invalid: int
    frames_seed: int
    frames_singular: int
    residual_rms_rad: tuple[float, float]
    residual_rms_sigma: tuple[float, float]
    gravity_check: GravityCheck | None
    message: str
    observations: Observations | None = None
    solution: Solution | None = None

    @property
    def converged(self) -> bool:
        return self.status is Status.CONVERGED

    @property
    def sigma_rad(self) -> NDArray | None:
        """√diag(covariance) (3,), rad."""
        return None if self.covariance_rad2 is None else np.sqrt(np.diag(self.covariance_rad2))


def start_attitude(obs: Observations, mode: str, gravity_B: NDArray | None = None) -> NDArray:
    """Closed-form start: Wahba (mode I) or azimuth given the gravity tilt (mode II)."""
    use = ~obs.seed
    u_B = los_from_angles(obs.shaft_rad[use], obs.trunnion_rad[use])
    u_L = obs.u_los_L[use]
    w = np.ones(u_B.shape[0])
    if mode == "I":
        return alpha_from_C_BL(wahba_C_BL(u_B, u_L, w))
    a2, a3 = tilt_from_gravity(gravity_B)
    a1 = azimuth_given_tilt(u_B, u_L, w, float(a2), float(a3))
    return np.array([wrap_2pi(a1), float(a2), float(a3)])


def _failure(status: Status, mode, ids, n_invalid, message, gcheck=None, obs=None, sol=None):
    return AttitudeResult(status, mode, ids, None, None, 0 if sol is None else sol.iterations,
                          0 if sol is None else int(sol.used.sum()),
                          0 if sol is None else int((sol.edited | sol.singular).sum()),
                          n_invalid, 0 if obs is None else int(obs.seed.sum()),
                          0 if sol is None else int(sol.singular.sum()),
                          (float("nan"), float("nan")), (float("nan"), float("nan")),
                          gcheck, message, obs, sol)


def estimate_attitude(batches: list[WorkingBatch], ephemeris: Ephemeris, lm: LmVector,
                      weights: WeightModel, *, mode: str = "I",
                      gravity_B: NDArray | None = None, gravity_sigma_rad: float = 0.0,
                      gravity_vectors: list[GravityVector] = (),
                      lm_position_sigma_m: float = 0.0,
                      options: ProcessorOptions = ProcessorOptions()) -> AttitudeResult:
    """Determine the LM attitude from one or two working batches.

    Parameters
    ----------
    batches : one or two :class:`WorkingBatch` (valid frames, observation times).
    ephemeris : CSM selenographic ephemeris covering every observation time.
    lm : the LM position vector used (LSD, PGNS or AGS estimate).
    weights : k1..k4, C1, C2.
    mode : "I" (all three rotations from RR data) or "II" (α2, α3 from ``gravity_B``).
    gravity_B : (3,) gravity in NB for mode II.
    gravity_sigma_rad : direction uncertainty of ``gravity_B`` for the mode II covariance.
    gravity_vectors : all telemetered gravity vectors, for the two-batch LM-moved check.
    lm_position_sigma_m : 1σ error (m) of the LM vector on each LV axis, carried into the
        covariance as a consider parameter (default 0: the note's covariance).

    Returns an :class:`AttitudeResult`; data that cannot give an attitude come back with a
    status other than ``converged`` and a one-line ``message``, never as numbers.
    """
    if mode not in ("I", "II"):
        raise ValueError(f"mode must be 'I' or 'II', got {mode!r}")
    if not 1 <= len(batches) <= 2:
        raise ValueError(f"one or two batches can be processed together, got {len(batches)}")
    if mode == "II" and gravity_B is None:
        raise ValueError("mode II needs a gravity vector")
    batches = sorted(batches, key=lambda b: b.t_s[0] if b.t_s.size else np.inf)
    ids = tuple(b.id for b in batches)
    n_invalid = sum(b.n_invalid for b in batches)
    gcheck = None
    if len(batches) == 2:
        gcheck = check_lm_stationary(list(gravity_vectors), [b.span_s for b in batches],
                                     options.gravity_tolerance_rad)
        if gcheck.missing:
            return _failure(Status.LM_MOTION_UNVERIFIED, mode, ids, n_invalid,
                            "cannot verify that the LM did not move: no gravity vector "
                            + " and none ".join(gcheck.missing), gcheck)
        if not gcheck.passed:
            return _failure(Status.LM_MOVED, mode, ids, n_invalid,
                            f"the LM moved between the batches: gravity vectors "
                            f"{', '.join(gcheck.compared)} differ by up to "
                            f"{np.degrees(gcheck.max_angle_rad):.4f} deg "
                            f"(tolerance {np.degrees(gcheck.tolerance_rad):.4f} deg)", gcheck)
    obs = build_observations(batches, ephemeris, lm)
    if obs.n - int(obs.seed.sum()) < options.min_frames:
        return _failure(Status.TOO_FEW_FRAMES, mode, ids, n_invalid,
                        f"{obs.n} valid frame(s) in {len(batches)} batch(es), at least "
                        f"{options.min_frames} besides the rate seeds are needed", gcheck, obs)
    alpha0 = start_attitude(obs, mode, gravity_B)
    free = (0, 1, 2) if mode == "I" else (0,)
    sol = solve(obs, weights, alpha0, free, options)
    if sol.status is not Status.CONVERGED:
        return _failure(sol.status, mode, ids, n_invalid, sol.message, gcheck, obs, sol)
    N = sol.normal_matrix
    if mode == "I":
        P = np.linalg.inv(N)
    else:
        a2 = sol.alpha_rad[1]
        Pg = gravity_sigma_rad**2 * np.diag([1.0, 1.0 / np.cos(a2) ** 2])
        n11_inv = 1.0 / N[0, 0]
        k = n11_inv * N[0, 1:]                        # N11⁻¹ N1g  (2,)
        P = np.zeros((3, 3))
        # P11 = N11⁻¹ + N11⁻¹ N1g P_g Ng1 N11⁻¹ ;  P1g = −N11⁻¹ N1g P_g
        P[0, 0] = n11_inv + k @ Pg @ k
        P[0, 1:] = P[1:, 0] = -k @ Pg
        P[1:, 1:] = Pg
    if lm_position_sigma_m > 0:
        # consider the LM vector: P += S P_r Sᵀ, S = N⁻¹ AᵀW H, P_r = σ² I (LV axes)
        H = lm_position_partials(obs, sol.alpha_rad, lm)
        w = np.where(np.concatenate([sol.used, sol.used]), sol.evaluation.weight, 0.0)
        S = consider_sensitivity(sol.evaluation.A, w, H, free)
        idx = np.ix_(free, free)
        P[idx] += lm_position_sigma_m**2 * (S @ S.T)
    P = 0.5 * (P + P.T)
    ev, used = sol.evaluation, sol.used
    rS, rT = ev.r_shaft[used], ev.r_trunnion[used]
    rms = (float(np.sqrt(np.mean(rS**2))), float(np.sqrt(np.mean(rT**2))))
    rms_sig = (float(np.sqrt(np.mean((rS / sol.sigma_shaft[used]) ** 2))),
               float(np.sqrt(np.mean((rT / sol.sigma_trunnion[used]) ** 2))))
    alpha = np.array([wrap_2pi(sol.alpha_rad[0]), sol.alpha_rad[1], wrap_pi(sol.alpha_rad[2])])
    return AttitudeResult(Status.CONVERGED, mode, ids, alpha, P, sol.iterations,
                          int(used.sum()), int((sol.edited | sol.singular).sum()), n_invalid,
                          int(obs.seed.sum()), int(sol.singular.sum()), rms, rms_sig, gcheck,
                          "", obs, sol)
