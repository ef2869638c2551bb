<!-- Two-link planar reacher for reacher-easy. An arm of two capsules (0.12 m and 0.1 m, radius 1 cm)
     turns about an unlimited shoulder and a wrist limited to +-160 degrees, both with damping 0.01
     and driven by 0.05-gear motors; a 1 cm sphere "finger" sits 0.12 m past the wrist. The target
     is a world sphere (geom id 6) that the task resizes and moves every episode. Contacts are
     off, so the walls are decoration only. Timestep 0.02 s. -->
<mujoco model="two-link planar reacher">
  <include file="./common/skybox.xml"/>
  <include file="./common/visual.xml"/>
  <include file="./common/materials.xml"/>

  <option timestep="0.02">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 0 1" damping="0.01"/>
    <motor gear="0.05" ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <light name="light" pos="0 0 1"/>
    <camera name="fixed" pos="0 0 0.75" quat="1 0 0 0"/>

    <!-- Arena: a floor and four low walls. -->
    <geom name="ground" type="plane" pos="0 0 0" size="0.625 0.625 10" material="grid"/>
    <geom name="wall_x" type="plane" pos="-0.3 0 0.02" zaxis="1 0 0" size="0.02 0.3 0.02" material="decoration"/>
    <geom name="wall_y" type="plane" pos="0 -0.3 0.02" zaxis="0 1 0" size="0.3 0.02 0.02" material="decoration"/>
    <geom name="wall_neg_x" type="plane" pos="0.3 0 0.02" zaxis="-1 0 0" size="0.02 0.3 0.02" material="decoration"/>
    <geom name="wall_neg_y" type="plane" pos="0 0.3 0.02" zaxis="0 -1 0" size="0.3 0.02 0.02" material="decoration"/>

    <!-- Arm. -->
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size="0.011" material="decoration"/>
    <body name="arm" pos="0 0 0.01">
      <geom name="arm" type="capsule" fromto="0 0 0 0.12 0 0" size="0.01" material="self"/>
      <joint name="shoulder"/>
      <body name="hand" pos="0.12 0 0">
        <geom name="hand" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" material="self"/>
        <joint name="wrist" limited="true" range="-160 160"/>
        <body name="finger" pos="0.12 0 0">
          <camera name="hand" pos="0 0 0.2" mode="track"/>
          <geom name="finger" type="sphere" size="0.01" material="effector"/>
        </body>
      </body>
    </body>

    <!-- Target: size and x-y position are set per episode by the task. -->
    <geom name="target" type="sphere" pos="0 0 0.01" size="0.05" material="target"/>
  </worldbody>

  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="wrist" joint="wrist"/>
  </actuator>
</mujoco>
