"""How the settled truth's timestep sensitivity depends on the secondary struts' damping.

The convergence study (``convergence_study.py``) finds cases whose settled attitude at
the default step and at half of it differ by more than 0.01°.  This study lands the same
cases with the secondary struts' viscous damping (``secondary_<leg>_<side>`` tendons,
500 N s/m as shipped) and Coulomb friction (600 N as shipped) set to other values, at
both steps, and prints the difference per case and damping:

    python benchmarks/gear_damping_study.py [--damping 500,5000,15000]
        [--frictionloss 600] [--cases crater_rim:0,nominal:6,...] [--jobs 2] [--out rows.json]

The damping and friction are changed in the compiled model (``mjModel.tendon_damping``,
``tendon_frictionloss``, and ``tendon_springyield`` so that the crush loads stay Rogers')
before the descent starts; nothing else differs from ``lmatt run``.  Default cases: 18 of the
convergence study's (seeds 0–19) — every case an earlier version of that study found not
converged or unsettled, five it found chaotic, and two converged ones (nominal 0,
gravity_mode 0).  The case ``rock:0`` is the construction of
``tests/test_lander.py::test_a_footpad_comes_to_rest_on_a_rock`` (a flat patch, a 1.2 m
rock 0.25 m high under the forward footpad, an aligned drop at 0.5 m/s).  docs/lander.md ("Convergence") gives the measured table and what it means.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from functools import partial

import numpy as np

from lmatt_sim.surface.truth_check import TouchdownCase, angle_deg

DEFAULT_CASES = ("rock:0,crater_rim:0,boulder_field:2,nominal:6,gravity_mode:8,degraded_ags:10,"
                 "two_passes_settling:12,degraded_ags:15,boulder_field:16,degraded_ags:16,"
                 "crater_rim:2,nominal:13,crater_rim:3,boulder_field:3,nominal:3,"
                 "two_passes_settling:4,nominal:0,gravity_mode:0,crater_rim:5")


#: Rogers' secondary-strut crush loads (N): the tension stage and compression
TENSION_N, COMPRESSION_N = 2224.0, 20017.0


def set_secondaries(damping_n_s_m: float, frictionloss_n: float, lander) -> None:
    """Damping and Coulomb friction of the secondary struts in ``lander``'s compiled model;
    the springs' yield moves with the friction so that the crush loads (yield force plus
    friction) stay Rogers' 2.2 kN in tension and 20.0 kN in compression."""
    m = lander.model
    ids = lander.vehicle.secondary.ravel()
    comp = np.array([m.tendon(f"{m.tendon(int(t)).name}_compression").id for t in ids])
    m.tendon_damping[ids] = damping_n_s_m
    m.tendon_frictionloss[ids] = frictionloss_n
    # crush load = k · yield + friction
    m.tendon_springyield[ids] = (TENSION_N - frictionloss_n) / m.tendon_stiffness[ids]
    m.tendon_springyield[comp] = (COMPRESSION_N - frictionloss_n) / m.tendon_stiffness[comp]


def settle(name: str, seed: int, timestep_s: float, damping_n_s_m: float,
           frictionloss_n: float = 0.0):
    """Settled C_BL and settle time of scenario ``name`` on terrain seed ``seed``."""
    if name == "rock":
        return _rock(timestep_s, damping_n_s_m, frictionloss_n)
    from lmatt_sim.scenario.file import load_scenario
    s = TouchdownCase(load_scenario(name), seed,
                      partial(set_secondaries, damping_n_s_m, frictionloss_n)).settle(timestep_s)
    return s.C_BL, s.settle_time_s


def _rock(timestep_s: float, damping_n_s_m: float, frictionloss_n: float):
    """The footpad-on-a-rock test's landing (see the module docstring)."""
    from estimators.conventions import R_MOON_M
    from lmatt_sim.surface import DescentState, Lander, SettleCriteria
    from lmatt_sim.surface.craters import CraterSpec
    from lmatt_sim.surface.relief import ReliefSpec
    from lmatt_sim.surface.rocks import RockSpec
    from lmatt_sim.surface.scene import PhysicsSpec, build_scene
    from lmatt_sim.surface.site import LandingSite
    from lmatt_sim.surface.terrain import Terrain, TerrainSpec, generate_terrain

    site = LandingSite(math.radians(0.674), math.radians(23.473), R_MOON_M - 1.9e3)
    flat = TerrainSpec(size_m=16.0, craters=CraterSpec(coefficient_per_m2=0.0),
                       rocks=RockSpec(coefficient_per_100m2=0.0), relief=ReliefSpec(deviation_1m_m=0.0))
    t0 = generate_terrain(flat, np.random.default_rng(0))
    terrain = Terrain(t0.heights_m, t0.cell_m, (), np.array([[4.242, 0.0, 1.2, 1.2, 0.25, 0.0]]))
    lander = Lander(build_scene(terrain, gravity_m_s2=site.gravity_m_s2, rock_radius_m=6.0,
                                physics=PhysicsSpec(timestep_s=timestep_s)), site)
    set_secondaries(damping_n_s_m, frictionloss_n, lander)
    lander.start(DescentState(mode="aligned_drop", drop_height_m=0.02, vertical_speed_m_s=0.5,
                              horizontal_speed_m_s=0.05, horizontal_azimuth_rad=math.radians(70.0),
                              heading_rad=math.radians(90.0)))
    st = lander.touch_down(SettleCriteria())     # the test's criteria
    return st.C_BL, st.touchdown.settle_time_s


def study_case(args) -> dict:
    name, seed, c, fl = args
    from lmatt_sim.scenario.file import load_scenario
    dt = 0.0005 if name == "rock" else load_scenario(name).physics.timestep_s
    row = {"scenario": name, "seed": seed, "damping_n_s_m": c, "frictionloss_n": fl}
    try:
        C0, t0 = settle(name, seed, dt, c, fl)
        C1, _ = settle(name, seed, 0.5 * dt, c, fl)
    except Exception as exc:            # a case that does not settle is reported
        row["error"] = f"{type(exc).__name__}: {exc}"
        row["unsettled"] = type(exc).__name__ == "DidNotSettleError"
        return row
    row.update(diff_deg=angle_deg(C0, C1), settle_time_s=t0)
    return row


def table(rows: list[dict], dampings: list[float]) -> str:
    head = "| case | " + " | ".join(f"{c:g} N s/m" for c in dampings) + " |"
    lines = [head, "|---" * (len(dampings) + 1) + "|"]
    cases = sorted({(r["scenario"], r["seed"]) for r in rows}, key=lambda k: (k[0], k[1]))
    for name, seed in cases:
        cells = []
        for c in dampings:
            r = next(r for r in rows if (r["scenario"], r["seed"], r["damping_n_s_m"]) == (name, seed, c))
            cells.append(f"{r['diff_deg']:.4f}°" if "error" not in r else
                         "did not settle" if r["unsettled"] else f"failed ({r['error'].split(':')[0]})")
        lines.append(f"| {name} {seed} | " + " | ".join(cells) + " |")
    med = []
    for c in dampings:
        d = [r["diff_deg"] for r in rows if r["damping_n_s_m"] == c and "diff_deg" in r]
        ok = sum(x <= 0.01 for x in d)
        failed = sum(1 for r in rows if r["damping_n_s_m"] == c and "error" in r)
        med.append((f"median {np.median(d):.4f}° of those settled, " if d else "")
                   + f"{ok} ≤ 0.01°, {failed} did not settle")
    lines.append("| all | " + " | ".join(med) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--damping", default="500,5000,15000", help="N s/m, comma-separated")
    ap.add_argument("--frictionloss", type=float, default=600.0,
                    help="Coulomb friction in the secondary struts, N (600 as shipped)")
    ap.add_argument("--cases", default=DEFAULT_CASES,
                    help="scenario:seed, comma-separated; 'rock:0' is the footpad-on-a-rock test")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="processes")
    ap.add_argument("--out", default=None, help="write the rows as JSON")
    a = ap.parse_args(argv)
    try:
        dampings = [float(x) for x in a.damping.split(",")]
        cases = [(c.split(":")[0], int(c.split(":")[1])) for c in a.cases.split(",")]
    except (ValueError, IndexError):
        ap.error("--damping takes numbers and --cases scenario:seed pairs, comma-separated")
    from lmatt_sim.scenario.file import BUILTIN_SCENARIOS
    unknown = sorted({n for n, _ in cases if n != "rock" and n not in BUILTIN_SCENARIOS})
    if unknown:
        ap.error(f"unknown scenario(s) {', '.join(unknown)}; built-in: {', '.join(sorted(BUILTIN_SCENARIOS))}")
    jobs = [(n, s, c, a.frictionloss) for n, s in cases for c in dampings]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        rows = list(pool.map(study_case, jobs))
    if a.out:
        from lmatt_sim.io.files import write_text_atomic
        write_text_atomic(a.out, json.dumps(rows, indent=1) + "\n")
    print(table(rows, dampings))
    print(f"# {len(rows)} rows in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
