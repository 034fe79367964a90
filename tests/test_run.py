"""Scenarios and `lmatt run`: every shipped scenario end to end, bad files, outputs."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from lmatt_sim.cli import main
from lmatt_sim.io.errors import InputError, SimulationError
from lmatt_sim.report import write_run
from lmatt_sim.scenario.run import run_scenario
from lmatt_sim.scenario.file import BUILTIN_SCENARIOS, SCENARIO_DIR, load_scenario, parse_scenario

EXPECTED_SCENARIOS = {"nominal", "gravity_mode", "crater_rim", "two_passes_settling",
                      "degraded_ags", "boulder_field"}


def run_cli(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def nominal_run(tmp_path_factory):
    """The default scenario with every output (figures and the recording)."""
    out = tmp_path_factory.mktemp("nominal")
    scenario = load_scenario("nominal")
    return write_run(run_scenario(scenario, name="nominal"), out), out


def test_shipped_scenarios_are_the_documented_ones():
    assert set(BUILTIN_SCENARIOS) == EXPECTED_SCENARIOS
    for name, path in BUILTIN_SCENARIOS.items():
        s = load_scenario(name)
        assert len(s.description) > 80, f"{name}: say what it demonstrates"
        assert path.parent == SCENARIO_DIR


@pytest.mark.parametrize("name", sorted(EXPECTED_SCENARIOS))
def test_every_scenario_runs_end_to_end(name):
    scenario = load_scenario(name)
    run = run_scenario(scenario, name=name)
    assert run.ok, [(e.name, e.result.status, e.result.message) for e in run.estimates]
    for e in run.estimates:
        if e.config.expect == "converged" and not (name == "degraded_ags" and e.name == "AGS"):
            # a consistent estimate: each axis within 4 sigma of the truth
            assert np.all(np.abs(e.error_rad) < 4 * e.result.sigma_rad), (name, e.name)
    if name == "crater_rim":
        assert math.degrees(run.simulation.truth.landed.tilt_rad) >= 10.0
    if name == "two_passes_settling":
        both = next(e for e in run.estimates if len(e.config.batches) == 2)
        assert both.result.status.value == "lm_moved"
        assert both.result.gravity_check.max_angle_rad > math.radians(0.1)
        assert "moved" in both.result.message
        singles = [e for e in run.estimates if len(e.config.batches) == 1]
        assert len(singles) == 2 and all(e.result.converged for e in singles)
        # the two passes saw different attitudes: each estimate is judged against its own
        a1, a2 = (e.truth_alpha_rad for e in singles)
        assert math.degrees(np.linalg.norm(a1 - a2)) > 0.1
    if name == "degraded_ags":
        ags = next(e for e in run.estimates if e.name == "AGS")
        lsd = next(e for e in run.estimates if e.name == "LSD")
        assert not ags.within_3sigma and lsd.within_3sigma
        assert ags.total_error_rad > 10 * lsd.total_error_rad
    if name == "gravity_mode":
        m2 = next(e for e in run.estimates if e.config.mode == "II")
        assert m2.result.sigma_rad[1] > 0  # gravity uncertainty carried into the covariance


def test_outputs_of_a_run(nominal_run):
    run, out = nominal_run
    names = {p.name for p in out.rglob("*") if p.is_file()}
    assert {"telemetry.json", "result.json", "report.html", "recording.rrd", "timings.json"} <= names
    assert {"residuals.png", "angles.png", "sky.png", "truth_vs_estimate.png"} <= names
    assert not [p for p in out.iterdir() if p.name.startswith(".lmatt-run-")]  # no staging left
    doc = json.loads((out / "result.json").read_text())
    assert doc["format"] == "lmatt-run-result/1" and doc["seed"] == 1969
    assert doc["versions"]["lmatt"] and doc["versions"]["mujoco"]
    e = doc["estimates"][0]
    for key in ["truth_alpha_deg", "alpha_deg", "sigma_deg", "error_deg", "total_error_deg",
                "nees", "status", "within_3sigma"]:
        assert key in e
    np.testing.assert_allclose(np.array(e["alpha_deg"]) - np.array(e["truth_alpha_deg"]),
                               e["error_deg"], atol=1e-9)
    # the telemetry file written is the one the estimate used: lmatt estimate agrees
    again = out.parent / "again.json"
    subprocess.run([sys.executable, "-m", "lmatt_sim.cli", "estimate", str(out / "telemetry.json"),
                    "--batches", "RR1", "--lm-vector", "LSD", "--json", str(again), "--quiet"],
                   capture_output=True, text=True, check=True)
    res = json.loads(again.read_text())
    np.testing.assert_allclose(res["alpha_deg"], e["alpha_deg"], atol=1e-12)


def test_report_page_holds_the_result_and_embeds_the_figures(nominal_run):
    run, out = nominal_run
    doc = json.loads((out / "result.json").read_text())
    page = (out / "report.html").read_text()
    e = doc["estimates"][0]
    assert doc["scenario"]["description"][:40] in page
    for k in range(3):
        assert f"{e['alpha_deg'][k]:.4f}" in page and f"{e['sigma_deg'][k]:.4f}" in page
        assert f"{e['error_deg'][k]:.4f}" in page
    assert f"NEES {e['nees']:.2f}" in page and "converged" in page
    # every figure of the estimate is embedded (the page stands alone)
    figs = sorted(p for p in run.files if p.startswith(f"figures/{e['name']}/"))
    everything = [p for p in run.files if p.startswith("figures/")]   # the touchdown's too
    assert len(figs) == 4 and page.count("data:image/png;base64,") == len(everything)
    assert all(f"<img alt='{p}'" in page for p in everything)
    assert "figures/touchdown.png" in run.files           # the run has a touchdown
    assert "src='figures/" not in page and 'src="figures/' not in page


def test_fixed_seed_gives_identical_result_json(tmp_path):
    docs = []
    for k in range(2):
        write_run(run_scenario(load_scenario("crater_rim"), name="crater_rim"), tmp_path / str(k),
                  record=False, figures=False)
        docs.append((tmp_path / str(k) / "result.json").read_bytes())
    assert docs[0] == docs[1]
    other = run_scenario(load_scenario("crater_rim"), seed=5, name="crater_rim")
    assert other.to_json() != json.loads(docs[0])


def test_cli_run_default_is_nominal_and_summary(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(["run", "--no-rerun", "--no-figures"], capsys)
    assert code == 0, err
    assert "lmatt run nominal, seed 1969" in out
    assert "|error| <= 3 sigma" in out and "pass" in out
    assert (tmp_path / "out" / "nominal" / "result.json").is_file()
    assert "simulation:" in err and "estimation:" in err  # progress on stderr
    code, out, err = run_cli(["run", "nominal", "--quiet", "--no-rerun", "--no-figures",
                              "--seed", "3", "--out", str(tmp_path / "q")], capsys)
    assert code == 0 and out == "" and err == ""
    assert json.loads((tmp_path / "q" / "result.json").read_text())["seed"] == 3


def _bad(tmp_path, mutate, text=None):
    doc = yaml.safe_load((SCENARIO_DIR / "nominal.yaml").read_text())
    if mutate is not None:
        mutate(doc)
    p = tmp_path / "bad.yaml"
    p.write_text(text if text is not None else yaml.safe_dump(doc))
    return p


@pytest.mark.parametrize("what, mutate, key", [
    ("unknown key", lambda d: d["radar"].__setitem__("frame_rate", 2.0), "radar.frame_rate"),
    ("NaN", lambda d: d["site"].__setitem__("latitude_deg", float("nan")), "site.latitude_deg"),
    ("negative sigma", lambda d: d["radar"].__setitem__("k1_mrad", -1.0), "radar.k1_mrad"),
    ("wrong unit suffix", lambda d: d["lander"].__setitem__("heading_rad", 1.0), "lander.heading_rad"),
    ("number as string", lambda d: d["orbit"].__setitem__("altitude_m", "111120"), "orbit.altitude_m"),
    ("missing required field", lambda d: d.pop("site"), "site"),
    ("latitude out of range", lambda d: d["site"].__setitem__("latitude_deg", 95.0), "site.latitude_deg"),
    ("empty pass list", lambda d: d.__setitem__("passes", []), "passes"),
    ("mode II without gravity readings",
     lambda d: (d.__setitem__("gravity_vectors", []),
                d["estimates"][0].update(mode="II", gravity="G1")), "estimates[0].gravity"),
    ("mode II naming no gravity vector", lambda d: d["estimates"][0].update(mode="II"),
     "estimates[0].gravity"),
    ("estimate of an unknown pass", lambda d: d["estimates"][0].__setitem__("batches", ["RR9"]),
     "estimates[0].batches[0]"),
    ("unknown LM vector", lambda d: d["estimates"][0].__setitem__("lm_vector", "AGS"),
     "estimates[0].lm_vector"),
    ("wrong format", lambda d: d.__setitem__("format", "lmatt-scenario/9"), "format"),
    ("no estimates", lambda d: d.__setitem__("estimates", []), "estimates"),
    ("infinite", lambda d: d["radar"].__setitem__("k2_s", float("inf")), "radar.k2_s"),
    ("unknown outcome", lambda d: d["estimates"][0].__setitem__("expect", "fine"), "estimates[0].expect"),
])
def test_bad_scenario_exits_2_naming_the_key(tmp_path, capsys, what, mutate, key):
    p = _bad(tmp_path, mutate)
    out_dir = tmp_path / "out"
    code, out, err = run_cli(["run", str(p), "--out", str(out_dir)], capsys)
    assert code == 2, (what, err)
    assert f"{p}: {key}" in err, (what, err)
    assert "Traceback" not in err
    assert not out_dir.exists()


@pytest.mark.parametrize("text, words", [
    ("site: {latitude_deg: 0.6\n  bad", "invalid YAML"),
    ("site: {a: 1}\nsite: {b: 2}\n", "duplicate key"),
    ("- just\n- a list\n", "expected a mapping"),
])
def test_unreadable_yaml_exits_2(tmp_path, capsys, text, words):
    p = _bad(tmp_path, None, text=text)
    code, out, err = run_cli(["run", str(p)], capsys)
    assert code == 2 and words in err and "Traceback" not in err


def test_missing_scenario_file(tmp_path, capsys):
    code, out, err = run_cli(["run", str(tmp_path / "nope.yaml")], capsys)
    assert code == 2 and "cannot read" in err
    code, out, err = run_cli(["run", "nominl"], capsys)
    assert code == 2 and "built-in" in err and "nominal" in err


def test_failed_run_leaves_no_output(tmp_path, capsys):
    """A simulation that fails (the LM cannot settle in the time allowed) writes nothing."""
    p = _bad(tmp_path, lambda d: d.__setitem__("settling", {"max_time_s": 0.2}))
    out_dir = tmp_path / "out"
    code, out, err = run_cli(["run", str(p), "--out", str(out_dir)], capsys)
    assert code == 4, err
    assert "did not settle" in err or "settle" in err
    assert "Traceback" not in err
    assert not out_dir.exists() or not any(out_dir.iterdir())


def test_failure_while_reporting_leaves_no_partial_output(tmp_path, monkeypatch):
    out_dir = tmp_path / "out"

    def broken(run, path, **kwargs):
        Path(path).write_bytes(b"partial")
        raise OSError("disk full")

    monkeypatch.setattr("lmatt_sim.report.recording.write_recording", broken)
    run = run_scenario(load_scenario("nominal"), name="nominal")
    with pytest.raises(OSError):
        write_run(run, out_dir, figures=False)
    assert not out_dir.exists()               # not even the directory the run made
    out_dir.mkdir()
    with pytest.raises(OSError):
        write_run(run, out_dir, figures=False)
    assert list(out_dir.iterdir()) == []


def test_parse_scenario_reports_every_cross_reference(tmp_path):
    doc = yaml.safe_load((SCENARIO_DIR / "nominal.yaml").read_text())
    doc["estimates"] = [{"batches": ["RR7"], "lm_vector": "PGNS"}]
    with pytest.raises(InputError) as exc:
        parse_scenario(doc, "s.yaml")
    text = "\n".join(exc.value.problems)
    assert "s.yaml: estimates[0].batches[0]: no pass 'RR7'" in text
    assert "s.yaml: estimates[0].lm_vector: no LM vector 'PGNS'" in text


def test_simulation_error_is_raised_not_returned():
    doc = yaml.safe_load((SCENARIO_DIR / "nominal.yaml").read_text())
    doc["settling"] = {"max_time_s": 0.2}
    with pytest.raises(SimulationError):
        run_scenario(parse_scenario(doc, "x.yaml"), name="x")


def test_reporting_libraries_load_only_for_their_outputs(tmp_path):
    """`lmatt run --no-rerun --no-figures` imports neither rerun nor matplotlib; with the
    outputs asked for, the reporting processes import them and the run's own process still
    does not (it never waits on their import); trimesh never."""
    code = ("import sys; from lmatt_sim.cli import main; rc = main(sys.argv[1:]); "
            "print(rc, 'rerun' in sys.modules, 'matplotlib' in sys.modules, 'trimesh' in sys.modules)")
    bare = subprocess.run([sys.executable, "-c", code, "run", "--quiet", "--no-rerun", "--no-figures",
                           "--out", str(tmp_path / "a")], capture_output=True, text=True, check=True)
    assert bare.stdout.split() == ["0", "False", "False", "False"]
    full = subprocess.run([sys.executable, "-c", code, "run", "--quiet", "--out", str(tmp_path / "b")],
                          capture_output=True, text=True, check=True)
    assert full.stdout.split() == ["0", "False", "False", "False"]
    assert (tmp_path / "b" / "recording.rrd").stat().st_size > 0
    assert (tmp_path / "b" / "figures" / "RR1" / "residuals.png").stat().st_size > 0
    assert (tmp_path / "a" / "report.html").is_file() and not (tmp_path / "a" / "recording.rrd").exists()


def test_a_run_into_an_earlier_runs_directory_leaves_none_of_its_outputs(nominal_run, tmp_path):
    """`--no-rerun --no-figures` into a directory with a full run: the earlier recording and
    figures go (they would belong to another result.json); the user's files stay, PNGs
    under figures/ included."""
    run, first = nominal_run
    out = tmp_path / "again"
    write_run(run, out)
    assert (out / "recording.rrd").exists() and list((out / "figures").rglob("*.png"))
    (out / "notes.txt").write_text("mine")
    (out / "figures" / "sketch.txt").write_text("mine too")
    (out / "figures" / "my_plot.png").write_bytes(b"png of mine")
    (out / "figures" / "mine").mkdir()
    (out / "figures" / "mine" / "plot.png").write_bytes(b"another")
    ours = [p for p in (out / "figures").rglob("*.png") if "mine" not in p.parts and p.name != "my_plot.png"]
    assert ours
    again = write_run(run, out, record=False, figures=False)
    assert not (out / "recording.rrd").exists()
    assert not any(p.exists() for p in ours)
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / "figures" / "sketch.txt").read_text() == "mine too"
    assert (out / "figures" / "my_plot.png").read_bytes() == b"png of mine"
    assert (out / "figures" / "mine" / "plot.png").read_bytes() == b"another"
    assert set(again.files) == {"telemetry.json", "result.json", "report.html", "timings.json"}
    assert all(p.exists() for p in again.files.values())
    # and the full run again puts every figure back
    full = write_run(run, out)
    assert all(p.exists() for p in full.files.values())
    assert {p.name for p in (out / "figures").rglob("*.png")} >= {"touchdown.png", "residuals.png"}


@pytest.mark.statistical
def test_truth_check_reports_the_half_step_difference_of_the_runs_own_truth(tmp_path, capsys):
    """nominal seed 7 (converged in the study): result.json's truth_check is the angle
    between the run's truth and an independent settle of the same touchdown at half the
    step; the summary says converged; exit 0."""
    from lmatt_sim.surface.simulate import simulate_touchdown
    from lmatt_sim.surface.truth_check import angle_deg
    from estimators.conventions import C_BL_from_alpha
    code, out, err = run_cli(["run", "nominal", "--seed", "7", "--truth-check", "--no-rerun",
                              "--no-figures", "--out", str(tmp_path / "r")], capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "r" / "result.json").read_text())
    check = doc["truth_check"]
    assert check["status"] == "converged" and check["diff_deg"] <= 0.01
    sc = load_scenario("nominal")
    half = sc.model_copy(update={"physics": sc.physics.model_copy(
        update={"timestep_s": 0.5 * sc.physics.timestep_s})})
    _, landed = simulate_touchdown(half, 7)
    truth = C_BL_from_alpha(np.radians(doc["truth"]["alpha_deg"]))
    # result.json's α carry ~1e-13 deg of decimal roundoff
    assert check["diff_deg"] == pytest.approx(angle_deg(truth, landed.C_BL), abs=1e-6)
    assert "truth check: converged" in out and "truth check:" in err


@pytest.mark.parametrize("status, code", [("chaotic", 0), ("not converged", 7), ("failed", 7)])
def test_a_truth_that_is_not_converged_exits_7_with_every_output(tmp_path, capsys, monkeypatch,
                                                                  status, code):
    from lmatt_sim.scenario import run as run_mod
    from lmatt_sim.surface.truth_check import TruthCheck
    extra = ({"error": "DidNotSettleError: still sliding"} if status == "failed" else
             dict(diff_deg=0.23, spread_deg=0.07, shift_deg=0.2, p_value=0.008,
                  cloud_sizes=[5, 5], perturbed_failed=0, diff_quarter_deg=0.24))
    fake = TruthCheck(status=status, timestep_s=5e-4, tolerance_deg=0.01, **extra)
    monkeypatch.setattr(run_mod, "check_run_truth", lambda *a, **k: fake)
    got, out, err = run_cli(["run", "nominal", "--truth-check", "--no-rerun", "--no-figures",
                             "--out", str(tmp_path / "r")], capsys)
    assert got == code
    doc = json.loads((tmp_path / "r" / "result.json").read_text())
    assert doc["truth_check"]["status"] == status
    line = {"chaotic": "truth check: chaotic", "not converged": "truth check: NOT CONVERGED",
            "failed": "truth check: FAILED"}[status]
    assert line in out
    if code:
        assert f"the settled truth is {status}" in err.splitlines()[-1]


def test_a_truth_check_whose_worker_dies_is_a_failed_verdict_not_a_traceback(tmp_path, capsys,
                                                                             monkeypatch):
    from concurrent.futures.process import BrokenProcessPool
    import lmatt_sim.surface.truth_check as tc

    def dies(*a, **k):
        raise BrokenProcessPool("A process in the process pool was terminated abruptly")
    monkeypatch.setattr(tc, "check_truth", dies)
    got, out, err = run_cli(["run", "nominal", "--truth-check", "--no-rerun", "--no-figures",
                             "--out", str(tmp_path / "r")], capsys)
    assert got == 7 and "Traceback" not in err
    assert "a settling process died" in err.splitlines()[-1]
    doc = json.loads((tmp_path / "r" / "result.json").read_text())
    assert doc["truth_check"]["status"] == "failed"
