<!-- gripper_pusher_v1: a 4-DoF arm with a two-finger gripper on a table (thesis Sec. 3.6.1,
     Appendix A.1.3). Joints 1-3 swing the arm in the table plane; joint 4 pitches the gripper
     out of that plane (the thesis penalises its angle so the gripper stays in the block's
     plane). The block slides and turns on the table (slide x, slide y, hinge z); the goal is a
     mocap marker. Control: four joint torques plus one gripper opening command (position
     servo on the left finger, the right one coupled by an equality). 20 Hz control
     (timestep 0.005 s, frame_skip 10 in the task). Rendering: no shadows, no multisampling. -->
<mujoco model="gripper_pusher_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint damping="0.5" armature="0.01"/>
    <geom friction="0.8 0.005 0.0001" condim="3" solref="0.01 1"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1" diffuse="0.5 0.5 0.5"/>
    <camera name="top" pos="0.45 0 1.6" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="front" pos="1.5 0 0.9" xyaxes="0 1 0 -0.5 0 0.866" fovy="45"/>
    <geom name="table" type="box" pos="0.45 0 -0.02" size="0.7 0.6 0.02" rgba="0.5 0.45 0.4 1"/>
    <body name="base" pos="0 0 0">
      <geom name="base" type="cylinder" size="0.05 0.05" rgba="0.3 0.3 0.3 1" contype="0" conaffinity="0"/>
      <body name="link1" pos="0 0 0.03">
        <joint name="j1" type="hinge" axis="0 0 1" range="-2.5 2.5" limited="true"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.3 0 0" size="0.025" rgba="0.2 0.4 0.8 1" contype="0" conaffinity="0"/>
        <body name="link2" pos="0.3 0 0">
          <joint name="j2" type="hinge" axis="0 0 1" range="-2.6 2.6" limited="true"/>
          <geom name="link2" type="capsule" fromto="0 0 0 0.25 0 0" size="0.022" rgba="0.2 0.5 0.8 1" contype="0" conaffinity="0"/>
          <body name="link3" pos="0.25 0 0">
            <joint name="j3" type="hinge" axis="0 0 1" range="-2.0 2.0" limited="true"/>
            <geom name="link3" type="capsule" fromto="0 0 0 0.08 0 0" size="0.02" rgba="0.2 0.6 0.8 1" contype="0" conaffinity="0"/>
            <body name="hand" pos="0.08 0 0" gravcomp="1">
              <joint name="j4" type="hinge" axis="0 1 0" range="-0.8 0.8" limited="true"/>
              <geom name="palm" type="box" pos="0.01 0 0" size="0.01 0.05 0.02" rgba="0.3 0.3 0.3 1"/>
              <site name="grip" pos="0.06 0 0" size="0.005" rgba="0 1 0 1"/>
              <body name="finger_l" pos="0.02 0 0" gravcomp="1">
                <joint name="finger_l" type="slide" axis="0 1 0" range="0 0.04" limited="true" damping="1"/>
                <geom name="finger_l" type="box" pos="0.035 0.008 0" size="0.035 0.006 0.018" rgba="0.1 0.1 0.1 1"/>
              </body>
              <body name="finger_r" pos="0.02 0 0" gravcomp="1">
                <joint name="finger_r" type="slide" axis="0 -1 0" range="0 0.04" limited="true" damping="1"/>
                <geom name="finger_r" type="box" pos="0.035 -0.008 0" size="0.035 0.006 0.018" rgba="0.1 0.1 0.1 1"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="block" pos="0.55 0.1 0.03">
      <joint name="block_x" type="slide" axis="1 0 0" damping="0.5" armature="0"/>
      <joint name="block_y" type="slide" axis="0 1 0" damping="0.5" armature="0"/>
      <joint name="block_yaw" type="hinge" axis="0 0 1" damping="0.01" armature="0"/>
      <geom name="block" type="box" size="0.03 0.03 0.03" mass="0.2" rgba="0.9 0.2 0.2 1"/>
    </body>
    <body name="goal" mocap="true" pos="0.6 -0.2 0.001">
      <geom name="goal" type="cylinder" size="0.05 0.001" rgba="0.1 0.9 0.1 0.6" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <equality>
    <joint name="finger_coupling" joint1="finger_r" joint2="finger_l" polycoef="0 1 0 0 0"/>
  </equality>
  <actuator>
    <motor name="j1" joint="j1" gear="10" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="j2" joint="j2" gear="10" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="j3" joint="j3" gear="5" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="j4" joint="j4" gear="5" ctrlrange="-1 1" ctrllimited="true"/>
    <position name="gripper" joint="finger_l" kp="50" ctrlrange="0 0.04" ctrllimited="true"/>
  </actuator>
  <sensor>
    <framepos name="grip_pos" objtype="site" objname="grip"/>
    <framepos name="block_pos" objtype="body" objname="block"/>
  </sensor>
</mujoco>
