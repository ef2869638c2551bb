<!-- Planar finger for finger-spin. A two-link finger (proximal capsule 0.17 m, distal 0.16 m with an
     effector fingertip) on hinges limited to +-110 degrees (damping 2.5; the proximal zero is at
     -90 degrees) and driven by 30- and 15-gear motors, flicks a free-spinning body of two capsules
     (hinge with frictionloss 0.1 and damping 0.5; the task lowers the damping to 0.03). Gravity
     is off; elliptic cones, 200 solver iterations, timestep 0.01 s.

     Site ids matter (the task hides sites by id): target = 0 (the only world site), touchtop = 1,
     touchbottom = 2, tip = 3. Every observation is a sensor, in dm_control's sensor order. -->
<mujoco model="finger">
  <include file="./common/visual.xml"/>
  <include file="./common/skybox.xml"/>
  <include file="./common/materials.xml"/>

  <option timestep="0.01" cone="elliptic" iterations="200">
    <flag gravity="disable"/>
  </option>

  <default>
    <geom solimp="0 0.9 0.01" solref="0.02 1"/>
    <joint type="hinge" axis="0 -1 0"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
    <default class="finger">
      <joint damping="2.5" limited="true"/>
      <site type="ellipsoid" size="0.025 0.03 0.025" material="site" group="3"/>
    </default>
  </default>

  <worldbody>
    <light name="light" directional="true" pos="0 0 2" diffuse="0.6 0.6 0.6" specular="0.3 0.3 0.3"/>
    <geom name="ground" type="plane" pos="0 0 0" size="0.6 0.2 10" material="grid"/>
    <camera name="cam0" pos="0 -1 0.8" xyaxes="1 0 0 0 1 2"/>
    <camera name="cam1" pos="0 -1 0.4" xyaxes="1 0 0 0 0 1"/>

    <body name="proximal" pos="-0.2 0 0.4" childclass="finger">
      <geom name="proximal_decoration" type="cylinder" fromto="0 -0.033 0 0 0.033 0" size="0.034" material="decoration"/>
      <joint name="proximal" range="-110 110" ref="-90"/>
      <geom name="proximal" type="capsule" fromto="0 0 0 0 0 -0.17" size="0.03" material="self"/>
      <body name="distal" pos="0 0 -0.18" childclass="finger">
        <joint name="distal" range="-110 110"/>
        <!-- The distal link does not collide; its fingertip does. -->
        <geom name="distal" type="capsule" fromto="0 0 0 0 0 -0.16" size="0.028" material="self"
              contype="0" conaffinity="0"/>
        <geom name="fingertip" type="capsule" fromto="0 0 -0.13 0 0 -0.161" size="0.03" material="effector"/>
        <site name="touchtop" pos="0.01 0 -0.17"/>
        <site name="touchbottom" pos="-0.01 0 -0.17"/>
      </body>
    </body>

    <body name="spinner" pos="0.2 0 0.4">
      <joint name="hinge" frictionloss="0.1" damping="0.5"/>
      <geom name="cap1" type="capsule" pos="0.02 0 0" size="0.04 0.09" material="self"/>
      <geom name="cap2" type="capsule" pos="-0.02 0 0" size="0.04 0.09" material="self"/>
      <site name="tip" type="sphere" pos="0 0 0.13" size="0.02" material="target"/>
      <geom name="spinner_decoration" type="cylinder" fromto="0 -0.045 0 0 0.045 0" size="0.02" material="decoration"/>
    </body>

    <!-- Used by the turn tasks; spin hides it. -->
    <site name="target" type="sphere" pos="0 0 0.4" size="0.03" material="target"/>
  </worldbody>

  <actuator>
    <motor name="proximal" joint="proximal" gear="30"/>
    <motor name="distal" joint="distal" gear="15"/>
  </actuator>

  <sensor>
    <jointpos name="proximal" joint="proximal"/>
    <jointpos name="distal" joint="distal"/>
    <jointvel name="proximal_velocity" joint="proximal"/>
    <jointvel name="distal_velocity" joint="distal"/>
    <jointvel name="hinge_velocity" joint="hinge"/>
    <framepos name="tip" objtype="site" objname="tip"/>
    <framepos name="target" objtype="site" objname="target"/>
    <framepos name="spinner" objtype="xbody" objname="spinner"/>
    <touch name="touchtop" site="touchtop"/>
    <touch name="touchbottom" site="touchbottom"/>
    <framepos name="touchtop_pos" objtype="site" objname="touchtop"/>
    <framepos name="touchbottom_pos" objtype="site" objname="touchbottom"/>
  </sensor>
</mujoco>
