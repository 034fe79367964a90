"""Touchdown and settling: the descent-state start (contact light, engine stop, tail-off),
the gear (crush, load factor), the regolith (sinkage, load sharing), level and sloped
ground, rocks, reproducibility, the truth attitude, the failure modes (did not settle,
topple, MuJoCo warning), resuming from a saved state, and convergence in the timestep."""

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from estimators.conventions import R_MOON_M, alpha_from_C_BL, rotation_angle, wrap_pi
from lmatt_sim.io.errors import DidNotSettleError, MujocoWarningError
from lmatt_sim.surface import LEGS, Lander, DescentState, SettleCriteria, release_alpha
from lmatt_sim.surface.craters import CraterSpec
from lmatt_sim.surface.relief import ReliefSpec
from lmatt_sim.surface.rocks import RockSpec
from lmatt_sim.surface.scene import PhysicsSpec, build_scene
from lmatt_sim.surface.settling import G0_M_S2
from lmatt_sim.surface.site import LandingSite
from lmatt_sim.surface.terrain import Terrain, TerrainSpec, generate_terrain

SITE = LandingSite(math.radians(0.674), math.radians(23.473), R_MOON_M - 1.9e3)
FLAT = TerrainSpec(size_m=16.0, craters=CraterSpec(coefficient_per_m2=0.0),
                   rocks=RockSpec(coefficient_per_100m2=0.0), relief=ReliefSpec(deviation_1m_m=0.0))
MARE = TerrainSpec(size_m=16.0, rocks=RockSpec(coefficient_per_100m2=0.0))
DROP = dict(mode="aligned_drop", drop_height_m=0.02, vertical_speed_m_s=0.5,
            horizontal_speed_m_s=0.05, horizontal_azimuth_rad=math.radians(70.0))


def make_lander(spec: TerrainSpec, seed: int = 0, **scene_kw) -> Lander:
    terrain = generate_terrain(spec, np.random.default_rng(seed))
    return Lander(build_scene(terrain, gravity_m_s2=SITE.gravity_m_s2, **scene_kw), SITE)


def land(lander: Lander, criteria: SettleCriteria = SettleCriteria(), **state):
    lander.start(DescentState(**state))
    return lander.touch_down(criteria)


@pytest.mark.parametrize("heading_deg", [33.0, 251.0])
def test_level_ground_settles_level_with_alpha1_minus_heading(heading_deg):
    """Level ground: α2, α3 within 0.05° (the centre of mass is 4 cm off the axis, so the
    pads under it are loaded and sunk a little more: 0.02–0.03°); α1 = −heading within
    0.03° (the drop drifts at 5 cm/s: the pads slide a few millimetres, and the friction
    turns the LM a little about its off-axis centre of mass)."""
    st = land(make_lander(FLAT), heading_rad=math.radians(heading_deg), **DROP)
    a1, a2, a3 = np.degrees(st.alpha_rad)
    assert abs(a2) < 0.05 and abs(a3) < 0.05
    assert abs(math.degrees(wrap_pi(math.radians(a1 + heading_deg)))) < 0.03
    assert np.all(np.isfinite(st.footpad_contact_enu_m))          # all four pads down


@pytest.mark.parametrize("slope_deg, azimuth_deg", [(5.0, 30.0), (12.0, 250.0)])
def test_uniform_slope_settles_at_the_slope_angle(slope_deg, azimuth_deg):
    """Thrust axis from the local vertical = slope within 0.15° (the downhill pads carry
    more and sink deeper), leaning downhill."""
    spec = replace(FLAT, slope_rad=math.radians(slope_deg), slope_azimuth_rad=math.radians(azimuth_deg))
    st = land(make_lander(spec), heading_rad=math.radians(61.0), **DROP)
    assert math.degrees(st.tilt_rad) == pytest.approx(slope_deg, abs=0.15)
    up_B_in_enu = st.C_B_ENU[0]                         # X_NB in ENU components
    lean_az = math.degrees(math.atan2(up_B_in_enu[0], up_B_in_enu[1])) % 360.0
    assert abs((lean_az - azimuth_deg + 180.0) % 360.0 - 180.0) < 1.0


def test_descent_state_start_contact_light_shutdown_and_free_fall():
    """From 0.5 m above the surface at 0.5 m/s with the engine holding the weight: the
    contact light when the lowest probe (1.727 m below its footpad) reaches the ground
    (0.5/0.5 s), the engine stop 0.2 s later, and with a 5 ms tail-off the LM falls freely
    from there: the footpads touch at √(v₀² + 2 g h) with h the pad height at the stop,
    within 1 %."""
    lander = make_lander(FLAT)
    g = SITE.gravity_m_s2
    st = land(lander, probe_height_m=0.5, vertical_speed_m_s=0.5, horizontal_speed_m_s=0.0,
              shutdown_delay_s=0.2, tail_off_s=0.005)
    td = st.touchdown
    assert td.probe_contact_s == pytest.approx(1.0, abs=1e-3)
    assert td.shutdown_s == pytest.approx(1.2, abs=1e-3)
    h = 1.727 - 0.5 * 0.2                       # pad height above the ground at the stop
    v_expected = math.sqrt(0.5**2 + 2 * g * h)
    assert -td.touchdown_velocity_m_s[2] == pytest.approx(v_expected, rel=0.01)
    assert td.first_contact_s == pytest.approx(1.2 + (v_expected - 0.5) / g, abs=0.01)
    assert td.tipped == 0.0 and td.history.t_s.size > 100


def test_engine_still_burning_at_touchdown_lands_at_the_descent_rate():
    """Apollo 11's way: the engine stopped only after the footpads touched, so they touch
    at the descent rate itself."""
    st = land(make_lander(FLAT), probe_height_m=0.2, vertical_speed_m_s=0.57,
              horizontal_speed_m_s=0.0, shutdown_delay_s=4.0)
    td = st.touchdown
    assert -td.touchdown_velocity_m_s[2] == pytest.approx(0.57, rel=0.01)
    assert td.first_contact_s < td.shutdown_s


def test_load_sharing_and_sinkage_on_level_regolith():
    """1 m/s vertical touchdown on level ground: every pad carries 25 % ± 8 % of the
    weight at rest, the loads add up to the weight within 0.5 %; the pads have sunk by
    centimetres (Apollo: 2.5–5 cm), far more than the static load alone would press them
    (W/4 / K ≈ 0.5 cm): the compaction of the impact is permanent."""
    lander = make_lander(FLAT)
    st = land(lander, probe_height_m=0.2, vertical_speed_m_s=1.0, horizontal_speed_m_s=0.0,
              shutdown_delay_s=4.0, heading_rad=0.4)
    td = st.touchdown
    W = lander.vehicle.total_mass_kg * SITE.gravity_m_s2
    assert td.pad_load_at_rest_n.sum() == pytest.approx(W, rel=0.005)
    assert np.all(np.abs(td.pad_load_at_rest_n / W - 0.25) < 0.08)
    static = 0.25 * W / (8e5 * math.pi * 0.47**2)
    assert np.all(td.sinkage_m > 0.01) and np.all(td.sinkage_m < 0.06)
    assert np.all(td.sinkage_m > 2.0 * static)


def test_peak_deceleration_of_a_3_m_s_touchdown():
    """3 m/s on level ground (the design vertical velocity is 10 ft/s): the honeycomb caps
    the loads — about 2 g (Earth) at the centre of mass, where the earlier rigid gear gave
    16 g; the primary struts crush tens of centimetres, within their 0.812 m."""
    st = land(make_lander(FLAT), heading_rad=0.9, mode="aligned_drop", drop_height_m=0.01,
              vertical_speed_m_s=3.0, horizontal_speed_m_s=0.0)
    td = st.touchdown
    assert 1.5 < td.peak_deceleration_g < 3.0
    assert np.all(td.primary_stroke_m > 0.15) and np.all(td.primary_stroke_m < 0.812)
    assert np.all(st.strut_crush_m > 0.15)
    # crush is permanent: what is above it is the 5 mm elastic range at most
    assert np.all(st.strut_stroke_m - st.strut_crush_m < 0.006)
    assert td.peak_pad_load_n.max() < 60e3


def test_a_footpad_comes_to_rest_on_a_rock():
    """A flat 1.2 m rock, 0.25 m high, under the forward footpad of an aligned drop: the
    dish rests on it (its base more than 0.2 m above the ground, carrying more than 1 kN,
    its contact on the rock), the LM leans away by about a degree; the start is raised
    above the rock (no footpad starts inside one)."""
    rock = np.array([[4.242, 0.0, 1.2, 1.2, 0.25, 0.0]])
    t0 = generate_terrain(FLAT, np.random.default_rng(0))
    t = Terrain(t0.heights_m, t0.cell_m, (), rock)
    lander = Lander(build_scene(t, gravity_m_s2=SITE.gravity_m_s2, rock_radius_m=6.0), SITE)
    st = land(lander, heading_rad=math.radians(90.0), **DROP)   # +Z_NB toward east (+x)
    d, v = lander.data, lander.vehicle
    assert d.site_xpos[v.pad_bottom_sites[0], 2] > 0.2
    assert st.touchdown.pad_load_at_rest_n[0] > 1e3
    rock_id = lander.model.geom("rock_0").id
    pairs = {tuple(sorted(c.geom)) for c in d.contact[:d.ncon]}
    assert tuple(sorted((rock_id, v.pad_geoms[0]))) in pairs
    assert 0.8 < math.degrees(st.tilt_rad) < 2.0
    # the first impact was the dish on the rock, not a start inside it
    assert st.touchdown.peak_pad_load_n[0] < 40e3


def test_same_seed_gives_bit_identical_truth():
    def run():
        return land(make_lander(MARE, seed=8), heading_rad=math.radians(97.0),
                    vertical_speed_m_s=0.8, horizontal_speed_m_s=0.3, horizontal_azimuth_rad=1.0,
                    probe_height_m=0.2)
    a, b = run(), run()
    for name in ("alpha_rad", "C_BL", "navbase_enu_m", "footpad_contact_enu_m",
                 "strut_stroke_m", "strut_crush_m"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert np.array_equal(a.state.integration, b.state.integration)
    assert np.array_equal(a.touchdown.history.quat_wxyz, b.touchdown.history.quat_wxyz)
    assert a.settle_time_s == b.settle_time_s and a.steps == b.steps


def test_truth_alpha_equals_an_independent_computation_from_the_navbase_quaternion():
    """From mjData.site_xquat (w, x, y, z) through SciPy (x, y, z, w) and hand-written
    east/north/up unit vectors at the LM's latitude and longitude — no shared code with
    LandingSite.C_BL beyond the MuJoCo state."""
    lander = make_lander(MARE, seed=2)
    st = land(lander, heading_rad=math.radians(143.0), east_m=1.3, north_m=-0.8, **DROP)
    d, m = lander.data, lander.model
    q_wxyz = d.site_xquat[m.site("navbase").id]
    R_world_nb = Rotation.from_quat(q_wxyz[[1, 2, 3, 0]]).as_matrix()   # xyzw for SciPy
    lat0, lon0 = SITE.latitude_rad, SITE.longitude_rad
    e0 = np.array([-math.sin(lon0), math.cos(lon0), 0.0])
    n0 = np.array([-math.sin(lat0) * math.cos(lon0), -math.sin(lat0) * math.sin(lon0), math.cos(lat0)])
    u0 = np.array([math.cos(lat0) * math.cos(lon0), math.cos(lat0) * math.sin(lon0), math.sin(lat0)])
    x, y, z = d.site_xpos[m.site("navbase").id]
    r = SITE.radius_m * u0 + x * e0 + y * n0 + z * u0
    lat, lon = math.atan2(r[2], math.hypot(r[0], r[1])), math.atan2(r[1], r[0])
    up = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    east = np.array([-math.sin(lon), math.cos(lon), 0.0])
    north = np.cross(up, east)
    nb_in_sg = np.column_stack([e0, n0, u0]) @ R_world_nb
    C_BL = nb_in_sg.T @ np.column_stack([up, east, north])             # rows NB, cols LV
    assert np.allclose(alpha_from_C_BL(C_BL), st.alpha_rad, atol=1e-9)
    # the history's last attitude is the truth's (to the µrad of the LV it uses)
    assert np.allclose(st.touchdown.history.alpha_rad[-1], st.alpha_rad, atol=1e-8)


def test_release_alpha_puts_the_thrust_axis_on_the_normal():
    n = np.array([0.12, -0.21, 1.0])
    n /= np.linalg.norm(n)
    a = release_alpha(math.radians(48.0), n)
    from estimators.conventions import C_BL_from_alpha, C_LV_ENU
    assert np.allclose(C_BL_from_alpha(a)[0], C_LV_ENU @ n, atol=1e-12)   # X_NB in LV
    assert a[0] == pytest.approx(math.radians(360.0 - 48.0))


def test_not_settling_within_the_time_limit_is_an_error():
    lander = make_lander(FLAT)
    lander.start(DescentState(heading_rad=0.3, **DROP))
    with pytest.raises(DidNotSettleError, match=r"did not settle within 0.4 s"):
        lander.touch_down(SettleCriteria(max_time_s=0.4))


def test_toppling_is_an_error_unless_allowed():
    lander = make_lander(replace(FLAT, slope_rad=math.radians(10.0)))
    lander.start(DescentState(heading_rad=0.3, **DROP))
    with pytest.raises(DidNotSettleError, match="toppled"):
        lander.touch_down(SettleCriteria(max_tilt_rad=math.radians(5.0)))
    lander.start(DescentState(heading_rad=0.3, **DROP))
    st = lander.touch_down(SettleCriteria(max_tilt_rad=math.radians(5.0), allow_tipover=True))
    assert st.touchdown.tipped == 1.0


def test_a_mujoco_warning_fails_the_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                        # MuJoCo logs warnings to MUJOCO_LOG.TXT
    lander = make_lander(FLAT)
    lander.start(DescentState(heading_rad=0.3, **DROP))
    lander.data.qvel[2] = np.nan                       # MuJoCo resets and warns BADQVEL
    with pytest.raises(MujocoWarningError, match="mjWARN_BADQVEL"):
        lander.touch_down()


def test_restoring_the_landed_state_resumes_exactly():
    lander = make_lander(MARE, seed=6)
    st = land(lander, heading_rad=2.0, **DROP)
    lander.planes.update(lander.data)
    mujoco.mj_step(lander.model, lander.data, nstep=200)
    q1 = lander.data.qpos.copy()
    lander.restore(st.state)
    assert np.array_equal(lander.data.qpos, st.state.qpos)
    assert np.array_equal(lander.data.plastic, st.state.plastic)
    lander.planes.update(lander.data)
    mujoco.mj_step(lander.model, lander.data, nstep=200)
    assert np.array_equal(lander.data.qpos, q1)


@pytest.mark.statistical
@pytest.mark.parametrize("seed", [1, 4])
def test_settled_attitude_is_converged_in_the_timestep(seed):
    """The convergence study's criterion on two of its converged cases (mare patch,
    vertical descent at 0.8 m/s, engine stopped at the contact light): the settled
    attitude at the default 0.5 ms and at 0.25 ms within 0.01°."""
    def settled(dt):
        terrain = generate_terrain(MARE, np.random.default_rng(seed))
        lander = Lander(build_scene(terrain, gravity_m_s2=SITE.gravity_m_s2,
                                    physics=PhysicsSpec(timestep_s=dt)), SITE)
        return land(lander, heading_rad=1.2, probe_height_m=0.1, vertical_speed_m_s=0.8,
                    horizontal_speed_m_s=0.0, shutdown_delay_s=0.0)
    a, b = settled(0.0005), settled(0.00025)
    assert math.degrees(rotation_angle(a.C_BL, b.C_BL)) <= 0.01


def test_a_leg_touching_a_rim_lightly_does_not_keep_the_lm_from_rest():
    """crater_rim's LM on the patch of seed 1: one pad ends touching the rim with a few tens
    of newtons (under 1 % of the pads' total) and its strut keeps sliding at ~1e-4 m/s, while
    the LM stands on the other three.  It comes to rest (it did not when every strut's
    speed counted), and a rest taken again 2 s later is the same attitude within what the
    criterion allows: its angular-speed limit over 2 s (2e-5 rad/s × 2 s = 0.0023°, a
    quarter of the truth's 0.01° tolerance)."""
    from lmatt_sim.scenario.file import load_scenario
    from lmatt_sim.surface.simulate import simulate_touchdown
    sc = load_scenario("crater_rim")
    _, landed = simulate_touchdown(sc, 1)
    td = landed.touchdown
    W = td.pad_load_at_rest_n.sum()
    light = td.pad_load_at_rest_n < 0.05 * W
    assert light.sum() == 1 and 0.0 < td.pad_load_at_rest_n[light][0] < 0.01 * W
    assert td.settle_time_s < 20.0
    # the rest holds: the criterion's limits bound what moves in the next 2 s
    from lmatt_sim.surface.simulate import STREAMS, _site, build_lander
    rng = np.random.default_rng(np.random.SeedSequence(1).spawn(len(STREAMS))[0])
    lander = build_lander(sc, generate_terrain(sc.terrain.to_spec(), rng), _site(sc))
    lander.restore(landed.state)
    lander.advance(2.0, "after rest")
    moved = rotation_angle(landed.C_B_ENU, lander.landed_state().C_B_ENU)
    assert moved <= sc.settling.to_spec().angular_speed_rad_s * 2.0
