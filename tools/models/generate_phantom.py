#!/usr/bin/env python3
"""Writes the Phantom platforms' two MJCF variants from one description.

For each platform P (a layout of arms around the object):
models/P/planning.xml: the model the planner optimises over (every link 1 kg, large
armature and damping, soft contacts that let a fingertip sink ~10 mm, 10 ms step).
models/P/world.xml: the stand-in for reality (light links, motor inertia, stiff
contacts, 1 ms step). Both share every length and frame, so the same joint angles give the
same fingertip positions in both.

  python3 tools/models/generate_phantom.py [OUT]
      the committed platforms (PLATFORMS) into OUT/P/ (default: models/)
  python3 tools/models/generate_phantom.py OUT --arm KIND,DISTANCE,DIRECTION [--arm ...]
      one platform of your own into OUT/: an arm per --arm, its Phantom model (premium_1.0,
      premium_1.5), its base's distance from the object axis (m) and direction seen from the
      object (degrees)

Run it after changing this file; a test checks that the committed models equal its output.
The arms' and the object's names and elements are what dexmpc's Platform reads
(src/dexmpc/core/platform.h). Standard library only.
"""

import argparse
import itertools
import math
import pathlib
import sys

# ---- the platforms: arms around the object -------------------------------------------------

# per Phantom model: thigh length, shin length, shoulder height (m)
KINDS = {
    "premium_1.0": (0.14, 0.14, 0.160),
    "premium_1.5": (0.209, 0.170, 0.175),
}
# per platform, per arm: (Phantom model, base distance from the object axis, direction of the
# base as seen from the object, degrees)
PLATFORMS = {
    # the paper's: three Premium 1.0 and a Premium 1.5, a quarter turn apart
    "phantom": [
        ("premium_1.0", 0.220, 0.0),
        ("premium_1.0", 0.220, 90.0),
        ("premium_1.0", 0.220, 180.0),
        ("premium_1.5", 0.295, 270.0),
    ],
    # three Premium 1.0, a third of a turn apart
    "phantom3": [
        ("premium_1.0", 0.220, 90.0),
        ("premium_1.0", 0.220, 210.0),
        ("premium_1.0", 0.220, 330.0),
    ],
}
FINGER_LENGTH = 0.03     # the L-shaped fingertip: a rod normal to the shin, in the arm's plane
TIP_RADIUS = 0.012       # silicone-covered ball
OBJECT_RADIUS = 0.035
OBJECT_HALF_HEIGHT = 0.06
OBJECT_MASS = 0.2
LIP_RADIUS = 0.043       # foam lip near the top
LIP_HALF_HEIGHT = 0.004
LIP_HEIGHT = 0.035       # lip centre above the object centre
GRASP_HEIGHT = 0.020     # fingertip targets, above the object centre
GRASP_DEPTH = 0.020      # how far inside the surface a fingertip target lies (soft contacts)
# lid markers (object frame, on the lid): spread in both directions (tilt about every axis is
# observed), no two pairwise distances within 5 mm (labeling tells them apart)
OBJECT_MARKERS = [(-0.008, 0.023), (-0.024, 0.0), (-0.013, -0.013), (0.028, -0.007)]
# base markers (base frame): three per base, distinct distances
BASE_MARKERS = [(0.03, 0.0, 0.02), (-0.02, 0.025, 0.02), (-0.015, -0.035, 0.02)]
JOINT_RANGES = {"yaw": (-60, 60), "thigh": (-40, 100), "shin": (0, 170)}  # degrees

# ---- the world's arm dynamics: the real Phantoms' (docs/robot.md, "The world's arm dynamics") ----

# Cavusoglu, Feygin and Tendick (2002), the Premium 1.5, as their model uses the numbers: a (the
# shin, centre at l2/2), c (the parallelogram's coupler, parallel to the thigh, hung from the crank
# at l3), be (the thigh with its counterweight, centre at l5), df (the shin's crank on the base with
# its counterweight, centre at -l6); masses kg, inertias (xx, yy, zz) kg m^2, a's and c's about
# their centres, be's and df's about the shoulder axis. Their x is the pitch axis; y is across the
# link for be and c and along it for a and df; z the remaining one.
CAVUSOGLU_PREMIUM_15 = dict(
    ma=0.0202, Ia=(0.4864e-4, 0.001843e-4, 0.4864e-4),
    mc=0.0249, Ic=(0.959e-4, 0.959e-4, 0.0051e-4),
    mbe=0.2359, Ibe=(11.09e-4, 10.06e-4, 0.591e-4),
    mdf=0.1906, Idf=(7.11e-4, 0.629e-4, 6.246e-4),
    Ibase=11.87e-4, l3=0.0325, l5=-0.0368, l6=0.0527)
BASE_MASS_15 = 0.362         # the turntable (CAD mass of the base; on the yaw axis it makes no torque)
MOTOR_ROTOR_INERTIA = 1.08e-6  # Maxon RE25 rotor, kg m^2; reflected: times the cable ratio squared
CABLE_RATIOS = {"premium_1.0": (10.0, 10.0, 10.0), "premium_1.5": (13.3, 11.2, 11.2)}
JOINT_COULOMB = 0.01         # N m at each joint (the value open Phantom simulators use)
JOINT_VISCOUS = 5e-4         # N m s/rad at each joint (likewise)


def phantom_links(kind, l1, l2):
    """The world arm's serial-chain inertials for a Phantom of `kind` (thigh l1, shin l2).

    The Phantom drives its shin through a parallelogram from a crank on the base; a serial chain
    carries the same planar dynamics when the coupler c is split into halves at its ends (one on
    the shin at l3, one on the crank) with its inertia beyond the halves' put on the thigh, and
    everything that turns with the shin's angle against the base (the crank, the shin's rotor) is
    inertia of the shin body (a body turns at that angle in space). What the chain cannot carry is
    the crank's weight: its first moment is returned as the crank moment, which the world applies
    as a gravity torque of its own (SimulatedWorld). The Premium 1.0 is the 1.5 with shorter links
    (no published model of it): each link's mass scaled by its length ratio, its inertias by the
    cube, the counterweights' and the crank's lever arms by the ratio.
    """
    p = CAVUSOGLU_PREMIUM_15
    st, ss = (1.0, 1.0) if kind == "premium_1.5" else (l1 / 0.209, l2 / 0.170)
    ma, mc, mbe, mdf = p["ma"] * ss, p["mc"] * st, p["mbe"] * st, p["mdf"] * ss
    Ia = [x * ss**3 for x in p["Ia"]]
    Ic = [x * st**3 for x in p["Ic"]]
    Ibe = [x * st**3 for x in p["Ibe"]]
    Idf = [x * ss**3 for x in p["Idf"]]
    l3, l5, l6 = p["l3"] * ss, p["l5"] * st, p["l6"] * ss
    rotor = [MOTOR_ROTOR_INERTIA * r * r for r in CABLE_RATIOS[kind]]
    armature = [rotor[0], rotor[1], 0.0]  # the shin's rotor turns with the shin against the base: in its body
    # thigh (x along the link, y the pitch axis, z across): be about its centre, c beyond its halves
    cw = mc * l1 * l1 / 4
    thigh_along = Ibe[2] + Ic[2]
    thigh_pitch = Ibe[0] - mbe * l5 * l5 + Ic[0] - cw
    thigh_across = Ibe[1] - mbe * l5 * l5 + Ic[1] - cw
    # pitch inertia beyond what a body can have (A + B >= C) turns with the thigh's joint alone:
    # the joint's armature carries it exactly
    # (with 1e-8 to spare: the file's six digits must still meet the bound)
    excess = max(0.0, thigh_pitch - (thigh_along + thigh_across - 1e-8))
    armature[1] += excess
    thigh = dict(mass=mbe, com=l5, inertia=(thigh_along, thigh_pitch - excess, thigh_across))
    # shin: a, c's half at l3, and (as inertia) the crank, c's other half and the shin's rotor
    m2 = ma + mc / 2
    c2 = (ma * l2 / 2 + mc / 2 * l3) / m2
    spread = ma * (l2 / 2 - c2) ** 2 + mc / 2 * (l3 - c2) ** 2
    shin_along = Ia[1] + Idf[1]
    shin_pitch = Ia[0] + spread + Idf[0] + mc / 2 * l3 * l3 + rotor[2]
    shin_across = Ia[2] + spread + Idf[2] + mc / 2 * l3 * l3
    # the body bound here would need the pitch inertia less: it goes across the link instead, which
    # adds it to the yaw's inertia when the shin is horizontal (docs/robot.md)
    shin_across = max(shin_across, shin_pitch - shin_along + 1e-8)
    shin = dict(mass=m2, com=c2, inertia=(shin_along, shin_pitch, shin_across))
    base_inertia = p["Ibase"] * st**3
    turntable = dict(mass=BASE_MASS_15 * st**3, inertia=(base_inertia, base_inertia, base_inertia))
    crank_moment = -l6 * mdf + mc / 2 * l3  # kg m, along the shin's direction
    return dict(turntable=turntable, thigh=thigh, shin=shin, armature=armature, crank_moment=crank_moment)

# ---- the two variants ---------------------------------------------------------------------

VARIANTS = {
    "planning": dict(
        timestep=0.01,
        link_mass=1.0,          # the paper's planning model: every link 1 kg
        counterweight=1.0,      # fraction of gravity torque the link inertials cancel
        armature=0.02,
        damping=0.15,
        contact_solref="0.04 1",
        contact_solimp="0.9 0.95 0.005 0.5 2",
        floor_solref="0.075 1",
        floor_solimp="0.5 0.6 0.02 0.5 2",
        # contact margins. The floor's pushes back from 1 cm out, so that the object resting on
        # the stiff real table is where the planning model's equilibrium puts it. The fingers'
        # is zero: a planned fingertip sinks into the object (the paper's design), the PD target
        # lies inside the real object and the planned contact force is fed forward
        # (docs/robot.md); an 8 mm margin made world grasps sit on the lip's rim and fail on
        # about half of the noise seeds (4 mm: a quarter).
        finger_margin=0.0,
        floor_margin=0.01,
        lip_solref="0.04 1",
        lip_solimp="0.9 0.95 0.005 0.5 2",
        # fingertip friction: planned below the world's 1.5, a margin for the contact normals
        # that differ between the soft plan and the stiff world (at the lip's edge most); with
        # 1.5 here world lifts failed on 2-3 of 8 seeds by sliding up over the lip, with 0.8
        # on 1 of 16 runs (docs/robot.md)
        finger_friction=0.8,
        impratio=10,
        ctrl_range=1.4,         # joint torque, N m
    ),
    "world": dict(
        timestep=0.001,
        link_mass=0.05,         # real links ~50 g ...
        motor_mass=0.12,        # ... plus ~120 g of motor, carried as the thigh's counterweight
        counterweight=0.9,      # nearly counterbalanced: a few hundredths of a N m remain
        armature=1.6e-4,        # reflected motor inertia
        damping=0.002,
        contact_solref="0.004 1",
        contact_solimp="0.95 0.99 0.0005 0.5 2",
        floor_solref="0.004 1",
        floor_solimp="0.95 0.99 0.0005 0.5 2",
        finger_margin=0,
        floor_margin=0,
        lip_solref="0.02 1",     # the lip is foam: a few millimetres of give
        lip_solimp="0.8 0.9 0.004 0.5 2",
        finger_friction=1.5,    # silicone fingertips on the object and its foam lip
        impratio=10,
        ctrl_range=3.5,         # wide: the driver saturates motor torques itself
        phantom_dynamics=True,  # the links, rotors and friction of phantom_links
    ),
}


def fmt(*values):
    return " ".join(f"{v:.6g}" for v in values)


def check_marker_layouts():
    points = [(x, y, OBJECT_HALF_HEIGHT) for x, y in OBJECT_MARKERS]
    distances = sorted(math.dist(a, b) for a, b in itertools.combinations(points, 2))
    gaps = [b - a for a, b in zip(distances, distances[1:])]
    if min(gaps) < 0.005:
        sys.exit(f"object markers: two pairwise distances within 5 mm ({distances})")


def finger_tip(l1, l2, thigh, shin):
    """Fingertip position in the arm's plane relative to the shoulder (x forward, z up)."""
    elevation = thigh - shin
    x = l1 * math.cos(thigh) + l2 * math.cos(elevation) - FINGER_LENGTH * math.sin(elevation)
    z = l1 * math.sin(thigh) + l2 * math.sin(elevation) + FINGER_LENGTH * math.cos(elevation)
    return x, z


def solve_pose(l1, l2, x, z):
    """Thigh and shin angles (model convention) that put the fingertip at (x, z); coarse-to-fine."""
    best = None
    lo_t, hi_t, lo_s, hi_s = -0.5, 1.6, 0.2, 2.8
    for _ in range(6):
        for i, j in itertools.product(range(41), range(41)):
            t = lo_t + (hi_t - lo_t) * i / 40
            s = lo_s + (hi_s - lo_s) * j / 40
            px, pz = finger_tip(l1, l2, t, s)
            err = (px - x) ** 2 + (pz - z) ** 2 + 1e-4 * (s - t - 1.7) ** 2
            if best is None or err < best[0]:
                best = (err, t, s)
        _, t, s = best
        wt, ws = (hi_t - lo_t) / 10, (hi_s - lo_s) / 10
        lo_t, hi_t, lo_s, hi_s = t - wt, t + wt, s - ws, s + ws
    return best[1], best[2]


def planning_links(l1, l2, height, v):
    """The planning model's inertials: every link of mass link_mass, counterbalanced."""
    m = v["link_mass"]
    # the shin's centre of mass sits (counterweight) at the elbow, the thigh's far enough behind
    # the shoulder to balance the shin too
    shin_com = l2 * 0.5 * (1 - v["counterweight"])
    thigh_mass = m + v.get("motor_mass", 0.0)
    thigh_com = (m * l1 * 0.5 - v["counterweight"] * (m * l1 * 0.5 + m * l1)) / thigh_mass
    rod = lambda mass, length: (mass * 1e-3 * 0.1 + 1e-6, mass * length**2 / 12 + 1e-6, mass * length**2 / 12 + 1e-6)
    return dict(turntable=dict(mass=m, inertia=rod(m, height)),
                thigh=dict(mass=thigh_mass, com=thigh_com, inertia=rod(thigh_mass, l1)),
                shin=dict(mass=m, com=shin_com, inertia=rod(m, l2)), armature=None, crank_moment=None)


def arm_xml(arm, v):
    name, l1, l2, height, distance, direction, kind = arm
    a = math.radians(direction)
    bx, by = distance * math.cos(a), distance * math.sin(a)
    yaw = math.degrees(a + math.pi)  # the base's x axis points at the object
    links = phantom_links(kind, l1, l2) if v.get("phantom_dynamics") else planning_links(l1, l2, height, v)
    joint_attrs = {}
    for j, joint in enumerate(("yaw", "thigh", "shin")):
        joint_attrs[joint] = "" if links["armature"] is None else (
            f' armature="{links["armature"][j]:.6g}" damping="{JOINT_VISCOUS:.6g}" frictionloss="{JOINT_COULOMB:.6g}"')
    t, th, sh = links["turntable"], links["thigh"], links["shin"]
    markers = "\n".join(
        f'      <site name="{name}_base_marker{i}" class="marker" pos="{fmt(*p)}"/>'
        for i, p in enumerate(BASE_MARKERS))
    return f"""
    <body name="{name}_base" mocap="true" pos="{fmt(bx, by, 0)}" euler="0 0 {yaw:.6g}">
      <geom name="{name}_base" class="visual" type="cylinder" size="0.05 0.01" pos="0 0 0.01" rgba="0.25 0.25 0.28 1"/>
{markers}
      <!-- the arm hangs from its base: moving the base (a mocap body) moves the arm -->
      <body name="{name}_turntable">
        <inertial pos="0 0 {height / 2:.6g}" mass="{t['mass']:.6g}" diaginertia="{fmt(*t['inertia'])}"/>
        <joint name="{name}_yaw" class="arm_joint" axis="0 0 1" range="{fmt(*JOINT_RANGES['yaw'])}"{joint_attrs['yaw']}/>
        <geom class="visual" type="box" size="0.03 0.03 {height / 2 - 0.01:.6g}" pos="0 0 {height / 2:.6g}" rgba="0.35 0.35 0.38 1"/>
        <body name="{name}_thigh" pos="0 0 {height:.6g}">
          <inertial pos="{th['com']:.6g} 0 0" mass="{th['mass']:.6g}" diaginertia="{fmt(*th['inertia'])}"/>
          <joint name="{name}_thigh" class="arm_joint" axis="0 -1 0" range="{fmt(*JOINT_RANGES['thigh'])}"{joint_attrs['thigh']}/>
          <geom class="visual" type="capsule" fromto="0 0 0 {l1:.6g} 0 0" size="0.008" rgba="0.6 0.6 0.65 1"/>
          <body name="{name}_shin" pos="{l1:.6g} 0 0">
            <inertial pos="{sh['com']:.6g} 0 0" mass="{sh['mass']:.6g}" diaginertia="{fmt(*sh['inertia'])}"/>
            <joint name="{name}_shin" class="arm_joint" axis="0 1 0" range="{fmt(*JOINT_RANGES['shin'])}"{joint_attrs['shin']}/>
            <geom class="visual" type="capsule" fromto="0 0 0 {l2:.6g} 0 0" size="0.006" rgba="0.6 0.6 0.65 1"/>
            <geom class="visual" type="capsule" fromto="{l2:.6g} 0 0 {l2:.6g} 0 {FINGER_LENGTH - TIP_RADIUS:.6g}" size="0.004" rgba="0.8 0.8 0.8 1"/>
            <geom name="{name}_tip" class="fingertip" pos="{l2:.6g} 0 {FINGER_LENGTH:.6g}"/>
            <site name="{name}_tip" pos="{l2:.6g} 0 {FINGER_LENGTH:.6g}" size="0.004"/>
            <site name="{name}_tip_marker" class="marker" pos="{l2:.6g} 0 {FINGER_LENGTH + TIP_RADIUS + 0.003:.6g}"/>
          </body>
        </body>
      </body>
    </body>"""


def home_pose(arm):
    """Joint angles that hold the fingertip 3 cm outside its grasp point."""
    name, l1, l2, height, distance, direction, _ = arm
    radius = OBJECT_RADIUS + TIP_RADIUS + 0.03
    z = OBJECT_HALF_HEIGHT + GRASP_HEIGHT - height
    thigh, shin = solve_pose(l1, l2, distance - radius, z)
    return [0.0, thigh, shin]


def object_xml(arms):
    markers = "\n".join(
        f'      <site name="object_marker{i}" class="marker" pos="{fmt(x, y, OBJECT_HALF_HEIGHT + 0.003)}"/>'
        for i, (x, y) in enumerate(OBJECT_MARKERS))
    grasps = []
    for name, _, _, _, _, direction, _ in arms:
        a = math.radians(direction)
        r = OBJECT_RADIUS + TIP_RADIUS - GRASP_DEPTH
        grasps.append(f'      <site name="object_grasp{name[3:]}" pos="{fmt(r * math.cos(a), r * math.sin(a), GRASP_HEIGHT)}" size="0.003" rgba="0 1 0 0.5"/>')
    grasps = "\n".join(grasps)
    return f"""
    <body name="object" pos="0 0 {OBJECT_HALF_HEIGHT:.6g}">
      <freejoint name="object"/>
      <inertial pos="0 0 0" mass="{OBJECT_MASS:.6g}" diaginertia="{fmt(OBJECT_MASS * (3 * OBJECT_RADIUS**2 + (2 * OBJECT_HALF_HEIGHT)**2) / 12, OBJECT_MASS * (3 * OBJECT_RADIUS**2 + (2 * OBJECT_HALF_HEIGHT)**2) / 12, OBJECT_MASS * OBJECT_RADIUS**2 / 2)}"/>
      <geom name="object_body" type="cylinder" size="{fmt(OBJECT_RADIUS, OBJECT_HALF_HEIGHT)}" rgba="0.85 0.5 0.2 1"/>
      <geom name="object_side" class="collision_only" type="capsule" size="{fmt(OBJECT_RADIUS, OBJECT_HALF_HEIGHT - OBJECT_RADIUS)}"/>
      <geom name="object_lip" type="cylinder" size="{fmt(LIP_RADIUS, LIP_HALF_HEIGHT)}" pos="0 0 {LIP_HEIGHT:.6g}" rgba="0.95 0.9 0.6 1"/>
      <site name="object_center" pos="0 0 0" size="0.005"/>
{markers}
{grasps}
    </body>"""


def contact_xml(arms):
    pairs = ['    <pair name="object_floor" geom1="object_body" geom2="floor" class="floor_contact"/>']
    for name, *_ in arms:
        pairs.append(f'    <pair name="{name}_side" geom1="{name}_tip" geom2="object_side" class="finger_contact"/>')
        pairs.append(f'    <pair name="{name}_lip" geom1="{name}_tip" geom2="object_lip" class="lip_contact"/>')
        pairs.append(f'    <pair name="{name}_floor" geom1="{name}_tip" geom2="floor" class="floor_contact"/>')
    return "\n".join(pairs)


def expand(layout):
    """The arms of a layout as (name, thigh, shin, shoulder height, distance, direction, kind)."""
    return [(f"arm{i}", *KINDS[kind], distance, direction, kind) for i, (kind, distance, direction) in enumerate(layout)]


def model_xml(platform, variant, layout):
    v = VARIANTS[variant]
    arms_ = expand(layout)
    kinds = "\n".join(f'    <text name="phantom:arm{i}" data="{kind}"/>' for i, (kind, _, _) in enumerate(layout))
    if v.get("phantom_dynamics"):
        # the parallelogram's crank: its first moment along the shin's direction (kg m), turning with
        # the shin's angle about the shoulder (phantom_links)
        kinds += "\n" + "\n".join(
            f'    <numeric name="phantom:{arm[0]}_crank_moment" data="{phantom_links(arm[6], arm[1], arm[2])["crank_moment"]:.6g}"/>'
            for arm in arms_)
    arms = "".join(arm_xml(arm, v) for arm in arms_)
    actuators = "\n".join(
        f'    <motor name="{arm[0]}_{j}" joint="{arm[0]}_{j}" ctrlrange="{-v["ctrl_range"]:.6g} {v["ctrl_range"]:.6g}"/>'
        for arm in arms_ for j in ("yaw", "thigh", "shin"))
    home_arms = " ".join(fmt(*home_pose(arm)) for arm in arms_)
    home = f"{home_arms} 0 0 {OBJECT_HALF_HEIGHT:.6g} 1 0 0 0"
    return f"""<!-- Generated by tools/models/generate_phantom.py ({variant} variant): do not edit by hand. -->
<mujoco model="{platform}_{variant}">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="{v['timestep']:.6g}" integrator="Euler" cone="elliptic" impratio="{v['impratio']:.6g}">
    <flag warmstart="enable"/>
  </option>
  <size nkey="1"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <default>
    <geom contype="0" conaffinity="0"/>
    <default class="visual"><geom group="1"/></default>
    <default class="collision_only"><geom group="3" rgba="0 0 0 0"/></default>
    <default class="fingertip"><geom type="sphere" size="{TIP_RADIUS:.6g}" rgba="0.2 0.6 0.9 1" group="1"/></default>
    <default class="marker"><site size="0.004" rgba="1 1 1 1" group="4"/></default>
    <default class="arm_joint"><joint type="hinge" armature="{v['armature']:.6g}" damping="{v['damping']:.6g}" limited="true"/></default>
    <default class="finger_contact"><pair condim="4" friction="{fmt(v['finger_friction'], v['finger_friction'])} 0.005 0.0001 0.0001" solref="{v['contact_solref']}" solimp="{v['contact_solimp']}" margin="{v['finger_margin']:.6g}"/></default>
    <default class="lip_contact"><pair condim="4" friction="{fmt(v['finger_friction'], v['finger_friction'])} 0.005 0.0001 0.0001" solref="{v['lip_solref']}" solimp="{v['lip_solimp']}" margin="{v['finger_margin']:.6g}"/></default>
    <default class="floor_contact"><pair condim="3" friction="0.8 0.8 0.005 0.0001 0.0001" solref="{v['floor_solref']}" solimp="{v['floor_solimp']}" margin="{v['floor_margin']:.6g}"/></default>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.8" rgb2="0.7 0.7 0.68" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0 -0.4 1.2" dir="0 0.3 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="0.6 0.6 0.01" material="grid"/>{arms}{object_xml(arms_)}
  </worldbody>
  <contact>
{contact_xml(arms_)}
  </contact>
  <actuator>
{actuators}
  </actuator>
  <keyframe>
    <key name="home" qpos="{home}"/>
  </keyframe>
  <custom>
    <!-- each arm's Phantom model: its nominal encoder calibration and PD gains -->
{kinds}
  </custom>
</mujoco>
"""


def parse_arm(text):
    try:
        kind, distance, direction = text.split(",")
        if kind not in KINDS:
            raise ValueError(f"unknown Phantom model {kind!r} (known: {', '.join(KINDS)})")
        return kind, float(distance), float(direction)
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"--arm {text}: {e} (expected KIND,DISTANCE,DIRECTION)")


def write_platform(out, platform, layout):
    out.mkdir(parents=True, exist_ok=True)
    for variant in VARIANTS:
        (out / f"{variant}.xml").write_text(model_xml(platform, variant, layout))


def main():
    check_marker_layouts()
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out", nargs="?", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parents[2] / "models")
    parser.add_argument("--arm", action="append", type=parse_arm, default=[],
                        help="KIND,DISTANCE,DIRECTION of one arm of your own platform (repeat per arm)")
    parser.add_argument("--name", default="phantom_custom", help="your platform's model name")
    args = parser.parse_args()
    if args.arm:
        write_platform(args.out, args.name, args.arm)
        return
    for platform, layout in PLATFORMS.items():
        write_platform(args.out / platform, platform, layout)


if __name__ == "__main__":
    main()
