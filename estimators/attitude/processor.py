"""Convergence processor: weighted Gauss–Newton with data editing.

The note's flow chart 2 is lost; this is the design (docs/attitude-processor.md):

1. *Active frames* are the frames that may enter the correction: not the first frame of a
   batch (it only seeds the rates) and not near the gimbal singularity
   (|cos T_observed| < ``min_cos_trunnion``).  Frames whose *computed* |cos T| falls
   below the same bound are left out of that round too.
2. *Gauss–Newton iterations* (iteratively re-weighted): at each iterate the weights
   W_S = C1/σ_S², W_T = C2/σ_T² are evaluated from the computed angles, then
   ΔF = (Σ AᵀWA)⁻¹ (Σ AᵀW Δy).  Steps larger than ``max_step_rad`` are scaled down, and
   the step is halved (up to 30 times) while it increases the weighted cost at the
   iterate's weights — the divergence guard.  Converged when max |ΔF| ≤
   ``convergence_rad``, or when the error left after the correction, estimated from the
   observed contraction ρ = |ΔF_k|/|ΔF_k−1| < 0.1 as |ΔF_k| ρ/(1 − ρ), is; that last
   correction is applied without another evaluation, so residuals, σ and the normal
   matrix are reported at an attitude within ``convergence_rad`` of the solution.
   ``max_iterations`` bounds a round.  A normal matrix whose weakest direction has
   σ > ``max_sigma_rad`` or whose condition number exceeds ``max_condition`` stops the
   processor with status ``unobservable``.  Gravity vectors (the fused mode) add their
   rows (:mod:`~estimators.attitude.gravity_rows`) to every sum.  The sums run over
   weights scaled to at most 1 (``WeightModel.scale``): no normal matrix under- or
   overflows.
3. *Data editing* after each converged round: normalised residuals z = Δy/σ for every
   active frame; a robust scale s = max(1, 1.4826 · median |z|); a frame is accepted when
   both |z_S| and |z_T| ≤ ``edit_sigma`` · s.  Rejected frames may come back in a later
   round.  The next round re-iterates from the current solution.
4. *Editing always ends*: it stops when the accepted set is unchanged (a fixed point).
   When a round produces a set seen in an earlier round (editing would cycle), or after
   ``max_edit_rounds`` rounds, the final set is the intersection of the sets since that
   earlier occurrence (at the round limit: of the last two sets) — every frame rejected
   anywhere in the cycle stays rejected — and one last round solves on it.  So at most
   ``max_edit_rounds`` + 1 rounds run, and editing never makes the result
   ``not_converged``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .linalg3 import eig_extremes, solve_small
from .options import ProcessorOptions, Status
from .editing import _edit, _observed_masks, edit_rounds, frame_classes, robust_start
from .model import Evaluation, Observations, WeightModel, _min, evaluate
from .sums import CHUNK, dot, gram

__all__ = ["ProcessorOptions", "Status", "Solution", "solve"]

_solve_small = solve_small  # the former private name


@dataclass(frozen=True)
class Solution:
    """Result of :func:`solve` (per-frame arrays have shape (N,)).

    ``alpha_rad`` (3,) final attitude (also for failures: the last iterate);
    ``normal_scaled`` (3, 3) Σ AᵀW̃A over the used frames (and gravity rows) with all
    three columns, at the solution, in the scaled weights W̃ = W / ``weight_scale``;
    ``normal_matrix`` the same in 1/rad²; ``used`` frames in the final correction;
    ``edited`` active frames rejected by data editing; ``singular`` frames rejected at the
    cos T guard; ``evaluation`` the model at the solution; ``sigma_shaft``/
    ``sigma_trunnion`` the final σ; ``alpha_history`` (K, 3) the start and every accepted
    iterate; ``edit_cycle`` True when editing ended by the cycle or round-limit rule.
    """

    status: Status
    alpha_rad: NDArray
    normal_scaled: NDArray
    iterations: int
    edit_rounds: int
    used: NDArray
    edited: NDArray
    singular: NDArray
    evaluation: Evaluation
    sigma_shaft: NDArray
    sigma_trunnion: NDArray
    alpha_history: NDArray
    message: str = ""
    free: tuple[int, ...] = field(default=(0, 1, 2))
    weight_scale: float = 1.0
    edit_cycle: bool = False

    @property
    def normal_matrix(self) -> NDArray:
        """Σ AᵀWA (3, 3), 1/rad² (may overflow to inf only for absurd weights)."""
        with np.errstate(over="ignore"):
            return self.normal_scaled * self.weight_scale


def _normal_equations(ev: Evaluation, w: NDArray) -> list[list[float]]:
    """G = Σ [A; Δy] W [A; Δy]ᵀ (4, 4) over the stacked rows: N = G[:3][:3] = Σ AᵀWA,
    b = G[:3][3] = Σ AᵀW Δy and the cost J = G[3][3] = Σ W Δy².

    BLAS products kept on the calling thread (:mod:`.sums`).
    """
    return gram(ev.AR * w, ev.AR).tolist()


def _cost(ev: Evaluation, w: NDArray) -> float:
    """Weighted sum of squared residuals Σ W Δy² over the stacked shaft and trunnion rows."""
    r = ev.residual
    return dot(w * r, r)


def _weights(ev: Evaluation, mask: NDArray) -> NDArray:
    """w̃ where ``mask`` (N,) allows, zero elsewhere; (2N,)."""
    return np.where(np.concatenate([mask, mask]), ev.w, 0.0)


def _observability(N_free: list[list[float]], scale: float, opt: ProcessorOptions,
                   rms_z=lambda: math.nan) -> str:
    """Empty string when the free states are observable, else the reason (``N_free`` in
    scaled weights: the true normal matrix is ``scale`` times it; ``rms_z()`` the RMS of
    the normalised residuals, asked for only then, to tell declared noise that is too
    large from geometry)."""
    lo, hi = eig_extremes(N_free)
    if not hi > 0:
        return "the normal matrix is zero: no information in the used frames"
    if lo <= hi / opt.max_condition:
        cond = f"{hi / lo:.1e}" if lo > hi * 1e-300 else "infinite"
        return (f"the normal matrix is singular (condition {cond} > {opt.max_condition:.0e}): "
                f"an axis is unobservable with this geometry")
    # σ_weak = 1/√(λ_min scale), without forming λ_min scale (it may overflow)
    sigma_weak = 1.0 / math.sqrt(lo) / math.sqrt(scale)
    if sigma_weak > opt.max_sigma_rad:
        head = (f"the weakest axis has sigma {math.degrees(sigma_weak):.4g} deg > "
                f"{math.degrees(opt.max_sigma_rad):.4g} deg")
        rms = rms_z()
        if rms < 0.1:
            return (f"{head}: the geometry is sound (condition {hi / lo:.1e}) but the weights "
                    f"declare far more noise than the residuals show (RMS {rms:.2g} of the "
                    f"declared sigma): k1..k4 (or C1, C2) are too large for an attitude")
        return (f"{head}: the declared noise (k1..k4, C1, C2) is too large for these frames "
                f"to give an attitude (condition of the geometry {hi / lo:.1e})")
    return ""


def _sub(N, b, free):
    if len(free) == 3:
        return N, b
    return [[N[i][j] for j in free] for i in free], [b[i] for i in free]


def _gauss_newton(obs: Observations, weights: WeightModel, alpha0: NDArray, ev: Evaluation,
                  accepted: NDArray, free: tuple[int, ...], opt: ProcessorOptions,
                  contraction: float = math.inf):
    """Iteratively re-weighted Gauss–Newton over the ``accepted`` frames from ``alpha0``,
    where ``ev`` is the model (with partials and σ) at ``alpha0``.

    ``contraction`` is the rate ρ measured in the previous editing round, used for the
    convergence test of this round's first correction (a round after editing starts at the
    previous solution, so its first correction is small and the local rate is the same).

    Returns ``(status, alpha, evaluation, final_step, iterations, history, detail, rho)``:
    ``evaluation`` belongs to ``alpha``, the last evaluated iterate, and ``final_step``
    (3,) is the last correction, at most ``convergence_rad`` in error, that the converged
    solution ``alpha + final_step`` still includes.  ``detail`` is the (scaled) normal
    matrix of that last iterate when converged, else the reason as a message; ``rho`` the
    last contraction measured.
    """
    alpha = np.array(alpha0, dtype=float)
    history = []
    zero = np.zeros(3)
    previous = math.inf  # size of the previous full Gauss–Newton correction
    n = accepted.size
    masks = _observed_masks(obs, opt)
    if accepted is masks.active and masks.n_singular_obs == 0:
        # every frame but the seeds, whose weight is zero already: w̃ as evaluated
        n_accepted, accepted2 = masks.n_active, None
    else:
        n_accepted = int(np.count_nonzero(accepted))
        accepted2 = np.empty(2 * n)      # the accepted set on both rows, as weights' factor
        accepted2[:n] = accepted
        accepted2[n:] = accepted
    all_free = len(free) == 3
    min_cos = opt.min_cos_trunnion
    small = 2 * n <= CHUNK
    for it in range(1, opt.max_iterations + 1):
        if _min(ev.cos_trunnion) >= min_cos:
            n_usable = n_accepted            # no computed angle near the singularity
            # W_S = C1/σ_S², W_T = C2/σ_T², from the computed angles at this iterate
            w = ev.w if accepted2 is None else ev.w * accepted2
        else:
            usable = accepted & (ev.cos_trunnion >= min_cos)
            n_usable = int(np.count_nonzero(usable))
            w = _weights(ev, usable)
        if n_usable < opt.min_frames:
            return (Status.TOO_FEW_FRAMES, alpha, ev, zero, it - 1, history,
                    f"{n_usable} usable frame(s), at least {opt.min_frames} needed", contraction)
        AR = ev.AR
        # G = Σ [A; Δy] W [A; Δy]ᵀ (:func:`_normal_equations`; one BLAS call on this thread)
        (N0, N1, N2, N3) = (np.matmul(AR * w, AR.T) if small else gram(AR * w, AR)).tolist()
        N = [N0[:3], N1[:3], N2[:3]]
        b = [N0[3], N1[3], N2[3]]
        J = N3[3]
        # ΔF = (Σ AᵀWA)⁻¹ (Σ AᵀW Δy) over the free states
        Nf, bf = (N, b) if all_free else _sub(N, b, free)
        dx = solve_small(Nf, bf, opt.max_condition)
        if dx is None:
            reason = (_observability(Nf, weights.scale, opt)
                      or "the normal matrix is singular")
            return Status.UNOBSERVABLE, alpha, ev, zero, it - 1, history, reason, contraction
        step = max(map(abs, dx))
        # Converged when the correction is within tolerance, or when the error left after
        # applying it, estimated from the observed contraction ρ = |ΔF_k| / |ΔF_k−1| as
        # |ΔF_k| ρ / (1 − ρ), is (only trusted for clearly contracting iterations, ρ < 0.1).
        rho = step / previous if previous < math.inf else (contraction if it == 1 else math.inf)
        if previous < math.inf:
            contraction = rho
        if step <= opt.convergence_rad or (rho < 0.1 and step * rho / (1.0 - rho) <= opt.convergence_rad):
            final = np.array(dx) if all_free else _embed(dx, free)
            return Status.CONVERGED, alpha, ev, final, it, history, N, contraction
        previous = step
        if step > opt.max_step_rad:
            dx = [x * opt.max_step_rad / step for x in dx]
            step = opt.max_step_rad
            previous = math.inf  # a capped step says nothing about the contraction
        for _ in range(30):
            trial = alpha + (np.array(dx) if all_free else _embed(dx, free))
            ev_t = evaluate(obs, trial, weights)
            r_t = ev_t.residual
            J_t = float(np.dot(w * r_t, r_t)) if small else _cost(ev_t, w)
            # divergence guard: accept only steps that do not increase the weighted cost
            if J_t <= J * (1.0 + 1e-12):
                break
            dx = [0.5 * x for x in dx]
            step *= 0.5
            previous = math.inf
        else:
            return (Status.DIVERGED, alpha, ev, zero, it, history,
                    "no step along the Gauss-Newton direction reduces the weighted residuals",
                    contraction)
        alpha, ev = trial, ev_t
        history.append(alpha)
    return (Status.NOT_CONVERGED, alpha, ev, zero, opt.max_iterations, history,
            f"no convergence in {opt.max_iterations} iterations", contraction)


def _embed(dx: list[float], free: tuple[int, ...]) -> NDArray:
    """The correction of the ``free`` states as a full (3,) vector (zero elsewhere)."""
    out = np.zeros(3)
    out[list(free)] = dx
    return out


def solve(obs: Observations, weights: WeightModel, alpha0: NDArray,
          free: tuple[int, ...] = (0, 1, 2),
          opt: ProcessorOptions = ProcessorOptions()) -> Solution:
    """Run the convergence processor from ``alpha0`` (3,), adjusting the states ``free``
    (modes I and II; the fused mode is :func:`estimators.attitude.fused.solve_fused`).

    Every valid frame ends in exactly one of: rate seed, ``used``, ``edited``, ``singular``.
    """
    free = tuple(free)
    active = _observed_masks(obs, opt).active
    alpha = np.array(alpha0, dtype=float)
    history = [alpha]
    ev = evaluate(obs, alpha, weights)
    alpha, ev, accepted, screened = robust_start(obs, weights, alpha, ev, active, free, opt)
    if screened:
        history.append(alpha)

    def round_fn(a, e, acc, rho):
        return _gauss_newton(obs, weights, a, e, acc, free, opt, rho)

    out = edit_rounds(round_fn, lambda a, e: _edit(obs, e, active, opt), alpha, ev, accepted, opt)
    status, alpha, ev = out.status, out.alpha, out.ev
    history.extend(out.history)
    _, used, edited, singular = frame_classes(obs, ev, out.accepted, opt)
    message = "" if status is Status.CONVERGED else out.detail
    if status is Status.CONVERGED:
        N = out.detail
    else:
        G = _normal_equations(ev, _weights(ev, used))
        N = [G[0][:3], G[1][:3], G[2][:3]]
    if status is Status.CONVERGED:
        reason = _observability(N if len(free) == 3 else _sub(N, [0.0] * 3, free)[0],
                                weights.scale, opt,
                                lambda: _rms_z(ev, used))
        if reason:
            status, message = Status.UNOBSERVABLE, reason
        alpha = alpha + out.final
        history.append(alpha)
    sigma = ev.sigma
    return Solution(status, alpha, np.array(N), out.iterations, out.rounds, used, edited,
                    singular, ev, sigma[:ev.n], sigma[ev.n:], np.array(history),
                    message, free, weights.scale, out.cycle)


def _rms_z(ev: Evaluation, used: NDArray) -> float:
    """RMS of the normalised residuals of the used rows (nan without rows)."""
    u2 = np.concatenate([used, used])
    if not u2.any():
        return math.nan
    z = ev.residual[u2] / (ev._sigma_scaled[u2] * ev._weights.sigma_unit_rad)
    return float(np.sqrt(np.mean(z * z)))
