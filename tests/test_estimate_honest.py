"""lmatt estimate with the error budget, the fit gate, the fused mode and every refusal:
format /2 (and /1), exit codes 0, 2, 3, 4, nothing written on bad input."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from estimators.attitude import SOURCES
from lmatt_sim.cli import main
from lmatt_sim.io.telemetry import Telemetry, TelemetryUncertainty, dumps_telemetry, parse_telemetry
from rr_cases import Uncertainty, displaced, make_case

UNC = Uncertainty(rr_bias_rad=(2e-4, 2e-4), time_tag_s=0.01, csm_position_m=(100.0, 300.0, 100.0),
                  gravity_rad=1e-4, lm_vector_m=(20.0, 20.0, 20.0))


def telemetry_doc(seed=1, n_batches=2, unc=UNC, lm_far=False, step_s=2.0, **kw):
    rng = np.random.default_rng(seed)
    case = make_case(np.radians([141.0, 6.0, -4.0]), rng, unc=unc, n_batches=n_batches,
                     step_s=step_s, granularity=2 * np.pi / 2**17, **kw)
    lms = {"LSD": case.lm_used, "AGS": displaced(case.lm_true, 0.0, 1500.0, 1300.0)}
    file_unc = TelemetryUncertainty(unc.rr_bias_rad, unc.time_tag_s, unc.csm_position_m,
                                    unc.gravity_rad, {"LSD": unc.lm_vector_m})
    tel = Telemetry(case.offset_s, case.granularity, case.granularity, lms, case.ephemeris,
                    {r.id: r for r in case.raw}, case.gravity, case.weights, "<memory>", file_unc)
    return json.loads(dumps_telemetry(tel))


@pytest.fixture(scope="module")
def doc():
    return telemetry_doc()


@pytest.fixture(scope="module")
def bare():
    """Nothing declared but the RR noise: an AGS vector 2 km off leaves residuals of many
    sigma.  (With a CSM ephemeris error declared, the same residuals are partly explained as
    one: a global test dilutes a single parameter's excursion over all the rows.)"""
    return telemetry_doc(seed=2, unc=Uncertainty())


def run(tmp_path, d, *args, name="tel.json"):
    path = tmp_path / name
    path.write_text(json.dumps(d) if not isinstance(d, str) else d)
    out = tmp_path / "out.json"
    if out.exists():
        out.unlink()
    import contextlib
    import io
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        code = main(["estimate", str(path), *args, "--json", str(out)])
    res = json.loads(out.read_text(), parse_constant=_no_nan) if out.exists() else None
    return code, o.getvalue(), e.getvalue(), res


def _no_nan(x):
    raise AssertionError(f"non-finite number {x} in the result JSON")


ONE = ("--batches", "RR1", "--lm-vector", "LSD")


def test_format_2_round_trip_keeps_the_uncertainty(doc):
    assert doc["format"] == "lmatt-rr-telemetry/2"
    tel = parse_telemetry(doc)
    assert tel.uncertainty.lm_vector_m == {"LSD": (20.0, 20.0, 20.0)}
    assert tel.uncertainty.csm_position_m == (100.0, 300.0, 100.0)
    assert json.loads(dumps_telemetry(tel)) == doc


def test_result_carries_the_total_the_noise_part_the_budget_and_the_fit(tmp_path, doc):
    code, out, err, res = run(tmp_path, doc, *ONE)
    assert code == 0, err
    s = np.radians(res["sigma_deg"])
    assert np.allclose(s, np.sqrt(np.diag(res["covariance_rad2"])))
    budget = res["error_budget_deg"]
    assert set(budget) == set(SOURCES)
    # the budget's variances add up to the total's, axis by axis
    total = np.sqrt(sum(np.square(v) for v in budget.values()))
    assert np.allclose(total, res["sigma_deg"], rtol=1e-9)
    assert np.all(np.array(res["sigma_noise_deg"]) < np.array(res["sigma_deg"]))
    assert set(res["fit"]) >= {"chi2", "dof", "p_value", "ok"} and res["fit"]["ok"] is True
    assert res["fit"]["dof"] == 2 * res["frames_used"] - 3
    assert res["uncertainty"]["lm_vector_m"] == [20.0, 20.0, 20.0]
    for word in ("error budget", "LM vector", "CSM ephemeris", "fit: chi2"):
        assert word in out


def test_options_override_the_file(tmp_path, doc):
    _, _, _, res = run(tmp_path, doc, *ONE, "--lm-sigma-m", "0", "--csm-sigma-m", "0,0,0",
                       "--rr-bias-sigma-mrad", "0,0", "--time-tag-sigma-ms", "0")
    for src in ("lm_vector", "csm_position", "rr_bias", "time_tag"):
        assert res["error_budget_deg"][src] == [0.0, 0.0, 0.0], src


def test_version_1_files_are_still_read_as_all_zero(tmp_path, doc):
    d = json.loads(json.dumps(doc))
    d["format"] = "lmatt-rr-telemetry/1"
    del d["uncertainty"]
    code, _, err, res = run(tmp_path, d, *ONE, "--mode", "II", "--gravity", "G1",
                            "--accept-poor-fit")
    assert code == 0, err
    assert res["error_budget_deg"]["lm_vector"] == [0.0, 0.0, 0.0]
    assert res["gravity_sigma_rad"] == pytest.approx(5e-5)      # never exact
    d["uncertainty"] = doc["uncertainty"]
    code, _, err, res = run(tmp_path, d, *ONE)
    assert code == 2 and "uncertainty" in err and res is None


def test_poor_fit_exits_4_with_alpha_sigma_and_the_cause(tmp_path, bare):
    doc = bare
    code, out, err, res = run(tmp_path, doc, "--batches", "RR1", "--lm-vector", "AGS")
    assert code == 4, err
    assert res["status"] == "poor_fit" and res["fit"]["ok"] is False
    assert res["alpha_deg"] is not None and res["sigma_deg"] is not None
    line = [l for l in err.splitlines() if l.startswith("lmatt estimate: poor_fit")]
    assert len(line) == 1 and "wrong LM vector" in line[0]
    assert "POOR FIT" in out
    code, _, _, res = run(tmp_path, doc, "--batches", "RR1", "--lm-vector", "AGS",
                          "--accept-poor-fit")
    assert code == 0 and res["fit"]["ok"] is False


def test_absurd_weights_get_the_statistic_and_the_reason_right(tmp_path, doc):
    """C1 = 1e-290, C2 = 1e290 (accepted by the validator): the trunnion rows' residuals of
    about a σ weigh 1e290 each, so χ² ≈ 1e292 ≫ dof — exit 4 with the residuals too large
    for the declared errors, never "smaller than" them (nor a χ² of 0)."""
    d = json.loads(json.dumps(doc))
    d["weights"].update(c1=1e-290, c2=1e290)
    code, _, err, res = run(tmp_path, d, *ONE, "--mode", "II", "--gravity", "G1")
    assert code == 4, err
    fit = res["fit"]
    assert fit["ok"] is False and 1e291 < fit["chi2"] < 1e293 and fit["p_value"] == 0.0
    line = [l for l in err.splitlines() if l.startswith("lmatt estimate: poor_fit")]
    assert len(line) == 1 and "the residuals do not fit the declared errors" in line[0]
    assert "smaller than the declared errors" not in err


def test_fused_mode(tmp_path, doc):
    code, _, err, res = run(tmp_path, doc, *ONE, "--mode", "fused", "--gravity", "G1,G2")
    assert code == 0, err
    assert res["mode"] == "fused" and res["gravity_vectors"] == ["G1", "G2"]
    assert any(v > 0 for v in res["error_budget_deg"]["gravity"])
    code, _, err, _ = run(tmp_path, doc, *ONE, "--mode", "fused")
    assert code == 2 and "--gravity" in err


def _bad(doc, fn):
    d = json.loads(json.dumps(doc))
    fn(d)
    return d


@pytest.mark.parametrize("what,fn,key", [
    ("count 2^63", lambda d: d["rr_batches"][0]["frames"][3].__setitem__(1, 2**63),
     "rr_batches[0].frames[3][1]"),
    ("integer too large for a float", lambda d: d["weights"].__setitem__("k1_rad", 10**400),
     "weights.k1_rad"),
    ("weights whose normal matrix would overflow", lambda d: d["weights"].__setitem__("k1_rad", 1e-200),
     "weights"),
    ("a zero gravity vector", lambda d: d["gravity_vectors"][0].__setitem__("body", [0, 0, 0]),
     "gravity_vectors[0].body"),
    ("a NaN gravity vector", lambda d: d["gravity_vectors"][0].__setitem__("body", [float("nan"), 0, 1]),
     "gravity_vectors[0].body[0]"),
    ("negative uncertainty", lambda d: d["uncertainty"].__setitem__("time_tag_s", -1.0),
     "uncertainty.time_tag_s"),
    ("uncertainty of an unknown LM vector", lambda d: d["uncertainty"]["lm_vector_m"].__setitem__("XYZ", [1, 1, 1]),
     "uncertainty.lm_vector_m.XYZ"),
    ("a zero gravity sigma", lambda d: d["uncertainty"].__setitem__("gravity_rad", 0.0),
     "uncertainty.gravity_rad"),
])
def test_bad_files_exit_2_naming_the_key_and_write_nothing(tmp_path, doc, what, fn, key):
    code, out, err, res = run(tmp_path, _bad(doc, fn), *ONE)
    assert code == 2, (what, err)
    assert key in err and "Traceback" not in err and res is None
    assert "np.float64" not in err


@pytest.mark.parametrize("args,key", [
    (("--batches", "RR1,RR1", "--lm-vector", "LSD"), "named twice"),
    (("--batches", "RR1", "--lm-vector", "LSD", "--max-iterations", "1000000000"),
     "--max-iterations: expected a value in [1, 10000]"),
    (("--batches", "RR1", "--lm-vector", "LSD", "--fit-significance", "2"),
     "--fit-significance: expected a value in (0, 1)"),
    (("--batches", "RR1", "--lm-vector", "LSD", "--edit-sigma", "0.5"),
     "--edit-sigma: expected a value in [1, 1e+06]"),
    (("--batches", "RR1", "--lm-vector", "LSD", "--gravity-sigma-mrad", "0"), "--gravity-sigma-mrad"),
    (("--batches", "RR1", "--lm-vector", "LSD", "--csm-sigma-m", "1,2"), "--csm-sigma-m"),
    (("--batches", "RR1", "--lm-vector", "LSD", "--mode", "II", "--gravity", "G1,G2"), "one gravity vector"),
])
def test_bad_requests_exit_2(tmp_path, doc, args, key):
    code, _, err, res = run(tmp_path, doc, *args)
    assert code == 2 and key in err and res is None, err


def test_overlapping_batches_exit_2(tmp_path, doc):
    d = json.loads(json.dumps(doc))
    frames = d["rr_batches"][0]["frames"]
    d["rr_batches"].append({"id": "RR9", "frames": frames[20:60]})
    code, _, err, res = run(tmp_path, d, "--batches", "RR1,RR9", "--lm-vector", "LSD")
    assert code == 2 and "overlap" in err and res is None


def test_a_batch_of_invalid_frames_exits_3(tmp_path, doc):
    d = json.loads(json.dumps(doc))
    for f in d["rr_batches"][0]["frames"]:
        f[1] = -abs(f[1]) if f[1] else "-0"
    text = json.dumps(d).replace('"-0"', "-0")
    code, _, err, res = run(tmp_path, text, *ONE)
    assert code == 3 and res["status"] == "too_few_frames" and res["alpha_deg"] is None


def test_outputs_are_checked_before_anything_is_written(tmp_path, doc):
    figs = tmp_path / "figs"
    path = tmp_path / "tel.json"
    path.write_text(json.dumps(doc))
    blocked = tmp_path / "blocked"
    blocked.write_text("a file where a directory should be")
    import contextlib
    import io
    e = io.StringIO()
    with contextlib.redirect_stderr(e), contextlib.redirect_stdout(io.StringIO()):
        code = main(["estimate", str(path), *ONE, "--json", str(tmp_path / "out.json"),
                     "--figures", str(blocked)])
    assert code == 2 and "--figures" in e.getvalue()
    assert not (tmp_path / "out.json").exists() and not figs.exists()
    e = io.StringIO()
    with contextlib.redirect_stderr(e), contextlib.redirect_stdout(io.StringIO()):
        code = main(["estimate", str(path), *ONE, "--json", str(tmp_path / "missing" / "o.json"),
                     "--figures", str(figs)])
    assert code == 2 and "--json" in e.getvalue() and not figs.exists()


def test_a_terminal_that_cannot_print_unicode(tmp_path, bare):
    path = tmp_path / "tel.json"
    path.write_text(json.dumps(bare))
    env = {**os.environ, "PYTHONIOENCODING": "ascii"}
    for lm, expected in (("LSD", 0), ("AGS", 4)):
        p = subprocess.run([sys.executable, "-m", "lmatt_sim.cli", "estimate", str(path),
                            "--batches", "RR1", "--lm-vector", lm], env=env,
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == expected, p.stderr
        assert "Traceback" not in p.stderr and "alpha1" in p.stdout


def test_frames_outside_the_coverage_are_counted_and_warned(tmp_path):
    d = telemetry_doc(seed=3, n_batches=1, unc=Uncertainty(), )
    tel = parse_telemetry(d)
    code, out, err, res = run(tmp_path, d, *ONE)
    assert res["frames_outside_coverage"] >= 0
    # an attitude tilted 40 deg puts part of the pass outside RRLIMCHK mode 2
    rng = np.random.default_rng(4)
    case = make_case(np.radians([10.0, 40.0, 5.0]), rng, granularity=2 * np.pi / 2**17)
    t2 = Telemetry(case.offset_s, case.granularity, case.granularity, {"LSD": case.lm_used},
                   case.ephemeris, {r.id: r for r in case.raw}, case.gravity, case.weights)
    code, out, err, res = run(tmp_path, json.loads(dumps_telemetry(t2)), *ONE)
    assert res["frames_outside_coverage"] > 0 and "warning:" in out and res["warnings"]
    assert tel is not None
