<!-- reacher_ref_v1: the reference implementation's reacher (cbfinn/gps mjc_models/reacher.xml,
     itself OpenAI Gym's Reacher model) rewritten for MuJoCo 3: the same arena, links, masses
     (from the geoms), joint armature/damping, gear-200 motors and RK4 integration at 0.01 s
     (frame_skip 2 in the task: 50 Hz control, 50 steps). Deviation: the target is a mocap
     body (the reference moves a fixed body by editing its position; neither has dynamics),
     and a top camera and offscreen buffer are added for rendering. -->
<mujoco model="reacher_ref_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom contype="0" conaffinity="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 2" dir="0 0 -1" diffuse="0.5 0.5 0.5"/>
    <camera name="top" pos="0 0 0.75" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <!-- Arena -->
    <geom name="sideS" type="capsule" fromto="-.3 -.3 .01 .3 -.3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <geom name="sideE" type="capsule" fromto=".3 -.3 .01 .3 .3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <geom name="sideN" type="capsule" fromto="-.3 .3 .01 .3 .3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <geom name="sideW" type="capsule" fromto="-.3 -.3 .01 -.3 .3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <!-- Arm -->
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size=".011" rgba="0.9 0.4 0.6 1"/>
    <body name="body0" pos="0 0 .01">
      <geom name="link0" type="capsule" fromto="0 0 0 0.1 0 0" size=".01" rgba="0.0 0.4 0.6 1"/>
      <joint name="joint0" type="hinge" axis="0 0 1" pos="0 0 0" limited="false"/>
      <body name="body1" pos="0.1 0 0">
        <joint name="joint1" type="hinge" axis="0 0 1" pos="0 0 0" range="-3.0 3.0"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.1 0 0" size=".01" rgba="0.0 0.4 0.6 1"/>
        <body name="fingertip" pos="0.11 0 0">
          <site name="fingertip" pos="0 0 0" size="0.01"/>
          <geom name="fingertip" type="sphere" pos="0 0 0" size=".01" rgba="0.0 0.8 0.6 1"/>
        </body>
      </body>
    </body>
    <!-- Target -->
    <body name="target" mocap="true" pos=".1 -.1 .01">
      <geom name="target" type="box" size="0.02 0.02 0.02" density="0.00001" rgba="1 1 1 1"/>
      <site name="target" pos="0 0 0" size="0.01"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="joint0" joint="joint0" gear="200.0" ctrlrange="-1.0 1.0" ctrllimited="true"/>
    <motor name="joint1" joint="joint1" gear="200.0" ctrlrange="-1.0 1.0" ctrllimited="true"/>
  </actuator>
</mujoco>
