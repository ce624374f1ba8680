<!-- gap_arm_v1: a 3-DoF arm in free motion under gravity, for the sim-to-real gap benchmark
     (bench/gap/). Torque motors (gear 1, |u| <= 15 N*m shoulder, 8 N*m elbow), joint
     damping 0.2 N*m*s/rad, armature 0.01 kg*m^2, no friction loss: the nominal model the
     diagnosis starts from. Shoulder yaw (z), shoulder pitch (y), elbow pitch (y); links are
     capsules of 0.3 m and 0.25 m (1.2 kg and 0.8 kg) and a 0.3 kg end mass (body `tool`).
     Timestep 0.002 s; record at 50 Hz (10 steps per frame). No contacts. -->
<mujoco model="gap_arm_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint damping="0.2" armature="0.01" limited="true"/>
    <geom contype="0" conaffinity="0" rgba="0.8 0.8 0.85 1"/>
    <motor ctrllimited="true"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1"/>
    <camera name="side" pos="1.6 -1.2 1.2" xyaxes="0.6 0.8 0 -0.3 0.22 0.93" fovy="50"/>
    <geom name="floor" type="plane" size="2 2 0.01" rgba="0.5 0.5 0.5 1"/>
    <geom name="pedestal" type="cylinder" pos="0 0 0.25" size="0.06 0.25"/>
    <body name="base" pos="0 0 0.5">
      <joint name="shoulder_yaw" type="hinge" axis="0 0 1" range="-2.5 2.5"/>
      <geom name="base" type="sphere" size="0.05" mass="0.5"/>
      <body name="upper" pos="0 0 0">
        <joint name="shoulder_pitch" type="hinge" axis="0 1 0" range="-1.6 1.6"/>
        <geom name="upper" type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" mass="1.2"/>
        <body name="fore" pos="0.3 0 0">
          <joint name="elbow" type="hinge" axis="0 1 0" range="-2.4 2.4"/>
          <geom name="fore" type="capsule" fromto="0 0 0 0.25 0 0" size="0.025" mass="0.8"/>
          <body name="tool" pos="0.25 0 0">
            <geom name="tool" type="sphere" size="0.035" mass="0.3" rgba="0.8 0.3 0.2 1"/>
            <site name="tool" size="0.01"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder_yaw" joint="shoulder_yaw" gear="1" ctrlrange="-15 15"/>
    <motor name="shoulder_pitch" joint="shoulder_pitch" gear="1" ctrlrange="-15 15"/>
    <motor name="elbow" joint="elbow" gear="1" ctrlrange="-8 8"/>
  </actuator>
</mujoco>
