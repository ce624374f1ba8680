<!-- drawer_v1: a 7-DoF arm with a two-finger gripper opens a cabinet drawer by its handle
     (thesis Sec. 7.4.1, Fig. 7.1 left, Tables A.1 and A.3). The robot stands at the origin
     and faces +y; the cabinet stands in front of it, so its lateral position is its x
     coordinate (the thesis' "cabinet X position", randomised in Fig. 7.4 left and offset by
     15 / 22 cm in the SimOpt ablation: override `body.pos:cabinet`).
     Arm joints: joint1 shoulder yaw (z), joint2 shoulder pitch, joint3 upper-arm roll,
     joint4 elbow, joint5 forearm roll, joint6 wrist pitch, joint7 wrist yaw. Each is driven
     by a velocity servo, force = kv_a (u - qdot / s) with kv_a = 20 N*m*s/rad: the
     commanded joint velocity (rad/s, |u| <= 1) is tracked with action scaling s = 1, and
     `actuator.gain` (gainprm[0], nominal 20) changes the scaling without changing the
     damping. Links carry gravity compensation. The gripper is one command in [-1, 1]
     (closed .. open) driving the left finger's slide joint by a position servo; the right
     finger follows through an equality constraint. Each finger ends in an inward tip, so a
     closed gripper traps the vertical handle bar and can pull the drawer.
     The cabinet stands 0.85 m in front of the robot; its handle is within reach for lateral
     positions up to about +-0.3 m. The drawer slides out along -y on the joint `drawer`
     (0 .. 0.25 m) with spring
     stiffness 5 N/m (towards closed) and damping 2 N*s/m.
     20 Hz control (timestep 0.005 s, frame_skip 10). No shadows, no multisampling. -->
<mujoco model="drawer_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint damping="0.5" armature="0.02"/>
    <geom friction="1.0 0.005 0.0001" condim="3" solref="0.01 1" contype="0" conaffinity="0"/>
    <default class="arm">
      <joint limited="true"/>
      <velocity kv="20" ctrlrange="-1 1" ctrllimited="true" forcerange="-60 60" forcelimited="true"/>
    </default>
    <default class="grip">
      <geom contype="1" conaffinity="1" rgba="0.25 0.25 0.25 1" friction="1.5 0.005 0.0001"/>
    </default>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0.5 3" dir="0 0 -1" diffuse="0.6 0.6 0.6"/>
    <camera name="side" pos="1.4 0.45 0.9" xyaxes="0 1 0 -0.35 0 0.94" fovy="50"/>
    <camera name="shoulder" pos="-0.25 -0.35 1.0" xyaxes="1 -0.1 0 0.05 0.5 0.86" fovy="55"/>
    <geom name="floor" type="plane" size="2 2 0.01" rgba="0.55 0.55 0.5 1"/>
    <body name="robot" pos="0 0 0" euler="0 0 1.5707963">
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
              <joint name="joint7" class="arm" type="hinge" axis="0 0 1" range="-1.8 1.8"/>
              <geom name="palm" class="grip" type="box" pos="0.035 0 0" size="0.015 0.055 0.02"/>
              <site name="ee" pos="0.095 0 0" size="0.008" rgba="0 1 0 1"/>
              <site name="ee_back" pos="-0.005 0 0" size="0.006" rgba="0 0.6 0 1"/>
              <body name="finger_l" pos="0.05 0 0" gravcomp="1">
                <joint name="finger_l" type="slide" axis="0 1 0" range="0 0.04" limited="true" damping="2" armature="0.01"/>
                <geom name="finger_l" class="grip" type="box" pos="0.04 0.012 0" size="0.04 0.004 0.012"/>
                <geom name="tip_l" class="grip" type="box" pos="0.077 0.006 0" size="0.003 0.006 0.012"/>
              </body>
              <body name="finger_r" pos="0.05 0 0" gravcomp="1">
                <joint name="finger_r" type="slide" axis="0 -1 0" range="0 0.04" limited="true" damping="2" armature="0.01"/>
                <geom name="finger_r" class="grip" type="box" pos="0.04 -0.012 0" size="0.04 0.004 0.012"/>
                <geom name="tip_r" class="grip" type="box" pos="0.077 -0.006 0" size="0.003 0.006 0.012"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="cabinet" pos="0 0.85 0">
      <geom name="carcass_top" type="box" pos="0 0 0.56" size="0.2 0.2 0.01" rgba="0.45 0.32 0.2 1"/>
      <geom name="carcass_bottom" type="box" pos="0 0 0.24" size="0.2 0.2 0.01" rgba="0.45 0.32 0.2 1"/>
      <geom name="carcass_left" type="box" pos="-0.2 0 0.4" size="0.01 0.2 0.16" rgba="0.45 0.32 0.2 1"/>
      <geom name="carcass_right" type="box" pos="0.2 0 0.4" size="0.01 0.2 0.16" rgba="0.45 0.32 0.2 1"/>
      <geom name="carcass_back" type="box" pos="0 0.2 0.4" size="0.2 0.01 0.16" rgba="0.45 0.32 0.2 1"/>
      <geom name="legs" type="box" pos="0 0 0.12" size="0.18 0.18 0.12" rgba="0.35 0.25 0.15 1"/>
      <body name="drawer" pos="0 0 0.4">
        <joint name="drawer" type="slide" axis="0 -1 0" range="0 0.25" limited="true" stiffness="5" springref="0" damping="2" armature="0"/>
        <geom name="drawer_front" type="box" pos="0 -0.19 0" size="0.19 0.01 0.14" mass="0.5" rgba="0.7 0.55 0.35 1" contype="1" conaffinity="1"/>
        <geom name="drawer_bottom" type="box" pos="0 0 -0.13" size="0.18 0.18 0.005" mass="0.5" rgba="0.6 0.45 0.3 1"/>
        <geom name="standoff_top" type="capsule" fromto="0 -0.2 0.05 0 -0.245 0.05" size="0.006" rgba="0.8 0.8 0.8 1" contype="1" conaffinity="1"/>
        <geom name="standoff_bottom" type="capsule" fromto="0 -0.2 -0.05 0 -0.245 -0.05" size="0.006" rgba="0.8 0.8 0.8 1" contype="1" conaffinity="1"/>
        <geom name="handle" type="capsule" fromto="0 -0.245 -0.055 0 -0.245 0.055" size="0.01" rgba="0.85 0.85 0.85 1" contype="1" conaffinity="1" friction="0.5 0.005 0.0001"/>
        <site name="handle" pos="0 -0.245 0" size="0.01" rgba="1 0 0 0.6"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="fingers" joint1="finger_r" joint2="finger_l" polycoef="0 1 0 0 0"/>
  </equality>
  <actuator>
    <velocity name="joint1" class="arm" joint="joint1"/>
    <velocity name="joint2" class="arm" joint="joint2"/>
    <velocity name="joint3" class="arm" joint="joint3"/>
    <velocity name="joint4" class="arm" joint="joint4"/>
    <velocity name="joint5" class="arm" joint="joint5"/>
    <velocity name="joint6" class="arm" joint="joint6"/>
    <velocity name="joint7" class="arm" joint="joint7"/>
    <general name="gripper" joint="finger_l" ctrlrange="-1 1" ctrllimited="true" gaintype="fixed" gainprm="4" biastype="affine" biasprm="4 -200 -5" forcerange="-20 20" forcelimited="true"/>
  </actuator>
</mujoco>
