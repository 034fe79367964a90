"""Attitude processor vs scipy.optimize.least_squares on a two-batch, 600-frame input, and
the per-frame cost of the processor from 600 to 6000 frames.

Every solver starts from the same closed-form (Wahba) attitude.  Our convergence processor
(``solve``) re-weights at every iteration and edits data; scipy minimises the same weighted
residuals r(α) = √W (y_obs − y(α)) through the processor's vectorised model function,
with the weights W the processor converged to (so both solve the same problem and the
same minimum is expected):

* scipy (a) — ``least_squares(method="lm")`` with its default finite-difference Jacobian;
* scipy (b) — ``least_squares(method="lm")`` with our analytic Jacobian −√W A;
* scipy (c) — ``least_squares`` with its defaults (method "trf", finite differences).

scipy's tolerances are tightened (1e-12) so that it reaches the processor's solution to
1e-9 rad; the default tolerances are timed too.  The whole ``estimate_attitude`` call
(interpolation, LOS, start, solve, error budget, fit test) is timed as well.  Times are
the best single call of 301 interleaved rounds (least disturbed by other load); ratios
come from one process.  Each round runs the functions in a new random order (a fixed
seed): a call that follows one working on other arrays starts with colder caches, and in
a fixed order the same function would always pay that (measured: our solve right after
the whole ``estimate_attitude`` call took 20 % longer than right after another solve,
and scipy's two 'lm' runs, which make the same number of residual calls, differed by
25 %).  Every solver is timed under the same conditions either way.

Steady speed: the same pass sampled 10× as densely (6000 frames) must cost no more per
frame than 600 frames — no O(N) step goes through a multi-threaded BLAS call, which on a
loaded machine costs more than the arithmetic.

Run:  python benchmarks/bench_attitude.py
"""

from __future__ import annotations

import random
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from estimators.attitude import build_observations, estimate_attitude, evaluate, solve, start_attitude  # noqa: E402
from estimators.conventions import wrap_pi  # noqa: E402
from rr_cases import make_case  # noqa: E402

ALPHA = np.radians([233.0, 9.0, -14.0])


def best_times(fns: dict, rounds: int = 301) -> dict:
    """Best time of one call (s) of each function, measured in interleaved rounds.

    Each round times every function once, so a change of load on the machine hits all of
    them alike; the minimum over the rounds is the least disturbed (as timeit advises).
    The order is shuffled every round (seeded), so that no function always runs after the
    same other one.  One call per sample (each is well above the timer's resolution): on
    a loaded machine a sample of a few hundred microseconds often runs undisturbed, a
    batch of 30 ms rarely.
    """
    for fn in fns.values():
        fn()
    best = {name: float("inf") for name in fns}
    order = list(fns)
    rng = random.Random(301)
    for _ in range(rounds):
        rng.shuffle(order)
        for name in order:
            t0 = time.perf_counter()
            fns[name]()
            best[name] = min(best[name], time.perf_counter() - t0)
    return best


def case_with(step_s: float, seed: int = 600):
    """Two passes over ±149.5 s about closest approach, frames every ``step_s``."""
    rng = np.random.default_rng(seed)
    return make_case(ALPHA, rng, n_batches=2, half_window_s=149.5, step_s=step_s,
                     granularity=2 * np.pi / 2**17)


def main() -> None:
    case = case_with(1.0)
    n_frames = sum(b.t_s.size for b in case.batches)

    def processor():
        return estimate_attitude(case.batches, case.ephemeris, case.lm_used, case.weights,
                                 gravity_vectors=case.gravity)

    res = processor()
    assert res.converged, res.message
    obs = build_observations(case.batches, case.ephemeris, case.lm_used)
    alpha0 = start_attitude(obs, "I")
    used = res.solution.used
    sw = np.sqrt(np.concatenate([np.where(used, case.weights.c1 / res.solution.sigma_shaft**2, 0.0),
                                 np.where(used, case.weights.c2 / res.solution.sigma_trunnion**2, 0.0)]))

    def residuals(a):
        return sw * evaluate(obs, a, partials=False).residual

    def jacobian(a):
        return -sw[:, None] * evaluate(obs, a).A.T

    tol = dict(xtol=1e-12, ftol=1e-12, gtol=1e-12)
    fd = least_squares(residuals, alpha0, method="lm", **tol)
    an = least_squares(residuals, alpha0, jac=jacobian, method="lm", **tol)
    default = least_squares(residuals, alpha0, method="lm")
    trf = least_squares(residuals, alpha0, **tol)
    diffs = {name: float(np.max(np.abs(wrap_pi(r.x - res.alpha_rad))))
             for name, r in [("(a)", fd), ("(b)", an), ("(a) default tolerances", default),
                             ("(c)", trf)]}

    # steady speed: the same passes with 10× the frames
    dense = case_with(0.1, seed=601)
    obs_d = build_observations(dense.batches, dense.ephemeris, dense.lm_used)
    a0_d = start_attitude(obs_d, "I")
    sol_d = solve(obs_d, dense.weights, a0_d)
    t = best_times({
        "full": processor,
        "solve": lambda: solve(obs, case.weights, alpha0),
        "fd": lambda: least_squares(residuals, alpha0, method="lm", **tol),
        "fd_default": lambda: least_squares(residuals, alpha0, method="lm"),
        "an": lambda: least_squares(residuals, alpha0, jac=jacobian, method="lm", **tol),
        "trf": lambda: least_squares(residuals, alpha0, **tol),
        "dense": lambda: solve(obs_d, dense.weights, a0_d),
    })
    t_full, t_solve, t_fd, t_fd_default, t_an, t_dense, t_trf = (
        t[k] for k in ("full", "solve", "fd", "fd_default", "an", "dense", "trf"))
    print(f"input: {len(case.batches)} batches, {n_frames} frames ({res.frames_used} used, "
          f"{res.frames_rejected} edited)")
    print("same solution as the processor: " + ", ".join(f"{k} {v:.1e} rad" for k, v in diffs.items())
          + " (required <= 1e-9)")
    rows = [
        ("ours: convergence processor", t_solve,
         f"{res.iterations} iterations in {res.solution.edit_rounds} editing round(s), re-weighting every iteration"),
        ("(a) scipy lm, finite-difference jac", t_fd, f"nfev {fd.nfev}, tolerances 1e-12"),
        ("(a) scipy lm, fd jac, default tol", t_fd_default, f"nfev {default.nfev}"),
        ("(b) scipy lm, analytic jac", t_an, f"nfev {an.nfev}, njev {an.njev}, tolerances 1e-12"),
        ("(c) scipy defaults (trf, fd jac)", t_trf, f"nfev {trf.nfev}, tolerances 1e-12"),
    ]
    print(f"{'solver, from the same start':38s}{'time/solve':>12s}{'vs ours':>9s}  work")
    for name, t, work in rows:
        print(f"{name:38s}{t * 1e3:9.3f} ms{t / t_solve:9.2f}  {work}")
    print(f"{'ours: whole estimate_attitude call':38s}{t_full * 1e3:9.3f} ms{t_full / t_solve:9.2f}  "
          f"interpolation, LOS, start, solve, error budget, fit test")
    per_600 = t_solve / n_frames
    per_6000 = t_dense / obs_d.n
    print(f"per-frame cost: {per_600 * 1e9:.0f} ns at {n_frames} frames "
          f"({res.iterations} iterations), {per_6000 * 1e9:.0f} ns at {obs_d.n} frames "
          f"({sol_d.iterations} iterations): ratio {per_6000 / per_600:.2f} (must not exceed 1)")
    print(f"targets: (a)/ours >= 3 -> {t_fd / t_solve:.2f} ({t_fd_default / t_solve:.2f} at default "
          f"tolerances); (b)/ours -> {t_an / t_solve:.2f}; (c)/ours -> {t_trf / t_solve:.2f}; "
          f"per-frame cost 6000/600 <= 1 -> {per_6000 / per_600:.2f}")
    if max(diffs.values()) > 1e-9:
        raise SystemExit("solutions differ by more than 1e-9 rad")


if __name__ == "__main__":
    main()
