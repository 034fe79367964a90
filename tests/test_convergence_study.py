"""The convergence study (benchmarks/convergence_study.py): its rows are the verdicts of
lmatt_sim.surface.truth_check on each case, and its table counts them."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture()
def study(monkeypatch):
    spec = importlib.util.spec_from_file_location("convergence_study",
                                                  ROOT / "benchmarks" / "convergence_study.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def rot(deg: float, axis=(0.3, -0.5, 0.81)) -> np.ndarray:
    """A rotation of ``deg`` degrees about an oblique axis, from a non-trivial base."""
    base = Rotation.from_euler("zyx", [37.0, 4.1, -2.3], degrees=True)
    a = np.asarray(axis) / np.linalg.norm(axis)
    return (Rotation.from_rotvec(math.radians(deg) * a) * base).as_matrix()


def test_a_row_is_the_cases_verdict_with_its_scenario_and_seed(study, monkeypatch):
    """The rules themselves are tests/test_truth_check.py's; the study passes each case
    to them at the scenario's step and labels the verdict."""
    from lmatt_sim.surface.truth_check import Settled
    seen = {}

    class Case:
        def __init__(self, sc, seed):
            seen.update(name=sc.name if hasattr(sc, "name") else None, seed=seed)

        def settle(self, timestep_s, dv_m_s=0.0, de_m=0.0):
            seen.setdefault("steps", []).append(timestep_s)
            return Settled(rot(0.004 if timestep_s < 4e-4 else 0.0), np.zeros(3), 5.0, 1.0, 9)

    monkeypatch.setattr(study, "TouchdownCase", Case)
    row = study.study_case(("nominal", 3))
    assert row["scenario"] == "nominal" and row["seed"] == 3
    assert row["status"] == "converged" and row["diff_deg"] == pytest.approx(0.004, abs=1e-9)
    assert seen["seed"] == 3 and seen["steps"] == [0.0005, 0.00025]


def test_the_table_counts_each_verdict_and_the_quarter_step_ratio(study):
    rows = [dict(scenario="x", seed=0, timestep_s=5e-4, status="converged", diff_deg=0.004),
            dict(scenario="x", seed=1, timestep_s=5e-4, status="chaotic", diff_deg=0.3,
                 spread_deg=0.2, diff_quarter_deg=0.3),
            dict(scenario="x", seed=2, timestep_s=5e-4, status="not converged", diff_deg=0.2,
                 spread_deg=0.01, diff_quarter_deg=0.05),
            dict(scenario="x", seed=3, timestep_s=5e-4, status="failed", error="e")]
    line = study.markdown(rows).splitlines()[2]
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[:7] == ["x", "0.5 ms", "4", "1", "1 (0.200°)", "1", "1"]
    assert cells[8] == "0.0040°" and cells[9] == "0.25"
