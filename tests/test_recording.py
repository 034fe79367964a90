"""The rerun recording of every shipped scenario, read back with ``rerun.chunk``.

What a reviewer sees without the code: every entity on ``mission_time`` and shown only while
it is true (the LM before and after the soil yields, the line of sight during its pass,
an estimate's axes until the LM moves), the vehicle and the ground drawn (meshes with
normals, the file under 2 MB), one panel per estimate and batch with data behind every
view, one recording id per run directory, and identical content for the same seed.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from estimators.conventions import alpha_from_C_BL, wrap_pi
from lmatt_sim.report import write_run
from lmatt_sim.report.lm_mesh import ROOT_BODY, lm_bodies, lm_model
from lmatt_sim.report.rrd import Recording
from lmatt_sim.scenario.file import BUILTIN_SCENARIOS, load_scenario
from lmatt_sim.scenario.run import run_scenario
from lmatt_sim.surface.vehicle import LEGS


SCENARIOS = sorted(BUILTIN_SCENARIOS)
#: Components that may be static: presentation, not state.
PRESENTATION = ("SeriesLines:", "SeriesPoints:", "ViewCoordinates:", "RecordingInfo:")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Every shipped scenario run once, with its recording (figures: nominal only)."""
    out = {}
    for name in SCENARIOS:
        d = tmp_path_factory.mktemp(name)
        run = write_run(run_scenario(load_scenario(name), name=name), d, figures=name == "nominal")
        out[name] = (run, d, Recording(d / "recording.rrd"))
    return out


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_entity_is_on_mission_time_and_only_presentation_is_static(runs, name):
    _, _, rec = runs[name]
    for entity in rec.entities():
        static = [r for r in rec.rows[entity] if not r.times]
        for r in static:
            assert all(k.startswith(PRESENTATION) for k in r.components), (entity, list(r.components))
        data = [r for r in rec.rows[entity] if r.times]
        if data or not entity.startswith(("/world", "/__properties")):
            assert data and all("mission_time" in r.times for r in data), entity
    assert "log_time" not in set().union(*rec.timelines.values())


def _navbase_shown(rec, t, timeline="mission_time", axes=False):
    """The navigation base in ENU as the viewer composes it: root pose ∘ navbase offset;
    with ``axes``, also the NB axes in ENU (columns)."""
    p = np.array(rec.latest_at("/world/lm", "Transform3D:translation", t, timeline)[0])
    R = Rotation.from_quat(rec.latest_at("/world/lm", "Transform3D:quaternion", t, timeline)[0])
    offset = np.array(rec.latest_at("/world/lm/navbase", "Transform3D:translation", t, timeline)[0])
    M = np.array(rec.latest_at("/world/lm/navbase", "Transform3D:mat3x3", t, timeline)[0])
    # rerun stores mat3x3 column-major
    M = M.reshape(3, 3).T
    position = p + R.apply(offset)
    return (position, R.as_matrix() @ M) if axes else position


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_lm_is_where_it_was_at_each_time(runs, name):
    """Before its first known pose (the first touchdown sample, else rest) the LM is not
    drawn; from 0 it stands at the landed pose through every pass; after the soil yields,
    at the new pose."""
    run, _, rec = runs[name]
    truth = run.simulation.truth
    td = getattr(truth.landed, "touchdown", None)
    first = 0.0 if td is None else float(td.history.t_s[0]) - truth.landed.settle_time_s
    assert rec.latest_at("/world/lm", "Transform3D:translation", first - 1e-3) is None
    # (times are stored in whole nanoseconds)
    assert rec.latest_at("/world/lm", "Transform3D:translation", first + 1e-6) is not None
    landed = truth.landed.navbase_enu_m
    for p in truth.passes:
        for t in (float(p.radar.t_obs_s[0]), float(p.radar.t_obs_s[-1])):
            np.testing.assert_allclose(_navbase_shown(rec, t), truth.state_at(t).navbase_enu_m,
                                       atol=1e-5)
    np.testing.assert_allclose(_navbase_shown(rec, 0.0), landed, atol=1e-5)
    # the drawn NB axes are the true ones: columns of C_B_ENUᵀ (NB → ENU)
    _, axes = _navbase_shown(rec, 0.0, axes=True)
    np.testing.assert_allclose(axes, truth.landed.C_B_ENU.T, atol=1e-6)
    if truth.post_landing is not None:
        after = truth.post_landing.landed.navbase_enu_m
        assert np.linalg.norm(after - landed) > 1e-3          # the yield does move it
        np.testing.assert_allclose(_navbase_shown(rec, truth.move_time_s - 0.01), landed, atol=1e-5)
        np.testing.assert_allclose(_navbase_shown(rec, truth.move_time_s), after, atol=1e-5)
        # the terrain is redrawn with the yielded soil at the same time, same triangles
        V0 = np.array(rec.latest_at("/world/terrain", "Mesh3D:vertex_positions", 0.0))
        V1 = np.array(rec.latest_at("/world/terrain", "Mesh3D:vertex_positions", truth.move_time_s))
        np.testing.assert_allclose(V1[:, :2], V0[:, :2])
        assert V1[:, 2].min() < V0[:, 2].min() + 1e-9 and np.any(V1[:, 2] < V0[:, 2] - 1e-3)


@pytest.mark.parametrize("name", SCENARIOS)
def test_line_of_sight_per_frame_only_during_its_pass(runs, name):
    run, _, rec = runs[name]
    truth = run.simulation.truth
    site = truth.site
    for p in truth.passes:
        t = p.radar.t_obs_s
        frames = rec.timed("/world/rr_los", "Arrows3D:vectors")
        times = np.array([x[0] for x in frames])
        # a row at every frame time (times are stored in whole nanoseconds)
        idx = np.clip(np.searchsorted(times, t), 1, times.size - 1)
        nearest = np.minimum(np.abs(times[idx] - t), np.abs(times[idx - 1] - t))
        assert np.all(nearest < 1e-6), p.id
        antenna = truth.state_at(float(t[0])).rr_antenna_enu_m
        for k in (0, t.size // 2, t.size - 1):
            # independent: SG position of the CSM minus the antenna, into ENU
            rho = truth.orbit.position_sg(t[k]) - site.sg_from_enu(antenna)
            u = site.C_SG_ENU.T @ (rho / np.linalg.norm(rho))
            v = np.array(rec.latest_at("/world/rr_los", "Arrows3D:vectors", float(t[k]))[0])
            np.testing.assert_allclose(v / np.linalg.norm(v), u, atol=1e-6)
            np.testing.assert_allclose(rec.latest_at("/world/rr_los", "Arrows3D:origins", float(t[k]))[0],
                                       antenna, atol=1e-6)
        assert rec.latest_at("/world/rr_los", "Arrows3D:vectors", float(t[0]) - 0.5) is None
        after = float(t[-1]) + 2.0
        assert rec.latest_at("/world/rr_los", "Arrows3D:vectors", after) is None
        assert rec.latest_at(f"/world/csm/track/{p.id}", "LineStrips3D:strips", after) is None
        assert rec.latest_at(f"/sky/track/{p.id}", "LineStrips2D:strips", float(t[0])) is not None
        assert rec.latest_at("/sky/csm", "Points2D:positions", after) is None


@pytest.mark.parametrize("name", SCENARIOS)
def test_estimate_axes_shown_from_their_batch_until_the_lm_moves(runs, name):
    run, _, rec = runs[name]
    truth = run.simulation.truth
    for e in run.estimates:
        ent = f"/world/lm/navbase/estimate/{e.name}/axes"
        if not e.result.has_estimate:
            assert ent not in rec.entities()
            continue
        t0, t1 = float(e.result.observations.t_s[0]), float(e.result.observations.t_s[-1])
        assert rec.latest_at(ent, "Arrows3D:vectors", t0 - 1.0) is None
        assert rec.latest_at(ent, "Arrows3D:vectors", t1) is not None
        moved = truth.move_time_s is not None and truth.move_time_s > t1
        assert (rec.latest_at(ent, "Arrows3D:vectors", 1e5) is None) == moved


@pytest.mark.parametrize("name", SCENARIOS)
def test_an_estimate_text_is_its_result_only_from_the_end_of_its_batches(runs, name):
    run, out, rec = runs[name]
    doc = {e["name"]: e for e in json.loads((out / "result.json").read_text())["estimates"]}
    ends = {p.id: float(p.radar.t_obs_s[-1]) for p in run.simulation.truth.passes}
    for e in run.estimates:
        made = max(ends[b] for b in e.config.batches)
        ent = f"/estimates/{e.name}/report"
        before = rec.latest_at(ent, "TextDocument:text", made - 1e-3)[0]
        after = rec.latest_at(ent, "TextDocument:text", made)[0]
        assert f"{made:.1f} s" in before and doc[e.name]["status"] not in before
        assert f"**{doc[e.name]['status']}**" in after
        if e.result.has_estimate:
            assert f"{doc[e.name]['alpha_deg'][0]:.4f}" in after
    # the summary view: the report's text, from the first logged instant on
    start = min(r.times["mission_time"] for ent in rec.entities() for r in rec.rows[ent] if r.times)
    summary = rec.latest_at("/summary", "TextDocument:text", start)[0]
    assert "## Scenario" in summary and "## Touchdown" in summary
    assert all(f"## Estimate {e.name}" in summary for e in run.estimates)


@pytest.mark.parametrize("name", SCENARIOS)
def test_values_are_those_of_result_json(runs, name):
    run, out, rec = runs[name]
    doc = json.loads((out / "result.json").read_text())
    truth = run.simulation.truth
    for p in truth.passes:
        t = float(p.radar.t_obs_s[0])
        for k in range(3):
            tt, v = rec.series(f"/truth/alpha{k + 1}_deg")
            value = v[np.searchsorted(tt, t, side="right") - 1]
            assert value == pytest.approx(math.degrees(p.alpha_rad[k]), abs=1e-9)
    for e, outcome in zip(doc["estimates"], run.estimates):
        base = f"/estimates/{e['name']}"
        if not outcome.result.has_estimate:
            assert f"{base}/error/alpha1_mrad" not in rec.entities()
            continue
        # α and σ as the processor gave them (result.json carries them for converged ones)
        for key, value in (("alpha_deg", outcome.result.alpha_rad), ("sigma_deg", outcome.result.sigma_rad),
                           ("error_deg", np.radians(e["error_deg"]))):
            t, values = rec.series(f"{base}/{key}")
            assert t.size == 1 and t[0] == pytest.approx(float(outcome.result.observations.t_s[-1]))
            np.testing.assert_allclose(values[0], np.degrees(value), atol=1e-12)
            if e.get(key) is not None:
                np.testing.assert_allclose(values[0], e[key], atol=1e-12)
        obs = outcome.result.observations
        for k in range(3):
            t, err = rec.series(f"{base}/error/alpha{k + 1}_mrad")
            np.testing.assert_allclose(t, obs.t_s, atol=1e-9)
            # the error against the truth of the first batch is result.json's
            assert err[0] == pytest.approx(1e3 * math.radians(e["error_deg"][k]), abs=1e-9)
            _, plus = rec.series(f"{base}/error/alpha{k + 1}_plus_3sigma_mrad")
            np.testing.assert_allclose(plus, 3e3 * outcome.result.sigma_rad[k], rtol=1e-12)
            # and frame by frame against the truth in effect (independently: C_BL_at)
            a_true = alpha_from_C_BL(truth.C_BL_at(obs.t_s[-1]))
            assert err[-1] == pytest.approx(1e3 * wrap_pi(outcome.result.alpha_rad[k] - a_true[k]),
                                            abs=1e-9)
        ev, sol = outcome.result.solution.evaluation, outcome.result.solution
        for j, batch in enumerate(outcome.result.batches):
            m = obs.batch == j
            t, r = rec.series(f"{base}/batches/{batch}/shaft/residual_mrad")
            used = sol.used[m]
            np.testing.assert_allclose(t, obs.t_s[m][used], atol=1e-9)
            np.testing.assert_allclose(r, 1e3 * ev.r_shaft[m][used], atol=1e-12)


@pytest.mark.parametrize("name", SCENARIOS)
def test_blueprint_has_a_panel_per_estimate_and_batch_with_data_behind_it(runs, name):
    run, _, rec = runs[name]
    views = rec.views()
    by_origin = {v["origin"]: v for v in views}
    assert by_origin["world"]["class"] == "3D" and by_origin["sky"]["class"] == "2D"
    assert by_origin["summary"]["class"] == "TextDocument"
    for e in run.estimates:
        base = f"estimates/{e.name}"
        assert by_origin[f"{base}/report"]["class"] == "TextDocument"
        obs = e.result.observations
        if e.result.has_estimate:
            assert by_origin[f"{base}/error"]["class"] == "TimeSeries"
        if obs is not None and e.result.solution is not None:
            for j, batch in enumerate(e.result.batches):
                for angle in ("shaft", "trunnion"):
                    assert by_origin[f"{base}/batches/{batch}/{angle}"]["class"] == "TimeSeries"
    for v in views:
        under = [ent for ent in rec.entities()
                 if ent == "/" + v["origin"] or ent.startswith("/" + v["origin"] + "/")]
        assert under, f"view {v['name']!r} has no data"
        if "x_range_s" in v:
            lo, hi = v["x_range_s"]
            times = [r.times["mission_time"] for ent in under for r in rec.rows[ent]
                     if "Scalars:scalars" in r.components and "iteration" not in r.times]
            assert times and lo <= min(times) and max(times) <= hi, v["name"]


def test_degraded_ags_shows_the_ags_residuals(runs):
    run, _, rec = runs["degraded_ags"]
    _, r = rec.series("/estimates/AGS/batches/RR1/shaft/residual_mrad")
    _, s = rec.series("/estimates/AGS/batches/RR1/shaft/plus_3sigma_mrad")
    assert r.size > 100 and s.size > 100
    origins = {v["origin"] for v in rec.views()}
    assert "estimates/AGS/batches/RR1/shaft" in origins and "estimates/AGS/error" in origins


def test_two_passes_show_every_estimate(runs):
    run, _, rec = runs["two_passes_settling"]
    origins = {v["origin"] for v in rec.views()}
    assert {"estimates/RR1/error", "estimates/RR2/error", "estimates/RR1_RR2/report",
            "estimates/RR2/batches/RR2/trunnion"} <= origins
    e = {e.name: e for e in run.estimates}["RR1_RR2"]
    made = max(float(p.radar.t_obs_s[-1]) for p in run.simulation.truth.passes
               if p.id in e.config.batches)
    text = rec.latest_at("/estimates/RR1_RR2/report", "TextDocument:text", made)[0]
    assert "lm_moved" in text


@pytest.mark.parametrize("name", SCENARIOS)
def test_ground_and_vehicle_are_drawn_and_the_file_is_small(runs, name):
    run, out, rec = runs[name]
    # 2.5 MB: the terrain (twice when the soil yields) and the touchdown's history of a few
    # thousand samples of every body's pose
    assert (out / "recording.rrd").stat().st_size < 2_500_000
    terrain = run.simulation.truth.terrain
    V = np.array(rec.latest_at("/world/terrain", "Mesh3D:vertex_positions", 0.0))
    N = np.array(rec.latest_at("/world/terrain", "Mesh3D:vertex_normals", 0.0))
    C = rec.latest_at("/world/terrain", "Mesh3D:vertex_colors", 0.0)
    assert len(V) < terrain.nrow * terrain.ncol / 5 and len(N) == len(V) == len(C)
    np.testing.assert_allclose(np.linalg.norm(N, axis=1), 1.0, atol=1e-6)
    assert np.all(N[:, 2] > 0)                                       # up, lit from above
    model = lm_model()
    bodies = lm_bodies(model)
    assert len(bodies) >= 5                                         # stages and four legs
    for name in bodies:
        P = rec.latest_at(f"/world/lm/{name}/mesh", "Mesh3D:vertex_positions", 0.0)
        assert P is not None and len(P) == len(rec.latest_at(f"/world/lm/{name}/mesh",
                                                             "Mesh3D:vertex_normals", 0.0))
    # each footpad drawn where the simulation had it: root ∘ body pose ∘ the pad geom's offset
    truth = run.simulation.truth
    p_root = np.array(rec.latest_at("/world/lm", "Transform3D:translation", 0.0)[0])
    R_root = Rotation.from_quat(rec.latest_at("/world/lm", "Transform3D:quaternion", 0.0)[0])
    for k, leg in enumerate(LEGS):
        g = model.geom(f"footpad_{leg}")
        body = model.body(int(model.geom_bodyid[g.id])).name
        p_b = np.array(rec.latest_at(f"/world/lm/{body}", "Transform3D:translation", 0.0)[0])
        R_b = Rotation.from_quat(rec.latest_at(f"/world/lm/{body}", "Transform3D:quaternion", 0.0)[0])
        pad = p_root + R_root.apply(p_b + R_b.apply(model.geom_pos[g.id]))
        np.testing.assert_allclose(pad, truth.landed.footpad_centre_enu_m[k], atol=1e-6)


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_crater_and_rock_a_pad_reaches_is_outlined_on_the_ground(runs, name):
    run, _, rec = runs[name]
    truth = run.simulation.truth
    terrain, pads = truth.terrain, truth.landed.footpad_centre_enu_m[:, :2]
    rocks = (np.asarray(terrain.rocks)[:, [0, 1, 2]] if hasattr(terrain, "rocks")
             else np.asarray(terrain.boulders, dtype=float).reshape(-1, 4)[:, :3])
    craters = np.array([[c.east_m, c.north_m, c.diameter_m] for c in terrain.craters]).reshape(-1, 3)
    for kind, table in (("craters", craters), ("rocks", rocks)):
        # reached: a pad (0.47 m dish radius) within the rim crest or the rock's footprint
        d = np.linalg.norm(table[:, None, :2] - pads[None], axis=2)
        want = table[np.any(d <= 0.5 * table[:, 2:3] + 0.47, axis=1)]
        strips = rec.latest_at(f"/world/features/{kind}", "LineStrips3D:strips", 0.0) or []
        assert len(strips) == len(want), (kind, len(strips), len(want))
        for strip, (x, y, D) in zip(strips, want):
            P = np.array(strip)
            r = np.hypot(P[:, 0] - x, P[:, 1] - y)
            inside = (np.abs(P[:, 0]) < terrain.half_x_m) & (np.abs(P[:, 1]) < terrain.half_y_m)
            np.testing.assert_allclose(r[inside], 0.5 * D, atol=1e-5)   # stored as float32
            # drawn 3 cm above the ground it outlines
            np.testing.assert_allclose(P[:, 2] - terrain.height_at(P[:, 0], P[:, 1]), 0.03, atol=1e-6)


def test_craters_under_the_pads_are_annotated(runs):
    run, _, rec = runs["crater_rim"]
    labels = rec.latest_at("/world/features/craters", "LineStrips3D:labels", 0.0)
    assert labels and any("24.0 m across" in s and "forward" in s for s in labels)
    strips = rec.latest_at("/world/features/craters", "LineStrips3D:strips", 0.0)
    assert len(strips) == len(labels)


@pytest.mark.parametrize("name", SCENARIOS)
def test_csm_track_per_pass(runs, name):
    run, _, rec = runs[name]
    for p in run.simulation.truth.passes:
        strip = rec.latest_at(f"/world/csm/track/{p.id}", "LineStrips3D:strips",
                              float(p.radar.t_obs_s[0]))
        assert strip is not None and len(strip[0]) == p.radar.t_obs_s.size


def test_one_recording_id_per_run_directory_and_reproducible_content(runs, tmp_path):
    run, out, rec = runs["nominal"]
    assert re.fullmatch(r"nominal-seed1969-v.+-[0-9a-f]{12}", rec.recording_id)
    # one layout per application in the viewer: each scenario is its own application
    assert rec.application_id == "lmatt-nominal"
    assert runs["two_passes_settling"][2].application_id == "lmatt-two_passes_settling"
    again = write_run(run_scenario(load_scenario("nominal"), name="nominal"), out,
                      figures=False)
    assert Recording(again.files["recording.rrd"]).recording_id == rec.recording_id
    other = write_run(run_scenario(load_scenario("nominal"), name="nominal"), tmp_path / "b",
                      figures=False)
    other_rec = Recording(other.files["recording.rrd"])
    assert other_rec.recording_id != rec.recording_id
    # the same entities and values; only the recording's name (its directory) differs
    data = [d for d in other_rec.digest() if d[0] != "/__properties"]
    assert data == [d for d in Recording(out / "recording.rrd").digest() if d[0] != "/__properties"]
    assert len(data) > 50
    seed = write_run(run_scenario(load_scenario("nominal"), 7, name="nominal"), tmp_path / "s",
                     figures=False, record=True)
    assert [d for d in Recording(seed.files["recording.rrd"]).digest() if d[0] != "/__properties"] != data


@pytest.mark.parametrize("name", [n for n in SCENARIOS if n != "nominal"])
def test_every_scenario_reruns_to_the_same_recording_under_its_own_id(runs, name, tmp_path):
    _, out, rec = runs[name]
    again = Recording(write_run(run_scenario(load_scenario(name), name=name), tmp_path / out.name,
                                figures=False).files["recording.rrd"])
    assert again.recording_id != rec.recording_id
    assert again.recording_id.startswith(f"{name}-seed{load_scenario(name).seed}-v")
    assert again.digest() == rec.digest()        # same directory name: even the name agrees


def test_touchdown_on_both_timelines_and_the_lm_pose_over_it(tmp_path):
    run = run_scenario(load_scenario("nominal"), name="nominal")
    td = run.simulation.truth.landed.touchdown          # the run's own, from its descent state
    assert td is not None and td.history.t_s.size > 100
    out = write_run(run, tmp_path / "td", figures=True)
    rec = Recording(tmp_path / "td" / "recording.rrd")
    h = td.history
    T = run.simulation.truth.landed.settle_time_s
    for k, leg in enumerate(LEGS):
        t_m, s = rec.series(f"/touchdown/stroke_m/{leg}")
        np.testing.assert_allclose(t_m, h.t_s - T, atol=1e-9)
        np.testing.assert_allclose(s, h.stroke_m[:, k], atol=1e-12)
        t_td, load = rec.series(f"/touchdown/pad_load_kn/{leg}", timeline="touchdown_time")
        np.testing.assert_allclose(t_td, h.t_s, atol=1e-9)
        np.testing.assert_allclose(load, 1e-3 * h.pad_load_n[:, k], rtol=1e-12)
    # the root pose over the touchdown, then at rest at 0
    mid = h.t_s.size // 2
    np.testing.assert_allclose(rec.latest_at("/world/lm", "Transform3D:translation",
                                             h.t_s[mid] - T + 1e-7)[0], h.position_enu_m[mid], atol=1e-6)
    q = np.array(rec.latest_at("/world/lm", "Transform3D:quaternion", h.t_s[mid] - T + 1e-7)[0])
    np.testing.assert_allclose(q, h.quat_wxyz[mid][[1, 2, 3, 0]], atol=1e-6)   # x, y, z, w
    np.testing.assert_allclose(rec.latest_at("/world/lm", "Transform3D:translation", h.t_s[mid] + 1e-7,
                                             timeline="touchdown_time")[0], h.position_enu_m[mid], atol=1e-6)
    assert rec.latest_at("/world/lm", "Transform3D:translation", -T - 1e-3) is None
    # the terrain and the meshes are there from the touchdown's first instant, on both timelines
    for ent in ("/world/terrain", f"/world/lm/{ROOT_BODY}/mesh", "/summary"):
        assert ent in rec.entities() and {"mission_time", "touchdown_time"} <= rec.timelines_of(ent)
        first = rec.timed(ent, next(iter(rec.components(ent))))[0][0]
        assert first == pytest.approx(h.t_s[0] - T)      # the first sample: first contact
    views = {v["origin"]: v for v in rec.views()}
    for origin in ("touchdown/stroke_m", "touchdown/pad_load_kn", "touchdown/attitude_from_rest_deg"):
        lo, hi = views[origin]["x_range_s"]
        assert lo <= h.t_s[0] - T and hi >= 0.0
    page = (tmp_path / "td" / "report.html").read_text()
    assert "Touchdown" in page and "peak deceleration" in page and "touchdown.png" in page
    assert "figures/touchdown.png" in out.files


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_real_touchdown_is_what_the_recording_and_the_page_show(runs, name):
    """The simulator's own touchdown report, as the run produced it: every history sample
    on both timelines, the LM's pose through it, and its summary figures on the page."""
    run, out, rec = runs[name]
    td = run.simulation.truth.landed.touchdown      # every run starts from a descent state
    assert td is not None, "the run recorded no touchdown"
    h = td.history
    T = run.simulation.truth.landed.settle_time_s
    assert h.t_s[-1] == pytest.approx(T, abs=1e-9)           # the history ends at rest
    for k, leg in enumerate(LEGS):
        t_m, s = rec.series(f"/touchdown/stroke_m/{leg}")
        np.testing.assert_allclose(t_m, h.t_s - T, atol=1e-9)
        np.testing.assert_allclose(s, h.stroke_m[:, k], atol=1e-12)
        t_td, load = rec.series(f"/touchdown/pad_load_kn/{leg}", timeline="touchdown_time")
        np.testing.assert_allclose(t_td, h.t_s, atol=1e-9)
        np.testing.assert_allclose(load, 1e-3 * h.pad_load_n[:, k], rtol=1e-12)
    for i in (0, h.t_s.size // 3, h.t_s.size - 1):
        t = h.t_s[i] - T + 1e-7
        np.testing.assert_allclose(rec.latest_at("/world/lm", "Transform3D:translation", t)[0],
                                   h.position_enu_m[i], atol=1e-5)
        q = rec.latest_at("/world/lm", "Transform3D:quaternion", t)[0]
        np.testing.assert_allclose(np.abs(np.dot(q, h.quat_wxyz[i][[1, 2, 3, 0]])), 1.0, atol=1e-6)
    # the attitude panel: α(t) − α at rest, ending at zero
    _, d1 = rec.series("/touchdown/attitude_from_rest_deg/alpha1")
    assert d1[-1] == pytest.approx(0.0, abs=1e-9)
    if name == "nominal":                 # figures are drawn for nominal only (fixture)
        # (another test rewrites this directory without figures: the run's own file list
        # says what it drew; test_run checks the figure embedded in the page)
        assert "figures/touchdown.png" in run.files
    page = (out / "report.html").read_text()
    for leg_value in np.asarray(td.sinkage_m, dtype=float):
        assert f"<td>{leg_value:.3f}</td>" in page
    for leg_value in np.asarray(td.peak_pad_load_n, dtype=float) * 1e-3:
        assert f"<td>{leg_value:.3f}</td>" in page
    assert f"{td.peak_deceleration_g:.3f} g" in page
