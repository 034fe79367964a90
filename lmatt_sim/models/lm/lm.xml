<mujoco model="lm">
  <!--
    Apollo Lunar Module at touchdown: descent and ascent stages, four cantilever legs
    (primary strut with a two-stage crushable honeycomb, two secondary struts, a dish
    footpad on a ball joint), the descent-engine skirt and the engine.  Every value, its
    source and the approximations: README.md in this directory.

    Body frame of every body: x forward (+Z of the navigation base, NB), y left (-Y NB),
    z up along the thrust axis (+X NB); origin on the thrust axis at the level of the
    footpad bases with every strut at its deployed length.  The "navbase" and
    "rr_antenna" sites carry the NB axes (site x = NB X up, y = NB Y right, z = NB Z fwd).

    lmatt_sim.surface.scene adds what depends on the run: the regolith under each footpad
    (the sink joint's bearing law, a stack of tendons, and the footpad's bearing plane),
    the rocks, the gravity and timestep of the site and scenario, and the J-mission
    engine skirt.  This file compiles and steps on its own (the footpads then meet no soil
    and the LM falls through; scene.xml adds a terrain).
  -->
  <compiler angle="radian" autolimits="true"/>

  <!-- Lunar gravity 1.62 m/s² (lmatt_sim sets the value at the site's radius).  Elliptic
       friction cones with impratio 100 (friction nearly as stiff as the normal
       direction); timestep 0.5 ms (docs/lander.md, "Convergence"). -->
  <option timestep="0.0005" gravity="0 0 -1.62" integrator="implicitfast" cone="elliptic"
          impratio="100"/>

  <default>
    <default class="lm">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <!-- contype 0: never collides with another LM geom.  conaffinity 2 = rocks;
           bits 4..32 = the bearing plane of one footpad, 64 = the skirt's (scene.xml). -->
      <default class="collision">
        <geom contype="0" conaffinity="2" group="3" density="0" condim="3" friction="0 0 0"
              solref="0.004 1"/>
        <!-- Dish footpad, 0.94 m across: an oblate spheroid whose lower surface has the
             dish's curvature (1.16 m radius), base 0.10 m below the ball joint.  condim 4:
             torsional friction of a loaded disk. -->
        <default class="footpad">
          <geom type="ellipsoid" size="0.47 0.47 0.19" pos="0 0 0.09" condim="4"/>
        </default>
      </default>
      <!-- Primary-strut universal joint at the upper truss: in-plane swing and
           out-of-plane splay, held only by the secondary struts. -->
      <default class="swing">
        <joint type="hinge" damping="100" armature="5"/>
      </default>
      <!-- Primary strut: 0.812 m of stroke (compression positive). -->
      <default class="strut">
        <joint type="slide" range="0 0.812" damping="500" armature="5"/>
      </default>
      <!-- Regolith compaction under the footpad, along the leg's vertical (sinkage
           positive); its bearing law is added by lmatt_sim.surface.scene.  The 150 N
           frictionloss holds a lifted footpad where it is on its leg (its weight is 18 N). -->
      <default class="sink">
        <joint type="slide" axis="0 0 1" range="0 0.3" damping="20000" armature="10" frictionloss="150"/>
      </default>
      <!-- Footpad ball joint (two tilts; a round pad's spin about its axis is immaterial). -->
      <default class="padtilt">
        <joint type="hinge" range="-0.7 0.7" damping="300" armature="0.5"/>
      </default>
    </default>
    <!-- Crushable honeycomb: an elasto-plastic tendon spring (springyield) whose dead band
         ends at the current crush; the spring rises over 0.005 m to the crush load, then
         the dead band follows the crush (permanent). -->
    <default class="honeycomb">
      <tendon springyield="0.005"/>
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
      <!-- 2052 kg: dry stage, the fixed half of the secondary struts, residual propellant. -->
      <inertial pos="0.025 -0.019 2.4000" mass="2052.26" diaginertia="3400.0 3900.0 7300.0"/>
      <geom name="descent_stage_visual" class="visual" type="box" size="1.5 1.5 0.825"
            pos="0 0 2.405" euler="0 0 0.7853982" material="lm_foil"/>
      <geom name="descent_stage_collision" class="collision" type="box" size="1.5 1.5 0.825"
            pos="0 0 2.405" euler="0 0 0.7853982"/>
      <!-- centre of mass of the whole LM: the engine's thrust line, the accelerometer -->
      <site name="cg" pos="0.0339 -0.0255 3.6200" size="0.08" group="4"/>

      <body name="ascent_stage" pos="0 0 0">
        <!-- 4700 kg: dry stage, ascent propellant, crew.  Uniform box 3.0 x 3.6 x 2.6 m. -->
        <inertial pos="0.04 -0.03 4.2980" mass="4700" diaginertia="4182.0 4599.0 8781.0"/>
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

      <!-- Descent-engine skirt: the nozzle exit (H missions: 59 in across, 0.74 m above
           the footpad bases); it crushes upward on the ground. -->
      <body name="engine_skirt" pos="0 0 0">
        <inertial pos="0 0 0.9" mass="20" diaginertia="8 8 11"/>
        <joint name="skirt_crush" type="slide" axis="0 0 1" range="0 0.4" damping="200"
               armature="5"/>
        <geom name="engine_skirt" class="collision" type="cylinder" size="0.75 0.03"
              pos="0 0 0.77" conaffinity="66"/>
        <geom name="engine_skirt_visual" class="visual" type="cylinder" size="0.75 0.5"
              pos="0 0 1.24" material="lm_engine"/>
        <site name="skirt_exit" pos="0 0 0.74" size="0.05" group="4"/>
      </body>

      <!-- forward leg -->
      <frame name="leg_forward_frame" euler="0 0 0.0000000">
        <site name="secondary_forward_left_root" pos="2.996 1.1195 1.19" size="0.04" group="4"/>
        <site name="secondary_forward_right_root" pos="2.996 -1.1195 1.19" size="0.04" group="4"/>
        <geom name="secondary_forward_left_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <geom name="secondary_forward_right_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 -1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <body name="upper_strut_forward" pos="3.061 0 2.874">
          <inertial pos="0.363892 0 -0.85473" mass="48.24" diaginertia="5.4 5.4 0.3"/>
          <joint name="swing_forward" class="swing" axis="0 1 0"/>
          <joint name="splay_forward" class="swing" axis="-0.920086 0 -0.391716"/>
          <geom name="upper_strut_forward_visual" class="visual" type="capsule" size="0.07"
                fromto="0 0 0 0.727784 0 -1.70946" material="lm_strut"/>
          <site name="junction_forward" pos="0.727784 0 -1.70946" size="0.04" group="4"/>
          <body name="lower_strut_forward" pos="1.181 0 -2.774">
            <inertial pos="-0.226608 0 0.53227" mass="13.6" diaginertia="1.5 1.5 0.05"/>
            <joint name="strut_forward" class="strut" axis="-0.391716 0 0.920086"/>
            <geom name="lower_strut_forward_visual" class="visual" type="capsule" size="0.05"
                  fromto="0 0 0 -0.453216 0 1.06454" material="lm_strut"/>
            <body name="sink_forward" pos="0 0 0">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
              <joint name="sink_forward" class="sink"/>
              <body name="footpad_forward" pos="0 0 0">
                <inertial pos="0 0 -0.05" mass="10.5" diaginertia="0.6 0.6 1.1"/>
                <joint name="pad_forward_pitch" class="padtilt" axis="0 1 0"/>
                <joint name="pad_forward_roll" class="padtilt" axis="1 0 0"/>
                <geom name="footpad_forward" class="footpad" conaffinity="6"/>
                <geom name="footpad_forward_visual" class="visual" type="cylinder" size="0.47 0.05"
                      pos="0 0 -0.05" material="lm_pad"/>
                <site name="footpad_forward_bottom" pos="0 0 -0.10" size="0.03" group="4"/>
              </body>
            </body>
          </body>
        </body>
      </frame>
      <!-- left leg -->
      <frame name="leg_left_frame" euler="0 0 1.5707963">
        <site name="secondary_left_left_root" pos="2.996 1.1195 1.19" size="0.04" group="4"/>
        <site name="secondary_left_right_root" pos="2.996 -1.1195 1.19" size="0.04" group="4"/>
        <geom name="secondary_left_left_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <geom name="secondary_left_right_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 -1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <body name="upper_strut_left" pos="3.061 0 2.874">
          <inertial pos="0.363892 0 -0.85473" mass="48.24" diaginertia="5.4 5.4 0.3"/>
          <joint name="swing_left" class="swing" axis="0 1 0"/>
          <joint name="splay_left" class="swing" axis="-0.920086 0 -0.391716"/>
          <geom name="upper_strut_left_visual" class="visual" type="capsule" size="0.07"
                fromto="0 0 0 0.727784 0 -1.70946" material="lm_strut"/>
          <site name="junction_left" pos="0.727784 0 -1.70946" size="0.04" group="4"/>
          <body name="lower_strut_left" pos="1.181 0 -2.774">
            <inertial pos="-0.226608 0 0.53227" mass="13.6" diaginertia="1.5 1.5 0.05"/>
            <joint name="strut_left" class="strut" axis="-0.391716 0 0.920086"/>
            <geom name="lower_strut_left_visual" class="visual" type="capsule" size="0.05"
                  fromto="0 0 0 -0.453216 0 1.06454" material="lm_strut"/>
            <body name="sink_left" pos="0 0 0">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
              <joint name="sink_left" class="sink"/>
              <body name="footpad_left" pos="0 0 0">
                <inertial pos="0 0 -0.05" mass="10.5" diaginertia="0.6 0.6 1.1"/>
                <joint name="pad_left_pitch" class="padtilt" axis="0 1 0"/>
                <joint name="pad_left_roll" class="padtilt" axis="1 0 0"/>
                <geom name="footpad_left" class="footpad" conaffinity="34"/>
                <geom name="footpad_left_visual" class="visual" type="cylinder" size="0.47 0.05"
                      pos="0 0 -0.05" material="lm_pad"/>
                <site name="footpad_left_bottom" pos="0 0 -0.10" size="0.03" group="4"/>
                <site name="probe_left_tip" pos="0 0 -1.827" size="0.03" group="4"/>
              </body>
            </body>
          </body>
        </body>
      </frame>
      <!-- aft leg -->
      <frame name="leg_aft_frame" euler="0 0 3.1415927">
        <site name="secondary_aft_left_root" pos="2.996 1.1195 1.19" size="0.04" group="4"/>
        <site name="secondary_aft_right_root" pos="2.996 -1.1195 1.19" size="0.04" group="4"/>
        <geom name="secondary_aft_left_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <geom name="secondary_aft_right_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 -1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <body name="upper_strut_aft" pos="3.061 0 2.874">
          <inertial pos="0.363892 0 -0.85473" mass="48.24" diaginertia="5.4 5.4 0.3"/>
          <joint name="swing_aft" class="swing" axis="0 1 0"/>
          <joint name="splay_aft" class="swing" axis="-0.920086 0 -0.391716"/>
          <geom name="upper_strut_aft_visual" class="visual" type="capsule" size="0.07"
                fromto="0 0 0 0.727784 0 -1.70946" material="lm_strut"/>
          <site name="junction_aft" pos="0.727784 0 -1.70946" size="0.04" group="4"/>
          <body name="lower_strut_aft" pos="1.181 0 -2.774">
            <inertial pos="-0.226608 0 0.53227" mass="13.6" diaginertia="1.5 1.5 0.05"/>
            <joint name="strut_aft" class="strut" axis="-0.391716 0 0.920086"/>
            <geom name="lower_strut_aft_visual" class="visual" type="capsule" size="0.05"
                  fromto="0 0 0 -0.453216 0 1.06454" material="lm_strut"/>
            <body name="sink_aft" pos="0 0 0">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
              <joint name="sink_aft" class="sink"/>
              <body name="footpad_aft" pos="0 0 0">
                <inertial pos="0 0 -0.05" mass="10.5" diaginertia="0.6 0.6 1.1"/>
                <joint name="pad_aft_pitch" class="padtilt" axis="0 1 0"/>
                <joint name="pad_aft_roll" class="padtilt" axis="1 0 0"/>
                <geom name="footpad_aft" class="footpad" conaffinity="18"/>
                <geom name="footpad_aft_visual" class="visual" type="cylinder" size="0.47 0.05"
                      pos="0 0 -0.05" material="lm_pad"/>
                <site name="footpad_aft_bottom" pos="0 0 -0.10" size="0.03" group="4"/>
                <site name="probe_aft_tip" pos="0 0 -1.827" size="0.03" group="4"/>
              </body>
            </body>
          </body>
        </body>
      </frame>
      <!-- right leg -->
      <frame name="leg_right_frame" euler="0 0 -1.5707963">
        <site name="secondary_right_left_root" pos="2.996 1.1195 1.19" size="0.04" group="4"/>
        <site name="secondary_right_right_root" pos="2.996 -1.1195 1.19" size="0.04" group="4"/>
        <geom name="secondary_right_left_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <geom name="secondary_right_right_visual" class="visual" type="capsule" size="0.035"
              fromto="2.996 -1.1195 1.19 3.78878 0 1.16454" material="lm_strut"/>
        <body name="upper_strut_right" pos="3.061 0 2.874">
          <inertial pos="0.363892 0 -0.85473" mass="48.24" diaginertia="5.4 5.4 0.3"/>
          <joint name="swing_right" class="swing" axis="0 1 0"/>
          <joint name="splay_right" class="swing" axis="-0.920086 0 -0.391716"/>
          <geom name="upper_strut_right_visual" class="visual" type="capsule" size="0.07"
                fromto="0 0 0 0.727784 0 -1.70946" material="lm_strut"/>
          <site name="junction_right" pos="0.727784 0 -1.70946" size="0.04" group="4"/>
          <body name="lower_strut_right" pos="1.181 0 -2.774">
            <inertial pos="-0.226608 0 0.53227" mass="13.6" diaginertia="1.5 1.5 0.05"/>
            <joint name="strut_right" class="strut" axis="-0.391716 0 0.920086"/>
            <geom name="lower_strut_right_visual" class="visual" type="capsule" size="0.05"
                  fromto="0 0 0 -0.453216 0 1.06454" material="lm_strut"/>
            <body name="sink_right" pos="0 0 0">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
              <joint name="sink_right" class="sink"/>
              <body name="footpad_right" pos="0 0 0">
                <inertial pos="0 0 -0.05" mass="10.5" diaginertia="0.6 0.6 1.1"/>
                <joint name="pad_right_pitch" class="padtilt" axis="0 1 0"/>
                <joint name="pad_right_roll" class="padtilt" axis="1 0 0"/>
                <geom name="footpad_right" class="footpad" conaffinity="10"/>
                <geom name="footpad_right_visual" class="visual" type="cylinder" size="0.47 0.05"
                      pos="0 0 -0.05" material="lm_pad"/>
                <site name="footpad_right_bottom" pos="0 0 -0.10" size="0.03" group="4"/>
                <site name="probe_right_tip" pos="0 0 -1.827" size="0.03" group="4"/>
              </body>
            </body>
          </body>
        </body>
      </frame>
    </body>
  </worldbody>

  <tendon>
    <!-- skirt crush: assumed 4.4 kN (a thin radiation-cooled shell; README) -->
    <fixed name="skirt_crush_load" class="honeycomb" springlength="-1 0" stiffness="880000">
      <joint joint="skirt_crush" coef="1"/></fixed>
    <!-- forward: primary strut, two stages (20 017 N for 0.254 m, then 42 358 N) -->
    <fixed name="primary_forward_stage1" class="honeycomb" springlength="-1 0" stiffness="4.0034e+06">
      <joint joint="strut_forward" coef="1"/></fixed>
    <fixed name="primary_forward_stage2" class="honeycomb" springlength="-1 0.254" stiffness="4.4682e+06">
      <joint joint="strut_forward" coef="1"/></fixed>
    <!-- forward: secondary struts, tension 2 224 N for 0.102 m then 22 241 N; compression 20 017 N;
         each load is its springs' yield force plus the strut's 600 N friction -->
    <spatial name="secondary_forward_left" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_forward"/><site site="secondary_forward_left_root"/></spatial>
    <spatial name="secondary_forward_left_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_forward"/><site site="secondary_forward_left_root"/></spatial>
    <spatial name="secondary_forward_left_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_forward"/><site site="secondary_forward_left_root"/></spatial>
    <spatial name="secondary_forward_right" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_forward"/><site site="secondary_forward_right_root"/></spatial>
    <spatial name="secondary_forward_right_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_forward"/><site site="secondary_forward_right_root"/></spatial>
    <spatial name="secondary_forward_right_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_forward"/><site site="secondary_forward_right_root"/></spatial>
    <!-- left: primary strut, two stages (20 017 N for 0.254 m, then 42 358 N) -->
    <fixed name="primary_left_stage1" class="honeycomb" springlength="-1 0" stiffness="4.0034e+06">
      <joint joint="strut_left" coef="1"/></fixed>
    <fixed name="primary_left_stage2" class="honeycomb" springlength="-1 0.254" stiffness="4.4682e+06">
      <joint joint="strut_left" coef="1"/></fixed>
    <!-- left: secondary struts, tension 2 224 N for 0.102 m then 22 241 N; compression 20 017 N;
         each load is its springs' yield force plus the strut's 600 N friction -->
    <spatial name="secondary_left_left" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_left"/><site site="secondary_left_left_root"/></spatial>
    <spatial name="secondary_left_left_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_left"/><site site="secondary_left_left_root"/></spatial>
    <spatial name="secondary_left_left_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_left"/><site site="secondary_left_left_root"/></spatial>
    <spatial name="secondary_left_right" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_left"/><site site="secondary_left_right_root"/></spatial>
    <spatial name="secondary_left_right_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_left"/><site site="secondary_left_right_root"/></spatial>
    <spatial name="secondary_left_right_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_left"/><site site="secondary_left_right_root"/></spatial>
    <!-- aft: primary strut, two stages (20 017 N for 0.254 m, then 42 358 N) -->
    <fixed name="primary_aft_stage1" class="honeycomb" springlength="-1 0" stiffness="4.0034e+06">
      <joint joint="strut_aft" coef="1"/></fixed>
    <fixed name="primary_aft_stage2" class="honeycomb" springlength="-1 0.254" stiffness="4.4682e+06">
      <joint joint="strut_aft" coef="1"/></fixed>
    <!-- aft: secondary struts, tension 2 224 N for 0.102 m then 22 241 N; compression 20 017 N;
         each load is its springs' yield force plus the strut's 600 N friction -->
    <spatial name="secondary_aft_left" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_aft"/><site site="secondary_aft_left_root"/></spatial>
    <spatial name="secondary_aft_left_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_aft"/><site site="secondary_aft_left_root"/></spatial>
    <spatial name="secondary_aft_left_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_aft"/><site site="secondary_aft_left_root"/></spatial>
    <spatial name="secondary_aft_right" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_aft"/><site site="secondary_aft_right_root"/></spatial>
    <spatial name="secondary_aft_right_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_aft"/><site site="secondary_aft_right_root"/></spatial>
    <spatial name="secondary_aft_right_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_aft"/><site site="secondary_aft_right_root"/></spatial>
    <!-- right: primary strut, two stages (20 017 N for 0.254 m, then 42 358 N) -->
    <fixed name="primary_right_stage1" class="honeycomb" springlength="-1 0" stiffness="4.0034e+06">
      <joint joint="strut_right" coef="1"/></fixed>
    <fixed name="primary_right_stage2" class="honeycomb" springlength="-1 0.254" stiffness="4.4682e+06">
      <joint joint="strut_right" coef="1"/></fixed>
    <!-- right: secondary struts, tension 2 224 N for 0.102 m then 22 241 N; compression 20 017 N;
         each load is its springs' yield force plus the strut's 600 N friction -->
    <spatial name="secondary_right_left" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_right"/><site site="secondary_right_left_root"/></spatial>
    <spatial name="secondary_right_left_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_right"/><site site="secondary_right_left_root"/></spatial>
    <spatial name="secondary_right_left_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_right"/><site site="secondary_right_left_root"/></spatial>
    <spatial name="secondary_right_right" class="honeycomb" springlength="0.372019 1.372019"
             stiffness="444800" springyield="0.003651079" damping="500" frictionloss="600" solreffriction="0.004 1" range="1.067019 1.779019"><site site="junction_right"/><site site="secondary_right_right_root"/></spatial>
    <spatial name="secondary_right_right_tension2" class="honeycomb" springlength="0.372019 1.474019"
             stiffness="4.0034e+06"><site site="junction_right"/><site site="secondary_right_right_root"/></spatial>
    <spatial name="secondary_right_right_compression" class="honeycomb" springlength="1.372019 2.372019"
             stiffness="4.0034e+06" springyield="0.004850127"><site site="junction_right"/><site site="secondary_right_right_root"/></spatial>
  </tendon>

  <actuator>
    <!-- Descent engine: thrust along the body z axis through the centre of mass (the DPS
         gimbal trims it there), first-order shutdown tail-off (time constant set by the
         run); 46.7 kN maximum rated thrust. -->
    <general name="descent_engine" site="cg" gear="0 0 1 0 0 0" dyntype="filter"
             dynprm="0.17" ctrlrange="0 46700"/>
  </actuator>

  <sensor>
    <!-- proper acceleration at the centre of mass (load factor), site axes -->
    <accelerometer name="cg_accelerometer" site="cg"/>
  </sensor>
</mujoco>
