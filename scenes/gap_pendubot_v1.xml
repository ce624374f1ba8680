<!-- gap_pendubot_v1: an under-actuated double pendulum in a vertical plane for the
     sim-to-real gap benchmark (bench/gap/): a torque motor at the shoulder (gear 1,
     |u| <= 4 N*m), a passive elbow that only swings. Links 0.3 m (0.5 kg) and 0.25 m
     (0.3 kg) plus a 0.1 kg bob; joint damping 0.02 N*m*s/rad, armature 0.002 kg*m^2.
     Hanging down at qpos 0. Timestep 0.002 s; record at 100, 50 or 25 Hz. -->
<mujoco model="gap_pendubot_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint damping="0.02" armature="0.002"/>
    <geom contype="0" conaffinity="0" rgba="0.8 0.8 0.85 1"/>
    <motor ctrllimited="true"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
  </visual>
  <worldbody>
    <light name="front" pos="0 -3 1.5" dir="0 1 0"/>
    <camera name="front" pos="0 -1.8 1.0" xyaxes="1 0 0 0 0 1" fovy="45"/>
    <body name="upper" pos="0 0 1.2">
      <joint name="shoulder" type="hinge" axis="0 1 0" range="-3 3" limited="true"/>
      <geom name="upper" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.02" mass="0.5"/>
      <body name="lower" pos="0 0 -0.3">
        <joint name="elbow" type="hinge" axis="0 1 0" range="-2.8 2.8" limited="true"/>
        <geom name="lower" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.016" mass="0.3"/>
        <geom name="bob" type="sphere" pos="0 0 -0.25" size="0.03" mass="0.1" rgba="0.8 0.3 0.2 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder" gear="1" ctrlrange="-4 4"/>
  </actuator>
</mujoco>
