<!-- Blue-to-black gradient sky with random white stars. -->
<mujoco>
  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="800" height="800" mark="random" markrgb="1 1 1"/>
  </asset>
</mujoco>
