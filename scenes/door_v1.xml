<!-- door_v1: a 6-DoF arm with a hook opens a hinged door by its handle (thesis Sec. 3.6.1,
     Fig. 3.2 right, Appendix A.1.3). The arm's base is a mocap body, so a task instance
     places the robot anywhere in a small square in front of the door (the thesis' four
     training corners and random test positions). Joints: shoulder yaw (z), shoulder pitch
     (y), elbow pitch (y), wrist roll (x), wrist pitch (y), wrist yaw (z); torque motors with
     gravity compensation on the links. The hook is an L: forward, then down, so it can be
     put over the handle bar and pulled. The door swings towards the robot for negative hinge
     angles; the task wants -1.0 rad. 20 Hz control (timestep 0.005 s, frame_skip 10).
     Rendering: no shadows, no multisampling. -->
<mujoco model="door_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint damping="1.0" armature="0.05"/>
    <geom friction="1.0 0.005 0.0001" condim="3" solref="0.01 1"/>
    <motor ctrlrange="-1 1" ctrllimited="true"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light name="top" pos="0.4 0 3" dir="0 0 -1" diffuse="0.6 0.6 0.6"/>
    <camera name="side" pos="0.4 -1.6 0.9" xyaxes="1 0 0 0 0.35 0.94" fovy="50"/>
    <camera name="shoulder" pos="-0.3 0.2 1.1" xyaxes="0.2 -1 0 0.55 0.11 0.83" fovy="55"/>
    <geom name="floor" type="plane" size="2 2 0.01" rgba="0.55 0.55 0.5 1"/>
    <body name="base" mocap="true" pos="0 0 0">
      <geom name="pedestal" type="cylinder" pos="0 0 0.2" size="0.07 0.2" rgba="0.3 0.3 0.3 1" contype="0" conaffinity="0"/>
      <body name="shoulder" pos="0 0 0.45" gravcomp="1">
        <joint name="shoulder_yaw" type="hinge" axis="0 0 1" range="-1.8 1.8" limited="true"/>
        <geom name="shoulder" type="sphere" size="0.05" rgba="0.2 0.4 0.8 1" contype="0" conaffinity="0"/>
        <body name="upper_arm" pos="0 0 0" gravcomp="1">
          <joint name="shoulder_pitch" type="hinge" axis="0 1 0" range="-1.6 1.6" limited="true"/>
          <geom name="upper_arm" type="capsule" fromto="0 0 0 0.32 0 0" size="0.03" rgba="0.2 0.45 0.8 1" contype="0" conaffinity="0"/>
          <body name="forearm" pos="0.32 0 0" gravcomp="1">
            <joint name="elbow" type="hinge" axis="0 1 0" range="-2.4 2.4" limited="true"/>
            <geom name="forearm" type="capsule" fromto="0 0 0 0.28 0 0" size="0.025" rgba="0.2 0.5 0.8 1" contype="0" conaffinity="0"/>
            <body name="wrist" pos="0.28 0 0" gravcomp="1">
              <joint name="wrist_roll" type="hinge" axis="1 0 0" range="-2.0 2.0" limited="true"/>
              <joint name="wrist_pitch" type="hinge" axis="0 1 0" range="-1.8 1.8" limited="true"/>
              <joint name="wrist_yaw" type="hinge" axis="0 0 1" range="-1.8 1.8" limited="true"/>
              <geom name="palm" type="box" pos="0.02 0 0" size="0.02 0.03 0.03" rgba="0.3 0.3 0.3 1" contype="0" conaffinity="0"/>
              <geom name="hook_reach" type="capsule" fromto="0.03 0 0 0.12 0 0" size="0.012" rgba="0.9 0.7 0.1 1"/>
              <geom name="hook_tip" type="capsule" fromto="0.12 0 0 0.12 0 -0.07" size="0.012" rgba="0.9 0.7 0.1 1"/>
              <site name="ee" pos="0.12 0 -0.07" size="0.01" rgba="0 1 0 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="frame" pos="0.65 0 0">
      <geom name="post_l" type="box" pos="0 0.3 0.45" size="0.02 0.02 0.45" rgba="0.4 0.3 0.2 1"/>
      <geom name="post_r" type="box" pos="0 -0.3 0.45" size="0.02 0.02 0.45" rgba="0.4 0.3 0.2 1"/>
      <body name="door" pos="0 0.27 0">
        <joint name="hinge" type="hinge" axis="0 0 1" range="-1.6 0.05" limited="true" damping="2.0" armature="0"/>
        <geom name="panel" type="box" pos="0 -0.26 0.45" size="0.015 0.25 0.4" mass="3" rgba="0.7 0.55 0.35 1"/>
        <geom name="handle_l" type="capsule" fromto="-0.015 -0.34 0.5 -0.09 -0.34 0.5" size="0.01" rgba="0.8 0.8 0.8 1"/>
        <geom name="handle_r" type="capsule" fromto="-0.015 -0.48 0.5 -0.09 -0.48 0.5" size="0.01" rgba="0.8 0.8 0.8 1"/>
        <geom name="handle_bar" type="capsule" fromto="-0.09 -0.34 0.5 -0.09 -0.48 0.5" size="0.012" rgba="0.8 0.8 0.8 1"/>
        <site name="handle_above" pos="-0.05 -0.41 0.62" size="0.01" rgba="1 0 0 0.6"/>
        <site name="handle_inside" pos="-0.05 -0.41 0.5" size="0.01" rgba="1 0 1 0.6"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder_yaw" joint="shoulder_yaw" gear="40"/>
    <motor name="shoulder_pitch" joint="shoulder_pitch" gear="40"/>
    <motor name="elbow" joint="elbow" gear="30"/>
    <motor name="wrist_roll" joint="wrist_roll" gear="10"/>
    <motor name="wrist_pitch" joint="wrist_pitch" gear="10"/>
    <motor name="wrist_yaw" joint="wrist_yaw" gear="10"/>
  </actuator>
</mujoco>
