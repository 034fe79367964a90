"""The convergence study's verdicts (benchmarks/convergence_study.py), on settles whose
outcomes are given, so each rule is checked without landing anything."""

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


def fake_settle(outcomes: dict):
    """A ``_settle`` returning C_BL by (timestep factor, dv, de); a value of None raises."""
    def settle(name, seed, timestep, dv=0.0, de=0.0):
        key = (round(timestep / 0.0005, 6), dv, de)
        C = outcomes[key]
        if C is None:
            raise RuntimeError("did not settle")
        return np.zeros(3), C, 5.0, 1.0, 100
    return settle


def run(study, monkeypatch, outcomes):
    monkeypatch.setattr(study, "_settle", fake_settle(outcomes))
    return study.study_case(("nominal", 3))


def perturbed(study, C: dict) -> dict:
    p, e = study.PERTURB_M_S, study.PERTURB_M
    return {(1.0, -p, 0.0): C["v-"], (1.0, p, 0.0): C["v+"],
            (1.0, 0.0, -e): C["e-"], (1.0, 0.0, e): C["e+"]}


def test_a_difference_within_the_tolerance_is_converged(study, monkeypatch):
    row = run(study, monkeypatch, {(1.0, 0.0, 0.0): rot(0.0), (0.5, 0.0, 0.0): rot(0.007)})
    assert row["status"] == "converged"
    assert row["diff_deg"] == pytest.approx(0.007, abs=1e-6)


def test_start_sensitivity_as_large_as_the_step_change_is_chaotic(study, monkeypatch):
    """Δ = 0.2°; one of the four perturbed starts moves the attitude by 0.1° (Δ ≤ 3 × it)."""
    out = {(1.0, 0.0, 0.0): rot(0.0), (0.5, 0.0, 0.0): rot(0.2), (0.25, 0.0, 0.0): rot(0.05)}
    out.update(perturbed(study, {"v-": rot(0.001), "v+": rot(0.002), "e-": rot(0.1), "e+": rot(0.003)}))
    row = run(study, monkeypatch, out)
    assert row["status"] == "chaotic"
    assert row["spread_deg"] == pytest.approx(0.1, abs=1e-6)
    assert "diff_quarter_deg" not in row            # the quarter step only where not converged


def test_a_step_change_far_beyond_the_start_sensitivity_is_not_converged(study, monkeypatch):
    out = {(1.0, 0.0, 0.0): rot(0.0), (0.5, 0.0, 0.0): rot(0.2), (0.25, 0.0, 0.0): rot(0.19)}
    out.update(perturbed(study, {"v-": rot(0.01), "v+": rot(0.02), "e-": rot(0.03), "e+": rot(0.01)}))
    row = run(study, monkeypatch, out)
    assert row["status"] == "not converged"
    assert row["diff_quarter_deg"] == pytest.approx(0.01, abs=1e-6)


def test_perturbed_starts_that_fail_are_no_evidence_of_chaos(study, monkeypatch):
    """Failed perturbed settles once counted as an infinite spread (always 'chaotic')."""
    out = {(1.0, 0.0, 0.0): rot(0.0), (0.5, 0.0, 0.0): rot(0.2), (0.25, 0.0, 0.0): None}
    out.update(perturbed(study, {"v-": None, "v+": None, "e-": rot(0.01), "e+": None}))
    row = run(study, monkeypatch, out)
    assert row["status"] == "not converged"
    assert row["perturbed_failed"] == 3
    assert row["diff_quarter_deg"] is None and "did not settle" in row["quarter_error"]


def test_a_case_that_does_not_settle_is_reported_as_failed(study, monkeypatch):
    row = run(study, monkeypatch, {(1.0, 0.0, 0.0): None, (0.5, 0.0, 0.0): rot(0.0)})
    assert row["status"] == "failed" and "did not settle" in row["error"]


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
