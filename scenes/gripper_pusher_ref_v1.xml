<!-- gripper_pusher_ref_v1: the chapter-3 gripper pusher as the author's reference experiment
     (cbfinn/gps, mjc_models/3link_gripper_pusher.xml, experiments/mjc_gripper_pusher_pilqr)
     defines it, rewritten for MuJoCo 3 from its facts and numbers: a planar three-link arm
     (0.4 m capsule links, hinges about y, so it moves in the x-z plane) with a two-prong
     gripper that rolls about the last link (distal_j_3); gravity off; RK4 at 0.01 s with 5
     substeps per 0.05 s control step; joint armature 0.04 and damping 0.5; frictionless
     single-condim contacts; torque motors in [-2, 2]. The block (0.1 m cube, density 1e-5,
     so its inertia is the 0.04 armature of its two slide joints, damping 0.07) slides in x
     and z; the goal is a mocap marker that does not collide; an invisible mocap marker
     keeps where the block started (the success rule is relative to that distance). Sites as the reference's
     end-effector points: tip_l, tip_r (the prongs), obj (block), goal (the task differences
     them over each control step for their velocities, as the reference does). The task places block and goal per condition (block through its
     slide joints, goal through the mocap body). Rendering: no shadows, no multisampling. -->
<mujoco model="gripper_pusher_ref_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" gravity="0 0 0" iterations="20" integrator="RK4"/>
  <default>
    <joint armature="0.04" damping="0.5"/>
    <geom friction="0.8 0.1 0.1" density="300" margin="0.002" condim="1" contype="1" conaffinity="1"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light name="side" pos="0.5 3 0.5" dir="0 -1 0" diffuse="0.6 0.6 0.6"/>
    <camera name="side" pos="0.4 4.5 0.0" xyaxes="1 0 0 0 0 1" fovy="45"/>
    <body name="palm" pos="0 0 0">
      <geom name="palm" type="capsule" fromto="0 -0.1 0 0 0.1 0" size="0.12" rgba="0.3 0.3 0.3 1"/>
      <body name="proximal_1" pos="0 0 0">
        <joint name="proximal_j_1" type="hinge" pos="0 0 0" axis="0 1 0" limited="false"/>
        <geom name="proximal_1" type="capsule" fromto="0 0 0 0.4 0 0" size="0.06" rgba="0.2 0.4 0.8 1"/>
        <body name="distal_1" pos="0.4 0 0">
          <joint name="distal_j_1" type="hinge" pos="0 0 0" axis="0 1 0" limited="true" range="-2.3213 2.3"/>
          <geom name="distal_1" type="capsule" fromto="0 0 0 0.4 0 0" size="0.06" rgba="0.2 0.4 0.8 1"/>
          <body name="distal_2" pos="0.4 0 0">
            <joint name="distal_j_2" type="hinge" pos="0 0 0" axis="0 1 0" limited="true" range="-2.3213 2.3"/>
            <geom name="distal_2" type="capsule" fromto="0 0 0 0.4 0 0" size="0.06" rgba="0.2 0.4 0.8 1"/>
            <body name="gripper" pos="0.4 0 0">
              <joint name="distal_j_3" type="hinge" pos="0 0 0" axis="1 0 0" limited="true" range="-3.3213 3.3"/>
              <site name="tip_l" pos="0.1 0 -0.2" size="0.01"/>
              <site name="tip_r" pos="0.1 0 0.2" size="0.01"/>
              <geom name="gripper_bar" type="capsule" fromto="0 0 -0.2 0 0 0.2" size="0.04" rgba="0.8 0.6 0.2 1"/>
              <geom name="prong_l" type="capsule" fromto="0 0 -0.2 0.2 0 -0.2" size="0.04" rgba="0.8 0.6 0.2 1"/>
              <geom name="prong_r" type="capsule" fromto="0 0 0.2 0.2 0 0.2" size="0.04" rgba="0.8 0.6 0.2 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="object" pos="0 0 0">
      <joint name="obj_slidez" type="slide" pos="0.025 0.025 0.025" axis="0 0 1" limited="true" range="-10.3213 10.3" damping="0.07"/>
      <joint name="obj_slidex" type="slide" pos="0.025 0.025 0.025" axis="1 0 0" limited="true" range="-10.3213 10.3" damping="0.07"/>
      <geom name="object" type="box" size="0.05 0.05 0.05" density="0.00001" rgba="1 1 1 1"/>
      <site name="obj" pos="0.025 0.025 0.025" size="0.01"/>
    </body>
    <body name="goal" mocap="true" pos="0 0 0">
      <geom name="goal" type="box" size="0.1 0.1 0.1" contype="0" conaffinity="0" rgba="1 0 0 0.5"/>
      <site name="goal" pos="0.05 0.05 0.05" size="0.01"/>
    </body>
    <body name="block_start" mocap="true" pos="0 0 0">
      <site name="block_start" pos="0.025 0.025 0.025" size="0.005" rgba="0 0 0 0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="proximal_j_1" joint="proximal_j_1" ctrlrange="-2 2" ctrllimited="true"/>
    <motor name="distal_j_1" joint="distal_j_1" ctrlrange="-2 2" ctrllimited="true"/>
    <motor name="distal_j_2" joint="distal_j_2" ctrlrange="-2 2" ctrllimited="true"/>
    <motor name="distal_j_3" joint="distal_j_3" ctrlrange="-2 2" ctrllimited="true"/>
  </actuator>
</mujoco>
