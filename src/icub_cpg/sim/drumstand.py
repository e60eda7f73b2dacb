"""Building the DrumStand world: the robot held at the hips, sticks in its hands, drums and pedals.

The robot is built without its free joint: ``root_link`` is a child of the world at
``(0, 0, root_height)`` facing +x, i.e. it is held rigidly at the hips; nothing can move it.
Sticks (capsules, ``stick_length`` long, radius ``STICK_RADIUS``, ``STICK_MASS``) are fixed
to both hands, starting behind the palm and pointing forward/down in the drumming pose
``DRUM_POSTURE``; their tips carry sites ``stick_tip_left`` / ``stick_tip_right``.  Sites
``sole_left`` / ``sole_right`` mark the centre of each sole's lower face (the point that
presses a pedal).

Drums and pedals are mocap bodies (``sim.drums.move_drum`` shifts them at run time).  A drum
head has two touch sites and sensors, like an electronic drum's dual-zone pad: ``drum_<name>``
covers the head inside the rim (radius ``radius - RIM_WIDTH``), ``pad_<name>`` the whole pad
and ``PAD_MARGIN`` beyond; both are ``2 * HEAD_SITE_HALF`` thick around the head.  A drum's
marker is a card (visual-only box ``<name>_marker``) standing on the far rim, tilted to face
the robot's eyes: a square of side ``MARKER_RATIO * radius`` inside a white border, its centre
``marker_offset(drum)`` from the head centre; the shells are plain.  A pedal is a box under a
foot, ``gap`` below its sole, textured with its marker, with a touch site on its top.

The wrist actuators of the drum stand are stiffer (``WRIST_KP``) than on the floor model: the
hands hold the sticks, and a 20 N m/rad wrist let a stick tip bounce by centimetres.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from icub_cpg.sim.aruco import MARKER_INNER, marker_material
from icub_cpg.sim.drums import HEAD_SENSOR, PAD_SENSOR, PEDAL_SIZE, marker_offset, marker_size
from icub_cpg.sim.pads import PAD_BODY
from icub_cpg.sim.util import quat2mat, set_joints

if TYPE_CHECKING:
    from icub_cpg.sim.worlds import DrumStand

__all__ = ["DRUM_POSTURE", "DRUM_START", "RIM_WIDTH", "add_drumstand"]

# Sitting/drumming posture (rad): thighs forward, shins down, forearms forward, sticks above
# the snare.  Within the URDF limits.
DRUM_POSTURE: dict[str, float] = {"torso_pitch": 0.0}
for _s in "lr":
    DRUM_POSTURE.update({
        f"{_s}_hip_pitch": 1.5, f"{_s}_knee": -1.5, f"{_s}_ankle_pitch": 0.0,
        f"{_s}_shoulder_pitch": -0.4, f"{_s}_shoulder_roll": 0.35, f"{_s}_shoulder_yaw": 0.0,
        f"{_s}_elbow": 1.3, f"{_s}_wrist_prosup": 0.0, f"{_s}_wrist_pitch": 0.0,
        f"{_s}_wrist_yaw": 0.0,
    })  # fmt: skip
# Start posture on the stand: DRUM_POSTURE with the forearms raised, sticks ~15 cm above the
# snare and tom (DRUM_POSTURE itself, which fixes how the sticks sit in the hands, has the
# sticks through the drums of the current layout).
DRUM_START: dict[str, float] = dict(DRUM_POSTURE)
for _s in "lr":
    DRUM_START.update({f"{_s}_shoulder_pitch": -0.3, f"{_s}_elbow": 1.6})

STICK_DIR_WORLD = (1.0, 0.0, -0.35)  # stick direction in the drumming posture (before norm)
STICK_BACK = 0.04  # stick butt this far behind the palm centre [m]
STICK_GRIP = 0.025  # stick axis this far inside the palm [m]: through the closed fist
STICK_RADIUS = 0.01  # [m]
STICK_MASS = 0.05  # [kg]
STICK_FRICTION = (0.6, 0.005, 0.0001)  # wood on a drum head: sliding, torsional, rolling
STICK_RGBA = (0.85, 0.7, 0.45, 1.0)
# marker cards stand on the far rim, facing the robot's eyes: normal (-cos 35, 0, sin 35)
MARKER_QUAT = (math.cos(math.radians(-27.5)), 0.0, math.sin(math.radians(-27.5)), 0.0)
MARKER_CARD_HALF_THICKNESS = 0.0005  # [m]: a card
SHELL_RGBA = (0.55, 0.1, 0.1, 1.0)
# drum heads as damped pads (an electronic drum's rubber/mesh): MuJoCo's default (0.02, 1) let a
# stick bounce off and strike again ~70 ms later in a third of the strokes
HEAD_SOLREF = (0.02, 4.0)
RIM_WIDTH = 0.015
"""The outer 1.5 cm of a drum (m) is its rim, the hoop of an electronic drum's dual-zone pad: a
stick landing there sounds the rim, not the head, and is not a hit of the drum."""
HEAD_SITE_HALF = 0.03  # a head's touch sites reach this far above and below the head [m]
PAD_MARGIN = 0.01  # the whole-pad site reaches this far beyond the shell [m]
PEDAL_MIN_HEIGHT = 0.02  # a pedal's box is at least this tall [m] (even with a foot near 0)
PEDAL_SITE_HALF = 0.015  # a pedal's touch site reaches this far above and below its top [m]
SITE_SIZE = 0.01  # radius of the sole sites [m], for the viewer only
TIP_SITE_SIZE = 0.012  # radius of the stick-tip sites [m], for the viewer only
WRIST_KP = 100.0  # wrist position gain on the drum stand [N m/rad] (floor model: 20)
WRIST_KV = 2.0  # wrist damping gain on the drum stand [N m s/rad] (floor model: 0.5)
FRONT_CAMERA = {"pos": [-1.6, 0.0, 0.2], "xyaxes": [0, -1, 0, 0.2, 0, 1]}  # facing the robot


def add_drumstand(spec: mujoco.MjSpec, world: DrumStand) -> None:
    """Turn the floor robot's ``spec`` into ``world``'s fixed-base drummer with its drums."""
    spec.delete(spec.joint("root"))
    root = spec.body("root_link")
    root.pos = [0.0, 0.0, world.root_height]
    root.quat = [0.0, 0.0, 0.0, 1.0]  # root x backward -> faces world +x
    # kinematics of the drumming posture, to place sticks and pedals
    m0 = spec.compile()
    d0 = mujoco.MjData(m0)
    set_joints(m0, d0, DRUM_POSTURE)
    mujoco.mj_kinematics(m0, d0)
    _add_sticks(spec, world, m0, d0)
    for side, foot in (("left", "l_foot"), ("right", "r_foot")):
        g = m0.geom(f"{foot}_sole").id
        zloc = quat2mat(m0.geom_quat[g])[:, 2] * m0.geom_size[g][2]  # half thickness, body
        down = d0.xmat[m0.body(foot).id].reshape(3, 3) @ zloc  # the same vector in the world
        local = m0.geom_pos[g] + (zloc if down[2] < 0 else -zloc)  # centre of the lower face
        spec.body(foot).add_site(name=f"sole_{side}", pos=local, size=[SITE_SIZE, 0, 0])
    for a in spec.actuators:
        if "wrist" in a.name:
            a.gainprm[0] = WRIST_KP
            a.biasprm[1] = -WRIST_KP
            a.biasprm[2] = -WRIST_KV
    for dr in world.drums:
        if dr.kind == "drum":
            _add_drum(spec, dr, world.root_height)
        else:
            _add_pedal(spec, dr, m0, d0)
        spec.add_sensor(
            name=f"{HEAD_SENSOR}{dr.name}", type=mujoco.mjtSensor.mjSENS_TOUCH,
            objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{dr.name}_head",
        )  # fmt: skip
    spec.body("root_link").add_camera(name="front", **FRONT_CAMERA)


STICK_GRIP_FRAME: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "left_arm": ((0.149172, 0.007214, 0.051856), (0.274747, 0.915144, 0.295002)),
    "right_arm": ((-0.149293, 0.006942, 0.051997), (-0.288121, 0.919574, 0.267152)),
}
"""Where each stick is gripped, in the hand's frame: a point (m) and the direction (unit) the
grip is offset against (``STICK_GRIP``).  They are the centre and the z axis of the touch pad
of the earlier pad build (before commit 6a1613f), on which the drumming was developed and
measured; the pads' rebuild (facing the floor) must not move the sticks."""


def _add_sticks(spec: mujoco.MjSpec, world: DrumStand, m0: mujoco.MjModel, d0: mujoco.MjData):
    sdir = np.asarray(STICK_DIR_WORLD) / np.linalg.norm(STICK_DIR_WORLD)
    for side, limb in (("left", "left_arm"), ("right", "right_arm")):
        hb = m0.body(PAD_BODY[limb]).id
        rot = d0.xmat[hb].reshape(3, 3)
        grip, palm_n = (np.asarray(v) for v in STICK_GRIP_FRAME[limb])
        ldir = rot.T @ sdir
        start = grip - palm_n * STICK_GRIP - ldir * STICK_BACK
        end = start + ldir * world.stick_length
        hand = spec.body(PAD_BODY[limb])
        hand.add_geom(
            name=f"stick_{side}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[*start, *end],
            size=[STICK_RADIUS, 0, 0], mass=STICK_MASS, rgba=list(STICK_RGBA), group=2,
            friction=list(STICK_FRICTION),
        )  # fmt: skip
        hand.add_site(name=f"stick_tip_{side}", pos=end, size=[TIP_SITE_SIZE, 0, 0])


def _add_drum(spec: mujoco.MjSpec, dr, root_height: float) -> None:
    top = np.array([0.0, 0.0, root_height]) + np.asarray(dr.pos)
    body = spec.worldbody.add_body(name=dr.name, mocap=True, pos=top)
    body.add_geom(
        name=f"{dr.name}_shell", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[dr.radius, dr.depth / 2, 0], pos=[0, 0, -dr.depth / 2],
        rgba=list(SHELL_RGBA), solref=list(HEAD_SOLREF),
    )  # fmt: skip
    plate = marker_size(dr) / MARKER_INNER / 2  # half side of the marker image (white border)
    body.add_geom(
        name=f"{dr.name}_marker", type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[plate, plate, MARKER_CARD_HALF_THICKNESS], pos=list(marker_offset(dr)),
        material=marker_material(spec, dr.marker_id), quat=list(MARKER_QUAT), contype=0,
        conaffinity=0,
    )  # fmt: skip
    body.add_site(
        name=f"{dr.name}_head", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[dr.radius - RIM_WIDTH, HEAD_SITE_HALF, 0], rgba=[1, 1, 1, 0.2],
    )  # fmt: skip
    body.add_site(
        name=f"{dr.name}_pad", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[dr.radius + PAD_MARGIN, HEAD_SITE_HALF, 0], rgba=[1, 1, 1, 0.1],
    )  # fmt: skip
    spec.add_sensor(
        name=f"{PAD_SENSOR}{dr.name}", type=mujoco.mjtSensor.mjSENS_TOUCH,
        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{dr.name}_pad",
    )  # fmt: skip


def _add_pedal(spec: mujoco.MjSpec, dr, m0: mujoco.MjModel, d0: mujoco.MjData) -> None:
    foot = "l_foot" if dr.foot == "left" else "r_foot"
    sole = d0.geom_xpos[m0.geom(f"{foot}_sole").id]
    ssize = m0.geom_size[m0.geom(f"{foot}_sole").id]
    top_z = sole[2] - ssize[2] - dr.gap
    half = np.array([PEDAL_SIZE[0] / 2, PEDAL_SIZE[1] / 2, max(top_z, PEDAL_MIN_HEIGHT) / 2])
    body = spec.worldbody.add_body(name=dr.name, mocap=True, pos=[sole[0], sole[1], top_z])
    body.add_geom(
        name=f"{dr.name}_shell", type=mujoco.mjtGeom.mjGEOM_BOX, size=half,
        pos=[0, 0, -half[2]], material=marker_material(spec, dr.marker_id),
    )  # fmt: skip
    body.add_site(
        name=f"{dr.name}_head", type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half[0] + PAD_MARGIN, half[1] + PAD_MARGIN, PEDAL_SITE_HALF], rgba=[1, 1, 1, 0.2],
    )  # fmt: skip
