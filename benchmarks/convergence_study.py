"""Convergence study of the settled truth: the default timestep against half of it.

For every scenario given (default: every shipped scenario) and N terrain seeds each, the
touchdown is simulated at ``physics.timestep_s`` and at half of it; the settled attitudes
are compared (rotation angle between them, and per α component).  A case whose difference
exceeds the tolerance (0.01°) is then tested for chaos: at the default step the descent
state is perturbed by ±1e-4 m/s in the descent rate and by ±1 mm in the start position
(east), four runs, far below how well a descent's state is ever known; if the perturbed attitudes
spread as much as the timestep changed it (the timestep difference is within 3× their
largest departure), the case is "chaotic" (sensitive to its start, not to the
integration) and its spread is reported; otherwise "not converged", and settled at a
quarter of the step too (``diff_quarter_deg``, half against quarter step): a difference
that does not shrink as the step is halved again is no discretisation error.

    python benchmarks/convergence_study.py [--seeds 20] [--scenarios a,b] [--jobs 2]
        [--out docs/convergence.json] [--markdown]

Each case settles twice (default and half step), four times more when it differs by more
than the tolerance, and once at the quarter step when not converged; a converged case
takes about 10 s of one core.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np

TOLERANCE_DEG = 0.01
PERTURB_M_S = 1e-4
PERTURB_M = 1e-3


def _settle(name: str, seed: int, timestep: float | None, dv: float = 0.0,
            de: float = 0.0, adjust=None):
    """Settled α (deg), C_BL, settle time, wall time and steps of one case; ``adjust``
    (a picklable function of the lander) may change the compiled model before the start."""
    from lmatt_sim.scenario.file import load_scenario
    from lmatt_sim.surface.simulate import STREAMS, _site, build_lander
    from lmatt_sim.surface.terrain import generate_terrain

    sc = load_scenario(name)
    if timestep is not None:
        sc = sc.model_copy(update={"physics": sc.physics.model_copy(update={"timestep_s": timestep})})
    rng = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(len(STREAMS))]
    terrain = generate_terrain(sc.terrain.to_spec(), rng[0])
    site = _site(sc)
    lander = build_lander(sc, terrain, site)
    if adjust is not None:
        adjust(lander)
    state = sc.lander.to_spec()
    if dv or de:
        state = replace(state, vertical_speed_m_s=state.vertical_speed_m_s + dv,
                        east_m=state.east_m + de)
    lander.start(state)
    w = time.perf_counter()
    st = lander.touch_down(sc.settling.to_spec())
    return (np.degrees(st.alpha_rad), st.C_BL, st.touchdown.settle_time_s,
            time.perf_counter() - w, st.steps)


def _angle_deg(A, B) -> float:
    c = (np.trace(A.T @ B) - 1.0) / 2.0
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def study_case(args) -> dict:
    name, seed = args
    from lmatt_sim.scenario.file import load_scenario
    dt = load_scenario(name).physics.timestep_s
    out = {"scenario": name, "seed": seed, "timestep_s": dt}
    try:
        a0, C0, ts, w0, n0 = _settle(name, seed, dt)
        a1, C1, _, w1, _ = _settle(name, seed, 0.5 * dt)
    except Exception as exc:            # a failed settle is reported, not hidden
        out.update(status="failed", error=f"{type(exc).__name__}: {exc}")
        return out
    diff = _angle_deg(C0, C1)
    d_alpha = ((a1 - a0 + 180.0) % 360.0) - 180.0
    out.update(alpha_deg=a0.tolist(), diff_deg=diff, d_alpha_deg=d_alpha.tolist(),
               settle_time_s=ts, wall_s=w0, steps=n0, wall_half_s=w1)
    if diff <= TOLERANCE_DEG:
        out["status"] = "converged"
        return out
    spreads, failed = [], 0
    for dv, de in ((-PERTURB_M_S, 0.0), (PERTURB_M_S, 0.0), (0.0, -PERTURB_M), (0.0, PERTURB_M)):
        try:
            _, Cp, *_ = _settle(name, seed, dt, dv, de)
            spreads.append(_angle_deg(C0, Cp))
        except Exception:               # a perturbed start that fails is no evidence of chaos
            failed += 1
    spread = float(np.max(spreads)) if spreads else 0.0
    out["perturbed_failed"] = failed
    out.update(spread_deg=spread, status="chaotic" if diff <= 3.0 * spread else "not converged")
    if out["status"] == "not converged":
        try:
            _, C2, *_ = _settle(name, seed, 0.25 * dt)
            out["diff_quarter_deg"] = _angle_deg(C1, C2)
        except Exception as exc:
            out["diff_quarter_deg"] = None
            out["quarter_error"] = f"{type(exc).__name__}: {exc}"
    return out


def shipped_scenarios() -> list[str]:
    from lmatt_sim.scenario.file import SCENARIO_DIR
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def markdown(rows: list[dict]) -> str:
    """The study as a table per scenario: cases, converged, chaotic (max spread), not
    converged, failed; largest and median difference."""
    lines = ["| scenario | timestep | cases | converged (≤ 0.01°) | chaotic (largest spread) | not converged | failed | median Δ | max Δ of the converged | median Δ(½, ¼)/Δ, not converged |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name in sorted({r["scenario"] for r in rows}):
        rs = [r for r in rows if r["scenario"] == name]
        ok = [r for r in rs if r["status"] == "converged"]
        ch = [r for r in rs if r["status"] == "chaotic"]
        nc = [r for r in rs if r["status"] == "not converged"]
        fl = [r for r in rs if r["status"] == "failed"]
        diffs = [r["diff_deg"] for r in rs if "diff_deg" in r]
        sp = f"{len(ch)} ({max(r['spread_deg'] for r in ch):.3f}°)" if ch else "0"
        lines.append(f"| {name} | {1e3 * rs[0]['timestep_s']:g} ms | {len(rs)} | {len(ok)} | {sp} | "
                     f"{len(nc)} | {len(fl)} | {np.median(diffs):.4f}° | "
                     f"{max([r['diff_deg'] for r in ok], default=float('nan')):.4f}° | "
                     f"{_quarter_ratio(nc)} |")
    return "\n".join(lines)


def _quarter_ratio(rows: list[dict]) -> str:
    """Median over ``rows`` of Δ(half, quarter step) / Δ(default, half step): near 0.5 or
    below, a discretisation error shrinking with the step; near 1 or above, none."""
    q = [r["diff_quarter_deg"] / r["diff_deg"] for r in rows if r.get("diff_quarter_deg") is not None]
    return f"{np.median(q):.2f}" if q else "–"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--scenarios", default=None, help="comma-separated (default: all shipped)")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--out", default=None, help="write the rows as JSON")
    ap.add_argument("--markdown", action="store_true", help="print the table")
    a = ap.parse_args(argv)
    names = a.scenarios.split(",") if a.scenarios else shipped_scenarios()
    unknown = sorted(set(names) - set(shipped_scenarios()))
    if unknown:
        ap.error(f"unknown scenario(s) {', '.join(unknown)}; shipped: {', '.join(shipped_scenarios())}")
    if a.seeds < 1 or a.jobs < 1:
        ap.error("--seeds and --jobs must be at least 1")
    # seed-major, so that a study stopped early covers every scenario
    cases = [(n, s) for s in range(a.first_seed, a.first_seed + a.seeds) for n in names]
    t0 = time.perf_counter()
    rows = []
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        for r in pool.map(study_case, cases):
            rows.append(r)
            print(json.dumps(r), flush=True)
    if a.out:
        from lmatt_sim.io.files import write_text_atomic
        write_text_atomic(a.out, json.dumps(rows, indent=1) + "\n")
    if a.markdown:
        print(markdown(rows))
    print(f"# {len(rows)} cases in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
