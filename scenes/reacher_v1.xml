<!-- reacher_v1: a 2-DoF planar arm (as in Gymnasium's Reacher) whose fingertip must reach a
     randomised target. The target is a mocap body (not part of qpos). 50 Hz control
     (timestep 0.01 s, frame_skip 2 in the task). Rendering: no shadows, no multisampling
     (see point_mass_v1.xml); offscreen buffer 640x480. -->
<mujoco model="reacher_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="implicitfast" gravity="0 0 -9.81"/>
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
    <camera name="side" pos="0 -0.6 0.35" xyaxes="1 0 0 0 0.5 0.866" fovy="50"/>
    <geom name="ground" type="plane" pos="0 0 -0.01" size="0.3 0.3 0.01" rgba="0.45 0.45 0.5 1"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size="0.011" rgba="0.9 0.4 0.6 1"/>
    <body name="body0" pos="0 0 0.01">
      <geom name="link0" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0 0.4 0.6 1"/>
      <joint name="joint0" type="hinge" axis="0 0 1" pos="0 0 0" limited="false"/>
      <body name="body1" pos="0.1 0 0">
        <joint name="joint1" type="hinge" axis="0 0 1" pos="0 0 0" range="-3.0 3.0"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0 0.4 0.6 1"/>
        <body name="fingertip" pos="0.11 0 0">
          <geom name="fingertip" type="sphere" size="0.01" rgba="0 0.8 0.6 1"/>
          <site name="fingertip" size="0.002"/>
        </body>
      </body>
    </body>
    <body name="target" mocap="true" pos="0.1 -0.1 0.01">
      <geom name="target" type="sphere" size="0.012" rgba="1 0.1 0.1 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="joint0" joint="joint0" gear="200" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="joint1" joint="joint1" gear="200" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
  <sensor>
    <framepos name="fingertip_pos" objtype="site" objname="fingertip"/>
  </sensor>
</mujoco>
