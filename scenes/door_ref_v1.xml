<!-- door_ref_v1: the reference implementation's door-opening model (cbfinn/gps
     mjc_models/pr2_arm3d_door.xml, thesis Sec. 3.6.1, Fig. 3.2 right) rewritten for MuJoCo 3:
     the PR2-like 6-DoF arm (shoulder pan, lift, upper-arm roll, elbow flex, wrist flex,
     wrist roll) with its hook-shaped finger, the hinged door with its handle, the same
     sizes, joint ranges and damping, armature 0.04, no gravity, frictional condim-1
     contacts with margin 0.002, torque motors in ±100 (gear 1), RK4 at 0.01 s (5 substeps
     per 0.05 s control step in the task). Sites: link_top / link_bottom (the finger tip's
     top and bottom), above_handle, handle. Deviations: the arm hangs from a mocap body
     "base" at the reference's shoulder position, so a task instance can shift the robot in
     the ground plane (the reference edits the shoulder body's position), skybox textures
     are dropped, and a camera and an offscreen buffer are added for rendering. -->
<mujoco model="door_ref_v1">
  <compiler inertiafromgeom="true" angle="radian"/>
  <option timestep="0.01" gravity="0 0 0" iterations="20" integrator="RK4"/>
  <default>
    <joint armature="0.04" damping="1" limited="true"/>
    <geom friction=".5 .1 .1" margin="0.002" condim="1" contype="0" conaffinity="0"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light diffuse=".8 .8 .8" specular="0.3 0.3 0.3" pos="0 0 4.0" dir="0 0 -1"/>
    <camera name="side" pos="2.2 -1.6 1.4" xyaxes="0.6 0.8 0 -0.3 0.22 0.93" fovy="45"/>
    <body name="base" mocap="true" pos="0.35 -0.35 0.5">
      <body name="r_shoulder_pan_link" pos="0 0 0">
        <geom name="e1" type="sphere" rgba="0.6 0.6 0.6 1" pos="-0.06 0.05 0.2" size="0.05"/>
        <geom name="e2" type="sphere" rgba="0.6 0.6 0.6 1" pos=" 0.06 0.05 0.2" size="0.05"/>
        <geom name="e1p" type="sphere" rgba="0.1 0.1 0.1 1" pos="-0.06 0.09 0.2" size="0.03"/>
        <geom name="e2p" type="sphere" rgba="0.1 0.1 0.1 1" pos=" 0.06 0.09 0.2" size="0.03"/>
        <geom name="sp" type="capsule" fromto="0 0 -0.4 0 0 0.2" size="0.1"/>
        <joint name="r_shoulder_pan_joint" type="hinge" pos="0 0 0" axis="0 0 1" range="-2.2854 1.714602" damping="1.0"/>
        <body name="r_shoulder_lift_link" pos="0.1 0 0" euler="0.0 -0.13 0.0">
          <geom name="sl" type="capsule" fromto="0 -0.1 0 0 0.1 0" size="0.1"/>
          <joint name="r_shoulder_lift_joint" type="hinge" pos="0 0 0" axis="0 1 0" range="-0.5236 1.3963" damping="10.0"/>
          <body name="r_upper_arm_roll_link" pos="0 0 0">
            <geom name="uar" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.02"/>
            <joint name="r_upper_arm_roll_joint" type="hinge" pos="0 0 0" axis="1 0 0" range="-3.9 0.8" damping="0.1"/>
            <body name="r_upper_arm_link" pos="0 0 0">
              <geom name="ua" type="capsule" fromto="0 0 0 0.4 0 0" size="0.06"/>
              <body name="r_elbow_flex_link" pos="0.4 0 0">
                <geom name="ef" type="capsule" fromto="0 -0.02 0 0.0 0.02 0" size="0.06"/>
                <joint name="r_elbow_flex_joint" type="hinge" pos="0 0 0" axis="0 1 0" range="-2.3213 0" damping="1.0"/>
                <body name="r_forearm_roll_link" pos="0 0 0" euler="0.0 0.0 0.8">
                  <geom name="fr" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.02" contype="1" conaffinity="1"/>
                  <body name="r_forearm_link" pos="0 0 0">
                    <geom name="fa" type="capsule" fromto="0 0 0 0.321 0 0" size="0.05" contype="1" conaffinity="1"/>
                    <body name="r_wrist_flex_link" pos="0.321 0 0">
                      <geom name="wf" type="capsule" fromto="0 -0.02 0 0 0.02 0" size="0.01" contype="1" conaffinity="1"/>
                      <joint name="r_wrist_flex_joint" type="hinge" pos="0 0 0" axis="0 1 0" range="-2.094 0" damping=".1"/>
                      <body name="r_wrist_roll_link" pos="0 0 0" euler="0.0 0.0 0.2">
                        <geom name="wr" type="capsule" fromto="-0.02 0 0 0.02 0 0" size="0.01" contype="1" conaffinity="1"/>
                        <joint name="r_wrist_roll_joint" type="hinge" pos="0 0 0" axis="1 0 0" range="-0.04 0.04" damping="10.0"/>
                        <body name="r_gripper_palm_link" pos="0 0 0">
                          <geom name="pl" type="capsule" fromto="0.05 0 -0.02 0.05 0 0.02" size="0.05" contype="1" conaffinity="1"/>
                          <body name="r_gripper_l_finger_link" pos="0.08 0.0 0">
                            <geom name="gf" type="capsule" fromto="0 0 0 0.15 0 0" size="0.015" contype="1" conaffinity="1"/>
                            <body name="r_gripper_l_finger_tip_link" pos="0.15 0.0 0.0">
                              <geom name="gft" type="capsule" fromto="0 0 0 0 0.0 -0.15" size="0.015" contype="1" conaffinity="1"/>
                              <site name="link_top" pos="0.0 0.0 0.0" size="0.01"/>
                              <site name="link_bottom" pos="0.0 0.0 -0.15" size="0.01"/>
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
        </body>
      </body>
    </body>
    <body name="door_frame" pos="0.35 0.50 0.30" euler="0.0 0.0 0.2">
      <geom name="frame_left" rgba="0.3 0.3 0.3 1" type="box" size="0.05 0.02 0.60" pos="-0.555 0.0 0.00"/>
      <geom name="frame_right" rgba="0.3 0.3 0.3 1" type="box" size="0.05 0.02 0.60" pos="0.555 0.0 0.00"/>
      <geom name="frame_top" rgba="0.3 0.3 0.3 1" type="box" size="0.61 0.02 0.05" pos="0.0 0.0 0.655"/>
    </body>
    <body name="door" pos="0.35 0.50 0.30" euler="0.0 0.0 0.2">
      <geom name="door" rgba="0.6 0.1 0.1 1" type="box" size="0.5 0.02 0.6" contype="1" conaffinity="1"/>
      <joint name="door_hinge" type="hinge" pos="-0.5 0.0 0.0" axis="0 0 1" range="-2.0 0.0" damping="5.0"/>
      <body name="door_handle" pos="0.15 -0.05 -0.25">
        <geom name="handle_left" type="box" rgba="0.6 0.6 0.6 1" pos="0.08 0 0.2" size="0.02 0.08 0.02" contype="1" conaffinity="1"/>
        <geom name="handle_right" type="box" rgba="0.6 0.6 0.6 1" pos="0.27 0 0.2" size="0.02 0.08 0.02" contype="1" conaffinity="1"/>
        <geom name="handle_center" type="box" rgba="0.6 0.6 0.6 1" pos="0.175 -0.075 0.2" size="0.12 0.02 0.02" contype="1" conaffinity="1"/>
        <site name="above_handle" pos="0.175 0 0.25" size="0.01"/>
        <site name="handle" pos="0.175 0 0.10" size="0.01"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="r_shoulder_pan_joint" joint="r_shoulder_pan_joint" ctrlrange="-100.0 100.0" ctrllimited="true"/>
    <motor name="r_shoulder_lift_joint" joint="r_shoulder_lift_joint" ctrlrange="-100.0 100.0" ctrllimited="true"/>
    <motor name="r_upper_arm_roll_joint" joint="r_upper_arm_roll_joint" ctrlrange="-100.0 100.0" ctrllimited="true"/>
    <motor name="r_elbow_flex_joint" joint="r_elbow_flex_joint" ctrlrange="-100.0 100.0" ctrllimited="true"/>
    <motor name="r_wrist_flex_joint" joint="r_wrist_flex_joint" ctrlrange="-100.0 100.0" ctrllimited="true"/>
    <motor name="r_wrist_roll_joint" joint="r_wrist_roll_joint" ctrlrange="-100.0 100.0" ctrllimited="true"/>
  </actuator>
</mujoco>
