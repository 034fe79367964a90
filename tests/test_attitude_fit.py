"""The goodness-of-fit gate: calibrated on data that match the declared errors, and
failing — with the right cause named — when they do not (estimators only)."""

import numpy as np
import pytest
from scipy.stats import binom

from estimators.attitude import ProcessorOptions, Status, Uncertainty, estimate_attitude
from rr_cases import make_case, random_attitude


def _run(case, **kw):
    return estimate_attitude(case.batches, case.ephemeris, case.lm_used, case.weights,
                             gravity_vectors=case.gravity, **kw)


@pytest.mark.statistical
@pytest.mark.parametrize("mode,declared", [("I", False), ("I", True), ("II", True),
                                           ("fused", True)])
def test_false_alarm_rate_matches_the_significance(mode, declared):
    """With significance 0.05 on 300 cases whose errors are all declared (and drawn from
    their σ), the number of failed fits lies in the binomial 99.9 % interval around 15 —
    including the consider parameters in the statistic is what makes this hold."""
    rng = np.random.default_rng({("I", False): 1, ("I", True): 2, ("II", True): 3,
                                 ("fused", True): 4}[(mode, declared)])
    unc = (Uncertainty(rr_bias_rad=(5e-4, 5e-4), time_tag_s=0.02,
                       csm_position_m=(200.0, 600.0, 200.0), gravity_rad=2e-4,
                       lm_vector_m=(50.0, 50.0, 50.0)) if declared else Uncertainty())
    opt = ProcessorOptions(fit_significance=0.05)
    n, failed, dofs = 300, 0, set()
    tails = {"low": 0, "high": 0}
    for _ in range(n):
        case = make_case(random_attitude(rng), rng, unc=unc, step_s=3.0)
        res = _run(case, mode=mode, gravity_B=None if mode == "I" else case.gravity[0].g_B,
                   uncertainty=unc, options=opt)
        assert res.has_estimate, res.message
        failed += not res.fit_ok
        tails["low"] += res.fit.low
        tails["high"] += res.fit.high
        dofs.add(res.fit.dof - 2 * res.frames_used)
    # the whole gate (χ² test and, with gravity, the tilt block) at 0.05: at most 0.05
    lo, hi = binom.ppf([0.0005, 0.9995], n, 0.05)
    assert lo <= failed <= hi, (failed, lo, hi)
    # each tail of the χ² test takes its half of the χ² test's share
    share = res.fit.significance
    lo, hi = binom.ppf([0.0005, 0.9995], n, share / 2)
    assert all(lo <= k <= hi for k in tails.values()), (tails, share, lo, hi)
    # dof = rows used − states adjusted (+ the two gravity rows of the fused mode)
    assert dofs == {{"I": -3, "II": -1, "fused": -1}[mode]}


def test_wrong_lm_vector_is_never_plain_converged():
    """An LM vector 2 km off, declared exact: residuals of many σ → poor_fit, with α and σ
    still given and the LM vector named as the likely cause."""
    rng = np.random.default_rng(20)
    case = make_case(np.radians([140.0, 5.0, -8.0]), rng, lm_error_m=(0.0, 2000.0, -1500.0))
    res = _run(case)
    assert res.status is Status.POOR_FIT
    assert res.has_estimate and np.all(np.isfinite(res.sigma_rad))
    assert not res.fit.ok and res.fit.p_value < 1e-3
    assert "likely cause: " in res.message and "a wrong LM vector (estimating" in res.message
    # declaring an LM vector error of that size makes the same data fit
    ok = _run(case, uncertainty=Uncertainty(lm_vector_m=(2000.0, 2000.0, 2000.0)))
    assert ok.status is Status.CONVERGED, ok.message


def test_undeclared_radar_bias_is_named():
    rng = np.random.default_rng(21)
    case = make_case(np.radians([310.0, -6.0, 4.0]), rng, extra_bias_rad=(0.0, 4e-3))
    res = _run(case)
    assert res.status is Status.POOR_FIT
    assert "likely cause: a radar bias" in res.message


def test_weights_too_large_are_named():
    """The real noise three times what k1..k4 say: no single input error explains it, and
    the weights are too large (k1..k4 below the real noise)."""
    rng = np.random.default_rng(22)
    case = make_case(np.radians([55.0, 9.0, 3.0]), rng, noise_factor=3.0)
    res = _run(case)
    assert res.status is Status.POOR_FIT and res.fit.high
    assert "likely causes: weights too large (k1..k4 below the real noise)" in res.message
    assert 2.5 < res.residual_rms_sigma[0] < 3.5


def test_edited_frames_leave_the_statistic_and_its_dof():
    """Gross errors are edited; the fit over the remaining frames passes."""
    rng = np.random.default_rng(23)
    case = make_case(np.radians([12.0, 4.0, 6.0]), rng)
    b = case.batches[0]
    S = b.shaft_rad.copy()
    bad = rng.choice(np.arange(1, S.size), 12, replace=False)
    S[bad] += 0.05
    case.batches[0] = type(b)(b.id, b.t_s, S, b.trunnion_rad, b.n_invalid)
    res = _run(case)
    assert res.status is Status.CONVERGED, res.message
    assert res.solution.edited.sum() == 12
    assert res.fit.dof == 2 * res.frames_used - 3 and res.fit.ok


def test_weights_too_small_fail_the_lower_tail():
    """k1..k4 ten times the real noise: χ² ≈ dof/100 — a poor fit on the lower tail, the
    reason saying the weights are too small (k1..k4 above the real noise) by about 10,
    every σ overstated."""
    rng = np.random.default_rng(24)
    case = make_case(np.radians([55.0, 9.0, 3.0]), rng, noise_factor=0.1)
    res = _run(case)
    assert res.status is Status.POOR_FIT and res.fit.low and not res.fit.high
    assert "weights too small (k1..k4 above the real noise, about " in res.message
    factor = float(res.message.split("real noise, about ")[1].split(" ")[0])
    assert 8.0 < factor < 12.0, factor
    assert res.fit.p_lower < res.fit.significance / 2
    assert res.residual_rms_sigma[0] < 0.2


def test_a_failed_fit_prints_its_statistic_with_sane_precision():
    """Weights of 1e-290 and 1e290: χ² ~ 1e292 is printed in scientific notation, not as a
    300-digit number — and it is the right χ²: the trunnion rows' Σ C2 z² (z ≈ 1σ, so
    ≈ 300 · 1e290) less the little that estimating α and the gravity angles explains
    (≈ 3 of 300 rows' worth, and the gravity vector agrees with the RR tilt to its σ), far
    above its dof: the residuals exceed the declared errors, never "smaller than"."""
    from estimators.attitude import WeightModel
    rng = np.random.default_rng(25)
    case = make_case(np.radians([55.0, 9.0, 3.0]), rng)
    res = estimate_attitude(case.batches, case.ephemeris, case.lm_used,
                            WeightModel(1e-3, 0.05, 1e-3, 0.05, c1=1e-290, c2=1e290),
                            mode="II", gravity_B=case.gravity[0].g_B)
    assert res.status is Status.POOR_FIT
    chi2_text = res.message.split("chi2 ")[1].split(" ")[0]
    assert "e+" in chi2_text and len(chi2_text) < 12, chi2_text
    sol = res.solution
    n, used = sol.used.size, sol.used
    z_T = sol.evaluation.residual[n:][used] / sol.sigma_trunnion[used]
    J = 1e290 * float(np.sum(z_T**2))        # the shaft rows' C1 z² add ~1e-288
    assert 0.95 * J < res.fit.chi2 <= J * (1 + 1e-12), (res.fit.chi2, J)
    assert res.fit.high and not res.fit.low
    assert res.message.startswith("the residuals do not fit the declared errors")
    assert "smaller than the declared errors" not in res.message
