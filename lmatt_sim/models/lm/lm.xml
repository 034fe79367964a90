<mujoco model="lm">
  <!--
    Apollo Lunar Module, landed configuration (descent + ascent stage, four legs).
    Dimensions, masses and their derivation: README.md in this directory.

    Body frame of every body here: x forward (+Z of the navigation base, NB),
    y left (-Y NB), z up along the thrust axis (+X NB).  The origin is on the thrust axis
    at the level of the footpad bottoms with the primary struts fully extended.
    The "navbase" and "rr_antenna" sites carry the NB axes (site x = NB X up,
    site y = NB Y right, site z = NB Z forward).
  -->
  <compiler angle="radian" autolimits="true"/>

  <!-- Lunar gravity 1.62 m/s² (GM / r² at the mean radius; lmatt_sim sets the value at the
       landing site's radius).  Contact: elliptic friction cones, impratio 100 and noslip
       iterations, so footpads do not creep down slopes (README.md, "Contact"). -->
  <option timestep="0.002" gravity="0 0 -1.62" integrator="implicitfast" cone="elliptic"
          impratio="100" noslip_iterations="50" noslip_tolerance="1e-12"/>

  <default>
    <default class="lm">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <!-- contype 2 / conaffinity 1: collide with the terrain (contype 1, conaffinity 2),
             never with another part of the LM -->
        <geom contype="2" conaffinity="1" group="3" density="0" condim="3"
              friction="0.7 0.005 0.0001"/>
        <default class="footpad">
          <geom type="sphere" size="0.47"/>
        </default>
      </default>
      <!-- Primary strut: crushable honeycomb approximated by an ideal elasto-plastic spring
           (springyield) along the strut axis; range = the 0.81 m stroke, compression only. -->
      <default class="strut">
        <joint type="slide" stiffness="2000000" springyield="0.02" damping="5000" armature="20"
               range="0 0.81"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="lm_foil" rgba="0.78 0.62 0.25 1"/>
    <material name="lm_ascent" rgba="0.62 0.62 0.60 1"/>
    <material name="lm_strut" rgba="0.85 0.78 0.45 1"/>
    <material name="lm_pad" rgba="0.82 0.74 0.40 1"/>
    <material name="lm_engine" rgba="0.25 0.25 0.27 1"/>
  </asset>

  <worldbody>
    <body name="descent_stage" childclass="lm" pos="0 0 0">
      <freejoint name="root"/>
      <!-- 2650 kg: dry stage with the fixed parts of the gear, residual propellant.
           Uniform box 4.2 x 4.2 x 1.7 m about its centre (README). -->
      <inertial pos="0 0 2.4" mass="2650" diaginertia="4534 4534 7790"/>
      <geom name="descent_stage_visual" class="visual" type="box" size="1.5 1.5 0.825"
            pos="0 0 2.405" euler="0 0 0.7853982" material="lm_foil"/>
      <geom name="descent_engine_visual" class="visual" type="cylinder" size="0.76 0.25"
            pos="0 0 1.33" material="lm_engine"/>
      <geom name="descent_stage_collision" class="collision" type="box" size="1.5 1.5 0.825"
            pos="0 0 2.405" euler="0 0 0.7853982"/>
      <geom name="descent_engine_collision" class="collision" type="capsule" size="0.5 0.1"
            pos="0 0 1.6"/>

      <body name="ascent_stage" pos="0 0 0">
        <!-- 4700 kg: dry stage, ascent propellant, crew.  Uniform box 3.0 x 3.6 x 2.6 m. -->
        <inertial pos="0.04 -0.03 4.5" mass="4700" diaginertia="7724 6173 8602"/>
        <geom name="ascent_stage_visual" class="visual" type="box" size="1.3 1.8 1.3"
              pos="0 0 4.53" material="lm_ascent"/>
        <geom name="ascent_cabin_visual" class="visual" type="cylinder" size="1.17 1.1"
              pos="0.6 0 4.6" material="lm_ascent"/>
        <geom name="ascent_stage_collision" class="collision" type="box" size="1.3 1.8 1.3"
              pos="0 0 4.53"/>
        <!-- Navigation base (IMU mount), NB axes: x up, y right, z forward. -->
        <site name="navbase" pos="-0.3 0 4.9" xyaxes="0 0 1 0 -1 0" size="0.1"
              rgba="0.1 0.9 0.1 1" group="4"/>
        <!-- Rendezvous-radar antenna (gimbal centre) on top of the ascent stage, forward. -->
        <site name="rr_antenna" pos="1.3 0 6.0" xyaxes="0 0 1 0 -1 0" size="0.3"
              rgba="0.9 0.9 0.9 1" group="2"/>
      </body>

      <!-- Legs.  Each leg frame turns the forward-leg geometry to its azimuth.  The leg body
           is the moving (inner) part of the primary strut with its footpad; its slide joint
           runs along the strut from the footpad centre to the upper outrigger. -->
      <frame name="leg_forward_frame" euler="0 0 0">
        <geom name="strut_forward_upper_visual" class="visual" type="capsule" size="0.06"
              fromto="2.2 0 2.9 3.46 0 1.685" material="lm_strut"/>
        <body name="leg_forward" pos="4.72 0 0.47">
          <inertial pos="0 0 0" mass="15" diaginertia="1.5 1.5 1.5"/>
          <joint name="strut_forward" class="strut" axis="-0.71984 0 0.69414"/>
          <geom name="strut_forward_lower_visual" class="visual" type="capsule" size="0.045"
                fromto="0 0 0 -1.44 0 1.389" material="lm_strut"/>
          <geom name="footpad_forward_visual" class="visual" type="cylinder" size="0.47 0.06"
                pos="0 0 -0.41" material="lm_pad"/>
          <geom name="footpad_forward" class="footpad"/>
          <site name="footpad_forward_bottom" pos="0 0 -0.47" size="0.03" group="4"/>
        </body>
      </frame>
      <frame name="leg_left_frame" euler="0 0 1.5707963">
        <geom name="strut_left_upper_visual" class="visual" type="capsule" size="0.06"
              fromto="2.2 0 2.9 3.46 0 1.685" material="lm_strut"/>
        <body name="leg_left" pos="4.72 0 0.47">
          <inertial pos="0 0 0" mass="15" diaginertia="1.5 1.5 1.5"/>
          <joint name="strut_left" class="strut" axis="-0.71984 0 0.69414"/>
          <geom name="strut_left_lower_visual" class="visual" type="capsule" size="0.045"
                fromto="0 0 0 -1.44 0 1.389" material="lm_strut"/>
          <geom name="footpad_left_visual" class="visual" type="cylinder" size="0.47 0.06"
                pos="0 0 -0.41" material="lm_pad"/>
          <geom name="footpad_left" class="footpad"/>
          <site name="footpad_left_bottom" pos="0 0 -0.47" size="0.03" group="4"/>
        </body>
      </frame>
      <frame name="leg_aft_frame" euler="0 0 3.1415927">
        <geom name="strut_aft_upper_visual" class="visual" type="capsule" size="0.06"
              fromto="2.2 0 2.9 3.46 0 1.685" material="lm_strut"/>
        <body name="leg_aft" pos="4.72 0 0.47">
          <inertial pos="0 0 0" mass="15" diaginertia="1.5 1.5 1.5"/>
          <joint name="strut_aft" class="strut" axis="-0.71984 0 0.69414"/>
          <geom name="strut_aft_lower_visual" class="visual" type="capsule" size="0.045"
                fromto="0 0 0 -1.44 0 1.389" material="lm_strut"/>
          <geom name="footpad_aft_visual" class="visual" type="cylinder" size="0.47 0.06"
                pos="0 0 -0.41" material="lm_pad"/>
          <geom name="footpad_aft" class="footpad"/>
          <site name="footpad_aft_bottom" pos="0 0 -0.47" size="0.03" group="4"/>
        </body>
      </frame>
      <frame name="leg_right_frame" euler="0 0 -1.5707963">
        <geom name="strut_right_upper_visual" class="visual" type="capsule" size="0.06"
              fromto="2.2 0 2.9 3.46 0 1.685" material="lm_strut"/>
        <body name="leg_right" pos="4.72 0 0.47">
          <inertial pos="0 0 0" mass="15" diaginertia="1.5 1.5 1.5"/>
          <joint name="strut_right" class="strut" axis="-0.71984 0 0.69414"/>
          <geom name="strut_right_lower_visual" class="visual" type="capsule" size="0.045"
                fromto="0 0 0 -1.44 0 1.389" material="lm_strut"/>
          <geom name="footpad_right_visual" class="visual" type="cylinder" size="0.47 0.06"
                pos="0 0 -0.41" material="lm_pad"/>
          <geom name="footpad_right" class="footpad"/>
          <site name="footpad_right_bottom" pos="0 0 -0.47" size="0.03" group="4"/>
        </body>
      </frame>
    </body>
  </worldbody>
</mujoco>
