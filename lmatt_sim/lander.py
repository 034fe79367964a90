"""Touchdown and settling of the LM on the terrain, and the settled truth.

:class:`Lander` wraps a compiled :class:`~lmatt_sim.scene.Scene`: :meth:`Lander.release`
places the LM over the site at a heading, height and velocity; :meth:`Lander.settle` steps
until the LM is at rest and returns a :class:`LandedState` (attitude, footpads, struts,
the physics state to resume from).

Release attitude.  ``heading`` is the azimuth of the LM's forward axis (+Z_NB) measured
from north toward east.  The release attitude is F(α) with α1 = −heading (mod 2π) and,
when ``align_to_terrain`` is set, (α2, α3) that put +X_NB along the normal of the plane
fitted to the terrain under the four footpads; otherwise α2 = α3 = 0 (thrust axis
vertical).  With m = R1(α1) n_LV (n the unit normal in LV):
``α3 = asin(m_2)``, ``α2 = atan2(−m_3, m_1)`` solve ``F(α)ᵀ e_1 = n``.  On level ground
the settled α1 therefore equals −heading: a heading of 33° gives α1 = 327°.

Settling.  The loop advances ``mj_step`` in chunks of ``check_interval_s`` (one call with
``nstep``, no per-step Python work) and after each chunk checks MuJoCo's warning counters
(any warning raises :class:`~lmatt_sim.errors.MujocoWarningError`), the LM's linear and
angular speed and the strut speeds.  The LM is at rest once every speed stays below its
threshold for ``hold_s``; past ``max_time_s`` (or a tilt beyond ``max_tilt_rad``, a
topple) it raises :class:`~lmatt_sim.errors.DidNotSettleError`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from estimators.attitude import LmVector
from estimators.conventions import (C_BL_from_alpha, C_LV_ENU, R1, alpha_from_C_BL,
                                    wrap_2pi)

from .errors import DidNotSettleError, MujocoWarningError
from .scene import TERRAIN_GEOM, Scene
from .site import LandingSite

__all__ = ["LEGS", "Release", "SettleCriteria", "PhysicsState", "LandedState", "Lander",
           "release_alpha", "check_warnings"]

#: Leg names: the footpad on +Z_NB (forward, with the ladder), +Y_NB, −Z_NB, −Y_NB.
LEGS = ("forward", "right", "aft", "left")


@dataclass(frozen=True)
class Release:
    """Release conditions (SI): heading of +Z_NB from north toward east (rad); height of
    the lowest footpad above the terrain (m); downward and horizontal speeds (m/s); azimuth
    of the horizontal velocity (rad); release point of the thrust axis (east, north, m)."""

    heading_rad: float = 0.0
    height_m: float = 0.05
    vertical_speed_m_s: float = 0.3
    horizontal_speed_m_s: float = 0.0
    horizontal_azimuth_rad: float = 0.0
    east_m: float = 0.0
    north_m: float = 0.0
    align_to_terrain: bool = True


@dataclass(frozen=True)
class SettleCriteria:
    """At rest: |v| < linear, |ω| < angular and every |strut speed| < strut, for hold_s."""

    linear_speed_m_s: float = 1e-4
    angular_speed_rad_s: float = 2e-5
    strut_speed_m_s: float = 1e-4
    hold_s: float = 1.0
    max_time_s: float = 30.0
    check_interval_s: float = 0.05
    max_tilt_rad: float = math.radians(45.0)
    #: Settling aid: once the LM touches down and its speed falls below
    #: ``aid_below_speed_m_s`` (the impact is over), the strut damping is raised to
    #: ``aid_strut_damping_n_s_m`` until at rest (then restored).  Damping forces vanish at
    #: rest, so the aid shortens the decay of the elastic rocking; it does not act during the
    #: impact, where the strut force is the spring and its plastic yield.  0 disables it.
    aid_below_speed_m_s: float = 0.05
    aid_strut_damping_n_s_m: float = 40000.0


@dataclass(frozen=True)
class PhysicsState:
    """Copies of the MuJoCo state: time (s), qpos, qvel, plastic (strut spring references)
    and the ``mjSTATE_INTEGRATION`` vector (everything :func:`mujoco.mj_step` depends on,
    including the solver warm start) for an exact resume with :func:`mujoco.mj_setState`."""

    time_s: float
    qpos: NDArray[np.float64]
    qvel: NDArray[np.float64]
    plastic: NDArray[np.float64]
    integration: NDArray[np.float64]


@dataclass(frozen=True)
class LandedState:
    """The LM at rest: the truth the measurements are generated from.

    Attitude: ``alpha_rad`` (3,) and ``C_BL`` (3, 3), NB relative to LV at the LM's
    position (the navbase site); ``C_B_ENU`` (3, 3) relative to the patch axes.
    Positions in the patch frame (ENU, m): ``navbase_enu_m``, ``rr_antenna_enu_m`` (3,);
    ``footpad_centre_enu_m`` (4, 3) sphere centres; ``footpad_contact_enu_m`` (4, 3) the
    deepest contact point of each pad (NaN without contact); ``footpad_penetration_m`` (4,)
    (positive into the soil).  Legs in :data:`LEGS` order.  ``strut_stroke_m`` (4,) strut
    compression; ``strut_crush_m`` (4,) its permanent (plastic) part.  ``lm_position`` the
    navbase as latitude, longitude, radius.  ``settle_time_s`` simulated time of the
    settle, ``steps`` MuJoCo steps, ``wall_time_s`` elapsed time of the loop (reported only),
    ``aid_started_s`` when (from the start of the settle) the settling aid switched on.
    """

    alpha_rad: NDArray[np.float64]
    C_BL: NDArray[np.float64]
    C_B_ENU: NDArray[np.float64]
    navbase_enu_m: NDArray[np.float64]
    rr_antenna_enu_m: NDArray[np.float64]
    lm_position: LmVector
    footpad_centre_enu_m: NDArray[np.float64]
    footpad_contact_enu_m: NDArray[np.float64]
    footpad_penetration_m: NDArray[np.float64]
    strut_stroke_m: NDArray[np.float64]
    strut_crush_m: NDArray[np.float64]
    settle_time_s: float
    steps: int
    wall_time_s: float
    state: PhysicsState
    aid_started_s: float | None = None

    @property
    def tilt_rad(self) -> float:
        """Angle of +X_NB from the local vertical, ``acos(cos α2 cos α3)``."""
        return float(np.arctan2(np.hypot(self.C_BL[1, 0], self.C_BL[2, 0]), self.C_BL[0, 0]))


def release_alpha(heading_rad: float, normal_enu: NDArray | None = None) -> NDArray:
    """Release attitude α (3,) for a heading and an optional terrain normal (ENU, unit)."""
    a1 = float(wrap_2pi(-heading_rad))
    if normal_enu is None:
        return np.array([a1, 0.0, 0.0])
    n_L = C_LV_ENU @ (np.asarray(normal_enu, dtype=float) / np.linalg.norm(normal_enu))
    m = R1(a1) @ n_L
    # F(α)ᵀ e1 = n  ⇔  R2ᵀ R3ᵀ e1 = R1 n = m = (cα2 cα3, sα3, −sα2 cα3)
    return np.array([a1, math.atan2(-m[2], m[0]), math.asin(float(np.clip(m[1], -1, 1)))])


def check_warnings(data: mujoco.MjData, what: str = "the run") -> None:
    """Raise :class:`MujocoWarningError` if any MuJoCo warning counter is non-zero."""
    bad = [(mujoco.mjtWarning(i).name, w.number, w.lastinfo)
           for i, w in enumerate(data.warning) if w.number]
    if bad:
        desc = "; ".join(f"{name} x{n} (last info {info})" for name, n, info in bad)
        raise MujocoWarningError(f"MuJoCo warning during {what} at t = {data.time:.3f} s: {desc}")


class Lander:
    """The LM in a compiled scene, on a landing site (see the module docstring)."""

    def __init__(self, scene: Scene, site: LandingSite):
        self.scene = scene
        self.site = site
        m = self.model = scene.model
        self.data = mujoco.MjData(m)
        self._warning_counts = self.data.warning.number     # a live view: cheap to poll
        self._aid_time = None
        root = m.joint("root")
        self._qadr = int(root.qposadr[0])
        self._vadr = int(root.dofadr[0])
        struts = [m.joint(f"strut_{leg}") for leg in LEGS]
        self._strut_q = np.array([int(j.qposadr[0]) for j in struts])
        self._strut_v = np.array([int(j.dofadr[0]) for j in struts])
        self._strut_plastic = np.array([int(m.jnt_plasticadr[j.id]) for j in struts])
        self._pad_geoms = np.array([m.geom(f"footpad_{leg}").id for leg in LEGS])
        self._pad_radius = np.array([float(m.geom_size[g][0]) for g in self._pad_geoms])
        self._terrain_geom = m.geom(TERRAIN_GEOM).id
        self._navbase = m.site("navbase").id
        self._antenna = m.site("rr_antenna").id
        # Orientation of the navbase site in the root body frame (R_root_site), from the
        # model itself: kinematics at the identity root pose.
        scratch = mujoco.MjData(m)
        scratch.qpos[self._qadr + 3:self._qadr + 7] = [1.0, 0.0, 0.0, 0.0]   # w, x, y, z
        mujoco.mj_kinematics(m, scratch)
        self._R_root_site = scratch.site_xmat[self._navbase].reshape(3, 3).copy()
        self._pad_offsets_root = np.array([scratch.geom_xpos[g] - scratch.xpos[m.body("descent_stage").id]
                                           for g in self._pad_geoms])

    # -- release ---------------------------------------------------------------------------
    def release(self, rel: Release) -> NDArray:
        """Reset the data and place the LM as ``rel`` says; returns the release α (3,)."""
        m, d, terrain = self.model, self.data, self.scene.terrain
        mujoco.mj_resetData(m, d)
        normal = None
        if rel.align_to_terrain:
            # plane h = a + b x + c y through the terrain under the upright footpads
            C_upright = C_BL_from_alpha(release_alpha(rel.heading_rad))
            xy = self._pad_xy(C_upright, rel.east_m, rel.north_m)
            h = terrain.height_at(xy[:, 0], xy[:, 1])
            A = np.column_stack([np.ones(4), xy])
            _, b, c = np.linalg.lstsq(A, h, rcond=None)[0]
            normal = np.array([-b, -c, 1.0]) / math.sqrt(1.0 + b * b + c * c)
        alpha = release_alpha(rel.heading_rad, normal)
        R_world_root = self._R_world_root(C_BL_from_alpha(alpha))
        quat_wxyz = np.zeros(4)
        mujoco.mju_mat2Quat(quat_wxyz, R_world_root.ravel())
        d.qpos[self._qadr + 3:self._qadr + 7] = quat_wxyz
        # height: lowest footpad ``height_m`` above the terrain (vertical gap, sampled on
        # the grid under each sphere)
        pads = self._pad_offsets_root @ R_world_root.T + [rel.east_m, rel.north_m, 0.0]
        gap = min(self._sphere_gap(p, r) for p, r in zip(pads, self._pad_radius))
        d.qpos[self._qadr:self._qadr + 3] = [rel.east_m, rel.north_m, rel.height_m - gap]
        d.qvel[self._vadr:self._vadr + 3] = [
            rel.horizontal_speed_m_s * math.sin(rel.horizontal_azimuth_rad),
            rel.horizontal_speed_m_s * math.cos(rel.horizontal_azimuth_rad),
            -rel.vertical_speed_m_s]
        mujoco.mj_forward(m, d)
        return alpha

    def _R_world_root(self, C_BL: NDArray) -> NDArray:
        # site axes in world = C_B_ENUᵀ;  R_world_root = R_world_site R_root_siteᵀ
        C_B_ENU = C_BL @ C_LV_ENU
        return C_B_ENU.T @ self._R_root_site.T

    def _pad_xy(self, C_BL: NDArray, east: float, north: float) -> NDArray:
        R = self._R_world_root(C_BL)
        return (self._pad_offsets_root @ R.T)[:, :2] + [east, north]

    def _sphere_gap(self, centre: NDArray, radius: float) -> float:
        """Smallest vertical gap (m) between a sphere's lower surface and the grid samples."""
        t = self.scene.terrain
        x, y = t.x_m, t.y_m
        j0, j1 = np.searchsorted(x, [centre[0] - radius, centre[0] + radius])
        i0, i1 = np.searchsorted(y, [centre[1] - radius, centre[1] + radius])
        if j0 >= j1 or i0 >= i1:
            raise ValueError("release point puts a footpad outside the terrain patch")
        dx = x[j0:j1] - centre[0]
        dy = y[i0:i1, None] - centre[1]
        rho2 = dx**2 + dy**2
        inside = rho2 < radius**2
        # bottom of the sphere above (x, y): z_c − √(R² − ρ²)
        bottom = centre[2] - np.sqrt(np.where(inside, radius**2 - rho2, 0.0))
        gap = np.where(inside, bottom - t.heights_m[i0:i1, j0:j1], np.inf)
        return float(gap.min())

    # -- settle ----------------------------------------------------------------------------
    def settle(self, criteria: SettleCriteria = SettleCriteria(), what: str = "settling") -> LandedState:
        """Step until at rest (see the module docstring); returns the :class:`LandedState`."""
        m, d = self.model, self.data
        nstep = max(1, int(round(criteria.check_interval_s / m.opt.timestep)))
        t_start = d.time
        sv = self._strut_v
        damping0 = m.dof_damping[sv].copy()
        aid = criteria.aid_strut_damping_n_s_m > 0.0
        self._aid_time = None
        wall0 = time.perf_counter()
        try:
            self._settle_loop(criteria, what, nstep, t_start, aid)
        finally:
            m.dof_damping[sv] = damping0
        wall = time.perf_counter() - wall0
        steps = int(round((d.time - t_start) / m.opt.timestep))
        mujoco.mj_forward(m, d)
        check_warnings(d, what)
        return self.landed_state(d.time - t_start, steps, wall,
                                 None if self._aid_time is None else self._aid_time - t_start)

    def _settle_loop(self, criteria: SettleCriteria, what: str, nstep: int, t_start: float,
                     aid: bool) -> None:
        m, d = self.model, self.data
        v, sv = self._vadr, self._strut_v
        rest_since = None
        warned = self._warning_counts
        while True:
            mujoco.mj_step(m, d, nstep=nstep)
            if warned.any():
                check_warnings(d, what)
            lin = math.sqrt(float(d.qvel[v] ** 2 + d.qvel[v + 1] ** 2 + d.qvel[v + 2] ** 2))
            ang = math.sqrt(float(d.qvel[v + 3] ** 2 + d.qvel[v + 4] ** 2 + d.qvel[v + 5] ** 2))
            strut = float(np.max(np.abs(d.qvel[sv])))
            # tilt of the thrust axis (site x) from world up: site_xmat[2, 0] = cos(tilt)
            cos_tilt = float(d.site_xmat[self._navbase][6])
            if cos_tilt < math.cos(criteria.max_tilt_rad):
                raise DidNotSettleError(
                    f"the LM toppled during {what}: thrust axis {math.degrees(math.acos(max(-1.0, cos_tilt))):.1f} deg "
                    f"from vertical at t = {d.time - t_start:.2f} s (limit "
                    f"{math.degrees(criteria.max_tilt_rad):.0f} deg)")
            if aid and d.ncon and lin < criteria.aid_below_speed_m_s:
                m.dof_damping[sv] = criteria.aid_strut_damping_n_s_m
                self._aid_time = d.time
                aid = False
            if (lin < criteria.linear_speed_m_s and ang < criteria.angular_speed_rad_s
                    and strut < criteria.strut_speed_m_s):
                if rest_since is None:
                    rest_since = d.time
                if d.time - rest_since >= criteria.hold_s - 1e-9:
                    return
            else:
                rest_since = None
            if d.time - t_start >= criteria.max_time_s:
                raise DidNotSettleError(
                    f"the LM did not settle within {criteria.max_time_s:g} s of {what}: "
                    f"speed {lin:.2e} m/s (limit {criteria.linear_speed_m_s:g}), angular "
                    f"{ang:.2e} rad/s (limit {criteria.angular_speed_rad_s:g}), strut "
                    f"{strut:.2e} m/s (limit {criteria.strut_speed_m_s:g})")

    def advance(self, duration_s: float, what: str, chunk_s: float = 0.05,
                before_chunk=None) -> None:
        """Step ``duration_s`` in chunks of ``chunk_s``, checking warnings after each chunk.

        ``before_chunk(fraction)`` is called before each chunk with the fraction of
        ``duration_s`` reached at its end (used to ramp the terrain during soil yielding).
        """
        m, d = self.model, self.data
        nstep = max(1, int(round(chunk_s / m.opt.timestep)))
        n_chunks = max(1, int(round(duration_s / (nstep * m.opt.timestep))))
        for k in range(1, n_chunks + 1):
            if before_chunk is not None:
                before_chunk(k / n_chunks)
            mujoco.mj_step(m, d, nstep=nstep)
            if self._warning_counts.any():
                check_warnings(d, what)

    # -- state -----------------------------------------------------------------------------
    def physics_state(self) -> PhysicsState:
        """Copies of the current state (MuJoCo buffers are not kept)."""
        m, d = self.model, self.data
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        full = np.zeros(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, full, spec)
        return PhysicsState(float(d.time), d.qpos.copy(), d.qvel.copy(), d.plastic.copy(), full)

    def restore(self, state: PhysicsState) -> None:
        """Resume exactly from a saved state (stepping on gives the same trajectory)."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        mujoco.mj_setState(m, d, state.integration, mujoco.mjtState.mjSTATE_INTEGRATION)
        mujoco.mj_forward(m, d)

    def landed_state(self, settle_time_s: float = 0.0, steps: int = 0,
                     wall_time_s: float = 0.0, aid_started_s: float | None = None) -> LandedState:
        """The truth at the current state (call after :func:`mujoco.mj_forward`)."""
        d = self.data
        R_world_site = d.site_xmat[self._navbase].reshape(3, 3).copy()
        C_B_ENU = R_world_site.T
        navbase = d.site_xpos[self._navbase].copy()
        C_BL = self.site.C_BL(C_B_ENU, navbase)
        contact_pos = np.full((4, 3), np.nan)
        penetration = np.zeros(4)
        n = d.ncon
        if n:
            geoms = np.asarray(d.contact.geom)[:n]
            dist = np.asarray(d.contact.dist)[:n]
            pos = np.asarray(d.contact.pos)[:n]
            for k, g in enumerate(self._pad_geoms):
                hit = ((geoms[:, 0] == g) & (geoms[:, 1] == self._terrain_geom)) | \
                      ((geoms[:, 1] == g) & (geoms[:, 0] == self._terrain_geom))
                if np.any(hit):
                    i = np.flatnonzero(hit)[np.argmin(dist[hit])]
                    contact_pos[k] = pos[i]
                    penetration[k] = -dist[i]
        return LandedState(
            alpha_rad=alpha_from_C_BL(C_BL), C_BL=C_BL, C_B_ENU=C_B_ENU,
            navbase_enu_m=navbase, rr_antenna_enu_m=d.site_xpos[self._antenna].copy(),
            lm_position=self.site.lm_vector(navbase),
            footpad_centre_enu_m=d.geom_xpos[self._pad_geoms].copy(),
            footpad_contact_enu_m=contact_pos, footpad_penetration_m=penetration,
            strut_stroke_m=d.qpos[self._strut_q].copy(),
            strut_crush_m=d.plastic[self._strut_plastic].copy(),
            settle_time_s=float(settle_time_s), steps=int(steps), wall_time_s=float(wall_time_s),
            state=self.physics_state(), aid_started_s=aid_started_s)
