"""Worlds around the iCub model: flat floor, slope, marker objects, drum stand.

World options are frozen dataclasses, validated on construction (``ValueError`` naming the
field).  ``build_world(world)`` returns a compiled ``mujoco.MjModel``; ``initial_state(model,
world)`` an ``MjData`` with the robot placed.

* ``Flat(objects=(), mark=False)``: the robot model's plane floor, sliding friction 1.0
  (torsional 0.005, rolling 0.0001, ``condim`` 3; see ``model.FLOOR_FRICTION``).  ``mark``:
  a reach target drawn in the world, a red disc of radius ``MARK_RADIUS`` (the reach
  tolerance) on a mocap body ``reach_mark``, visual only (contype 0), that
  ``SimRobot.set_mark`` moves (it starts 1 m under the floor, out of sight).
* ``Slope(degrees, objects=())``: the same floor rotated about world y so that the height grows
  along +x (the crawling direction of ``initial_state``) for ``degrees`` > 0 (uphill).
  Range [-20, 20] deg.  The floor normal is ``(-sin a, 0, cos a)`` (``sim.floor``).
* ``Obstacle`` / ``Target``: static box or cylinder standing on the floor at ``pos`` (x, y), with
  an ArUco marker (``cv2.aruco`` DICT_4X4_50, id ``marker_id``; ``sim.aruco``) on its top and
  sides.  Bodies are named ``obstacle_<i>`` / ``target_<i>`` (or ``name``).  Obstacles are
  collidable, targets are visual only (contype 0) unless ``solid=True``.  With ``marker_side``
  > 0 a box is plain grey and carries square marker plates of that side on its four vertical
  faces, ``floor.PLATE_LIFT`` above the floor (low: the eyes on all fours look down, see
  ``docs/scenario.md``), so that every face shows an undistorted square marker.
* ``DrumStand(...)``: fixed-base drumming (built by ``sim.drumstand``, played through
  ``sim.drums``): the robot held at the hips, sticks in its hands, drums and pedals with
  ArUco markers and touch sensors.  Default layout ``DEFAULT_DRUMS`` (coordinates relative to
  the ``root_link`` origin, x forward, y left, z up; z is the top of the head):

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
  the head.  The root is at (0, 0, ``root_height`` = 0.6) and faces +x.

The models are cached in ``model.cache_dir()`` as MJB, keyed by the robot model key, the
sources of the world builders and ``repr(world)``; a warm ``build_world`` is a single MJB load.
"""

from __future__ import annotations

import hashlib
import math
import os
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import mujoco

from icub_cpg.sim import aruco, drums, drumstand, floor
from icub_cpg.sim import model as _m
from icub_cpg.sim.aruco import aruco_png, check_marker_id
from icub_cpg.sim.drums import HitDetector, drum_forces, marker_offset, marker_size, move_drum
from icub_cpg.sim.drumstand import DRUM_POSTURE, DRUM_START, RIM_WIDTH, add_drumstand
from icub_cpg.sim.floor import add_object, floor_normal, tilt_floor
from icub_cpg.sim.placement import lowest_point, place_all_fours, place_sitting
from icub_cpg.sim.util import finite, set_joints

__all__ = [
    "DEFAULT_DRUMS",
    "DRUM_POSTURE",
    "DRUM_START",
    "RIM_WIDTH",
    "Drum",
    "DrumStand",
    "Flat",
    "HitDetector",
    "Obstacle",
    "Slope",
    "Target",
    "World",
    "aruco_png",
    "build_world",
    "drum_forces",
    "floor_normal",
    "initial_state",
    "lowest_point",
    "marker_offset",
    "marker_size",
    "move_drum",
]

WORLD_VERSION = "1"
MAX_SLOPE_DEG = 20.0
REST_S = 2.0  # physics run by initial_state so that a floor robot starts at rest
# accepted ranges of the world options [m]: generous bounds that catch unit mistakes
OBJECT_SIZE = (0.01, 5.0)  # an object's extents: from a marker card to a wall
OBJECT_POS = (-50.0, 50.0)  # an object's (x, y): a room
DRUM_POS = (-2.0, 2.0)  # a drum head's centre rel. root: past the sticks' ~0.7 m reach
DRUM_RADIUS = (0.02, 0.5)
DRUM_DEPTH = (0.01, 0.6)
PEDAL_GAP = (0.0, 0.1)  # a pedal's top below its sole
ROOT_HEIGHT = (0.45, 1.5)  # the drummer's root link above the floor
STICK_LENGTH = (0.1, 0.6)
MARK_RADIUS = 0.02  # the reach mark's disc [m]: drawn the size of behaviors.reach.REACH_TOL
MARK_THICKNESS = 0.002  # [m]
MARK_RGBA = (0.9, 0.1, 0.1, 1.0)
_BUILDERS = (aruco, drums, drumstand, floor)  # besides this file: what a world's model holds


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
    marker_side: float = 0.0
    """0: the marker texture covers every face; > 0: square marker plates of this side (m) on
    the four vertical faces of a box (each face at least this wide, and this tall above
    ``floor.PLATE_LIFT``)."""

    def __post_init__(self):
        if self.shape not in ("box", "cylinder"):
            raise ValueError(f"shape must be 'box' or 'cylinder', got {self.shape!r}")
        if len(self.size) != 3:
            raise ValueError("size must have 3 entries")
        size = tuple(finite(f"size[{i}]", s, *OBJECT_SIZE) for i, s in enumerate(self.size))
        if self.shape == "cylinder" and size[0] != size[1]:
            raise ValueError("size: a cylinder needs size[0] == size[1] (diameter)")
        if len(self.pos) != 2:
            raise ValueError("pos must be (x, y)")
        pos = tuple(finite(f"pos[{i}]", p, *OBJECT_POS) for i, p in enumerate(self.pos))
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "pos", pos)
        object.__setattr__(self, "yaw", finite("yaw", self.yaw, -2 * math.pi, 2 * math.pi))
        object.__setattr__(self, "marker_id", check_marker_id("marker_id", self.marker_id))
        if self.name and not self.name.replace("_", "").isalnum():
            raise ValueError(f"name must be alphanumeric/underscore, got {self.name!r}")
        side = finite("marker_side", self.marker_side, 0.0, OBJECT_SIZE[1])
        object.__setattr__(self, "marker_side", side)
        if side > 0.0:
            if self.shape != "box":
                raise ValueError("marker_side: marker plates go on boxes only")
            if side > min(size[0], size[1]) or side + floor.PLATE_LIFT > size[2]:
                raise ValueError(f"marker_side: a {side} m plate does not fit on a face of "
                                 f"{size[0]} x {size[2]} m or {size[1]} x {size[2]} m")  # fmt: skip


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
    """Plane floor, sliding friction 1.0 (``model.FLOOR_FRICTION``), plus optional objects
    and an optional reach mark (``mark``, see the module docstring)."""

    objects: tuple = ()
    mark: bool = False

    def __post_init__(self):
        object.__setattr__(self, "objects", _objects(self.objects))


@dataclass(frozen=True)
class Slope:
    """Floor tilted by ``degrees`` about world y; > 0 is uphill towards +x (crawl direction)."""

    degrees: float = 0.0
    objects: tuple = ()

    def __post_init__(self):
        d = finite("degrees", self.degrees, -MAX_SLOPE_DEG, MAX_SLOPE_DEG)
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
        pos = tuple(finite(f"pos[{i}]", p, *DRUM_POS) for i, p in enumerate(self.pos))
        object.__setattr__(self, "pos", pos)
        object.__setattr__(self, "radius", finite("radius", self.radius, *DRUM_RADIUS))
        object.__setattr__(self, "depth", finite("depth", self.depth, *DRUM_DEPTH))
        object.__setattr__(self, "gap", finite("gap", self.gap, *PEDAL_GAP))
        object.__setattr__(self, "marker_id", check_marker_id("marker_id", self.marker_id))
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


@dataclass(frozen=True)
class DrumStand:
    """Fixed-base drumming world (see the module docstring)."""

    root_height: float = 0.6
    drums: tuple[Drum, ...] = field(default=DEFAULT_DRUMS)
    stick_length: float = 0.3

    def __post_init__(self):
        object.__setattr__(
            self, "root_height", finite("root_height", self.root_height, *ROOT_HEIGHT)
        )
        length = finite("stick_length", self.stick_length, *STICK_LENGTH)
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


# ----------------------------------------------------------------------------- build
def _world_spec(world: World, robot: str) -> mujoco.MjSpec:
    spec = _m.robot_spec(robot)
    spec.modelname = f"iCub-{type(world).__name__}"
    if isinstance(world, (Flat, Slope)):
        degrees = world.degrees if isinstance(world, Slope) else 0.0
        tilt_floor(spec, degrees)
        for i, obj in enumerate(world.objects):
            kind = "target" if isinstance(obj, Target) else "obstacle"
            solid = not isinstance(obj, Target) or obj.solid
            add_object(spec, obj, obj.name or f"{kind}_{i}", solid, degrees)
        if isinstance(world, Flat) and world.mark:
            _add_mark(spec)
    elif isinstance(world, DrumStand):
        add_drumstand(spec, world)
    else:
        raise TypeError(f"unknown world {world!r}")
    return spec


def _add_mark(spec: mujoco.MjSpec) -> None:
    """The reach mark: a visual disc on a mocap body, hidden under the floor until moved."""
    body = spec.worldbody.add_body(name="reach_mark", mocap=True, pos=[0.0, 0.0, -1.0])
    body.add_geom(
        name="reach_mark", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[MARK_RADIUS, MARK_THICKNESS / 2, 0.0], rgba=list(MARK_RGBA),
        contype=0, conaffinity=0, density=0.0, group=0,
    )  # fmt: skip


def _world_key(world: World, robot: str) -> str:
    h = hashlib.sha256()
    h.update(_m.model_key(robot).encode())
    h.update(WORLD_VERSION.encode())
    h.update(Path(__file__).read_bytes())
    for module in _BUILDERS:
        h.update(Path(module.__file__).read_bytes())
    h.update(repr(world).encode())
    return h.hexdigest()[:16]


def build_world(
    world: World, robot: str = "iCubGazeboV2_5", *, use_cache: bool = True
) -> mujoco.MjModel:
    """Compiled model of ``robot`` (``model.build_model``) in
    ``world`` (cached as MJB in ``model.cache_dir()``)."""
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
def initial_state(
    model: mujoco.MjModel,
    world: World,
    settle: float = 0.0,
    posture: str = "all_fours",
    joints: Mapping[str, float] | None = None,
) -> mujoco.MjData:
    """MjData with the robot placed for ``world`` (position targets = posture).

    Flat/Slope: on all fours, hands and knees on the floor (``sim.placement``), then simulated
    ``REST_S`` s with its posture held so that it starts at rest (time reset to 0), then
    ``settle`` s more.  ``posture="sitting"`` (flat floor only): upright, facing +x, seated on
    the floor.  DrumStand: ``DRUM_START``.
    ``joints``: the joint angles (rad, by name) to place instead of ``POSTURES[posture]``.
    """
    data = mujoco.MjData(model)
    if posture not in ("all_fours", "sitting"):
        raise ValueError(f"posture: expected 'all_fours' or 'sitting', got {posture!r}")
    if isinstance(world, DrumStand):
        set_joints(model, data, DRUM_START)
    elif posture == "sitting":
        if not isinstance(world, Flat):
            raise ValueError("posture: sitting is placed on the flat floor only")
        place_sitting(model, data, joints)
    elif isinstance(world, (Flat, Slope)):
        degrees = world.degrees if isinstance(world, Slope) else 0.0
        place_all_fours(model, data, degrees, joints)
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
