"""Is a settled truth numerically converged?  The timestep check and the start test.

The settled attitude is the truth every estimate is judged against, so it is trusted only
where the integration does not decide it.  :func:`check_truth` lands the same touchdown
again:

1. **Half the step.**  Δ = angle(C_BL(dt), C_BL(dt/2)), by composing the rotations.
   Δ ≤ ``tolerance_deg`` (0.01°, a tenth of the estimator's accuracy) → ``converged``.
2. **Start sensitivity.**  Otherwise four perturbed starts at each step (descent rate
   ±1 mm/s, start ±1 cm east: ten times finer than the 0.01 m/s to which the scenarios'
   touchdown rates are given, and far below how well a descent's state is known) give
   two clouds of up to five attitudes each.  (At ±0.1 mm/s and ±1 mm the clouds of several sensitive cases
   stayed around their own start — each cloud a neighbourhood, not a sample of the
   outcomes — and the test below then compared two neighbourhoods: docs/lander.md.)  ``spread_deg`` is the largest angle of an
   attitude from its cloud's mean (the chordal L2 mean); ``shift_deg`` the angle between
   the two means and ``p_value`` its exact permutation p-value (the fraction of all
   splits of the pooled attitudes into groups of the clouds' sizes whose means are at
   least as far apart).  The case is ``chaotic`` — the start decides the outcome and the
   timestep only draws another sample of it — when the spread exceeds the tolerance,
   each cloud has at least four attitudes (a perturbed start that fails to settle is no
   evidence of chaos) and p ≥ ``significance`` (0.05); the truth is then uncertain by
   its spread.  Otherwise ``not converged``: the timestep moves the outcome's
   distribution, not only its sample.
3. **Quarter step**, for a case not converged: ``diff_quarter_deg`` = angle(C_BL(dt/2),
   C_BL(dt/4)).  A difference that shrinks by about half or more per halving is
   discretisation error (a smaller step would converge it); one that does not shrink is
   no error of the step.

A case whose default or half-step settle fails is ``failed``, with the error.

With five attitudes a cloud, the smallest p-value is 1/126; the test detects a shift of
the timestep's outcomes about as large as the spread, and not a much smaller one, which
is why a chaotic truth is reported with its spread: nothing below it is known.

Cost: two settles when converged, ten when not, eleven with the quarter step; ``map``
(e.g. ``ProcessPoolExecutor.map``) runs each group of them in parallel.
"""

from __future__ import annotations

import functools
import itertools
import math
import time
from dataclasses import asdict, dataclass, replace
from typing import Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["TOLERANCE_DEG", "PERTURB_M_S", "PERTURB_M", "SIGNIFICANCE", "PERTURBATIONS",
           "Settled", "TouchdownCase", "TruthCheck", "check_truth", "angle_deg",
           "mean_rotation", "shift_p_value"]

#: Largest change of the settled attitude (deg) for a converged truth.
TOLERANCE_DEG = 0.01
#: Start perturbations: descent rate (m/s) and start position east (m).
PERTURB_M_S = 1e-3
PERTURB_M = 1e-2
#: (descent-rate change m/s, east change m) of the four perturbed starts.
PERTURBATIONS = ((-PERTURB_M_S, 0.0), (PERTURB_M_S, 0.0), (0.0, -PERTURB_M), (0.0, PERTURB_M))
#: Permutation-test level below which the timestep is said to move the outcome.
SIGNIFICANCE = 0.05
#: Attitudes a cloud needs (of five) for the start test to count.
MIN_CLOUD = 4


@dataclass(frozen=True)
class Settled:
    """One settle: ``C_BL`` (3, 3) body from local vertical, ``alpha_deg`` (3,) its
    angles, ``settle_time_s`` simulated, ``wall_s`` its cost, ``steps`` MuJoCo steps."""

    C_BL: NDArray[np.float64]
    alpha_deg: NDArray[np.float64]
    settle_time_s: float
    wall_s: float
    steps: int


@dataclass(frozen=True)
class TouchdownCase:
    """The touchdown of ``config`` (a :class:`~.config.SimulationConfig`, or a scenario)
    on the terrain of ``seed``, landed as :func:`~.simulate.simulate_touchdown` lands it;
    ``adjust`` (a picklable function of the :class:`~.lander.Lander`) may change the
    compiled model before the start.  Picklable, for a process pool."""

    config: object
    seed: int
    adjust: Callable | None = None

    def settle(self, timestep_s: float, dv_m_s: float = 0.0, de_m: float = 0.0) -> Settled:
        """Settle with ``physics.timestep_s = timestep_s``, the descent rate changed by
        ``dv_m_s`` and the start moved east by ``de_m``."""
        from .simulate import STREAMS, _site, build_lander
        from .terrain import generate_terrain

        cfg = self.config
        cfg = cfg.model_copy(update={"physics": cfg.physics.model_copy(update={"timestep_s": timestep_s})})
        rng = np.random.default_rng(np.random.SeedSequence(int(self.seed)).spawn(len(STREAMS))[0])
        terrain = generate_terrain(cfg.terrain.to_spec(), rng)
        lander = build_lander(cfg, terrain, _site(cfg))
        if self.adjust is not None:
            self.adjust(lander)
        state = cfg.lander.to_spec()
        if dv_m_s or de_m:
            state = replace(state, vertical_speed_m_s=state.vertical_speed_m_s + dv_m_s,
                            east_m=state.east_m + de_m)
        lander.start(state)
        w = time.perf_counter()
        st = lander.touch_down(cfg.settling.to_spec(), what="touchdown and settling")
        return Settled(st.C_BL, np.degrees(st.alpha_rad), float(st.touchdown.settle_time_s),
                       time.perf_counter() - w, int(st.steps))


@dataclass(frozen=True)
class TruthCheck:
    """The verdict of :func:`check_truth` (module docstring); angles in degrees.  Fields
    that a verdict did not need are None."""

    status: str
    timestep_s: float
    tolerance_deg: float
    alpha_deg: list | None = None
    diff_deg: float | None = None
    d_alpha_deg: list | None = None
    spread_deg: float | None = None
    shift_deg: float | None = None
    p_value: float | None = None
    cloud_sizes: list | None = None
    perturbed_failed: int | None = None
    diff_quarter_deg: float | None = None
    quarter_error: str | None = None
    error: str | None = None
    settle_time_s: float | None = None
    steps: int | None = None
    wall_s: float | None = None
    wall_half_s: float | None = None

    def to_json(self) -> dict:
        """The verdict as a JSON object, without the fields it did not need."""
        return {k: v for k, v in asdict(self).items() if v is not None}

    @property
    def uncertainty_deg(self) -> float | None:
        """How far the truth is known: Δ when converged, the spread when chaotic, None
        (not known to the tolerance) otherwise."""
        return {"converged": self.diff_deg, "chaotic": self.spread_deg}.get(self.status)


def angle_deg(A: NDArray, B: NDArray) -> float:
    """Rotation angle (deg) of ``Aᵀ B`` for rotation matrices ``A``, ``B`` (3, 3)."""
    # cos θ = (tr(AᵀB) − 1)/2, the angle of the relative rotation
    c = (np.trace(A.T @ B) - 1.0) / 2.0
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def mean_rotation(C: NDArray) -> NDArray:
    """Chordal L2 mean of rotations ``C`` (..., n, 3, 3) → (..., 3, 3): the rotation
    nearest (Frobenius) to their arithmetic mean, by SVD (Hartley et al., "Rotation
    averaging", IJCV 103, 2013, §5.1)."""
    M = np.asarray(C).sum(axis=-3)
    U, _, Vt = np.linalg.svd(M)
    d = np.sign(np.linalg.det(U @ Vt))
    # R = U diag(1, 1, det(U Vᵀ)) Vᵀ
    return U @ (np.concatenate([np.ones(d.shape + (2,)), d[..., None]], axis=-1)[..., :, None] * Vt)


def _angles_deg(A: NDArray, B: NDArray) -> NDArray:
    """Rotation angles (deg) between stacks of rotations ``A``, ``B`` (k, 3, 3)."""
    c = (np.einsum("kij,kij->k", A, B) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def shift_p_value(A: NDArray, B: NDArray) -> tuple[float, float]:
    """(shift_deg, p): the angle between the mean rotations of clouds ``A`` (n, 3, 3) and
    ``B`` (m, 3, 3), and its exact permutation p-value — the fraction of the C(n+m, n)
    splits of the pooled rotations into groups of n and m whose means are at least as
    far apart (the observed split is one of them, so p ≥ 1/C(n+m, n))."""
    pool = np.concatenate([A, B])
    n, N = len(A), len(A) + len(B)
    masks = np.zeros((math.comb(N, n), N), dtype=bool)
    for k, idx in enumerate(itertools.combinations(range(N), n)):
        masks[k, list(idx)] = True
    flat = pool.reshape(N, 9)
    total = flat.sum(axis=0)
    sums_a = masks @ flat
    mean_a = mean_rotation((sums_a).reshape(-1, 1, 3, 3))
    mean_b = mean_rotation((total - sums_a).reshape(-1, 1, 3, 3))
    stats = _angles_deg(mean_a, mean_b)
    observed = stats[0]                      # combinations start with (0, …, n−1): A itself
    # ties to roundoff count as "at least as far apart"
    p = float(np.mean(stats >= observed - 1e-9 * max(observed, 1e-12)))
    return float(observed), p


def _attempt(case: TouchdownCase, args: tuple) -> Settled | str:
    try:
        return case.settle(*args)
    except Exception as exc:                 # a failed settle is a finding, reported
        return f"{type(exc).__name__}: {exc}"


def check_truth(case: TouchdownCase, timestep_s: float, *, map: Callable = map,
                reference: Settled | None = None, tolerance_deg: float = TOLERANCE_DEG,
                significance: float = SIGNIFICANCE, perturbations=PERTURBATIONS,
                on_stage: Callable[[str], None] | None = None) -> TruthCheck:
    """The verdict on ``case`` settled at ``timestep_s`` (module docstring).  ``map``
    runs a group of settles (the builtin, or a process pool's); ``reference`` is the
    settle at ``timestep_s`` when it is already known (a run's own truth: then the check
    is about that very state); ``perturbations`` the (descent-rate m/s, east m) changes of
    the perturbed starts; ``on_stage`` is told each stage's name before it runs."""
    attempt = functools.partial(_attempt, case)
    tell = on_stage or (lambda _s: None)
    dt = float(timestep_s)
    if reference is None:
        tell("default and half step")
        s0, s1 = list(map(attempt, [(dt,), (0.5 * dt,)]))
    else:
        tell("half step")
        s0, (s1,) = reference, list(map(attempt, [(0.5 * dt,)]))
    base = dict(status="failed", timestep_s=dt, tolerance_deg=tolerance_deg)
    for s in (s0, s1):
        if isinstance(s, str):
            return TruthCheck(**base, error=s)
    diff = angle_deg(s0.C_BL, s1.C_BL)
    d_alpha = ((s1.alpha_deg - s0.alpha_deg + 180.0) % 360.0) - 180.0
    base.update(alpha_deg=s0.alpha_deg.tolist(), diff_deg=diff, d_alpha_deg=d_alpha.tolist(),
                settle_time_s=s0.settle_time_s, steps=s0.steps, wall_s=s0.wall_s,
                wall_half_s=s1.wall_s)
    if diff <= tolerance_deg:
        return TruthCheck(**{**base, "status": "converged"})

    tell("perturbed starts")
    jobs = [(h * dt, dv, de) for h in (1.0, 0.5) for dv, de in perturbations]
    out = list(map(attempt, jobs))
    k = len(perturbations)
    clouds = [[s0.C_BL] + [s.C_BL for s in out[:k] if not isinstance(s, str)],
              [s1.C_BL] + [s.C_BL for s in out[k:] if not isinstance(s, str)]]
    failed = sum(isinstance(s, str) for s in out)
    A, B = (np.array(c) for c in clouds)
    spread = max(float(_angles_deg(np.broadcast_to(mean_rotation(X), X.shape), X).max())
                 for X in (A, B))
    shift, p = shift_p_value(A, B)
    chaotic = (spread > tolerance_deg and min(len(A), len(B)) >= MIN_CLOUD
               and p >= significance)
    base.update(spread_deg=spread, shift_deg=shift, p_value=p,
                cloud_sizes=[len(A), len(B)], perturbed_failed=failed)
    if chaotic:
        return TruthCheck(**{**base, "status": "chaotic"})

    tell("quarter step")
    (s2,) = list(map(attempt, [(0.25 * dt,)]))
    if isinstance(s2, str):
        return TruthCheck(**{**base, "status": "not converged"}, quarter_error=s2)
    return TruthCheck(**{**base, "status": "not converged"},
                      diff_quarter_deg=angle_deg(s1.C_BL, s2.C_BL))
