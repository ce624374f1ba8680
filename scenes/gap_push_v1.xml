<!-- gap_push_v1: a 2-DoF planar arm pushing a puck across a table, for the sim-to-real gap
     benchmark (bench/gap/): contact between the arm's tip and the puck, and sliding
     friction between the puck and the table (geoms `puck` and `table`, sliding friction
     0.3). Torque motors (gear 1, |u| <= 6 N*m and 3 N*m), joint damping 0.1 N*m*s/rad,
     armature 0.005 kg*m^2. The puck (0.2 kg, radius 0.05 m) moves on slide joints puck_x,
     puck_y and puck_z (no rotation; gravity presses it on the table, so table friction
     acts), starting 0.52 m in front of the shoulder where the stretched arm sweeps (about
     half the episodes of bench/gap/make_dataset.py push it).
     Timestep 0.002 s; record at 50 Hz. -->
<mujoco model="gap_push_v1">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint damping="0.1" armature="0.005"/>
    <geom contype="0" conaffinity="0" condim="3" rgba="0.8 0.8 0.85 1"/>
    <motor ctrllimited="true"/>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1"/>
    <camera name="top" pos="0.35 0 1.4" xyaxes="0 -1 0 1 0 0" fovy="50"/>
    <geom name="table" type="plane" size="1.5 1.5 0.01" rgba="0.55 0.5 0.45 1" contype="1" conaffinity="1" friction="0.3 0.005 0.0001"/>
    <body name="link1" pos="0 0 0.03">
      <joint name="shoulder" type="hinge" axis="0 0 1" range="-1.5 1.5" limited="true"/>
      <geom name="link1" type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.6"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="elbow" type="hinge" axis="0 0 1" range="-2.5 2.5" limited="true"/>
        <geom name="link2" type="capsule" fromto="0 0 0 0.25 0 0" size="0.018" mass="0.4"/>
        <geom name="tip" type="sphere" pos="0.25 0 0" size="0.025" mass="0.1" contype="2" conaffinity="2" friction="0.3 0.005 0.0001" rgba="0.8 0.3 0.2 1"/>
      </body>
    </body>
    <body name="puck" pos="0.52 0.0 0.02">
      <joint name="puck_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="puck_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
      <joint name="puck_z" type="slide" axis="0 0 1" damping="0" armature="0"/>
      <geom name="puck" type="cylinder" size="0.05 0.02" mass="0.2" contype="3" conaffinity="3" friction="0.3 0.005 0.0001" rgba="0.2 0.4 0.8 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder" gear="1" ctrlrange="-6 6"/>
    <motor name="elbow" joint="elbow" gear="1" ctrlrange="-3 3"/>
  </actuator>
</mujoco>
