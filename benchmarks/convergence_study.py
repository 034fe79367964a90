"""Convergence study of the settled truth: the default timestep against half of it.

For every scenario given (default: every shipped scenario) and N terrain seeds each, the
verdict of :func:`lmatt_sim.surface.truth_check.check_truth` (its docstring has the rules):
the touchdown is simulated at ``physics.timestep_s`` and at half of it and the settled
attitudes compared (rotation angle between them, and per α component); a case that differs
by more than 0.01° is landed from four perturbed starts at each step (descent rate
±1 mm/s, start ±1 cm east), and is "chaotic" when the start moves it more than the
tolerance and the two steps' clouds of outcomes are indistinguishable (exact permutation
test on the shift of their mean attitudes, p ≥ 0.05) — the start decides the outcome, the
step only draws another sample of it; otherwise "not converged", and settled at a
quarter of the step too (``diff_quarter_deg``, half against quarter step): a difference
that does not shrink as the step is halved again is no discretisation error.

    python benchmarks/convergence_study.py [--seeds 20] [--scenarios a,b] [--jobs 2]
        [--out docs/convergence.json] [--markdown]

Each case settles twice (default and half step), eight times more when it differs by more
than the tolerance, and once at the quarter step when not converged; a converged case
takes about 10 s of one core.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from lmatt_sim.surface.truth_check import TouchdownCase, check_truth


def study_case(args) -> dict:
    """The verdict on one (scenario, seed) as a row."""
    name, seed = args
    from lmatt_sim.scenario.file import load_scenario
    sc = load_scenario(name)
    check = check_truth(TouchdownCase(sc, seed), sc.physics.timestep_s)
    return {"scenario": name, "seed": seed, **check.to_json()}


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
