"""Worlds around the iCub model: flat floor, slope, marker objects, drum stand.

World options are frozen dataclasses, validated on construction (``ValueError`` naming the
field).  ``build_world(world)`` returns a compiled ``mujoco.MjModel``; ``initial_state(model,
world)`` an ``MjData`` with the robot placed.

* ``Flat(objects=())``: the robot model's plane floor, sliding friction 1.0 (torsional 0.005,
  rolling 0.0001, ``condim`` 3; see ``model.FLOOR_FRICTION``).
* ``Slope(degrees, objects=())``: the same floor rotated about world y so that the height grows
  along +x (the crawling direction of ``initial_state``) for ``degrees`` > 0 (uphill).
  Range [-20, 20] deg.  The floor normal is ``(-sin a, 0, cos a)``.
* ``Obstacle`` / ``Target``: static box or cylinder standing on the floor at ``pos`` (x, y), with
  an ArUco marker (``cv2.aruco`` DICT_4X4_50, id ``marker_id``) on its top and sides.  The
  marker PNG is written to ``<cache_dir>/aruco/`` and used as a cube texture (same image on
  every face).  Bodies are named ``obstacle_<i>`` / ``target_<i>`` (or ``name``).  Obstacles are
  collidable, targets are visual only (contype 0) unless ``solid=True``.
* ``DrumStand(...)``: fixed-base drumming.  The robot is built without its free joint:
  ``root_link`` is a child of the world at ``(0, 0, root_height)`` facing +x, i.e. it is held
  rigidly at the hips; nothing can move it.  Sticks (capsules, ``stick_length`` long, radius
  1 cm, 0.05 kg) are fixed to both hands, starting behind the palm and pointing forward/down
  in the drumming pose ``DRUM_POSTURE``; their tips carry sites ``stick_tip_left`` /
  ``stick_tip_right``.  Drums and pedals are mocap bodies (``move_drum`` shifts them at run
  time) with an ArUco marker, a touch site covering the drum head / pedal top and a touch
  sensor named ``drum_<name>``.  A hit is a contact-force onset above a threshold
  (``HitDetector``).  Default layout ``DEFAULT_DRUMS`` (coordinates relative to the
  ``root_link`` origin, x forward, y left, z up; z is the top of the head):

  =======  ==================================  ==========================================
  name     head centre (x, y, z) rel. root [m]  reached by
  =======  ==================================  ==========================================
  snare    (0.60, -0.10, -0.05), r 0.08         both sticks with the 4 drumming arm joints
  tom      (0.60, +0.10, -0.05), r 0.075        both sticks with the 4 drumming arm joints
  crash    (0.56, +0.30, +0.10), r 0.08         left stick (4 joints), both with the wrists
  ride     (0.56, -0.30, +0.10), r 0.08         right stick (4 joints), both with the wrists
  hihat    pedal 3 cm under the left sole       left hip/knee
  bass     pedal 3 cm under the right sole      right hip/knee
  =======  ==================================  ==========================================

  Snare and tom sit where the stick tips get with shoulder pitch/roll/yaw and elbow only (the
  seed's 4 drumming joints per arm, wrists held): 8 cm above and 4 cm below either head are
  reached by both arms within 0.1 mm by ``mink`` IK (``sim/ik.py``), so a stroke can run through
  the head.  (The first layout, snare/tom at x = 0.50 and r 0.10-0.11, needed the wrists.)
  ``move_drum(..., dz=)`` also slides a drum up or down its stand.  Sites ``sole_left`` /
  ``sole_right`` mark the centre of each sole's lower face (the point that presses a pedal).
  A drum's marker is a card (visual-only box ``<name>_marker``) standing on the far rim, tilted
  to face the robot's eyes: a square of side ``MARKER_RATIO * radius`` inside a white border,
  its centre ``marker_offset(drum)`` from the head centre; the shells are plain.  (The first
  version textured the shell: the cube texture's top face put the marker's corners on the rim
  against the marker images on the side, and the 320x240 eyes found it in few frames; a sticker
  on the head was hidden by the hands and sticks hovering over it in most frames.)
  The wrist actuators of the drum stand are stiffer (``WRIST_KP``) than on the floor model:
  the hands hold the sticks, and a 20 N m/rad wrist let a stick tip bounce by centimetres.

  The root is at (0, 0, ``root_height`` = 0.6) and faces +x.  Reachability: ``reach_samples``
  samples the 7 arm joints uniformly within their limits and computes the stick tips with
  ``mj_kinematics`` (20000 samples: tips span x -0.65..0.71, z 0.09..1.45 m in the world,
  y -0.44..0.80 for the left stick, mirrored for the right); ``reach_ik`` refines the best
  sample by damped least squares with joint clipping.  ``tests/sim/test_worlds.py`` drives
  each arm by IK to 1 cm below the snare/tom head centre and checks that only that drum's
  sensor reads > 0 N.  The head sites are 6 cm thick (3 cm above and below the head).  Pads
  are dual-zone, like an electronic drum's: the head sensor ``drum_<name>`` covers the head
  inside the rim (radius ``radius - RIM_WIDTH``), a second sensor ``pad_<name>`` the whole pad
  and 1 cm beyond; their difference is the force on the rim.  A stick landing on the rim is a
  rim sound, not a hit of the drum (``HitDetector(zone="rim")`` counts them).

The models are cached in ``model.cache_dir()`` as MJB, keyed by the robot model key, this file
and ``repr(world)``; a warm ``build_world`` is a single MJB load.
"""

from __future__ import annotations

import hashlib
import math
import os
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from icub_cpg.robot.icub import POSTURES
from icub_cpg.sim import model as _m

__all__ = [
    "DEFAULT_DRUMS",
    "DRUM_POSTURE",
    "Drum",
    "DrumStand",
    "Flat",
    "HitDetector",
    "Obstacle",
    "Slope",
    "Target",
    "aruco_png",
    "build_world",
    "drum_forces",
    "floor_normal",
    "initial_state",
    "marker_size",
    "move_drum",
    "reach_ik",
    "reach_samples",
]

WORLD_VERSION = "1"
MAX_SLOPE_DEG = 20.0
REST_S = 2.0  # physics run by initial_state so that a floor robot starts at rest
ARUCO_DICT = "DICT_4X4_50"
ARUCO_IDS = 50


def _finite(name: str, value: float, lo: float = -math.inf, hi: float = math.inf) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if not lo <= v <= hi:
        raise ValueError(f"{name} must be in [{lo}, {hi}], got {v}")
    return v


def _marker(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an int, got {value!r}")
    if not 0 <= int(value) < ARUCO_IDS:
        raise ValueError(f"{name} must be in [0, {ARUCO_IDS - 1}] ({ARUCO_DICT}), got {value}")
    return int(value)


# ----------------------------------------------------------------------------- objects
@dataclass(frozen=True)
class _Object:
    """Box or cylinder standing on the floor.

    ``size``: full extents (x, y, z) [m] for a box; (diameter, diameter, height) for a cylinder.
    ``pos``: (x, y) of the centre in the world [m]; ``yaw`` [rad] about the floor normal.
    """

    shape: str = "box"
    size: tuple[float, float, float] = (0.2, 0.2, 0.2)
    pos: tuple[float, float] = (1.0, 0.0)
    marker_id: int = 0
    yaw: float = 0.0
    name: str = ""

    def __post_init__(self):
        if self.shape not in ("box", "cylinder"):
            raise ValueError(f"shape must be 'box' or 'cylinder', got {self.shape!r}")
        if len(self.size) != 3:
            raise ValueError("size must have 3 entries")
        size = tuple(_finite(f"size[{i}]", s, 0.01, 5.0) for i, s in enumerate(self.size))
        if self.shape == "cylinder" and size[0] != size[1]:
            raise ValueError("size: a cylinder needs size[0] == size[1] (diameter)")
        if len(self.pos) != 2:
            raise ValueError("pos must be (x, y)")
        pos = tuple(_finite(f"pos[{i}]", p, -50.0, 50.0) for i, p in enumerate(self.pos))
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "pos", pos)
        object.__setattr__(self, "yaw", _finite("yaw", self.yaw, -2 * math.pi, 2 * math.pi))
        object.__setattr__(self, "marker_id", _marker("marker_id", self.marker_id))
        if self.name and not self.name.replace("_", "").isalnum():
            raise ValueError(f"name must be alphanumeric/underscore, got {self.name!r}")


@dataclass(frozen=True)
class Obstacle(_Object):
    """Collidable object (see ``_Object`` for the fields)."""


@dataclass(frozen=True)
class Target(_Object):
    """Goal object; visual only unless ``solid``."""

    solid: bool = False


def _objects(value) -> tuple:
    objs = tuple(value)
    for i, o in enumerate(objs):
        if not isinstance(o, _Object):
            raise ValueError(f"objects[{i}] must be an Obstacle or Target, got {o!r}")
    return objs


@dataclass(frozen=True)
class Flat:
    """Plane floor, sliding friction 1.0 (``model.FLOOR_FRICTION``), plus optional objects."""

    objects: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "objects", _objects(self.objects))


@dataclass(frozen=True)
class Slope:
    """Floor tilted by ``degrees`` about world y; > 0 is uphill towards +x (crawl direction)."""

    degrees: float = 0.0
    objects: tuple = ()

    def __post_init__(self):
        d = _finite("degrees", self.degrees, -MAX_SLOPE_DEG, MAX_SLOPE_DEG)
        object.__setattr__(self, "degrees", d)
        object.__setattr__(self, "objects", _objects(self.objects))


# ----------------------------------------------------------------------------- drums
@dataclass(frozen=True)
class Drum:
    """A drum (cylinder, head on top) or a pedal (box under a foot).

    Drum ``pos`` = head centre (x, y, z) relative to the ``root_link`` origin (x forward, y left,
    z up) [m].  Pedals are placed under the named foot (``foot`` = "left"/"right"), ``gap``
    below its sole, and ``pos`` is ignored.
    """

    name: str
    kind: str = "drum"
    pos: tuple[float, float, float] = (0.5, 0.0, -0.1)
    radius: float = 0.12
    depth: float = 0.12
    marker_id: int = 0
    foot: str = ""
    gap: float = 0.03

    def __post_init__(self):
        if not self.name or not self.name.replace("_", "").isalnum():
            raise ValueError(f"name must be alphanumeric/underscore, got {self.name!r}")
        if self.kind not in ("drum", "pedal"):
            raise ValueError(f"kind must be 'drum' or 'pedal', got {self.kind!r}")
        if len(self.pos) != 3:
            raise ValueError("pos must be (x, y, z)")
        pos = tuple(_finite(f"pos[{i}]", p, -2.0, 2.0) for i, p in enumerate(self.pos))
        object.__setattr__(self, "pos", pos)
        object.__setattr__(self, "radius", _finite("radius", self.radius, 0.02, 0.5))
        object.__setattr__(self, "depth", _finite("depth", self.depth, 0.01, 0.6))
        object.__setattr__(self, "gap", _finite("gap", self.gap, 0.0, 0.1))
        object.__setattr__(self, "marker_id", _marker("marker_id", self.marker_id))
        if self.kind == "pedal" and self.foot not in ("left", "right"):
            raise ValueError(f"foot must be 'left' or 'right' for a pedal, got {self.foot!r}")


DEFAULT_DRUMS: tuple[Drum, ...] = (
    Drum("snare", pos=(0.60, -0.10, -0.05), radius=0.08, depth=0.10, marker_id=10),
    Drum("tom", pos=(0.60, 0.10, -0.05), radius=0.075, depth=0.10, marker_id=11),
    Drum("crash", pos=(0.56, 0.30, 0.10), radius=0.08, depth=0.02, marker_id=12),
    Drum("ride", pos=(0.56, -0.30, 0.10), radius=0.08, depth=0.02, marker_id=13),
    Drum("hihat", kind="pedal", foot="left", marker_id=14),
    Drum("bass", kind="pedal", foot="right", marker_id=15),
)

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
MARKER_RATIO = 1.0  # marker side / drum radius
# marker cards stand on the far rim, facing the robot's eyes: normal (-cos 35, 0, sin 35)
MARKER_QUAT = (math.cos(math.radians(-27.5)), 0.0, math.sin(math.radians(-27.5)), 0.0)
SHELL_RGBA = (0.55, 0.1, 0.1, 1.0)
# drum heads as damped pads (an electronic drum's rubber/mesh): MuJoCo's default (0.02, 1) let a
# stick bounce off and strike again ~70 ms later in a third of the strokes
HEAD_SOLREF = (0.02, 4.0)
RIM_WIDTH = 0.015
"""The outer 1.5 cm of a drum (m) is its rim, the hoop of an electronic drum's dual-zone pad: a
stick landing there sounds the rim, not the head, and is not a hit of the drum."""
WRIST_KP = 100.0  # wrist position gain on the drum stand [N m/rad] (floor model: 20)
WRIST_KV = 2.0  # wrist damping gain on the drum stand [N m s/rad] (floor model: 0.5)


@dataclass(frozen=True)
class DrumStand:
    """Fixed-base drumming world (see the module docstring)."""

    root_height: float = 0.6
    drums: tuple[Drum, ...] = field(default=DEFAULT_DRUMS)
    stick_length: float = 0.3

    def __post_init__(self):
        object.__setattr__(self, "root_height", _finite("root_height", self.root_height, 0.45, 1.5))
        length = _finite("stick_length", self.stick_length, 0.1, 0.6)
        object.__setattr__(self, "stick_length", length)
        drums = tuple(self.drums)
        names = [d.name for d in drums]
        for i, d in enumerate(drums):
            if not isinstance(d, Drum):
                raise ValueError(f"drums[{i}] must be a Drum, got {d!r}")
        if len(set(names)) != len(names):
            raise ValueError(f"drums: duplicate names {names}")
        object.__setattr__(self, "drums", drums)


World = Flat | Slope | DrumStand


# ----------------------------------------------------------------------------- aruco
def aruco_png(marker_id: int, pixels: int = 240) -> Path:
    """PNG of ArUco marker ``marker_id`` (DICT_4X4_50) with a white border, in the cache."""
    import cv2

    marker_id = _marker("marker_id", marker_id)
    out = _m.cache_dir() / "aruco" / f"{ARUCO_DICT.lower()}_{marker_id}_{pixels}.png"
    if out.exists():
        return out
    dic = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, ARUCO_DICT))
    inner = pixels * 3 // 4
    img = cv2.aruco.generateImageMarker(dic, marker_id, inner)
    pad = (pixels - inner) // 2
    img = cv2.copyMakeBorder(img, pad, pixels - inner - pad, pad, pixels - inner - pad,
                             cv2.BORDER_CONSTANT, value=255)  # fmt: skip
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(f".{os.getpid()}.tmp.png")
    cv2.imwrite(str(tmp), cv2.cvtColor(img, cv2.COLOR_GRAY2BGR))
    tmp.replace(out)
    return out


def _marker_material(spec: mujoco.MjSpec, marker_id: int) -> str:
    name = f"aruco_{marker_id}"
    if spec.material(name) is None:
        tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_CUBE,
                               file=str(aruco_png(marker_id)))  # fmt: skip
        mat = spec.add_material(name=name)
        mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    return name


# ----------------------------------------------------------------------------- geometry
def _slope_quat(degrees: float) -> np.ndarray:
    """Rotation about world y by -degrees: maps +z to the uphill-towards-+x floor normal."""
    a = -math.radians(degrees)
    return np.array([math.cos(a / 2), 0.0, math.sin(a / 2), 0.0])


def floor_normal(model: mujoco.MjModel) -> np.ndarray:
    """Unit normal of the floor plane in world coordinates."""
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, model.geom_quat[model.geom("floor").id])
    return mat.reshape(3, 3)[:, 2].copy()


def _floor_height(degrees: float, x: float) -> float:
    return x * math.tan(math.radians(degrees))


def _add_object(spec: mujoco.MjSpec, obj: _Object, index: int, degrees: float) -> None:
    kind = "target" if isinstance(obj, Target) else "obstacle"
    name = obj.name or f"{kind}_{index}"
    x, y = obj.pos
    sx, sy, sz = obj.size
    tilt = _slope_quat(degrees)
    yawq = np.array([math.cos(obj.yaw / 2), 0, 0, math.sin(obj.yaw / 2)])
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, tilt, yawq)
    normal = np.array([-math.sin(math.radians(degrees)), 0.0, math.cos(math.radians(degrees))])
    base = np.array([x, y, _floor_height(degrees, x)])
    body = spec.worldbody.add_body(name=name, pos=base + normal * sz / 2, quat=quat)
    solid = not isinstance(obj, Target) or obj.solid
    if obj.shape == "box":
        gtype, size = mujoco.mjtGeom.mjGEOM_BOX, [sx / 2, sy / 2, sz / 2]
    else:
        gtype, size = mujoco.mjtGeom.mjGEOM_CYLINDER, [sx / 2, sz / 2, 0.0]
    body.add_geom(
        name=f"{name}_geom", type=gtype, size=size, material=_marker_material(spec, obj.marker_id),
        contype=1 if solid else 0, conaffinity=1 if solid else 0,
        friction=list(_m.FLOOR_FRICTION),
    )  # fmt: skip


def _set_posture_qpos(model, data, posture):
    for name, val in posture.items():
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = val


def _add_drumstand(spec: mujoco.MjSpec, world: DrumStand) -> None:
    spec.delete(spec.joint("root"))
    root = spec.body("root_link")
    root.pos = [0.0, 0.0, world.root_height]
    root.quat = [0.0, 0.0, 0.0, 1.0]  # root x backward -> faces world +x
    # kinematics of the drumming posture, to place sticks and pedals
    m0 = spec.compile()
    d0 = mujoco.MjData(m0)
    _set_posture_qpos(m0, d0, DRUM_POSTURE)
    mujoco.mj_kinematics(m0, d0)
    sdir = np.asarray(STICK_DIR_WORLD) / np.linalg.norm(STICK_DIR_WORLD)
    for side, limb in (("left", "left_arm"), ("right", "right_arm")):
        hb = m0.body(_m._PAD_BODY[limb]).id
        rot = d0.xmat[hb].reshape(3, 3)
        grip = m0.geom_pos[m0.geom(f"pad_{limb}").id]  # palm centre, hand frame
        ldir = rot.T @ sdir
        # stick axis through a point 2.5 cm above the palm (inside the closed fist)
        palm_n = _quat2mat(m0.geom_quat[m0.geom(f"pad_{limb}").id])[:, 2]  # outward palm normal
        start = grip - palm_n * 0.025 - ldir * STICK_BACK
        end = start + ldir * world.stick_length
        hand = spec.body(_m._PAD_BODY[limb])
        hand.add_geom(
            name=f"stick_{side}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[*start, *end],
            size=[0.01, 0, 0], mass=0.05, rgba=[0.85, 0.7, 0.45, 1.0], group=2,
            friction=[0.6, 0.005, 0.0001],
        )  # fmt: skip
        hand.add_site(name=f"stick_tip_{side}", pos=end, size=[0.012, 0, 0])
    for side, foot in (("left", "l_foot"), ("right", "r_foot")):
        g = m0.geom(f"{foot}_sole").id
        zloc = _quat2mat(m0.geom_quat[g])[:, 2] * m0.geom_size[g][2]  # half thickness, body
        down = d0.xmat[m0.body(foot).id].reshape(3, 3) @ zloc  # the same vector in the world
        local = m0.geom_pos[g] + (zloc if down[2] < 0 else -zloc)  # centre of the lower face
        spec.body(foot).add_site(name=f"sole_{side}", pos=local, size=[0.01, 0, 0])
    for a in spec.actuators:
        if "wrist" in a.name:
            a.gainprm[0] = WRIST_KP
            a.biasprm[1] = -WRIST_KP
            a.biasprm[2] = -WRIST_KV
    wb = spec.worldbody
    origin = np.array([0.0, 0.0, world.root_height])
    for dr in world.drums:
        mat = _marker_material(spec, dr.marker_id)
        if dr.kind == "drum":
            top = origin + np.asarray(dr.pos)
            body = wb.add_body(name=dr.name, mocap=True, pos=top)
            body.add_geom(
                name=f"{dr.name}_shell", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[dr.radius, dr.depth / 2, 0], pos=[0, 0, -dr.depth / 2],
                rgba=list(SHELL_RGBA), solref=list(HEAD_SOLREF),
            )  # fmt: skip
            plate = marker_size(dr) / 0.75 / 2  # half side of the marker image (white border)
            body.add_geom(
                name=f"{dr.name}_marker", type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[plate, plate, 0.0005], pos=list(marker_offset(dr)), material=mat,
                quat=list(MARKER_QUAT), contype=0, conaffinity=0,
            )  # fmt: skip
            body.add_site(
                name=f"{dr.name}_head", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[dr.radius - RIM_WIDTH, 0.03, 0], rgba=[1, 1, 1, 0.2],
            )  # fmt: skip
            body.add_site(
                name=f"{dr.name}_pad", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[dr.radius + 0.01, 0.03, 0], rgba=[1, 1, 1, 0.1],
            )  # fmt: skip
            spec.add_sensor(
                name=f"pad_{dr.name}", type=mujoco.mjtSensor.mjSENS_TOUCH,
                objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{dr.name}_pad",
            )  # fmt: skip
        else:
            foot = "l_foot" if dr.foot == "left" else "r_foot"
            sole = d0.geom_xpos[m0.geom(f"{foot}_sole").id]
            ssize = m0.geom_size[m0.geom(f"{foot}_sole").id]
            top_z = sole[2] - ssize[2] - dr.gap
            half = np.array([0.10, 0.05, max(top_z, 0.02) / 2])
            body = wb.add_body(name=dr.name, mocap=True, pos=[sole[0], sole[1], top_z])
            body.add_geom(
                name=f"{dr.name}_shell", type=mujoco.mjtGeom.mjGEOM_BOX, size=half,
                pos=[0, 0, -half[2]], material=mat,
            )  # fmt: skip
            body.add_site(
                name=f"{dr.name}_head", type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[half[0] + 0.01, half[1] + 0.01, 0.015], rgba=[1, 1, 1, 0.2],
            )  # fmt: skip
        spec.add_sensor(
            name=f"drum_{dr.name}", type=mujoco.mjtSensor.mjSENS_TOUCH,
            objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{dr.name}_head",
        )  # fmt: skip
    spec.body("root_link").add_camera(
        name="front", pos=[-1.6, 0.0, 0.2], xyaxes=[0, -1, 0, 0.2, 0, 1],
    )  # fmt: skip


def _quat2mat(q) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(q, dtype=float))
    return mat.reshape(3, 3)


def _world_spec(world: World, robot: str) -> mujoco.MjSpec:
    spec = _m.robot_spec(robot)
    spec.modelname = f"iCub-{type(world).__name__}"
    if isinstance(world, (Flat, Slope)):
        degrees = world.degrees if isinstance(world, Slope) else 0.0
        spec.geom("floor").quat = _slope_quat(degrees)
        for i, obj in enumerate(world.objects):
            _add_object(spec, obj, i, degrees)
    elif isinstance(world, DrumStand):
        _add_drumstand(spec, world)
    else:
        raise TypeError(f"unknown world {world!r}")
    return spec


def _world_key(world: World, robot: str) -> str:
    h = hashlib.sha256()
    h.update(_m.model_key(robot).encode())
    h.update(WORLD_VERSION.encode())
    h.update(Path(__file__).read_bytes())
    h.update(repr(world).encode())
    return h.hexdigest()[:16]


def build_world(
    world: World, robot: str = "iCubGazeboV2_5", *, use_cache: bool = True
) -> mujoco.MjModel:
    """Compiled model of ``robot`` in ``world`` (cached as MJB in ``model.cache_dir()``)."""
    if not isinstance(world, (Flat, Slope, DrumStand)):
        raise TypeError(f"world must be Flat, Slope or DrumStand, got {world!r}")
    key = _world_key(world, robot)
    mjb = _m.cache_dir() / "worlds" / f"{robot}-{type(world).__name__}-{key}.mjb"
    if use_cache and mjb.exists():
        try:
            return mujoco.MjModel.from_binary_path(str(mjb))
        except Exception:  # corrupt cache: rebuild
            pass
    model = _world_spec(world, robot).compile()
    if use_cache:
        mjb.parent.mkdir(parents=True, exist_ok=True)
        tmp = mjb.with_suffix(f".{os.getpid()}.{time.monotonic_ns()}.tmp")
        mujoco.mj_saveModel(model, str(tmp), None)
        tmp.replace(mjb)
    return model


# ----------------------------------------------------------------------------- initial state
_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])


def _geom_points(model, data, g) -> np.ndarray:
    """Points whose lowest projection approximates the geom's extent (minus radius)."""
    t, size = model.geom_type[g], model.geom_size[g]
    pos, mat = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3)
    if t == mujoco.mjtGeom.mjGEOM_BOX:
        return (_CORNERS * size) @ mat.T + pos, 0.0
    if t == mujoco.mjtGeom.mjGEOM_CAPSULE:
        ax = mat[:, 2] * size[1]
        return np.stack([pos - ax, pos + ax]), size[0]
    return pos[None], size[0]


def lowest_point(model: mujoco.MjModel, data: mujoco.MjData, normal: np.ndarray,
                 geoms: list[int]) -> float:  # fmt: skip
    """Lowest extent (m) of ``geoms`` along ``normal`` (boxes, capsules, spheres)."""
    out = math.inf
    for g in geoms:
        points, radius = _geom_points(model, data, g)
        out = min(out, float((points @ normal).min()) - radius)
    return out


def _robot_geoms(model) -> list[int]:
    return [g for g in range(model.ngeom)
            if model.geom_contype[g] and model.body_rootid[model.geom_bodyid[g]] ==
            model.body("root_link").id]  # fmt: skip


def initial_state(
    model: mujoco.MjModel,
    world: World,
    settle: float = 0.0,
    posture: str = "all_fours",
    joints: Mapping[str, float] | None = None,
) -> mujoco.MjData:
    """MjData with the robot placed for ``world`` (position targets = posture).

    Flat/Slope: ``POSTURES["all_fours"]``; the trunk is pitched so that the hand pads and the
    knee pads lie in one plane (all four touch at once), rotated onto the slope, and the robot is
    set 2 mm above the floor along its normal, then simulated ``REST_S`` s with its posture
    held so that it starts at rest (time reset to 0).  ``posture="sitting"`` (flat floor
    only): upright, facing +x, seated 2 mm above the floor.  DrumStand: ``DRUM_START``.
    ``joints``: the joint angles (rad, by name) to place instead of ``POSTURES[posture]``.
    """
    data = mujoco.MjData(model)
    if posture not in ("all_fours", "sitting"):
        raise ValueError(f"posture: expected 'all_fours' or 'sitting', got {posture!r}")
    if isinstance(world, DrumStand):
        _set_posture_qpos(model, data, DRUM_START)
    elif posture == "sitting":
        if not isinstance(world, Flat):
            raise ValueError("posture: sitting is placed on the flat floor only")
        _place_sitting(model, data, POSTURES["sitting"] if joints is None else joints)
    elif isinstance(world, (Flat, Slope)):
        degrees = world.degrees if isinstance(world, Slope) else 0.0
        _place_all_fours(model, data, degrees, POSTURES["all_fours"] if joints is None else joints)
    else:
        raise TypeError(f"unknown world {world!r}")
    for i in range(model.nu):
        data.ctrl[i] = data.qpos[model.jnt_qposadr[model.actuator_trnid[i, 0]]]
    mujoco.mj_forward(model, data)
    if not isinstance(world, DrumStand):
        # the placement is only geometric: let the robot come to rest on the floor (it drops
        # and rocks for ~1.3 s from the placed pose), then start the clock at 0
        while data.time < REST_S:
            mujoco.mj_step(model, data)
        data.time = 0.0
        mujoco.mj_forward(model, data)
    while data.time < settle:
        mujoco.mj_step(model, data)
    return data


def _place_sitting(model, data, joints: Mapping[str, float]) -> None:
    data.qpos[:] = model.qpos0
    _set_posture_qpos(model, data, joints)
    data.qpos[3:7] = (0.0, 0.0, 0.0, 1.0)  # root x backward -> facing world +x, upright
    data.qpos[0:3] = 0.0
    mujoco.mj_kinematics(model, data)
    dist = lowest_point(model, data, np.array([0.0, 0.0, 1.0]), _robot_geoms(model))
    data.qpos[2] = -dist + 0.002


def _place_all_fours(model, data, degrees: float, joints: Mapping[str, float]) -> None:
    data.qpos[:] = model.qpos0
    _set_posture_qpos(model, data, joints)
    up = np.array([0.0, 0.0, 1.0])

    def segment_geoms(bodies):  # every colliding geom of the hands (or shins), pads included
        ids = {model.body(b).id for b in bodies}
        return [
            g for g in range(model.ngeom) if model.geom_bodyid[g] in ids and model.geom_contype[g]
        ]

    hands = segment_geoms(("l_hand", "r_hand"))
    knees = segment_geoms(("l_lower_leg", "r_lower_leg"))
    q0 = np.asarray(_m.ALL_FOURS_ROOT_QUAT, dtype=float)

    def orient(pitch):
        qp = np.array([math.cos(pitch / 2), 0, math.sin(pitch / 2), 0])
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, qp, q0)
        return q

    def diff(pitch):  # hands minus knees lowest height with the trunk pitched by `pitch`
        data.qpos[3:7] = orient(pitch)
        data.qpos[0:3] = 0.0
        mujoco.mj_kinematics(model, data)
        return lowest_point(model, data, up, hands) - lowest_point(model, data, up, knees)

    # bracket the trunk pitch that puts hands and knees at one height, then bisect
    grid = np.linspace(-1.2, 1.2, 25)
    vals = [diff(p) for p in grid]
    brackets = [k for k in range(len(grid) - 1) if vals[k] * vals[k + 1] <= 0]
    if not brackets:
        raise ValueError("posture: no trunk pitch puts both hands and knees on the floor")
    k = min(brackets, key=lambda k: abs(grid[k]))
    lo, hi = float(grid[k]), float(grid[k + 1])
    for _ in range(40):
        mid = (lo + hi) / 2
        if diff(lo) * diff(mid) <= 0:
            hi = mid
        else:
            lo = mid
    pitch = (lo + hi) / 2
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, _slope_quat(degrees), orient(pitch))
    data.qpos[3:7] = q
    data.qpos[0:3] = 0.0
    mujoco.mj_kinematics(model, data)
    normal = floor_normal(model)
    dist = lowest_point(model, data, normal, _robot_geoms(model))
    data.qpos[0:3] = normal * (-dist + 0.002)


# ----------------------------------------------------------------------------- drums at runtime
def _drum_names(model) -> list[str]:
    return [model.sensor(i).name[5:] for i in range(model.nsensor)
            if model.sensor(i).name.startswith("drum_")]  # fmt: skip


def drum_forces(model: mujoco.MjModel, data: mujoco.MjData) -> dict[str, float]:
    """Normal contact force [N] on each drum head / pedal top."""
    return {n: float(data.sensordata[model.sensor_adr[model.sensor(f"drum_{n}").id]])
            for n in _drum_names(model)}  # fmt: skip


def move_drum(
    model: mujoco.MjModel, data: mujoco.MjData, name: str, dx: float, dy: float, dz: float = 0.0
):
    """Shift drum/pedal ``name`` by (dx, dy) [m] in the world's horizontal plane (and by ``dz``
    up its stand)."""
    dx, dy = _finite("dx", dx, -1.0, 1.0), _finite("dy", dy, -1.0, 1.0)
    dz = _finite("dz", dz, -1.0, 1.0)
    mid = model.body_mocapid[model.body(name).id]
    if mid < 0:
        raise ValueError(f"{name!r} is not a movable drum")
    data.mocap_pos[mid, 0] += dx
    data.mocap_pos[mid, 1] += dy
    data.mocap_pos[mid, 2] += dz


def marker_offset(drum: Drum) -> np.ndarray:
    """Centre of ``drum``'s marker card relative to its head centre (world axes, m)."""
    return np.array([drum.radius, 0.0, 0.05])


def marker_size(drum: Drum) -> float:
    """Side (m) of the black square of ``drum``'s ArUco marker: on a drum a card of side
    ``MARKER_RATIO * radius`` (inside a white border); on a pedal's top 0.75 of the box's width
    (the cube texture's face)."""
    if drum.kind == "drum":
        return MARKER_RATIO * drum.radius
    return 0.75 * 0.10


class HitDetector:
    """Detect hits: a drum's contact force crossing ``threshold`` [N] upwards, with its time, once
    per contact.

    After a hit a drum is re-armed only when its force has dropped to ``REARM * threshold``,
    i.e. when the stick (or foot) has left it: one contact is one sound event, as on an
    electronic drum, whose trigger answers a strike, not a stick left lying on the head.  A stick
    that bounces off and strikes again is a second hit (``SimRobot.HIT_MASK`` then merges
    onsets within 30 ms, the module's retrigger mask).  (A bare level crossing counted a stick
    held on the head after a stroke by the Eq 1-2 freeze, its force wobbling between 0.75 and
    1.13 N, as new hits 0.16-0.29 s after the stroke: 19 extra hits in 30 s at 1 beat/s; a
    "rise by ``threshold``" rule still counted a held stick whose press crept from 1.0 to 2.4 N
    when the other arm leaned on the tom's rim.)

    ``zone="head"`` (the default) watches each drum's head and each pedal's top (the hits the
    robot hears); ``zone="rim"`` each drum's rim (pad minus head force), to count rim strikes.
    """

    REARM = 0.1
    """Fraction of ``threshold`` below which a drum counts as left (re-armed)."""

    def __init__(self, model: mujoco.MjModel, threshold: float = 1.0, zone: str = "head"):
        self.threshold = _finite("threshold", threshold, 0.0)
        if zone not in ("head", "rim"):
            raise ValueError(f"zone must be 'head' or 'rim', got {zone!r}")
        self.zone = zone
        self.names = _drum_names(model)
        if zone == "rim":
            self.names = [n for n in self.names if mujoco.mj_name2id(
                model, mujoco.mjtObj.mjOBJ_SENSOR, f"pad_{n}") >= 0]  # fmt: skip
        self._adr = np.array([model.sensor_adr[model.sensor(f"drum_{n}").id] for n in self.names],
                             dtype=int)  # fmt: skip
        self._pad = np.array([model.sensor_adr[model.sensor(f"pad_{n}").id] for n in self.names
                              ] if zone == "rim" else [], dtype=int)  # fmt: skip
        self._armed = np.ones(len(self.names), dtype=bool)
        self.hits: list[tuple[str, float, float]] = []

    def update(self, data: mujoco.MjData) -> list[tuple[str, float, float]]:
        """Call after each step; returns the new hits as (name, time, force)."""
        f = data.sensordata[self._adr]
        if self.zone == "rim":
            f = data.sensordata[self._pad] - f  # below 0 only by round-off: "left" either way
        armed = self._armed
        armed |= f <= self.REARM * self.threshold
        onset = armed & (f > self.threshold)
        if not onset.any():
            return []
        armed &= ~onset
        new = [(self.names[i], float(data.time), float(f[i])) for i in np.flatnonzero(onset)]
        self.hits.extend(new)
        return new


# ----------------------------------------------------------------------------- reachability
ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
              "wrist_prosup", "wrist_pitch", "wrist_yaw")  # fmt: skip


def reach_samples(
    model: mujoco.MjModel,
    side: str,
    n: int = 4000,
    seed: int = 0,
    joints: Iterable[str] = ARM_JOINTS,
) -> tuple[np.ndarray, np.ndarray]:
    """Sample arm joint angles uniformly within limits; returns (angles (n, k), tips (n, 3)).

    Other joints stay in ``DRUM_POSTURE``.
    """
    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    rng = np.random.default_rng(seed)
    names = [f"{side[0]}_{j}" for j in joints]
    jid = [model.joint(j).id for j in names]
    lim = model.jnt_range[jid]
    q = rng.uniform(lim[:, 0], lim[:, 1], size=(n, len(jid)))
    data = mujoco.MjData(model)
    _set_posture_qpos(model, data, DRUM_POSTURE)
    adr = model.jnt_qposadr[jid]
    site = model.site(f"stick_tip_{side}").id
    tips = np.empty((n, 3))
    for i in range(n):
        data.qpos[adr] = q[i]
        mujoco.mj_kinematics(model, data)
        tips[i] = data.site_xpos[site]
    return q, tips


def reach_ik(
    model: mujoco.MjModel,
    side: str,
    target,
    iters: int = 200,
    n_seed: int = 2000,
    seed: int = 0,
) -> tuple[dict[str, float], float]:
    """Arm joint angles (within limits) putting the ``side`` stick tip at ``target`` (world).

    Best of ``n_seed`` uniform samples refined by damped least squares with joint clipping.
    Returns ({joint: angle}, remaining distance [m]).
    """
    target = np.asarray(target, dtype=float)
    q, tips = reach_samples(model, side, n=n_seed, seed=seed)
    names = [f"{side[0]}_{j}" for j in ARM_JOINTS]
    jid = [model.joint(j).id for j in names]
    lim = model.jnt_range[jid]
    adr, dof = model.jnt_qposadr[jid], model.jnt_dofadr[jid]
    site = model.site(f"stick_tip_{side}").id
    data = mujoco.MjData(model)
    _set_posture_qpos(model, data, DRUM_POSTURE)
    x = q[int(np.argmin(np.linalg.norm(tips - target, axis=1)))].copy()
    jac = np.zeros((3, model.nv))
    for _ in range(iters):
        data.qpos[adr] = x
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        err = target - data.site_xpos[site]
        if np.linalg.norm(err) < 1e-4:
            break
        mujoco.mj_jacSite(model, data, jac, None, site)
        j = jac[:, dof]
        step = j.T @ np.linalg.solve(j @ j.T + 1e-4 * np.eye(3), err)
        x = np.clip(x + step, lim[:, 0], lim[:, 1])
    data.qpos[adr] = x
    mujoco.mj_kinematics(model, data)
    dist = float(np.linalg.norm(target - data.site_xpos[site]))
    return dict(zip(names, x.tolist(), strict=True)), dist
