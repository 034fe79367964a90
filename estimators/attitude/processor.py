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
   ``max_iterations`` bounds a round.  A normal matrix whose weakest direction has σ > ``max_sigma_rad``
   or whose condition number exceeds ``max_condition`` stops the processor with status
   ``unobservable``.
3. *Data editing* after each converged round: normalised residuals z = Δy/σ for every
   active frame; a robust scale s = max(1, 1.4826 · median |z|); a frame is accepted when
   both |z_S| and |z_T| ≤ ``edit_sigma`` · s.  Rejected frames may come back in a later
   round.  The robust scale keeps clean frames while a solution is still pulled by gross
   errors; the next round re-iterates from the current solution.
4. The processor stops when editing leaves the accepted set unchanged, or after
   ``max_edit_rounds`` rounds (status ``not_converged``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from numpy.typing import NDArray

from .model import Evaluation, Observations, WeightModel, evaluate

__all__ = ["ProcessorOptions", "Status", "Solution", "solve"]


class Status(str, Enum):
    """Outcome of an attitude determination."""

    CONVERGED = "converged"
    NOT_CONVERGED = "not_converged"
    DIVERGED = "diverged"
    UNOBSERVABLE = "unobservable"
    TOO_FEW_FRAMES = "too_few_frames"
    LM_MOVED = "lm_moved"
    LM_MOTION_UNVERIFIED = "lm_motion_unverified"


@dataclass(frozen=True)
class ProcessorOptions:
    """Tuning of the convergence processor (rad unless the name says otherwise)."""

    max_iterations: int = 25
    convergence_rad: float = 1e-10
    max_step_rad: float = 0.5
    edit_sigma: float = 4.0
    max_edit_rounds: int = 10
    min_cos_trunnion: float = 0.05
    min_frames: int = 3
    max_sigma_rad: float = 0.1
    max_condition: float = 1e12
    gravity_tolerance_rad: float = float(np.radians(0.05))

    def __post_init__(self):
        problems = [name for name, ok in [
            ("max_iterations", self.max_iterations >= 1),
            ("convergence_rad", self.convergence_rad > 0),
            ("max_step_rad", self.max_step_rad > 0),
            ("edit_sigma", self.edit_sigma > 0),
            ("max_edit_rounds", self.max_edit_rounds >= 1),
            ("min_cos_trunnion", 0 <= self.min_cos_trunnion < 1),
            ("min_frames", self.min_frames >= 2),
            ("max_sigma_rad", self.max_sigma_rad > 0),
            ("max_condition", self.max_condition > 1),
            ("gravity_tolerance_rad", self.gravity_tolerance_rad > 0),
        ] if not ok]
        if problems:
            raise ValueError(f"invalid processor options: {', '.join(problems)}")


@dataclass(frozen=True)
class Solution:
    """Result of :func:`solve` (per-frame arrays have shape (N,)).

    ``alpha_rad`` (3,) final attitude (also for failures: the last iterate);
    ``normal_matrix`` (3, 3) Σ AᵀWA over the used frames with all three columns, at the
    solution; ``used`` frames in the final correction; ``edited`` active frames rejected
    by data editing; ``singular`` frames rejected at the cos T guard; ``evaluation`` the
    model at the solution; ``sigma_shaft``/``sigma_trunnion`` the final σ;
    ``alpha_history`` (K, 3) the start and every accepted iterate.
    """

    status: Status
    alpha_rad: NDArray
    normal_matrix: NDArray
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


def _normal_equations(ev: Evaluation, w: NDArray):
    """N = Σ AᵀWA (3, 3), b = Σ AᵀW Δy (3,) and the cost J = Σ W Δy², for stacked rows."""
    wr = w * ev.residual
    return (ev.A * w) @ ev.A.T, ev.A @ wr, float(wr @ ev.residual)


def _cost(ev: Evaluation, w: NDArray) -> float:
    """Weighted sum of squared residuals Σ W Δy² over the stacked shaft and trunnion rows."""
    return float(w @ (ev.residual * ev.residual))


def _weights(ev: Evaluation, mask: NDArray) -> NDArray:
    """W_S = C1/σ_S², W_T = C2/σ_T² where ``mask`` (N,) allows, zero elsewhere; (2N,)."""
    return np.where(np.concatenate([mask, mask]), ev.weight, 0.0)


def _solve_small(N: list[list[float]], b: list[float], max_condition: float):
    """Solve N x = b for a symmetric positive-definite N of order 1, 2 or 3 (pure Python:
    numpy's per-call overhead dominates at this size).

    Returns None when N is singular for practical purposes: det N ≤ Π N_ii / max_condition
    (Hadamard's ratio, 1 for a diagonal N and 0 for a singular one).
    """
    n = len(b)
    if n == 1:
        return [b[0] / N[0][0]] if N[0][0] > 0 else None
    if n == 2:
        (a, bb), (_, d) = N
        det = a * d - bb * bb
        if not (a > 0 and d > 0 and det > a * d / max_condition):
            return None
        return [(d * b[0] - bb * b[1]) / det, (a * b[1] - bb * b[0]) / det]
    (a, bb, c), (_, d, e), (_, _, f) = N
    # cofactors of the symmetric matrix [[a, bb, c], [bb, d, e], [c, e, f]]
    A11, A12, A13 = d * f - e * e, c * e - bb * f, bb * e - c * d
    A22, A23, A33 = a * f - c * c, bb * c - a * e, a * d - bb * bb
    det = a * A11 + bb * A12 + c * A13
    if not (a > 0 and d > 0 and f > 0 and det > a * d * f / max_condition):
        return None
    x0, x1, x2 = b
    return [(A11 * x0 + A12 * x1 + A13 * x2) / det,
            (A12 * x0 + A22 * x1 + A23 * x2) / det,
            (A13 * x0 + A23 * x1 + A33 * x2) / det]


def _median(x: NDArray) -> float:
    """Median of a 1-D array by partial sorting (np.median's overhead matters here)."""
    k = x.size // 2
    if x.size % 2:
        return float(np.partition(x, k)[k])
    part = np.partition(x, (k - 1, k))
    return 0.5 * float(part[k - 1] + part[k])


def _observability(N_free: NDArray, opt: ProcessorOptions) -> str:
    """Empty string when the free states are observable, else the reason."""
    lam = np.linalg.eigvalsh(N_free)
    if not lam[-1] > 0:
        return "the normal matrix is zero: no information in the used frames"
    if lam[0] <= lam[-1] / opt.max_condition:
        cond = f"{lam[-1] / lam[0]:.1e}" if lam[0] > lam[-1] * 1e-300 else "infinite"
        return (f"the normal matrix is singular (condition {cond} > {opt.max_condition:.0e}): "
                f"an axis is unobservable with this geometry")
    sigma_weak = 1.0 / np.sqrt(lam[0])
    if sigma_weak > opt.max_sigma_rad:
        return (f"the weakest axis has sigma {np.degrees(sigma_weak):.2f} deg "
                f"> {np.degrees(opt.max_sigma_rad):.2f} deg: the geometry cannot give an attitude")
    return ""


def _gauss_newton(obs: Observations, weights: WeightModel, alpha0: NDArray, ev: Evaluation,
                  accepted: NDArray, free: tuple[int, ...], opt: ProcessorOptions):
    """Iteratively re-weighted Gauss–Newton over the ``accepted`` frames from ``alpha0``,
    where ``ev`` is the model (with partials and σ) at ``alpha0``.

    Returns ``(status, alpha, evaluation, final_step, iterations, history, detail)``:
    ``evaluation`` belongs to ``alpha``, the last evaluated iterate, and ``final_step``
    (3,) is the last correction, at most ``convergence_rad`` in error, that the converged
    solution ``alpha + final_step`` still includes.  ``detail`` is the normal matrix of
    that last iterate when converged, else the reason as a message.
    """
    alpha = np.array(alpha0, dtype=float)
    history = []
    zero = np.zeros(3)
    previous = math.inf  # size of the previous full Gauss–Newton correction
    for it in range(1, opt.max_iterations + 1):
        usable = accepted & (ev.cos_trunnion >= opt.min_cos_trunnion)
        n_usable = int(np.count_nonzero(usable))
        if n_usable < opt.min_frames:
            return (Status.TOO_FEW_FRAMES, alpha, ev, zero, it - 1, history,
                    f"{n_usable} usable frame(s), at least {opt.min_frames} needed")
        # W_S = C1/σ_S², W_T = C2/σ_T², from the computed angles at this iterate
        w = _weights(ev, usable)
        N, b, J = _normal_equations(ev, w)
        Nl, bl = N.tolist(), b.tolist()
        # ΔF = (Σ AᵀWA)⁻¹ (Σ AᵀW Δy) over the free states
        if len(free) == 3:
            dx = _solve_small(Nl, bl, opt.max_condition)
        else:
            dx = _solve_small([[Nl[i][j] for j in free] for i in free], [bl[i] for i in free],
                              opt.max_condition)
        if dx is None:
            reason = _observability(N[np.ix_(free, free)], opt) or "the normal matrix is singular"
            return Status.UNOBSERVABLE, alpha, ev, zero, it - 1, history, reason
        step = max(abs(x) for x in dx)
        # Converged when the correction is within tolerance, or when the error left after
        # applying it, estimated from the observed contraction ρ = |ΔF_k| / |ΔF_k−1| as
        # |ΔF_k| ρ / (1 − ρ), is (only trusted for clearly contracting iterations, ρ < 0.1).
        rho = step / previous if previous < math.inf else math.inf
        if step <= opt.convergence_rad or (rho < 0.1 and step * rho / (1.0 - rho) <= opt.convergence_rad):
            final = zero.copy()
            final[list(free)] = dx
            return Status.CONVERGED, alpha, ev, final, it, history, N
        previous = step
        if step > opt.max_step_rad:
            dx = [x * opt.max_step_rad / step for x in dx]
            step = opt.max_step_rad
            previous = math.inf  # a capped step says nothing about the contraction
        for _ in range(30):
            trial = alpha.copy()
            for k, j in enumerate(free):
                trial[j] += dx[k]
            ev_t = evaluate(obs, trial, weights)
            # divergence guard: accept only steps that do not increase the weighted cost
            if _cost(ev_t, w) <= J * (1.0 + 1e-12):
                break
            dx = [0.5 * x for x in dx]
            step *= 0.5
            previous = math.inf
        else:
            return (Status.DIVERGED, alpha, ev, zero, it, history,
                    "no step along the Gauss-Newton direction reduces the weighted residuals")
        alpha, ev = trial, ev_t
        history.append(alpha)
    return (Status.NOT_CONVERGED, alpha, ev, zero, opt.max_iterations, history,
            f"no convergence in {opt.max_iterations} iterations")


def solve(obs: Observations, weights: WeightModel, alpha0: NDArray,
          free: tuple[int, ...] = (0, 1, 2),
          opt: ProcessorOptions = ProcessorOptions()) -> Solution:
    """Run the convergence processor from ``alpha0`` (3,), adjusting the states ``free``.

    Every valid frame ends in exactly one of: rate seed, ``used``, ``edited``, ``singular``.
    """
    free = tuple(free)
    singular_obs = ~obs.seed & (obs.cos_trunnion_obs < opt.min_cos_trunnion)
    active = ~obs.seed & ~singular_obs
    accepted = active
    alpha = np.array(alpha0, dtype=float)
    history = [alpha]
    iterations = 0
    rounds = 0
    ev = evaluate(obs, alpha, weights)
    final = np.zeros(3)
    N = None
    for rounds in range(1, opt.max_edit_rounds + 1):
        status, alpha, ev, final, it, hist, detail = _gauss_newton(obs, weights, alpha, ev,
                                                                   accepted, free, opt)
        iterations += it
        history.extend(hist)
        if status is not Status.CONVERGED:
            message, N = detail, None
            break
        N, message = detail, ""
        # data editing: normalised residuals z = Δy/σ and their robust scale
        z2 = np.abs(ev.residual) / ev.sigma
        z = z2.reshape(2, obs.n).max(axis=0)
        new_accepted = active & (z <= opt.edit_sigma)
        if not np.array_equal(new_accepted, active):  # the robust scale can only widen the gate
            pool = active & (ev.cos_trunnion >= opt.min_cos_trunnion)
            scale = max(1.0, 1.4826 * _median(z2[np.concatenate([pool, pool])]))
            new_accepted = active & (z <= opt.edit_sigma * scale)
        if np.array_equal(new_accepted, accepted):
            break
        accepted = new_accepted
        status = Status.NOT_CONVERGED
        message = f"data editing did not settle in {opt.max_edit_rounds} rounds"
    singular_comp = ev.cos_trunnion < opt.min_cos_trunnion
    used = accepted & ~singular_comp
    edited = active & ~accepted & ~singular_comp
    singular = ~obs.seed & (singular_obs | singular_comp)
    if N is None or status is not Status.CONVERGED:
        N = _normal_equations(ev, _weights(ev, used))[0]
    if status is Status.CONVERGED:
        reason = _observability(N if len(free) == 3 else N[np.ix_(free, free)], opt)
        if reason:
            status, message = Status.UNOBSERVABLE, reason
        alpha = alpha + final
        history.append(alpha)
    return Solution(status, alpha, N, iterations, rounds, used, edited, singular, ev,
                    ev.sigma_shaft, ev.sigma_trunnion, np.array(history), message, free)
