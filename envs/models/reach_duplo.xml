<!-- reach-duplo: a Jaco-like 6-joint arm with a 3-finger hand above a 1x1 m floor, and a free
     2x4 Duplo brick to reach (dm_control manipulation `reach_duplo`).

     No Kinova meshes: every link is a capsule, cylinder or box. What is the real robot's is kept
     exactly: the kinematic chain (body positions and orientations, joint axes and ranges, from
     Kinova's Jaco 2 6-DOF model: 0.2755 m base-to-shoulder, 0.41 m upper arm, 0.2073 m forearm
     with a 0.0114 m offset, two 0.0741 m wrist segments bent 60 degrees), the link masses, the joint
     armature, friction loss and damping, the contact softness, and the velocity actuators. What is
     approximated: link shapes and hence inertias (computed by MuJoCo from the primitive that carries
     each link's mass, where dm_control's come from the meshes). docs/tasks.d/reach_duplo.md lists
     every difference from dm_control.

     Visuals follow composer's arena (headlight, gradient sky, checker floor, overhead spot light),
     not the control suite's common/visual.xml, since that is what dm_control renders this task
     with; the shadow map is 2048 like the suite's, not MuJoCo's default 4096, to keep OSMesa fast. -->
<mujoco model="reach_duplo">
  <!-- boundmass/boundinertia as in composer's arena: the last wrist link carries only a token mass
       (the hand is a welded child), which MuJoCo would otherwise reject. -->
  <compiler angle="radian" boundmass="1e-5" boundinertia="1e-11"/>

  <!-- composer's arena physics: 2 ms steps, elliptic friction cones, 5 no-slip iterations. -->
  <option timestep="0.002" cone="elliptic" noslip_iterations="5" noslip_tolerance="0"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.6 0.6 0.6" specular="0 0 0"/>
    <map znear="0.01"/>
    <quality shadowsize="2048"/>
  </visual>

  <statistic center="0 0 0"/>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="100" height="100"/>
    <texture name="groundplane" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             width="300" height="300" mark="edge" markrgb="0.8 0.8 0.8"/>
    <material name="groundplane" texture="groundplane" texrepeat="5 5" texuniform="true" reflectance="0.2"/>
    <!-- Kinova's colours: a dark arm with light joint rings and fingers; dm_control's red brick. -->
    <material name="dark_gray" rgba="0.1 0.1 0.1 1"/>
    <material name="light_gray" rgba="0.7 0.7 0.7 1"/>
    <material name="duplo" rgba="1 0 0 1"/>
  </asset>

  <default>
    <!-- Kinova's contact softness, much harder than MuJoCo's default. Robot geoms are contype 3,
         conaffinity 2: they touch the floor, each other (non-adjacent links) and the brick. -->
    <geom solimp="0.99 0.999 0.001" solref="0.01 1"/>
    <site type="sphere" size="0.01" rgba="1 0 0 0.5" group="4"/>
    <default class="arm">
      <geom material="dark_gray" condim="3" contype="3" conaffinity="2"/>
      <joint type="hinge" axis="0 0 1" damping="0.01"/>
      <default class="large_joint">
        <joint armature="4" frictionloss="2"/>
      </default>
      <default class="small_joint">
        <joint armature="2" frictionloss="1"/>
      </default>
      <!-- The light rings at each joint have no mass, as in Kinova's model. -->
      <default class="large_ring">
        <geom type="cylinder" size="0.044 0.011" material="light_gray" mass="0"/>
      </default>
      <default class="small_ring">
        <geom type="cylinder" size="0.035 0.009" material="light_gray" mass="0"/>
      </default>
      <!-- Joint torque sensors read at the body origin; group 4 keeps them out of the pixels. -->
      <default class="torque_site">
        <site size="0.001"/>
      </default>
      <!-- Joint motor housings and link shells that do not carry the link's mass. -->
      <default class="shell">
        <geom mass="0"/>
      </default>
    </default>
    <default class="hand">
      <geom material="dark_gray" condim="3" contype="3" conaffinity="2"/>
      <default class="finger">
        <geom type="capsule" material="light_gray" condim="4"/>
        <joint type="hinge" axis="0 0 1" limited="true" range="0.15 1.35" frictionloss="0.1"
               armature="0.1" damping="0.75"/>
      </default>
    </default>
    <!-- The brick: Duplo's friction and Kinova-like hard contacts. Its solid shell touches the floor
         and the robot; the studs touch only the floor, as in dm_control's brick. -->
    <default class="duplo">
      <geom material="duplo" friction="0.35" solimp="0.99 0.999 0.001" solref="0.01 1"/>
      <default class="duplo_stud">
        <geom type="cylinder" size="0.0047 0.0023" contype="1" conaffinity="0" mass="0"/>
      </default>
    </default>
    <!-- dm_control's velocity actuators: force = kv * (ctrl - qvel), clamped to the forcerange. -->
    <default class="large_actuator">
      <velocity kv="500" ctrllimited="true" ctrlrange="-0.6283185307179586 0.6283185307179586"
                forcelimited="true" forcerange="-30.5 30.5"/>
    </default>
    <default class="small_actuator">
      <velocity kv="500" ctrllimited="true" ctrlrange="-0.8377580409572781 0.8377580409572781"
                forcelimited="true" forcerange="-6.8 6.8"/>
    </default>
    <default class="finger_actuator">
      <velocity kv="10" ctrllimited="true" ctrlrange="-5 5" forcelimited="true" forcerange="-1 1"/>
    </default>
  </default>

  <worldbody>
    <!-- composer's arenas.Standard: a 1x1 m floor and one shadow-casting light overhead. -->
    <geom name="ground" type="plane" size="1 1 0.1" material="groundplane" friction="0.4"
          solimp="0.95 0.99 0.001" solref="0.002 1"/>
    <light name="light" pos="0 0 1.5" dir="0 0 -1" diffuse="0.7 0.7 0.7" specular="0.3 0.3 0.3"
           directional="false" castshadow="true"/>
    <camera name="front_close" pos="0 -0.6 0.75" xyaxes="1 0 0 0 0.7 0.75"/>

    <!-- The arm stands at dm_control's ARM_OFFSET, 0.4 m behind the brick's placement area. -->
    <body name="b_base" pos="0 0.4 0" childclass="arm">
      <geom name="base" type="cylinder" fromto="0 0 0 0 0 0.145" size="0.042" mass="0.718306"/>
      <geom name="base_foot" class="shell" type="cylinder" fromto="0 0 0 0 0 0.012" size="0.05"/>
      <body name="b_1" pos="0 0 0.15675" quat="0 0 1 0">
        <joint name="joint_1" class="large_joint"/>
        <site name="joint_1_site" class="torque_site"/>
        <geom name="link_1" type="cylinder" fromto="0 0 0 0 0 -0.085" size="0.04" mass="0.643205"/>
        <geom name="ring_1" class="large_ring"/>
        <body name="b_2" pos="0 0.0016 -0.11875" quat="0 0 -0.707107 0.707107">
          <joint name="joint_2" class="large_joint" limited="true" range="0.820305 5.462881"/>
          <site name="joint_2_site" class="torque_site"/>
          <geom name="link_2" type="capsule" fromto="0 0 0 0 -0.41 0" size="0.035" mass="1.16915"/>
          <geom name="housing_2" class="shell" type="cylinder" fromto="0 0 -0.045 0 0 0.045" size="0.04"/>
          <geom name="ring_2" class="large_ring"/>
          <body name="b_3" pos="0 -0.41 0" quat="0 0 1 0">
            <joint name="joint_3" class="large_joint" limited="true" range="0.331613 5.951573"/>
            <site name="joint_3_site" class="torque_site"/>
            <geom name="link_3" type="capsule" fromto="0 0.04 -0.0114 0 0.2073 -0.0114" size="0.03"
                  mass="0.673443"/>
            <geom name="housing_3" class="shell" type="cylinder" fromto="0 0 -0.045 0 0 0.04" size="0.04"/>
            <geom name="ring_3" class="large_ring"/>
            <body name="b_4" pos="0 0.2073 -0.0114" quat="0 0 -0.707107 0.707107">
              <joint name="joint_4" class="small_joint"/>
              <site name="joint_4_site" class="torque_site"/>
              <geom name="link_4" type="capsule" fromto="0 0 0 0 -0.03703 -0.06414" size="0.03"
                    mass="0.221432"/>
              <geom name="ring_4" class="small_ring"/>
              <body name="b_5" pos="0 -0.03703 -0.06414" quat="0 0 0.5 0.866025">
                <joint name="joint_5" class="small_joint"/>
                <site name="joint_5_site" class="torque_site"/>
                <geom name="link_5" type="capsule" fromto="0 0 0 0 -0.03703 -0.06414" size="0.03"
                      mass="0.221432"/>
                <geom name="ring_5" class="small_ring"/>
                <body name="b_6" pos="0 -0.03703 -0.06414" quat="0 0 0.5 0.866025">
                  <joint name="joint_6" class="small_joint"/>
                  <site name="joint_6_site" class="torque_site"/>
                  <!-- A token mass: the hand below is welded to this link and carries the rest. -->
                  <geom name="ring_6" class="small_ring" mass="1e-9"/>

                  <!-- The hand's frame coincides with the last link's (dm_control's wrist site and
                       hand body turn by the same half turn twice); it points along -z. -->
                  <body name="hand" childclass="hand">
                    <geom name="link_6_main" type="cylinder" fromto="0 0 -0.005 0 0 -0.085" size="0.04"
                          mass="0.54719"/>
                    <geom name="palm" type="cylinder" fromto="0 0 -0.085 0 0 -0.112" size="0.047" mass="0"/>
                    <geom name="link_6_insert" type="cylinder" fromto="0 0 0 0 0 -0.01" size="0.041"
                          material="light_gray" mass="0"/>
                    <!-- The tool centre point: between the fingertips, z down when the hand is. -->
                    <site name="gripsite" pos="0 -0.0001 -0.159" quat="0 0.70710678118 0.70710678118 0"/>
                    <site name="pinchsite" pos="0.015 0.0024 -0.193" quat="0 0.70710678118 0.70710678118 0"/>
                    <body name="b_finger_1" pos="0.00279 0.03126 -0.11467"
                          quat="0.24396 -0.63159 -0.38818 0.62521" childclass="finger">
                      <joint name="finger_1"/>
                      <geom name="finger_knuckle_1" fromto="0 0 0 0.044 -0.003 0" size="0.011" mass="0.0255204"/>
                      <body name="b_finger_tip_1" pos="0.044 -0.003 0">
                        <geom name="finger_tip_1" fromto="0 0 0 0.035 0.012 0" size="0.009" mass="0.0132655"/>
                      </body>
                    </body>
                    <body name="b_finger_2" pos="-0.02226 -0.02707 -0.11482"
                          quat="0.601679 -0.254671 0.659653 -0.37146" childclass="finger">
                      <joint name="finger_2"/>
                      <geom name="finger_knuckle_2" fromto="0 0 0 0.044 -0.003 0" size="0.011" mass="0.0255204"/>
                      <body name="b_finger_tip_2" pos="0.044 -0.003 0">
                        <geom name="finger_tip_2" fromto="0 0 0 0.035 0.012 0" size="0.009" mass="0.0132655"/>
                      </body>
                    </body>
                    <body name="b_finger_3" pos="0.02226 -0.02707 -0.11482"
                          quat="0.659653 -0.37146 0.601679 -0.254671" childclass="finger">
                      <joint name="finger_3"/>
                      <geom name="finger_knuckle_3" fromto="0 0 0 0.044 -0.003 0" size="0.011" mass="0.0255204"/>
                      <body name="b_finger_tip_3" pos="0.044 -0.003 0">
                        <geom name="finger_tip_3" fromto="0 0 0 0.035 0.012 0" size="0.009" mass="0.0132655"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- A 2x4 Duplo brick (31.8 x 63.6 x 19.2 mm body, 4.6 mm studs), origin at the centre of its
         underside, which is the point the reward measures to. Mass, centre of mass and inertia are
         those MuJoCo computes for dm_control's brick (walls, tubes, flanges and studs at their
         densities); the shape here is the solid outer box plus the studs. -->
    <body name="duplo" childclass="duplo">
      <freejoint name="duplo"/>
      <inertial pos="0 0 0.0128352" mass="0.01228742" diaginertia="5.29321e-06 1.88118e-06 6.18804e-06"/>
      <geom name="duplo_shell" type="box" pos="0 0 0.0096" size="0.0159 0.0318 0.0096"
            contype="3" conaffinity="2"/>
      <geom name="stud_00" class="duplo_stud" pos="-0.008 -0.024 0.0215"/>
      <geom name="stud_01" class="duplo_stud" pos="-0.008 -0.008 0.0215"/>
      <geom name="stud_02" class="duplo_stud" pos="-0.008 0.008 0.0215"/>
      <geom name="stud_03" class="duplo_stud" pos="-0.008 0.024 0.0215"/>
      <geom name="stud_10" class="duplo_stud" pos="0.008 -0.024 0.0215"/>
      <geom name="stud_11" class="duplo_stud" pos="0.008 -0.008 0.0215"/>
      <geom name="stud_12" class="duplo_stud" pos="0.008 0.008 0.0215"/>
      <geom name="stud_13" class="duplo_stud" pos="0.008 0.024 0.0215"/>
      <!-- The centre of the brick's bounding box: its pose observations are read here. -->
      <site name="duplo_center" type="box" size="0.016 0.0319 0.012" pos="0 0 0.0119" group="3"/>
    </body>
  </worldbody>

  <!-- The base is welded to the world, where MuJoCo's parent-child filter does not apply: keep the
       first link's ring from touching it, as Kinova's model does. -->
  <contact>
    <exclude body1="b_base" body2="b_1"/>
  </contact>

  <actuator>
    <velocity name="joint_1" joint="joint_1" class="large_actuator"/>
    <velocity name="joint_2" joint="joint_2" class="large_actuator"/>
    <velocity name="joint_3" joint="joint_3" class="large_actuator"/>
    <velocity name="joint_4" joint="joint_4" class="small_actuator"/>
    <velocity name="joint_5" joint="joint_5" class="small_actuator"/>
    <velocity name="joint_6" joint="joint_6" class="small_actuator"/>
    <velocity name="finger_1" joint="finger_1" class="finger_actuator"/>
    <velocity name="finger_2" joint="finger_2" class="finger_actuator"/>
    <velocity name="finger_3" joint="finger_3" class="finger_actuator"/>
  </actuator>

  <sensor>
    <!-- 3-axis torques at each arm joint; the task projects them onto the joint axis. -->
    <torque name="joint_1_torque" site="joint_1_site"/>
    <torque name="joint_2_torque" site="joint_2_site"/>
    <torque name="joint_3_torque" site="joint_3_site"/>
    <torque name="joint_4_torque" site="joint_4_site"/>
    <torque name="joint_5_torque" site="joint_5_site"/>
    <torque name="joint_6_torque" site="joint_6_site"/>
    <!-- The brick's pose and velocity (dm_control's prop observables), at its bounding-box centre. -->
    <framepos name="duplo_position" objtype="site" objname="duplo_center"/>
    <framequat name="duplo_orientation" objtype="site" objname="duplo_center"/>
    <framelinvel name="duplo_linear_velocity" objtype="site" objname="duplo_center"/>
    <frameangvel name="duplo_angular_velocity" objtype="site" objname="duplo_center"/>
  </sensor>
</mujoco>
