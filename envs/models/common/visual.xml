<!-- Visual settings shared by the suite's tasks: dm_control's headlight, near plane and 2048^2
     shadow map. MuJoCo's default 4x offscreen multisampling is kept. -->
<mujoco>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.8 0.8 0.8" specular="0.1 0.1 0.1"/>
    <map znear="0.01"/>
    <quality shadowsize="2048"/>
  </visual>
</mujoco>
