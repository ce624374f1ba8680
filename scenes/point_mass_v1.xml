<!-- point_mass_v1: a 2-D point mass (slide joints x, y; force actuators) that must reach a
     randomised target (a mocap body, so the target is not part of qpos). 50 Hz control
     (timestep 0.01 s, frame_skip 2 in the task). Rendering settings are chosen for speed:
     no shadows (shadowsize 0: MuJoCo's default 4096² shadow map dominates software EGL),
     no multisampling (offsamples 0). -->
<mujoco model="point_mass_v1">
  <compiler angle="radian"/>
  <option timestep="0.01" integrator="implicitfast"/>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.15 0.15 0.18" rgb2="0.2 0.2 0.24" width="64" height="64"/>
    <material name="grid" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light name="top" pos="0 0 2" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="0.4 0.4 0.01" material="grid"/>
    <camera name="top" pos="0 0 1.0" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="angled" pos="0 -0.7 0.7" xyaxes="1 0 0 0 0.707 0.707" fovy="45"/>
    <body name="mass" pos="0 0 0.02">
      <joint name="x" type="slide" axis="1 0 0" range="-0.3 0.3" limited="true" damping="0.5"/>
      <joint name="y" type="slide" axis="0 1 0" range="-0.3 0.3" limited="true" damping="0.5"/>
      <geom name="mass" type="sphere" size="0.02" mass="0.1" rgba="0.2 0.4 1 1" contype="0" conaffinity="0"/>
      <site name="mass" size="0.005"/>
    </body>
    <body name="target" mocap="true" pos="0.1 0.1 0.02">
      <geom name="target" type="sphere" size="0.02" rgba="1 0.1 0.1 1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="x" joint="x" gear="1" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="y" joint="y" gear="1" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
  <sensor>
    <framepos name="mass_pos" objtype="site" objname="mass"/>
  </sensor>
</mujoco>
