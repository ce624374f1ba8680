<!-- walker2d_v1: a planar biped for the multi-skill imitation of thesis Sec. 6.6 (Fig. 6.1
     left: run forward, run backward, jump). A torso on a planar root (slide x, slide z,
     hinge about y) and two legs of thigh, shin and foot: six hinge joints, each driven by a
     torque motor (gear 100 N m, control in [-1, 1]). Standing height 1.45 m; masses from
     the capsules' volumes at 1000 kg/m^3. The legs collide with the floor, not with each
     other. Joint positions and geoms are written in the world frame at the standing pose
     (all bodies at the origin). 125 Hz simulation (timestep 0.002 s); a task sets its own
     frame skip. Rendering: a camera that follows the torso, no shadows. -->
<mujoco model="walker2d_v1">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint armature="0.01" damping="0.1" limited="true"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.9 0.1 0.1" density="1000"
          rgba="0.8 0.6 0.4 1"/>
    <motor gear="100" ctrlrange="-1 1" ctrllimited="true"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <map znear="0.01"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 4" dir="0 0 -1" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 0.1" contype="0" conaffinity="1"
          rgba="0.45 0.5 0.45 1"/>
    <body name="torso" pos="0 0 0">
      <camera name="track" mode="trackcom" pos="0 -3 1" xyaxes="1 0 0 0 0.3 1"/>
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 0" limited="false" armature="0"
             damping="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" pos="0 0 0" limited="false" armature="0"
             damping="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 1.25" limited="false"
             armature="0" damping="0"/>
      <geom name="torso" type="capsule" fromto="0 0 1.45 0 0 1.05" size="0.05"/>
      <body name="thigh_right" pos="0 0 0">
        <joint name="hip_right" type="hinge" axis="0 -1 0" pos="0 0 1.05" range="-150 0"/>
        <geom name="thigh_right" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05"/>
        <body name="shin_right" pos="0 0 0">
          <joint name="knee_right" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="shin_right" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04"/>
          <body name="foot_right" pos="0 0 0">
            <joint name="ankle_right" type="hinge" axis="0 -1 0" pos="0 0 0.1" range="-45 45"/>
            <geom name="foot_right" type="capsule" fromto="-0.05 0 0.1 0.15 0 0.1" size="0.06"/>
          </body>
        </body>
      </body>
      <body name="thigh_left" pos="0 0 0">
        <joint name="hip_left" type="hinge" axis="0 -1 0" pos="0 0 1.05" range="-150 0"/>
        <geom name="thigh_left" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05"
              rgba="0.7 0.3 0.3 1"/>
        <body name="shin_left" pos="0 0 0">
          <joint name="knee_left" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="shin_left" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04"
                rgba="0.7 0.3 0.3 1"/>
          <body name="foot_left" pos="0 0 0">
            <joint name="ankle_left" type="hinge" axis="0 -1 0" pos="0 0 0.1" range="-45 45"/>
            <geom name="foot_left" type="capsule" fromto="-0.05 0 0.1 0.15 0 0.1" size="0.06"
                  rgba="0.7 0.3 0.3 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="hip_right" joint="hip_right"/>
    <motor name="knee_right" joint="knee_right"/>
    <motor name="ankle_right" joint="ankle_right"/>
    <motor name="hip_left" joint="hip_left"/>
    <motor name="knee_left" joint="knee_left"/>
    <motor name="ankle_left" joint="ankle_left"/>
  </actuator>
  <sensor>
    <framepos name="torso_pos" objtype="body" objname="torso"/>
  </sensor>
</mujoco>
