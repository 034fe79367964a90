"""Data editing for the convergence processor (docs/attitude-processor.md; the rule is
stated in :mod:`~estimators.attitude.processor`, steps 1, 3 and 4): the frame masks, the
robust start, the accepted set after a converged round, and the loop of editing rounds
that always ends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .model import Evaluation, Observations, WeightModel, _max, _min, evaluate
from .options import ProcessorOptions, Status
from .robust import frame_z, lts_start, robust_scale, scale_of_squares

__all__ = ["Rounds", "edit_rounds", "frame_classes", "robust_start"]


@dataclass(frozen=True)
class _Masks:
    """Frame masks from the observed angles (cached per ``min_cos_trunnion`` on the
    observations; read-only): ``active`` (N,) frames that may enter the correction,
    ``singular_obs`` (N,) non-seed frames with observed |cos T| below the bound,
    ``out_rows`` their rows (of the 2N stacked rows), ``n_active`` the count of active
    frames."""

    active: NDArray
    singular_obs: NDArray
    out_rows: NDArray
    n_active: int
    n_singular_obs: int


def _observed_masks(obs: Observations, opt: ProcessorOptions) -> _Masks:
    key = ("masks", opt.min_cos_trunnion)
    hit = obs._cache.get(key)
    if hit is None:
        singular_obs = ~obs.seed & (obs.cos_trunnion_obs < opt.min_cos_trunnion)
        active = ~obs.seed & ~singular_obs
        out = np.flatnonzero(singular_obs)
        active.flags.writeable = singular_obs.flags.writeable = False
        hit = obs._cache[key] = _Masks(active, singular_obs, np.concatenate([out, out + obs.n]),
                                       int(np.count_nonzero(active)),
                                       int(np.count_nonzero(singular_obs)))
    return hit


def _pool(obs: Observations, ev: Evaluation, active: NDArray, opt: ProcessorOptions):
    """The rows (of the 2N) of the frames outside the pool of usable active frames at
    ``ev`` (inactive, or computed near the singularity) that are not seeds, and the
    pool's size in frames."""
    masks = _observed_masks(obs, opt)
    if active is masks.active and _min(ev.cos_trunnion) >= opt.min_cos_trunnion:
        return masks.out_rows, masks.n_active
    out = np.flatnonzero(~(active & (ev.cos_trunnion >= opt.min_cos_trunnion)) & ~obs.seed)
    n_pool = obs.n - out.size - obs._seed_rows.size // 2
    return np.concatenate([out, out + obs.n]), n_pool


def frame_classes(obs: Observations, ev: Evaluation, accepted: NDArray, opt: ProcessorOptions):
    """(active, used, edited, singular) masks (N,) at the evaluation ``ev``."""
    if _min(ev.cos_trunnion) >= opt.min_cos_trunnion:
        # no computed angle near the singularity (the usual case)
        m = _observed_masks(obs, opt)
        return m.active, accepted.copy(), m.active & ~accepted, m.singular_obs.copy()
    singular_obs = ~obs.seed & (obs.cos_trunnion_obs < opt.min_cos_trunnion)
    active = ~obs.seed & ~singular_obs
    singular_comp = ev.cos_trunnion < opt.min_cos_trunnion
    used = accepted & ~singular_comp
    edited = active & ~accepted & ~singular_comp
    singular = ~obs.seed & (singular_obs | singular_comp)
    return active, used, edited, singular


def _edit(obs: Observations, ev: Evaluation, active: NDArray, opt: ProcessorOptions,
          residual: NDArray | None = None) -> NDArray:
    """The accepted set (N,) after a converged round: |z_S|, |z_T| ≤ edit_sigma · s, with
    the robust scale s = max(1, :func:`~estimators.attitude.robust.robust_scale`) of the
    active rows (``residual``: the model's residuals when they are not ``ev.residual``)."""
    z_rows = _row_z(ev, residual)
    n = ev.n
    z = np.maximum(z_rows[:n], z_rows[n:])
    # s ≥ 1, so no frame within edit_sigma is ever rejected: when none is beyond it (the
    # largest z of all frames tells), every active frame is accepted
    z_max = _max(z)
    if z_max <= opt.edit_sigma:
        return active
    masks = _observed_masks(obs, opt)
    if not (active is masks.active and masks.n_singular_obs == 0) and \
            not (active & (z > opt.edit_sigma)).any():
        return active               # only frames that are not active are beyond the gate
    return active & (z <= opt.edit_sigma * _scale(obs, ev, active, opt, z_rows=z_rows,
                                                  z_max=z_max))


def _row_z(ev: Evaluation, residual: NDArray | None = None) -> NDArray:
    """|Δy|/σ of every row (2N,), in units of σ."""
    r = ev.residual if residual is None else residual
    return np.abs(r) / (ev._sigma_scaled * ev._weights.sigma_unit_rad)


def _scale(obs: Observations, ev: Evaluation, active: NDArray, opt: ProcessorOptions,
           residual: NDArray | None = None, z_rows: NDArray | None = None,
           z_max: float | None = None) -> float:
    """max(1, robust scale) of the normalised residuals of the usable active rows: the
    gate widens only when the data show more noise than the weights declare, and
    contamination of any sign does not widen it (``z_rows``: :func:`_row_z`, and
    ``z_max`` its largest value, if known)."""
    z = _row_z(ev, residual) if z_rows is None else z_rows
    out_rows, n_pool = _pool(obs, ev, active, opt)
    if not (z_max if z_max is not None else _max(z)) < 1e150:
        # z² may be beyond the float range (absurd weights): the scale of the finite ones
        keep = np.ones(obs.n, dtype=bool)
        keep[out_rows[:out_rows.size // 2]] = False
        keep &= ~obs.seed
        return max(1.0, robust_scale(z[np.concatenate([keep, keep])]))
    # the rows of the frames outside the pool count as left-out zeros (the seeds' z is
    # zero already: σ = ∞)
    z2 = z * z
    z2[out_rows] = 0.0
    return max(1.0, scale_of_squares(z2, z2.size - 2 * n_pool))


def robust_start(obs: Observations, weights: WeightModel, alpha0: NDArray, ev: Evaluation,
                 active: NDArray, free: tuple[int, ...], opt: ProcessorOptions):
    """The start and the first accepted set.

    When the frames at ``alpha0`` show no gross error — none beyond twice the gate, and
    at most max(2, 1 %) of them beyond the gate (a few frames just past it cannot pull a
    least-squares solution by a fraction of its σ; ordinary editing takes them) —
    ``alpha0`` with every active frame.  Otherwise the least-trimmed-squares attitude
    (:func:`~estimators.attitude.robust.lts_start`) with the frames inside the gate
    there (scale :func:`_scale`): gross errors are screened out before any least-squares
    round, so they can neither pull the solution nor stall its convergence.
    Returns ``(alpha, ev, accepted, robust)``.
    """
    z_all = frame_z(ev)
    g = opt.edit_sigma
    # no frame at all beyond the gate: nothing to screen (the common case, one reduction)
    z_max = _max(z_all)
    if z_max <= g:
        return alpha0, ev, active, False
    out_rows, n_pool = _pool(obs, ev, active, opt)
    if n_pool == obs.n - obs._seed_rows.size // 2:
        # the pool is every frame but the seeds, whose z is 0 (σ = ∞): count over all
        beyond = int(np.count_nonzero(z_all > g))
        gross = z_max > 2.0 * g
    else:
        z = z_all[active & (ev.cos_trunnion >= opt.min_cos_trunnion)]
        beyond = int(np.count_nonzero(z > g))
        gross = bool(np.any(z > 2.0 * g))
    if not (gross or beyond > max(2, 0.01 * n_pool)):
        return alpha0, ev, active, False
    usable = active & (ev.cos_trunnion >= opt.min_cos_trunnion)
    alpha = lts_start(obs, weights, alpha0, usable, free, opt)
    ev = evaluate(obs, alpha, weights)
    z = frame_z(ev)
    accepted = active & (z <= opt.edit_sigma * _scale(obs, ev, active, opt))
    return alpha, ev, accepted, True


@dataclass
class Rounds:
    """What :func:`edit_rounds` ends with: the status, the last iterate ``alpha`` and its
    evaluation ``ev``, the ``final`` correction still to apply (converged), the iteration
    and round counts, the accepted iterates, ``detail`` (the round's normal matrix when
    converged, else its reason), the ``accepted`` set and whether editing ended on the
    cycle rule."""

    status: Status
    alpha: NDArray
    ev: Evaluation
    final: NDArray
    iterations: int
    rounds: int
    history: list
    detail: object
    accepted: NDArray
    cycle: bool


def edit_rounds(round_fn, edit_fn, alpha: NDArray, ev: Evaluation, accepted: NDArray,
                opt: ProcessorOptions) -> Rounds:
    """The editing loop (module docstring, steps 3 and 4): ``round_fn(alpha, ev,
    accepted, rho)`` runs one Gauss–Newton round (as :func:`_gauss_newton` returns);
    ``edit_fn(alpha, ev)`` gives the accepted set after a converged round.  Ends on a fixed
    point, a cycle or the round limit: at most ``max_edit_rounds`` + 1 rounds."""
    seen = {accepted.tobytes(): 0}   # every accepted set so far → the round that used it
    sets = [accepted]
    last_round = cycle = False
    rounds = iterations = 0
    history = []
    rho = math.inf
    while True:
        rounds += 1
        status, alpha, ev, final, it, hist, detail, rho = round_fn(alpha, ev, accepted, rho)
        iterations += it
        history.extend(hist)
        if status is not Status.CONVERGED or last_round:
            break
        new_accepted = edit_fn(alpha, ev)
        key = new_accepted.tobytes()
        if new_accepted is accepted or key == accepted.tobytes():
            break                                   # a fixed point: editing is done
        if key in seen or rounds >= opt.max_edit_rounds:
            # a cycle (or the round limit): every frame rejected in it stays rejected
            first = seen.get(key, len(sets) - 1)
            new_accepted = np.logical_and.reduce(sets[first:] + [new_accepted])
            last_round = cycle = True
        seen[key] = len(sets)
        sets.append(new_accepted)
        accepted = new_accepted
    return Rounds(status, alpha, ev, final, iterations, rounds, history, detail, accepted, cycle)
