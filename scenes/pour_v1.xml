<mujoco model="pour_v1">
<!-- pour_v1: pouring granular beads (thesis Sec. 5.4.1, TCN pouring analogue).
     Written by scripts/scenes/pour.py; edit that, not this file.
     Table: the plane z = 0, with a back wall and two side walls behind it (their colours,
     the table's and the lights are what a data generator randomises as nuisance factors).
     `source`: a free container (radius 3.7 cm, height 9.2 cm, twelve wall segments on a
     base) holding 35 beads (radius 6.5 mm, 1.7 g) at the start. `recipient`: a free,
     translucent cup (radius 4.5 cm, height 7 cm). Both embodiments hold the source through
     a weld equality (`hand_hold`, `robot_hold`), activated when the embodiment's palm is at
     the grasp pose (the weld's relpose: the source 6 cm in front of the palm along the
     palm's x axis, 5 cm below it) - a grasp abstraction; their geoms do not collide.
     Demonstrator: `hand`, a skin-coloured mocap hand (palm, four curled fingers, thumb).
     Robot: a grey two-finger gripper on a 4-DoF gantry (`robot_x`, `robot_y`, `robot_z`
     slides, `robot_roll` hinge about x: the pouring tilt), each joint a position servo
     (`act_x`, `act_y`, `act_z` in m, `act_roll` in rad). The embodiment not in use is
     parked under the table, out of every camera's view. Cameras track the body `look`
     (between the two cups): `fixed` at the table's far side, `moving` on the mocap body
     `cam_rig`, which a data generator moves along a random path. Pour direction: tilting
     the source about +x (roll < 0) lowers its +y rim, towards the recipient.
     Timestep 0.002 s; no shadows, no multisampling. -->
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <geom contype="0" conaffinity="0" friction="0.6 0.005 0.0001"/>
    <default class="cup">
      <geom contype="1" conaffinity="1" condim="3" density="800"/>
    </default>
    <default class="bead">
      <geom type="sphere" size="0.0065" contype="1" conaffinity="1" condim="3" density="1500"
            friction="0.4 0.005 0.0001" rgba="0.95 0.55 0.1 1"/>
    </default>
    <default class="robot">
      <geom rgba="0.55 0.57 0.6 1"/>
      <position kp="400" ctrllimited="true"/>
    </default>
  </default>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.75 0.7 0.62" rgb2="0.68 0.63 0.55" width="256" height="256"/>
    <material name="table" texture="grid" texrepeat="6 6"/>
  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0.3 0.3 1.5" dir="-0.2 -0.2 -1" diffuse="0.5 0.5 0.5" castshadow="false"/>
    <light name="lamp" pos="-0.4 -0.3 0.8" dir="0.4 0.3 -0.8" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <geom name="table" type="plane" size="1.5 1.5 0.05" material="table" contype="1" conaffinity="1" condim="3"/>
    <geom name="wall_back" type="box" size="0.02 1.2 0.6" pos="0.8 0 0.6" rgba="0.6 0.7 0.8 1"/>
    <geom name="wall_left" type="box" size="1.2 0.02 0.6" pos="0 0.9 0.6" rgba="0.7 0.75 0.65 1"/>
    <geom name="wall_right" type="box" size="1.2 0.02 0.6" pos="0 -0.9 0.6" rgba="0.75 0.7 0.7 1"/>
    <body name="look" pos="0 0 0.06"/>
    <camera name="fixed" pos="0.55 0.0 0.32" mode="targetbody" target="look" fovy="50"/>
    <body name="cam_rig" mocap="true" pos="-0.05 -0.55 0.3">
      <camera name="moving" mode="targetbody" target="look" fovy="50"/>
    </body>
    <body name="source" pos="0.0 -0.1 0">
      <freejoint name="source"/>
      <geom name="source_base" class="cup" type="cylinder" size="0.037 0.004" pos="0 0 0.004" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall0" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="0.0370 0.0000 0.0520" euler="0 0 0.0000" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall1" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="0.0320 0.0185 0.0520" euler="0 0 0.5236" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall2" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="0.0185 0.0320 0.0520" euler="0 0 1.0472" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall3" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="0.0000 0.0370 0.0520" euler="0 0 1.5708" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall4" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="-0.0185 0.0320 0.0520" euler="0 0 2.0944" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall5" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="-0.0320 0.0185 0.0520" euler="0 0 2.6180" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall6" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="-0.0370 0.0000 0.0520" euler="0 0 3.1416" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall7" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="-0.0320 -0.0185 0.0520" euler="0 0 3.6652" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall8" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="-0.0185 -0.0320 0.0520" euler="0 0 4.1888" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall9" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="-0.0000 -0.0370 0.0520" euler="0 0 4.7124" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall10" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="0.0185 -0.0320 0.0520" euler="0 0 5.2360" rgba="0.2 0.45 0.75 1"/>
      <geom name="source_wall11" class="cup" type="box" size="0.0030 0.0105 0.0440" pos="0.0320 -0.0185 0.0520" euler="0 0 5.7596" rgba="0.2 0.45 0.75 1"/>
      <site name="source_mouth" pos="0 0.037 0.092" size="0.004"/>
      <site name="source_centre" pos="0 0 0.04" size="0.004"/>
    </body>
    <body name="recipient" pos="0 0.10 0">
      <freejoint name="recipient"/>
      <geom name="recipient_base" class="cup" type="cylinder" size="0.045 0.004" pos="0 0 0.004" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall0" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="0.0450 0.0000 0.0390" euler="0 0 0.0000" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall1" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="0.0405 0.0195 0.0390" euler="0 0 0.4488" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall2" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="0.0281 0.0352 0.0390" euler="0 0 0.8976" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall3" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="0.0100 0.0439 0.0390" euler="0 0 1.3464" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall4" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="-0.0100 0.0439 0.0390" euler="0 0 1.7952" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall5" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="-0.0281 0.0352 0.0390" euler="0 0 2.2440" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall6" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="-0.0405 0.0195 0.0390" euler="0 0 2.6928" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall7" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="-0.0450 0.0000 0.0390" euler="0 0 3.1416" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall8" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="-0.0405 -0.0195 0.0390" euler="0 0 3.5904" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall9" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="-0.0281 -0.0352 0.0390" euler="0 0 4.0392" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall10" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="-0.0100 -0.0439 0.0390" euler="0 0 4.4880" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall11" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="0.0100 -0.0439 0.0390" euler="0 0 4.9368" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall12" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="0.0281 -0.0352 0.0390" euler="0 0 5.3856" rgba="0.8 0.85 0.9 0.45"/>
      <geom name="recipient_wall13" class="cup" type="box" size="0.0030 0.0109 0.0310" pos="0.0405 -0.0195 0.0390" euler="0 0 5.8344" rgba="0.8 0.85 0.9 0.45"/>
      <site name="recipient_centre" pos="0 0 0.03" size="0.004"/>
    </body>
    <body name="bead0" pos="0.0000 -0.1000 0.0160">
      <freejoint name="bead0"/>
      <geom class="bead"/>
    </body>
    <body name="bead1" pos="0.0160 -0.1000 0.0160">
      <freejoint name="bead1"/>
      <geom class="bead"/>
    </body>
    <body name="bead2" pos="0.0080 -0.0861 0.0160">
      <freejoint name="bead2"/>
      <geom class="bead"/>
    </body>
    <body name="bead3" pos="-0.0080 -0.0861 0.0160">
      <freejoint name="bead3"/>
      <geom class="bead"/>
    </body>
    <body name="bead4" pos="-0.0160 -0.1000 0.0160">
      <freejoint name="bead4"/>
      <geom class="bead"/>
    </body>
    <body name="bead5" pos="-0.0080 -0.1139 0.0160">
      <freejoint name="bead5"/>
      <geom class="bead"/>
    </body>
    <body name="bead6" pos="0.0080 -0.1139 0.0160">
      <freejoint name="bead6"/>
      <geom class="bead"/>
    </body>
    <body name="bead7" pos="0.0000 -0.1000 0.0300">
      <freejoint name="bead7"/>
      <geom class="bead"/>
    </body>
    <body name="bead8" pos="0.0140 -0.0923 0.0300">
      <freejoint name="bead8"/>
      <geom class="bead"/>
    </body>
    <body name="bead9" pos="0.0004 -0.0840 0.0300">
      <freejoint name="bead9"/>
      <geom class="bead"/>
    </body>
    <body name="bead10" pos="-0.0137 -0.0917 0.0300">
      <freejoint name="bead10"/>
      <geom class="bead"/>
    </body>
    <body name="bead11" pos="-0.0140 -0.1077 0.0300">
      <freejoint name="bead11"/>
      <geom class="bead"/>
    </body>
    <body name="bead12" pos="-0.0004 -0.1160 0.0300">
      <freejoint name="bead12"/>
      <geom class="bead"/>
    </body>
    <body name="bead13" pos="0.0137 -0.1083 0.0300">
      <freejoint name="bead13"/>
      <geom class="bead"/>
    </body>
    <body name="bead14" pos="0.0000 -0.1000 0.0440">
      <freejoint name="bead14"/>
      <geom class="bead"/>
    </body>
    <body name="bead15" pos="0.0086 -0.0865 0.0440">
      <freejoint name="bead15"/>
      <geom class="bead"/>
    </body>
    <body name="bead16" pos="-0.0073 -0.0858 0.0440">
      <freejoint name="bead16"/>
      <geom class="bead"/>
    </body>
    <body name="bead17" pos="-0.0160 -0.0992 0.0440">
      <freejoint name="bead17"/>
      <geom class="bead"/>
    </body>
    <body name="bead18" pos="-0.0086 -0.1135 0.0440">
      <freejoint name="bead18"/>
      <geom class="bead"/>
    </body>
    <body name="bead19" pos="0.0073 -0.1142 0.0440">
      <freejoint name="bead19"/>
      <geom class="bead"/>
    </body>
    <body name="bead20" pos="0.0160 -0.1008 0.0440">
      <freejoint name="bead20"/>
      <geom class="bead"/>
    </body>
    <body name="bead21" pos="0.0000 -0.1000 0.0580">
      <freejoint name="bead21"/>
      <geom class="bead"/>
    </body>
    <body name="bead22" pos="0.0011 -0.0840 0.0580">
      <freejoint name="bead22"/>
      <geom class="bead"/>
    </body>
    <body name="bead23" pos="-0.0133 -0.0910 0.0580">
      <freejoint name="bead23"/>
      <geom class="bead"/>
    </body>
    <body name="bead24" pos="-0.0144 -0.1070 0.0580">
      <freejoint name="bead24"/>
      <geom class="bead"/>
    </body>
    <body name="bead25" pos="-0.0011 -0.1160 0.0580">
      <freejoint name="bead25"/>
      <geom class="bead"/>
    </body>
    <body name="bead26" pos="0.0133 -0.1090 0.0580">
      <freejoint name="bead26"/>
      <geom class="bead"/>
    </body>
    <body name="bead27" pos="0.0144 -0.0930 0.0580">
      <freejoint name="bead27"/>
      <geom class="bead"/>
    </body>
    <body name="bead28" pos="0.0000 -0.1000 0.0720">
      <freejoint name="bead28"/>
      <geom class="bead"/>
    </body>
    <body name="bead29" pos="-0.0067 -0.0855 0.0720">
      <freejoint name="bead29"/>
      <geom class="bead"/>
    </body>
    <body name="bead30" pos="-0.0159 -0.0985 0.0720">
      <freejoint name="bead30"/>
      <geom class="bead"/>
    </body>
    <body name="bead31" pos="-0.0093 -0.1130 0.0720">
      <freejoint name="bead31"/>
      <geom class="bead"/>
    </body>
    <body name="bead32" pos="0.0067 -0.1145 0.0720">
      <freejoint name="bead32"/>
      <geom class="bead"/>
    </body>
    <body name="bead33" pos="0.0159 -0.1015 0.0720">
      <freejoint name="bead33"/>
      <geom class="bead"/>
    </body>
    <body name="bead34" pos="0.0093 -0.0870 0.0720">
      <freejoint name="bead34"/>
      <geom class="bead"/>
    </body>
    <body name="hand" mocap="true" pos="-0.06 -0.10 -0.5">
      <geom type="box" size="0.012 0.04 0.045" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.0075" fromto="0.012 -0.027 0.035 0.05 -0.027 0.02" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.007" fromto="0.05 -0.027 0.02 0.07 -0.027 -0.005" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.0075" fromto="0.012 -0.009 0.035 0.05 -0.009 0.02" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.007" fromto="0.05 -0.009 0.02 0.07 -0.009 -0.005" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.0075" fromto="0.012 0.009 0.035 0.05 0.009 0.02" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.007" fromto="0.05 0.009 0.02 0.07 0.009 -0.005" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.0075" fromto="0.012 0.027 0.035 0.05 0.027 0.02" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.007" fromto="0.05 0.027 0.02 0.07 0.027 -0.005" rgba="0.87 0.68 0.55 1"/>
      <geom type="capsule" size="0.008" fromto="0.012 -0.045 -0.02 0.055 -0.05 -0.035" rgba="0.87 0.68 0.55 1"/>
    </body>
    <body name="robot_base" pos="0 0 0">
      <joint name="robot_x" type="slide" axis="1 0 0" range="-0.6 0.6" damping="40"/>
      <joint name="robot_y" type="slide" axis="0 1 0" range="-0.6 0.6" damping="40"/>
      <joint name="robot_z" type="slide" axis="0 0 1" range="-0.8 0.6" damping="40"/>
      <joint name="robot_roll" type="hinge" axis="1 0 0" range="-2.6 2.6" damping="2"/>
      <body name="robot_ee" pos="0 0 0" gravcomp="1">
        <geom class="robot" type="cylinder" size="0.018 0.04" pos="-0.01 0 0.06" mass="0.5"/>
        <geom class="robot" type="box" size="0.012 0.045 0.018" pos="0 0 0.01" mass="0.3"/>
        <geom class="robot" type="box" size="0.05 0.006 0.012" pos="0.05 -0.045 0.0" rgba="0.3 0.3 0.32 1" mass="0.05"/>
        <geom class="robot" type="box" size="0.05 0.006 0.012" pos="0.05 0.045 0.0" rgba="0.3 0.3 0.32 1" mass="0.05"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="hand_hold" body1="hand" body2="source" relpose="0.06 0 -0.05 1 0 0 0" active="false"/>
    <weld name="robot_hold" body1="robot_ee" body2="source" relpose="0.06 0 -0.05 1 0 0 0" active="false"/>
  </equality>
  <actuator>
    <position name="act_x" class="robot" joint="robot_x" ctrlrange="-0.6 0.6"/>
    <position name="act_y" class="robot" joint="robot_y" ctrlrange="-0.6 0.6"/>
    <position name="act_z" class="robot" joint="robot_z" ctrlrange="-0.8 0.6"/>
    <position name="act_roll" class="robot" joint="robot_roll" kp="20" ctrlrange="-2.6 2.6"/>
  </actuator>
</mujoco>
