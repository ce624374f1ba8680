<!-- arm7_door_v1: door opening from camera images (thesis Sec. 2.5, Fig. 2.3 left). Generated
     by scripts/scenes/arm7.py; edit that, not this.
     Door: body `door_frame` is a mocap body, so a task instance moves and turns the whole
     door (nominal 0.58 m in front of the robot; the task randomises x over 16 cm, y over
     8 cm and yaw over +-30 degrees). The panel (0.4 m wide) hangs on joint `hinge` at the
     frame's +y edge and swings towards the robot for negative angles (range -1.5 .. 0;
     damping 1 N*m*s/rad, a weak closing spring of 0.5 N*m/rad). The handle is a vertical bar
     on two standoffs, 0.32 m from the hinge, 0.06 m in front of the panel; the fingers have
     inward tips so a closed gripper traps the bar.
     "IMU": sensor `imu` is the x axis of site `imu` on the handle (a framexaxis sensor, what
     an orientation estimate of an IMU strapped to the handle gives); sensor `imu_open` is
     the same axis of site `imu_open` on the frame, which points where the handle's axis
     points once the door is opened by 0.9 rad (the demonstrated opened reading).
     The arm (a PR2-like 7-DoF arm standing at the origin, facing +x): joint1 shoulder yaw
     (z), joint2 shoulder pitch (y), joint3 upper-arm roll (x), joint4 elbow (y), joint5
     forearm roll (x), joint6 wrist pitch (y), joint7 wrist roll (x). Each is driven by a
     torque motor, torque = gear * u with |u| <= 1 (gears 40 40 20 30 10 8 8 N*m); links
     carry gravity compensation, as the PR2's counterweights do. The gripper is one command
     in [-1, 1] (closed .. open) driving the left finger's slide joint by a position servo
     (force 10 (u + 1) - 500 q - 5 qdot N: open at 4 cm, closed squeezing 500 N/m);
     the right finger follows through an equality constraint. Sites ee (between the
     fingertips), ee_top and ee_side (5 cm above / beside it) are the three end-effector
     points of the pose labels. Camera `shoulder` stands behind the arm and looks over its
     shoulder at the workspace (thesis Fig. 2.3); materials are plain colours. Multi-point
     convex contacts (multiccd) let the finger pads hold a bottle without it pivoting.
     20 Hz control (timestep 0.005 s, frame_skip 10). No shadows, no multisampling. -->
<mujoco model="arm7_door_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.005" integrator="implicitfast" gravity="0 0 -9.81">
    <flag multiccd="enable"/>
  </option>
  <default>
    <joint damping="0.5" armature="0.02"/>
    <geom friction="1.0 0.005 0.0001" condim="3" solref="0.01 1" contype="0" conaffinity="0"/>
    <default class="arm">
      <joint limited="true"/>
      <motor ctrlrange="-1 1" ctrllimited="true"/>
    </default>
    <default class="grip">
      <geom contype="1" conaffinity="1" condim="4" rgba="0.25 0.25 0.25 1" friction="1.5 0.05 0.001"/>
    </default>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light name="top" pos="0.3 0 3" dir="0 0 -1" diffuse="0.7 0.7 0.7"/>
    <light name="fill" pos="-1 1 1.5" dir="1 -0.5 -0.6" diffuse="0.3 0.3 0.3"/>
    <camera name="shoulder" pos="-0.4 0.05 1.1" xyaxes="0 -1 0 0.58 0 0.81" fovy="45"/>
    <camera name="side" pos="0.4 -1.5 0.9" xyaxes="1 0 0 0 0.4 0.92" fovy="55"/>
    <geom name="floor" type="plane" size="3 3 0.01" rgba="0.55 0.55 0.5 1" contype="1" conaffinity="1"/>
    <body name="robot" pos="0 0 0">
      <geom name="pedestal" type="cylinder" pos="0 0 0.2" size="0.07 0.2" rgba="0.9 0.9 0.9 1"/>
      <body name="link1" pos="0 0 0.45" gravcomp="1">
        <joint name="joint1" class="arm" type="hinge" axis="0 0 1" range="-2.0 2.0"/>
        <geom name="link1" type="sphere" size="0.055" rgba="0.85 0.85 0.85 1"/>
        <body name="link2" pos="0 0 0" gravcomp="1">
          <joint name="joint2" class="arm" type="hinge" axis="0 1 0" range="-1.7 1.7"/>
          <joint name="joint3" class="arm" type="hinge" axis="1 0 0" range="-2.0 2.0"/>
          <geom name="upper_arm" type="capsule" fromto="0 0 0 0.32 0 0" size="0.035" rgba="0.9 0.9 0.9 1"/>
          <body name="link4" pos="0.32 0 0" gravcomp="1">
            <joint name="joint4" class="arm" type="hinge" axis="0 1 0" range="-0.1 2.6"/>
            <joint name="joint5" class="arm" type="hinge" axis="1 0 0" range="-2.0 2.0"/>
            <geom name="forearm" type="capsule" fromto="0 0 0 0.28 0 0" size="0.03" rgba="0.9 0.9 0.9 1"/>
            <body name="hand" pos="0.28 0 0" gravcomp="1">
              <joint name="joint6" class="arm" type="hinge" axis="0 1 0" range="-1.8 1.8"/>
              <joint name="joint7" class="arm" type="hinge" axis="1 0 0" range="-2.5 2.5"/>
              <geom name="palm" class="grip" type="box" pos="0.035 0 0" size="0.015 0.055 0.02" rgba="0.2 0.2 0.25 1"/>
              <site name="ee" pos="0.11 0 0" size="0.008" rgba="0 1 0 0"/>
              <site name="ee_top" pos="0.11 0 0.05" size="0.006" rgba="0 1 0 0"/>
              <site name="ee_side" pos="0.11 0.05 0" size="0.006" rgba="0 1 0 0"/>
              <body name="finger_l" pos="0.05 0 0" gravcomp="1">
                <joint name="finger_l" type="slide" axis="0 1 0" range="0 0.045" limited="true" damping="2" armature="0.01"/>
                <geom name="finger_l" class="grip" type="box" pos="0.045 0.012 0" size="0.045 0.004 0.025"/>
                <geom name="tip_l" class="grip" type="box" pos="0.086 0.004 0" size="0.004 0.008 0.015"/>
              </body>
              <body name="finger_r" pos="0.05 0 0" gravcomp="1">
                <joint name="finger_r" type="slide" axis="0 -1 0" range="0 0.045" limited="true" damping="2" armature="0.01"/>
                <geom name="finger_r" class="grip" type="box" pos="0.045 -0.012 0" size="0.045 0.004 0.025"/>
                <geom name="tip_r" class="grip" type="box" pos="0.086 -0.004 0" size="0.004 0.008 0.015"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="door_frame" mocap="true" pos="0.58 0 0">
      <geom name="post_l" type="box" pos="0 0.23 0.45" size="0.02 0.02 0.45" rgba="0.4 0.3 0.2 1" contype="1" conaffinity="1"/>
      <geom name="post_r" type="box" pos="0 -0.23 0.45" size="0.02 0.02 0.45" rgba="0.4 0.3 0.2 1" contype="1" conaffinity="1"/>
      <geom name="lintel" type="box" pos="0 0 0.91" size="0.02 0.25 0.02" rgba="0.4 0.3 0.2 1"/>
      <site name="imu_open" pos="-0.25 0.02 0.6" euler="0 0 -0.9" size="0.01" rgba="0 0 1 0"/>
      <body name="door" pos="0 0.2 0">
        <joint name="hinge" type="hinge" axis="0 0 1" range="-1.5 0.0" limited="true" damping="1.0" stiffness="0.5" springref="0" armature="0"/>
        <geom name="panel" type="box" pos="0 -0.2 0.45" size="0.012 0.2 0.42" mass="3" rgba="0.72 0.52 0.3 1" contype="1" conaffinity="1"/>
        <geom name="standoff_top" type="capsule" fromto="-0.012 -0.32 0.65 -0.06 -0.32 0.65" size="0.007" rgba="0.8 0.8 0.8 1" contype="1" conaffinity="1"/>
        <geom name="standoff_bottom" type="capsule" fromto="-0.012 -0.32 0.49 -0.06 -0.32 0.49" size="0.007" rgba="0.8 0.8 0.8 1" contype="1" conaffinity="1"/>
        <geom name="handle" type="capsule" fromto="-0.06 -0.32 0.48 -0.06 -0.32 0.66" size="0.011" rgba="0.9 0.85 0.2 1" contype="1" conaffinity="1" friction="0.8 0.005 0.0001"/>
        <site name="handle" pos="-0.06 -0.32 0.57" size="0.01" rgba="1 0 0 0"/>
        <site name="handle_approach" pos="-0.16 -0.32 0.57" size="0.01" rgba="1 0 0 0"/>
        <site name="imu" pos="-0.06 -0.32 0.6" size="0.01" rgba="0 0 1 0"/>
        <site name="handle_top" pos="-0.06 -0.32 0.62" size="0.006" rgba="1 0 0 0"/>
        <site name="handle_side" pos="-0.01 -0.32 0.57" size="0.006" rgba="1 0 0 0"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="fingers" joint1="finger_r" joint2="finger_l" polycoef="0 1 0 0 0"/>
  </equality>
  <actuator>
    <motor name="joint1" class="arm" joint="joint1" gear="40"/>
    <motor name="joint2" class="arm" joint="joint2" gear="40"/>
    <motor name="joint3" class="arm" joint="joint3" gear="20"/>
    <motor name="joint4" class="arm" joint="joint4" gear="30"/>
    <motor name="joint5" class="arm" joint="joint5" gear="10"/>
    <motor name="joint6" class="arm" joint="joint6" gear="8"/>
    <motor name="joint7" class="arm" joint="joint7" gear="8"/>
    <general name="gripper" joint="finger_l" ctrlrange="-1 1" ctrllimited="true" gaintype="fixed" gainprm="10" biastype="affine" biasprm="10 -500 -5" forcerange="-30 30" forcelimited="true"/>
  </actuator>
  <sensor>
    <framexaxis name="imu" objtype="site" objname="imu"/>
    <framexaxis name="imu_open" objtype="site" objname="imu_open"/>
  </sensor>
</mujoco>
