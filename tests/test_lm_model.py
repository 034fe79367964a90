"""The MJCF model: compiles and steps without warnings, every element named, NB sites,
the documented dimensions and masses, and the files ship with a non-editable install."""

import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import mujoco
import numpy as np
import pytest

from lmatt_sim.surface import LEGS
from lmatt_sim.surface.scene import MODEL_DIR, build_scene, model_path
from lmatt_sim.surface.terrain import TerrainSpec, generate_terrain

ROOT = Path(__file__).resolve().parents[1]
SCENES = [model_path("lm.xml"), model_path("scene.xml")]
NAMED_TAGS = {"body", "joint", "freejoint", "geom", "site", "light", "material", "texture",
              "hfield", "frame", "mesh", "camera"}
OBJECTS = [mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_GEOM,
           mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_LIGHT, mujoco.mjtObj.mjOBJ_MATERIAL,
           mujoco.mjtObj.mjOBJ_TEXTURE, mujoco.mjtObj.mjOBJ_HFIELD]
SIZES = {mujoco.mjtObj.mjOBJ_BODY: "nbody", mujoco.mjtObj.mjOBJ_JOINT: "njnt",
         mujoco.mjtObj.mjOBJ_GEOM: "ngeom", mujoco.mjtObj.mjOBJ_SITE: "nsite",
         mujoco.mjtObj.mjOBJ_LIGHT: "nlight", mujoco.mjtObj.mjOBJ_MATERIAL: "nmat",
         mujoco.mjtObj.mjOBJ_TEXTURE: "ntex", mujoco.mjtObj.mjOBJ_HFIELD: "nhfield"}


def _warnings(d):
    return {mujoco.mjtWarning(i).name: w.number for i, w in enumerate(d.warning) if w.number}


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_every_scene_compiles_and_steps_without_warnings(path):
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    d.qpos[m.joint("root").qposadr[0] + 2] = 0.3
    mujoco.mj_step(m, d, nstep=4000)                       # 2 s of flight
    assert _warnings(d) == {}
    assert np.all(np.isfinite(d.qpos))


def test_generated_scene_steps_without_warnings():
    """With its bearing planes under the pads, the LM dropped on a generated patch lands."""
    from lmatt_sim.surface.regolith import BearingPlanes

    terrain = generate_terrain(TerrainSpec(size_m=14.0), np.random.default_rng(3))
    scene = build_scene(terrain)
    d = mujoco.MjData(scene.model)
    d.qpos[2] = terrain.heights_m.max() + 0.2
    planes = BearingPlanes(scene.model, scene)
    for _ in range(200):
        planes.update(d)
        mujoco.mj_step(scene.model, d, nstep=20)
    assert _warnings(d) == {}
    assert d.ncon > 0                                      # it did land on the regolith


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_every_element_is_named_in_the_xml(path):
    root = ET.parse(path).getroot()
    in_defaults = {id(el) for d in root.iter("default") for el in d.iter()}
    # a tendon's path elements (<joint joint=…>, <site site=…>) name what they refer to
    in_defaults |= {id(el) for t in root.iter("tendon") for w in t for el in w}
    unnamed = [f"<{el.tag}> at {el.attrib}" for el in root.iter()
               if el.tag in NAMED_TAGS and id(el) not in in_defaults and not el.get("name")]
    assert unnamed == []


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_every_compiled_object_has_a_unique_name(path):
    m = mujoco.MjModel.from_xml_path(str(path))
    for obj in OBJECTS:
        start = 1 if obj == mujoco.mjtObj.mjOBJ_BODY else 0   # body 0 is the world
        names = [mujoco.mj_id2name(m, obj, i) for i in range(start, getattr(m, SIZES[obj]))]
        assert all(names), f"unnamed {obj.name}"
        assert len(set(names)) == len(names), f"duplicate {obj.name} names"


def test_compiler_and_option_settings():
    root = ET.parse(model_path("lm.xml")).getroot()
    comp = root.find("compiler")
    assert comp.get("angle") == "radian" and comp.get("autolimits") == "true"
    m = mujoco.MjModel.from_xml_path(str(model_path("lm.xml")))
    assert m.opt.gravity == pytest.approx([0.0, 0.0, -1.62])
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.impratio >= 10 and m.opt.timestep == 0.0005


def test_navbase_and_antenna_sites_carry_nb_axes():
    """At a non-trivial root orientation: X_NB along the body's thrust axis, Z_NB toward
    the forward footpad, Y_NB toward the right footpad (NB = X up, Y right, Z forward)."""
    m = mujoco.MjModel.from_xml_path(str(model_path("lm.xml")))
    d = mujoco.MjData(m)
    q = np.array([0.9, 0.2, -0.3, 0.25])
    d.qpos[3:7] = q / np.linalg.norm(q)                                    # w, x, y, z
    mujoco.mj_kinematics(m, d)
    R_body = d.xmat[m.body("descent_stage").id].reshape(3, 3)
    for site in ("navbase", "rr_antenna"):
        R = d.site_xmat[m.site(site).id].reshape(3, 3)
        assert np.allclose(R[:, 0], R_body[:, 2], atol=1e-12)                 # X_NB = body up
        centre = d.xpos[m.body("descent_stage").id]
        to_fwd = d.geom_xpos[m.geom("footpad_forward").id] - centre
        to_right = d.geom_xpos[m.geom("footpad_right").id] - centre
        # the footpads lie 4.242 m out along +Z_NB and +Y_NB (and 0.19 m up: the dish's centre)
        assert to_fwd @ R[:, 2] == pytest.approx(4.242, abs=1e-6)
        assert to_right @ R[:, 1] == pytest.approx(4.242, abs=1e-6)
        assert abs(to_fwd @ R[:, 1]) < 1e-6 and abs(to_right @ R[:, 2]) < 1e-6
        assert np.linalg.det(R) == pytest.approx(1.0)


def test_dimensions_and_mass_properties_match_the_readme():
    """Ali et al. (AAS 26-167) Tables 1–3: 7063.5 kg, centre of mass 3.62 m above the
    footpad bases, roll and pitch inertias 16 492 and 17 409 kg m²; footpads 4.242 m out,
    0.94 m dishes on two tilt hinges; primary strut 0.812 m with 20 017 N then 42 358 N
    crush; secondary struts 2 224 N then 22 241 N in tension, 20 017 N in compression;
    1.73 m probes on three legs."""
    m = mujoco.MjModel.from_xml_path(str(model_path("lm.xml")))
    d = mujoco.MjData(m)
    d.qpos[3:7] = [1.0, 0.0, 0.0, 0.0]
    mujoco.mj_forward(m, d)
    root = m.body("descent_stage").id
    assert m.body_subtreemass[root] == pytest.approx(7063.5, abs=1.0)
    com = d.subtree_com[root]
    assert com[2] == pytest.approx(3.62, abs=0.005)
    I = np.zeros((3, 3))
    for b in range(root, m.nbody):
        R = d.ximat[b].reshape(3, 3)
        r = d.xipos[b] - com
        I += R @ np.diag(m.body_inertia[b]) @ R.T + m.body_mass[b] * (r @ r * np.eye(3) - np.outer(r, r))
    assert I[0, 0] == pytest.approx(16_492.0, rel=0.01) and I[1, 1] == pytest.approx(17_409.0, rel=0.01)
    assert I[2, 2] == pytest.approx(20_800.0, rel=0.05)   # the README says why not closer
    pads = {leg: d.geom_xpos[m.geom(f"footpad_{leg}").id] for leg in LEGS}
    assert np.linalg.norm(pads["forward"][:2] - pads["aft"][:2]) == pytest.approx(2 * 4.242, abs=1e-3)
    assert np.linalg.norm(pads["left"][:2] - pads["right"][:2]) == pytest.approx(2 * 4.242, abs=1e-3)
    for leg in LEGS:
        g = m.geom(f"footpad_{leg}")
        assert g.type[0] == mujoco.mjtGeom.mjGEOM_ELLIPSOID
        assert 2 * g.size[0] == pytest.approx(0.94) and 2 * g.size[1] == pytest.approx(0.94)
        j = m.joint(f"strut_{leg}")
        assert j.type[0] == mujoco.mjtJoint.mjJNT_SLIDE
        assert j.range == pytest.approx([0.0, 0.812])
        for stage, load in ((1, 20_017.0), (2, 42_358.0 - 20_017.0)):
            t = m.tendon(f"primary_{leg}_stage{stage}").id
            assert m.tendon_stiffness[t] * m.tendon_springyield[t] == pytest.approx(load)
        for side in ("left", "right"):
            t1 = m.tendon(f"secondary_{leg}_{side}").id
            t2 = m.tendon(f"secondary_{leg}_{side}_tension2").id
            tc = m.tendon(f"secondary_{leg}_{side}_compression").id
            # a crush load is the springs' yield force plus the strut's Coulomb friction
            f = m.tendon_frictionloss[t1]
            assert f == pytest.approx(600.0) and m.tendon_frictionloss[[t2, tc]].max() == 0.0
            assert m.tendon_stiffness[t1] * m.tendon_springyield[t1] + f == pytest.approx(2224.0)
            assert m.tendon_stiffness[t2] * m.tendon_springyield[t2] == pytest.approx(22241.0 - 2224.0)
            assert m.tendon_stiffness[tc] * m.tendon_springyield[tc] + f == pytest.approx(20017.0)
            L0 = m.tendon_lengthspring[t1][1]
            assert m.tendon_range[t1] == pytest.approx([L0 - 0.305, L0 + 0.407])
    for leg in ("right", "aft", "left"):
        tip = d.site_xpos[m.site(f"probe_{leg}_tip").id]
        base = d.site_xpos[m.site(f"footpad_{leg}_bottom").id]
        assert base[2] - tip[2] == pytest.approx(1.727, abs=1e-6)
    assert "probe_forward_tip" not in [m.site(i).name for i in range(m.nsite)]
    for body in ("descent_stage", "ascent_stage"):
        b = m.body(body)
        assert b.mass[0] > 1000.0 and np.all(b.inertia > 1000.0)             # explicit inertials


def test_models_and_scenarios_are_found_after_a_non_editable_install(tmp_path):
    """Build a wheel from a copy of the sources, install it by unpacking, and load the
    scene and the built-in covariance study from there in a fresh interpreter started
    outside the source tree."""
    setuptools = pytest.importorskip("setuptools")
    src = tmp_path / "src"
    src.mkdir()
    shutil.copy(ROOT / "pyproject.toml", src)
    for pkg in ("estimators", "lmatt_sim"):
        shutil.copytree(ROOT / pkg, src / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    (src / "README.md").write_text("lmatt\n")
    dist = tmp_path / "dist"
    # the build backend of pyproject.toml, in-process and offline (needs setuptools >= 68)
    build = subprocess.run(
        [sys.executable, "-c", "import sys; from setuptools import build_meta as b; "
         "print(b.build_wheel(sys.argv[1]))", str(dist)],
        cwd=src, capture_output=True, text=True)
    if build.returncode != 0 and int(setuptools.__version__.split(".")[0]) < 77:
        pytest.skip(f"setuptools {setuptools.__version__} is older than the 77 pyproject.toml "
                    f"needs (the test extra installs a newer one)")
    assert build.returncode == 0, build.stderr   # a packaging defect fails, never skips
    wheel = dist / build.stdout.strip().splitlines()[-1]
    names = zipfile.ZipFile(wheel).namelist()
    for f in ("lm.xml", "scene.xml", "README.md", "CHANGELOG.md"):
        assert f"lmatt_sim/models/lm/{f}" in names
    shipped = {n for n in names if n.startswith("lmatt_sim/scenarios/")}
    in_tree = {"lmatt_sim/" + p.relative_to(ROOT / "lmatt_sim").as_posix()
               for p in (ROOT / "lmatt_sim" / "scenarios").rglob("*.yaml")}
    assert in_tree and shipped == in_tree              # every scenario file is packaged
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    code = ("import mujoco, lmatt_sim.surface.scene as s; p = s.model_path('scene.xml'); "
            "m = mujoco.MjModel.from_xml_path(str(p)); print(p); print(m.nbody); "
            "from lmatt_sim.rendezvous.study.config import DEFAULT_STUDY, load_study; "
            "load_study(DEFAULT_STUDY); print(DEFAULT_STUDY)")
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                         capture_output=True, text=True, check=True).stdout.split()
    assert Path(out[0]).is_relative_to(site)           # loaded from the installed copy
    assert int(out[1]) == 25          # world, 3 stage bodies, 4 x 4 leg bodies, 5 bearing planes
    assert Path(out[2]).is_relative_to(site)


def test_model_dir_is_inside_the_package():
    assert MODEL_DIR.parent.name == "lmatt_sim"
    assert (ROOT / "models" / "lm" / "scene.xml").resolve() == model_path("scene.xml").resolve()
    with pytest.raises(FileNotFoundError, match="incomplete"):
        model_path("nope.xml")
