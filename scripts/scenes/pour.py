#!/usr/bin/env python3
"""Writes the pouring scene of the Time-Contrastive Networks chapter (thesis Sec. 5.4.1, the
pouring analogue of issue 8): granular beads poured from a container into a recipient cup,
by either of two embodiments that look different, seen by a fixed and a freely moving camera.
Run from the repository root:
    python3 scripts/scenes/pour.py
It writes scenes/pour_v1.xml.
"""
import math

DOC = """<!-- pour_v1: pouring granular beads (thesis Sec. 5.4.1, TCN pouring analogue).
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
     Timestep 0.002 s; no shadows, no multisampling. -->"""

N_BEADS_RING = 6


def ring(name, radius, half_height, segments, thickness, rgba, z0):
    """Wall segments of a cylindrical container, centred on its body's z axis."""
    out = []
    tangential = math.pi * radius / segments * 1.08
    for k in range(segments):
        a = 2 * math.pi * k / segments
        x, y = radius * math.cos(a), radius * math.sin(a)
        out.append(
            f'      <geom name="{name}_wall{k}" class="cup" type="box" '
            f'size="{thickness:.4f} {tangential:.4f} {half_height:.4f}" '
            f'pos="{x:.4f} {y:.4f} {z0 + half_height:.4f}" euler="0 0 {a:.4f}" rgba="{rgba}"/>'
        )
    return "\n".join(out)


def beads(source_xy):
    out = []
    k = 0
    for layer in range(5):
        z = 0.016 + 0.014 * layer
        spots = [(0.0, 0.0)] + [
            (0.016 * math.cos(2 * math.pi * j / N_BEADS_RING + layer * 0.5),
             0.016 * math.sin(2 * math.pi * j / N_BEADS_RING + layer * 0.5))
            for j in range(N_BEADS_RING)
        ]
        for dx, dy in spots:
            out.append(
                f'    <body name="bead{k}" pos="{source_xy[0] + dx:.4f} {source_xy[1] + dy:.4f} {z:.4f}">\n'
                f'      <freejoint name="bead{k}"/>\n'
                f'      <geom class="bead"/>\n'
                f'    </body>'
            )
            k += 1
    return "\n".join(out), k


def hand_geoms():
    skin = "0.87 0.68 0.55 1"
    g = [f'      <geom type="box" size="0.012 0.04 0.045" rgba="{skin}"/>']
    for j, y in enumerate([-0.027, -0.009, 0.009, 0.027]):
        g.append(
            f'      <geom type="capsule" size="0.0075" fromto="0.012 {y} 0.035 0.05 {y} 0.02" rgba="{skin}"/>'
        )
        g.append(
            f'      <geom type="capsule" size="0.007" fromto="0.05 {y} 0.02 0.07 {y} -0.005" rgba="{skin}"/>'
        )
    g.append(
        f'      <geom type="capsule" size="0.008" fromto="0.012 -0.045 -0.02 0.055 -0.05 -0.035" rgba="{skin}"/>'
    )
    return "\n".join(g)


def scene():
    source_xy = (0.0, -0.10)
    bead_xml, n = beads(source_xy)
    assert n == 35, n
    return f"""<mujoco model="pour_v1">
{DOC}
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
    <body name="source" pos="{source_xy[0]} {source_xy[1]} 0">
      <freejoint name="source"/>
      <geom name="source_base" class="cup" type="cylinder" size="0.037 0.004" pos="0 0 0.004" rgba="0.2 0.45 0.75 1"/>
{ring("source", 0.037, 0.044, 12, 0.003, "0.2 0.45 0.75 1", 0.008)}
      <site name="source_mouth" pos="0 0.037 0.092" size="0.004"/>
      <site name="source_centre" pos="0 0 0.04" size="0.004"/>
    </body>
    <body name="recipient" pos="0 0.10 0">
      <freejoint name="recipient"/>
      <geom name="recipient_base" class="cup" type="cylinder" size="0.045 0.004" pos="0 0 0.004" rgba="0.8 0.85 0.9 0.45"/>
{ring("recipient", 0.045, 0.031, 14, 0.003, "0.8 0.85 0.9 0.45", 0.008)}
      <site name="recipient_centre" pos="0 0 0.03" size="0.004"/>
    </body>
{bead_xml}
    <body name="hand" mocap="true" pos="-0.06 -0.10 -0.5">
{hand_geoms()}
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
"""


if __name__ == "__main__":
    with open("scenes/pour_v1.xml", "w") as f:
        f.write(scene())
