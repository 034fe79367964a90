"""The settled truth's convergence verdict (lmatt_sim.surface.truth_check), on settles whose
outcomes are given, so each rule is checked without landing anything (a real case:
tests/test_run.py, `lmatt run --truth-check` against an independent half-step landing)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from lmatt_sim.surface import truth_check as tc

DT = 0.0005
AXIS = np.array([0.3, -0.5, 0.81]) / np.linalg.norm([0.3, -0.5, 0.81])
BASE = Rotation.from_euler("zyx", [37.0, 4.1, -2.3], degrees=True)


def rot(deg: float, axis=AXIS) -> np.ndarray:
    """A rotation ``deg`` degrees about ``axis`` from a non-trivial base attitude."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return (Rotation.from_rotvec(math.radians(deg) * a) * BASE).as_matrix()


def scatter(rng: np.random.Generator, sigma_deg: float, around_deg: float = 0.0) -> np.ndarray:
    """A rotation scattered by ``sigma_deg`` per axis about ``rot(around_deg)``."""
    return (Rotation.from_rotvec(np.radians(rng.normal(0.0, sigma_deg, 3)))
            * Rotation.from_matrix(rot(around_deg))).as_matrix()


class FakeCase:
    """A case whose settles return C_BL by (step factor, dv, de); None raises; records calls."""

    def __init__(self, outcomes: dict):
        self.outcomes, self.calls = outcomes, []

    def settle(self, timestep_s, dv_m_s=0.0, de_m=0.0):
        key = (round(timestep_s / DT, 6), dv_m_s, de_m)
        self.calls.append(key)
        C = self.outcomes[key]
        if C is None:
            raise RuntimeError("did not settle")
        return tc.Settled(C, np.zeros(3), 5.0, 1.0, 100)


def outcomes(C0, C1, cloud0, cloud1, quarter=None) -> dict:
    out = {(1.0, 0.0, 0.0): C0, (0.5, 0.0, 0.0): C1, (0.25, 0.0, 0.0): quarter}
    for h, cloud in ((1.0, cloud0), (0.5, cloud1)):
        out.update({(h, dv, de): C for (dv, de), C in zip(tc.PERTURBATIONS, cloud)})
    return out


def test_a_difference_within_the_tolerance_is_converged_after_two_settles():
    case = FakeCase({(1.0, 0.0, 0.0): rot(0.0), (0.5, 0.0, 0.0): rot(0.007)})
    v = tc.check_truth(case, DT)
    assert v.status == "converged" and v.diff_deg == pytest.approx(0.007, abs=1e-9)
    assert v.uncertainty_deg == v.diff_deg and len(case.calls) == 2


def test_clouds_from_one_distribution_are_chaotic_with_their_spread():
    """Both steps' outcomes scatter by 0.1° about the same attitude: the 0.15° timestep
    difference is a sample of the start sensitivity, not a shift of it."""
    rng = np.random.default_rng(11)
    c = [scatter(rng, 0.1) for _ in range(10)]
    v = tc.check_truth(FakeCase(outcomes(c[0], c[5], c[1:5], c[6:10])), DT)
    assert v.diff_deg > 0.01
    assert v.status == "chaotic", v
    assert v.p_value >= 0.05 and v.cloud_sizes == [5, 5]
    assert 0.05 < v.spread_deg < 0.6 and v.uncertainty_deg == v.spread_deg
    assert v.diff_quarter_deg is None                 # the quarter step only where not converged


def test_a_half_step_cloud_shifted_beyond_its_spread_is_not_converged():
    """The same 0.02° scatter at each step, the half step's whole cloud 0.2° away: every
    other split of the ten is closer, p = 1/126; the quarter step is then settled."""
    rng = np.random.default_rng(12)
    c0 = [scatter(rng, 0.02) for _ in range(5)]
    c1 = [scatter(rng, 0.02, around_deg=0.2) for _ in range(5)]
    v = tc.check_truth(FakeCase(outcomes(c0[0], c1[0], c0[1:], c1[1:], quarter=rot(0.21))), DT)
    assert v.status == "not converged"
    assert v.p_value == pytest.approx(1 / 126)
    assert v.shift_deg == pytest.approx(0.2, abs=0.03)
    assert v.diff_quarter_deg == pytest.approx(tc.angle_deg(c1[0], rot(0.21)))
    assert v.uncertainty_deg is None


def test_a_start_that_moves_nothing_is_no_chaos_whatever_the_p_value():
    """Starts move the outcome by ~0.001° (≤ tolerance) while the step moves every
    outcome by 0.05°."""
    rng = np.random.default_rng(13)
    c0 = [scatter(rng, 0.0005) for _ in range(4)]
    c1 = [scatter(rng, 0.0005, around_deg=0.05) for _ in range(4)]
    v = tc.check_truth(FakeCase(outcomes(rot(0.0), rot(0.05), c0, c1, quarter=rot(0.05))), DT)
    assert v.status == "not converged" and v.spread_deg <= 0.01


def test_perturbed_starts_that_fail_are_no_evidence_of_chaos():
    rng = np.random.default_rng(14)
    c = [scatter(rng, 0.1) for _ in range(10)]
    cloud0 = [c[1], None, None, c[2]]                      # a cloud of three
    v = tc.check_truth(FakeCase(outcomes(c[0], c[5], cloud0, c[6:10], quarter=None)), DT)
    assert v.status == "not converged" and v.perturbed_failed == 2 and v.cloud_sizes == [3, 5]
    assert v.diff_quarter_deg is None and "did not settle" in v.quarter_error


def test_a_case_that_does_not_settle_is_reported_as_failed():
    v = tc.check_truth(FakeCase({(1.0, 0.0, 0.0): None, (0.5, 0.0, 0.0): rot(0.0)}), DT)
    assert v.status == "failed" and "did not settle" in v.error
    assert set(v.to_json()) == {"status", "timestep_s", "tolerance_deg", "error"}


def test_mean_rotation_is_scipys_chordal_mean():
    """scipy's Rotation.mean is the chordal L2 mean too, computed by quaternions."""
    rng = np.random.default_rng(15)
    for spread in (0.5, 20.0):
        R = Rotation.from_rotvec(np.radians(rng.normal(0.0, spread, (7, 3)))) * BASE
        ours = tc.mean_rotation(R.as_matrix())
        assert tc.angle_deg(ours, R.mean().as_matrix()) < 1e-9


def test_the_shift_test_does_not_depend_on_the_frame_and_is_uniform_under_the_null():
    rng = np.random.default_rng(16)
    A = np.array([scatter(rng, 0.1) for _ in range(5)])
    B = np.array([scatter(rng, 0.1, around_deg=0.05) for _ in range(5)])
    s, p = tc.shift_p_value(A, B)
    G = Rotation.from_euler("xyz", [23.0, -61.0, 118.0], degrees=True).as_matrix()
    s2, p2 = tc.shift_p_value(G @ A, G @ B)
    assert s2 == pytest.approx(s, abs=1e-9) and p2 == p
    # under the null (one distribution) P(p < 0.05) is at most 0.05 (discrete test)
    ps = np.array([tc.shift_p_value(np.array([scatter(rng, 0.1) for _ in range(5)]),
                                    np.array([scatter(rng, 0.1) for _ in range(5)]))[1]
                   for _ in range(400)])
    # binomial(400, 0.05): mean 20, sd 4.4; 4 sd above is 37
    assert (ps < 0.05).sum() <= 37
    assert ps.min() >= 1 / 126 - 1e-12
