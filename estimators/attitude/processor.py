"""Convergence processor: weighted Gauss–Newton with data editing.

The note's flow chart 2 is lost; this is the design (docs/attitude-processor.md):

1. *Active frames* are the frames that may enter the correction: not the first frame of a
   batch (it only seeds the rates) and not near the gimbal singularity
   (|cos T_observed| < ``min_cos_trunnion``).  Frames whose *computed* |cos T| falls
   below the same bound are left out of that round too.
2. *Editing rounds.*  At the start of each round the weights W_S = C1/σ_S², W_T = C2/σ_T²
   are evaluated from the computed angles at the current attitude and held fixed for the
   round, so each round solves one well-posed weighted least-squares problem.
3. *Gauss–Newton iterations* inside a round:
   ΔF = (Σ AᵀWA)⁻¹ (Σ AᵀW Δy), steps larger than ``max_step_rad`` scaled down, and the step
   halved (up to 30 times) while it increases the weighted cost — the divergence guard.
   The round converges when max |ΔF| ≤ ``convergence_rad``; ``max_iterations`` bounds it.
   A normal matrix whose weakest direction has σ > ``max_sigma_rad`` or whose condition
   number exceeds ``max_condition`` stops the processor with status ``unobservable``.
4. *Data editing* after each round: normalised residuals z = Δy/σ for every active frame;
   a robust scale s = max(1, 1.4826 · median |z|); a frame is accepted when both |z_S| and
   |z_T| ≤ ``edit_sigma`` · s.  Rejected frames may come back in a later round.  The
   robust scale keeps clean frames while a solution is still pulled by gross errors.
5. The processor stops when the accepted set is unchanged and the last round moved the
   attitude by no more than ``convergence_rad`` (so the weights belong to the solution),
   or after ``max_edit_rounds`` rounds (status ``not_converged``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from numpy.typing import NDArray

from ..conventions.rotations import wrap_pi
from .model import Evaluation, Observations, WeightModel, evaluate

__all__ = ["ProcessorOptions", "Status", "Solution", "solve", "solve_fixed_weights"]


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


def _normal_equations(ev: Evaluation, wS: NDArray, wT: NDArray):
    """N = Σ AᵀWA (3, 3) and b = Σ AᵀW Δy (3,)."""
    AS, AT = ev.A_shaft, ev.A_trunnion
    N = (AS * wS[:, None]).T @ AS + (AT * wT[:, None]).T @ AT
    b = AS.T @ (wS * ev.r_shaft) + AT.T @ (wT * ev.r_trunnion)
    return N, b


def _cost(ev: Evaluation, wS: NDArray, wT: NDArray) -> float:
    return float(wS @ (ev.r_shaft * ev.r_shaft) + wT @ (ev.r_trunnion * ev.r_trunnion))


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


def solve_fixed_weights(obs: Observations, alpha0: NDArray, wS: NDArray, wT: NDArray,
                        free: tuple[int, ...], opt: ProcessorOptions):
    """Gauss–Newton on one fixed weighted least-squares problem.

    Returns ``(status, alpha, evaluation, iterations, history, message)``.
    ``wS``, ``wT`` (N,) are zero for frames outside the correction.
    """
    idx = np.asarray(free)
    alpha = np.array(alpha0, dtype=float)
    ev = evaluate(obs, alpha)
    J = _cost(ev, wS, wT)
    history = []
    for it in range(1, opt.max_iterations + 1):
        N, b = _normal_equations(ev, wS, wT)
        Nf = N[np.ix_(idx, idx)]
        reason = _observability(Nf, opt)
        if reason:
            return Status.UNOBSERVABLE, alpha, ev, it - 1, history, reason
        # ΔF = (Σ AᵀWA)⁻¹ (Σ AᵀW Δy)
        dx = np.linalg.solve(Nf, b[idx])
        big = np.max(np.abs(dx))
        if big > opt.max_step_rad:
            dx *= opt.max_step_rad / big
        for _ in range(30):
            trial = alpha.copy()
            trial[idx] += dx
            ev_t = evaluate(obs, trial)
            J_t = _cost(ev_t, wS, wT)
            step = np.max(np.abs(dx))
            if J_t <= J * (1.0 + 1e-12) or step <= opt.convergence_rad:
                break
            dx *= 0.5
        else:
            return (Status.DIVERGED, alpha, ev, it, history,
                    "no step along the Gauss-Newton direction reduces the weighted residuals")
        alpha, ev, J = trial, ev_t, J_t
        history.append(alpha.copy())
        if step <= opt.convergence_rad:
            return Status.CONVERGED, alpha, ev, it, history, ""
    return (Status.NOT_CONVERGED, alpha, ev, opt.max_iterations, history,
            f"no convergence in {opt.max_iterations} iterations")


def solve(obs: Observations, weights: WeightModel, alpha0: NDArray,
          free: tuple[int, ...] = (0, 1, 2),
          opt: ProcessorOptions = ProcessorOptions()) -> Solution:
    """Run the convergence processor from ``alpha0`` (3,), adjusting the states ``free``.

    Every valid frame ends in exactly one of: rate seed, ``used``, ``edited``, ``singular``.
    """
    alpha = np.array(alpha0, dtype=float)
    singular_obs = ~obs.seed & (np.abs(np.cos(obs.trunnion_rad)) < opt.min_cos_trunnion)
    active = ~obs.seed & ~singular_obs
    accepted = active.copy()
    history = [alpha.copy()]
    iterations = 0
    status, message = Status.NOT_CONVERGED, ""
    ev, ev_alpha = evaluate(obs, alpha, weights), alpha
    rounds = 0
    for rounds in range(1, opt.max_edit_rounds + 1):
        usable = accepted & (ev.cos_trunnion >= opt.min_cos_trunnion)
        if usable.sum() < opt.min_frames:
            status = Status.TOO_FEW_FRAMES
            message = (f"{int(usable.sum())} usable frame(s), at least {opt.min_frames} needed "
                       f"({int(obs.seed.sum())} rate seed(s), {int(singular_obs.sum())} near "
                       f"cos T = 0, {int((active & ~accepted).sum())} edited)")
            break
        # W_S = C1/σ_S², W_T = C2/σ_T², evaluated at the round's start and fixed for it
        wS = np.where(usable, weights.c1 / ev.sigma_shaft**2, 0.0)
        wT = np.where(usable, weights.c2 / ev.sigma_trunnion**2, 0.0)
        start = alpha
        status, alpha, _, it, hist, message = solve_fixed_weights(obs, alpha, wS, wT, free, opt)
        iterations += it
        history.extend(hist)
        if status is not Status.CONVERGED:
            break
        moved = float(np.max(np.abs(wrap_pi(alpha - start))))
        ev, ev_alpha = evaluate(obs, alpha, weights), alpha
        # normalised residuals z = Δy/σ and their robust scale over the active frames
        zS = np.abs(ev.r_shaft) / ev.sigma_shaft
        zT = np.abs(ev.r_trunnion) / ev.sigma_trunnion
        pool = active & (ev.cos_trunnion >= opt.min_cos_trunnion)
        scale = max(1.0, 1.4826 * float(np.median(np.concatenate([zS[pool], zT[pool]]))))
        new_accepted = active & (np.maximum(zS, zT) <= opt.edit_sigma * scale)
        if np.array_equal(new_accepted, accepted) and moved <= opt.convergence_rad:
            break
        accepted = new_accepted
        status = Status.NOT_CONVERGED
        message = f"data editing did not settle in {opt.max_edit_rounds} rounds"
    if ev_alpha is not alpha:
        ev = evaluate(obs, alpha, weights)
    singular_comp = ev.cos_trunnion < opt.min_cos_trunnion
    used = accepted & ~singular_comp
    edited = active & ~accepted & ~singular_comp
    singular = ~obs.seed & (singular_obs | singular_comp)
    wS = np.where(used, weights.c1 / ev.sigma_shaft**2, 0.0)
    wT = np.where(used, weights.c2 / ev.sigma_trunnion**2, 0.0)
    N, _ = _normal_equations(ev, wS, wT)
    if status is Status.CONVERGED:
        reason = _observability(N[np.ix_(free, free)], opt)
        if reason:
            status, message = Status.UNOBSERVABLE, reason
    return Solution(status, alpha, N, iterations, rounds, used, edited, singular, ev,
                    ev.sigma_shaft, ev.sigma_trunnion, np.array(history), message, tuple(free))
