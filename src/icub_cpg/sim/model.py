"""MuJoCo model of the iCub built from the official ``icub-models`` URDF.

Pipeline (``build_model``)
--------------------------
1. ``icub_models.get_model_file(name)`` gives ``share/iCub/robots/<name>/model.urdf``.  All meshes
   it references are ``package://iCub/meshes/simmechanics/*.stl`` (binary STL, scale 0.001); the
   package also ships ``meshes/dae/*.dae`` but the URDFs do not use them, so no mesh conversion is
   needed.  ``package://iCub/`` is rewritten to the absolute ``share/iCub/`` folder, all
   ``<gazebo>`` and top-level ``<sensor>`` blocks are removed and a ``<mujoco><compiler
   balanceinertia="true" discardvisual="false" fusestatic="false" strippath="false"/></mujoco>``
   block is inserted.
2. The URDF is parsed into a ``mujoco.MjSpec`` and edited there: free joint on ``root_link``,
   floor, light, cameras, actuators, touch pads, collision primitives and contact exclusions.
3. The compiled model is cached as MJB (fast load) plus the MJCF text (for inspection) in
   ``$ICUB_CPG_CACHE`` (default ``~/.cache/icub-cpg``), keyed by a hash of the URDF text, the
   pad build, the builder's sources and version and the MuJoCo version.

Physics choices and their sources
---------------------------------
* Mass and inertia: URDF ``<inertial>`` (total 33.06 kg for iCubGazeboV2_5 / V2_7).
* Floor: plane, friction ``(1.0, 0.005, 0.0001)`` (sliding = 1.0 as in the original crawling
  simulation; torsional/rolling are the MuJoCo defaults), ``condim=3``.
* Integrator ``implicitfast`` (actuator damping ``kv`` treated implicitly), default timestep
  ``TIMESTEP`` = 2 ms (the project's physics step is 1-2 ms; see "Speed" below).
* Friction cone ``elliptic`` with ``impratio`` = 100 (``IMPRATIO``).  With the default
  pyramidal cone and impratio 1, MuJoCo's soft friction lets the loaded hands and knees creep
  (the all-fours torso sank 17-30 mm in 10 s with position targets held); with the elliptic cone
  and impratio 100 the creep is 0.3 mm in 10 s and the step is not slower (fewer constraint
  rows, Newton converges in ~1 iteration).  Solver Newton, iterations 100, ls_iterations 50
  (defaults; cutting them to 10/5 made the high-impratio solve diverge).
* Constraint Jacobian ``sparse`` (MuJoCo's ``auto`` picks dense below 60 DoFs; the iCub has
  38).  Same trajectories to the printed digits, and the crawl's step costs 54 instead of
  80 us (seed 1, 10 s, ``mjTIMER_STEP``; the solve dominates while crawling).

Speed (iCub holding all fours on the flat floor, physics only, one core of the 2-core dev VM,
``mj_step`` from Python): about 30 us per step, i.e. ~65x real time at 2 ms, ~100x at 3 ms.
The VM's speed varies by up to ~1.7x between runs (CPU time, not only wall time): with the
other core busy, 2 ms gave 36-62x; on a quiet machine 53-61x (measured again at 2 ms).
Tried and found within noise (< 10 %): disabling midphase, islands or robot self-collision,
CG/PGS solvers (PGS 2x slower), Euler integrator, fewer solver iterations (unstable, see
above), noslip (stops creep too but costs ~40 %).
* Joint damping: URDF ``<dynamics damping="1.0">`` for every joint (kept as is).
* Armature (reflected rotor inertia, iCub harmonic drives are ~1:100): 0.05 kg m^2 for
  legs/torso/shoulders/elbows, 0.01 kg m^2 for wrists and neck (assumed values, no URDF entry).
* Position actuators (``<position>`` with ``kp``, ``kv``), one per revolute joint, named like
  the joint.  ``ctrlrange`` = URDF ``<limit lower upper>``.  ``forcerange`` = URDF
  ``<limit effort>`` when it is a real value (legs: hip pitch 55.5 N m, other leg joints 37 N m);
  torso, neck and arm joints carry the placeholder ``effort="50000"`` in the URDF and are capped
  at ``EFFORT_CAP`` = 40 N m.  Gains (assumed, chosen to be stiff but below saturation for
  small errors): legs/torso kp=200 N m/rad kv=5; shoulders/elbows kp=150 kv=3;
  wrists kp=20 kv=0.5; neck kp=30 kv=0.5.
* Collision: one primitive per link fitted to the link's collision mesh, the URDF foot-sole
  boxes kept, self-contacts of near or overlapping bodies excluded (``sim.collision``).
  Meshes remain as visual geoms (group 1), primitives are in group 3.
* Touch pads: a box on each palm and on the front of each shin, facing the floor on all fours,
  mirror images left and right (``sim.pads``).  The model has no MuJoCo ``touch`` sensors:
  :class:`TouchReader` reports as each limb's touch the ground reaction of the whole hand or shin,
  pad included, because in the crawling posture a loaded hand also meets the ground with its edge,
  where a pad-sized touch sensor read 0 N (earlier builds had one).
* Cameras: the URDF has no eye links (``head_without_eyes`` configuration), so ``left_eye`` and
  ``right_eye`` are attached to the ``head`` link, 0.034 m left/right of the mid-plane (iCub eye
  baseline 68 mm), 0.10 m above the head frame origin, just in front of the face, looking
  along the head's forward axis.  ``track`` follows the root link from the side.

Frames: ``root_link`` has x backward, y to the robot's right, z up.
"""

from __future__ import annotations

import hashlib
import os
import re
import time
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from icub_cpg.robot.icub import JOINT_NAMES, LIMBS, POSTURES, urdf_joint_limits, urdf_path
from icub_cpg.sim import collision as _collision
from icub_cpg.sim import pads as _pads
from icub_cpg.sim import util as _util
from icub_cpg.sim.collision import add_self_exclusions, replace_meshes
from icub_cpg.sim.pads import (
    ALL_FOURS_ROOT_QUAT,
    GROUND_POINTS,
    PAD_REFERENCE_POSTURE,
    add_pads,
)

__all__ = [
    "ALL_FOURS_POSTURE",
    "ALL_FOURS_ROOT_QUAT",
    "DISTAL_BODIES",
    "GROUND_POINTS",
    "JOINT_NAMES",
    "LIMBS",
    "PAD_REFERENCE_POSTURE",
    "ModelInfo",
    "TouchReader",
    "build_model",
    "cache_dir",
    "model_key",
    "robot_spec",
    "urdf_path",
]

BUILDER_VERSION = "7"
TIMESTEP = 2e-3
IMPRATIO = 100.0
EFFORT_CAP = 40.0
EFFORT_PLACEHOLDER_MIN = 1000.0  # URDF efforts at or above this (or <= 0) are placeholders
FLOOR_FRICTION = (1.0, 0.005, 0.0001)
DISTAL_BODIES: tuple[str, ...] = ("l_hand", "r_hand", "l_lower_leg", "r_lower_leg")
"""The segment whose ground reaction is each limb's touch reading (LIMBS order)."""
# The all-fours posture the robot is placed in (rad); within the URDF limits.
ALL_FOURS_POSTURE: Mapping[str, float] = POSTURES["all_fours"]  # read-only


# (kp [N m/rad], kv [N m s/rad], armature [kg m^2]): assumed, stiff but below saturation for
# small errors; armature ~ reflected rotor inertia of the ~1:100 harmonic drives
WRIST_GAINS = (20.0, 0.5, 0.01)
NECK_GAINS = (30.0, 0.5, 0.01)
ARM_GAINS = (150.0, 3.0, 0.05)  # shoulders and elbows
LEG_GAINS = (200.0, 5.0, 0.05)  # legs and torso
OFFSCREEN_SIZE = (640, 480)  # largest offscreen render (video) [px]
EYE_HALF_BASELINE = 0.034  # eye camera offset from the head's mid-plane [m] (68 mm baseline)
EYE_POS = (0.10, 0.08)  # eye camera (up, forward) on the head frame [m]: in front of the face
EYE_FOVY = 60.0  # vertical field of view of the eye cameras [deg]


def _gains(joint: str) -> tuple[float, float, float]:
    """(kp [N m/rad], kv [N m s/rad], armature [kg m^2]) for a joint."""
    if "wrist" in joint:
        return WRIST_GAINS
    if joint.startswith("neck"):
        return NECK_GAINS
    if "shoulder" in joint or "elbow" in joint:
        return ARM_GAINS
    return LEG_GAINS


def cache_dir() -> Path:
    env = os.environ.get("ICUB_CPG_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "icub-cpg"


def _prepare_urdf(path: Path) -> str:
    share = path.parent.parent.parent  # .../share/iCub
    root = ET.parse(path).getroot()
    for tag in ("gazebo", "sensor"):
        for el in root.findall(tag):
            root.remove(el)
    for mesh in root.iter("mesh"):
        fn = mesh.get("filename", "")
        if not fn.startswith("package://iCub/"):
            raise ValueError(f"unexpected mesh uri {fn!r}")
        fn = str(share / fn[len("package://iCub/") :])
        if not fn.lower().endswith((".stl", ".obj", ".msh")):
            raise ValueError(f"mesh format not readable by MuJoCo: {fn}")
        mesh.set("filename", fn)
    mj = ET.SubElement(root, "mujoco")
    ET.SubElement(
        mj,
        "compiler",
        {
            "meshdir": str(share / "meshes"),
            "balanceinertia": "true",
            "discardvisual": "false",
            "fusestatic": "false",
            "strippath": "false",
        },
    )
    return ET.tostring(root, encoding="unicode")


def _urdf_limits(name: str) -> dict[str, tuple[float, float, float]]:
    lim = urdf_joint_limits(name)
    return {
        jn: (float(lim.lower[k]), float(lim.upper[k]), float(lim.effort[k]))
        for k, jn in enumerate(JOINT_NAMES)
    }


def _effort_limit(effort: float) -> float:
    if effort <= 0 or effort >= EFFORT_PLACEHOLDER_MIN:
        return EFFORT_CAP
    return effort


# ----------------------------------------------------------------------------- builder
def _base_spec(urdf: Path) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_string(_prepare_urdf(urdf))
    spec.modelname = "iCub"
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO
    spec.option.jacobian = mujoco.mjtJacobian.mjJAC_SPARSE
    spec.compiler.autolimits = True
    spec.visual.global_.offwidth, spec.visual.global_.offheight = OFFSCREEN_SIZE
    spec.body("root_link").add_freejoint(name="root")
    _prune_frames(spec)
    return spec


def _prune_frames(spec: mujoco.MjSpec) -> int:
    """Delete pure frame links (no joint, geom, mass or children: sensor/IMU/DH frames).

    The URDFs hold ~175 such links; removing them halves the kinematics cost per step.
    """
    removed = 0
    changed = True
    while changed:
        changed = False
        for body in list(spec.bodies):
            if body.name in ("world", "") or body == spec.worldbody:
                continue
            if body.joints or body.geoms or body.bodies or body.sites or body.cameras:
                continue
            if body.mass > 0:
                continue
            spec.delete(body)
            removed += 1
            changed = True
    return removed


def _build_spec(name: str) -> tuple[mujoco.MjSpec, dict]:
    urdf = urdf_path(name)
    limits = _urdf_limits(name)
    spec = _base_spec(urdf)
    model0 = spec.compile()
    report: dict = {"urdf": str(urdf)}
    report["fitted"] = replace_meshes(spec, model0)  # collision primitives for the meshes

    # --- joints and actuators
    for jn in JOINT_NAMES:
        lo, hi, effort = limits[jn]
        kp, kv, arm = _gains(jn)
        frc = _effort_limit(effort)
        j = spec.joint(jn)
        j.range = [lo, hi]
        j.armature = arm
        j.actfrcrange = [-frc, frc]
        a = spec.add_actuator(name=jn, target=jn, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.set_to_position(kp=kp, kv=kv)
        a.ctrlrange = [lo, hi]
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.forcerange = [-frc, frc]
        a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE

    add_pads(spec)

    # --- cameras on the head (forward = +z_head, up = +y_head, left = +x_head)
    head = spec.body("head")
    for side, x in (("left", EYE_HALF_BASELINE), ("right", -EYE_HALF_BASELINE)):
        head.add_camera(name=f"{side}_eye", pos=[x, *EYE_POS], quat=[0, 0, 1, 0], fovy=EYE_FOVY)
    spec.body("root_link").add_camera(
        name="track", mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM, pos=[0.0, -2.0, 0.3],
        xyaxes=[1, 0, 0, 0, 0.15, 1],
    )  # fmt: skip

    # --- world: floor, light
    wb = spec.worldbody
    tex = spec.add_texture(
        name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, rgb1=[0.2, 0.3, 0.4], rgb2=[0.1, 0.2, 0.3],
        width=512, height=512,
    )  # fmt: skip
    mat = spec.add_material(name="grid", texrepeat=[8, 8], reflectance=0.1)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    wb.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05], material="grid",
        friction=list(FLOOR_FRICTION), condim=3,
    )  # fmt: skip
    wb.add_light(
        name="sun",
        pos=[0, 0, 3],
        dir=[0, 0, -1],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        castshadow=1,
    )
    del tex, mat

    # --- self-collision exclusions
    report["excluded_by_tree"], report["excluded_by_overlap"] = add_self_exclusions(spec, limits)
    return spec, report


_BUILDERS = (_collision, _pads, _util)  # besides this file: the sources a model is built by


def _cache_key(name: str) -> str:
    h = hashlib.sha256()
    h.update(urdf_path(name).read_bytes())
    h.update(str(urdf_path(name)).encode())
    h.update(BUILDER_VERSION.encode())
    h.update(mujoco.__version__.encode())
    h.update(Path(__file__).read_bytes())
    for module in _BUILDERS:
        h.update(Path(module.__file__).read_bytes())
    return h.hexdigest()[:16]


def model_key(name: str) -> str:
    """Cache key of the robot model ``name`` (changes with URDF, builder and MuJoCo
    version)."""
    if not re.fullmatch(r"[A-Za-z0-9_\-]+", name):
        raise ValueError(f"bad robot name {name!r}")
    return _cache_key(name)


def robot_spec(name: str = "iCubGazeboV2_5") -> mujoco.MjSpec:
    """Editable ``MjSpec`` of the robot (plus floor), e.g. to add world elements.

    Loaded from the cached MJCF written by ``build_model`` (built first if missing).
    """
    key = model_key(name)
    xml = cache_dir() / f"{name}-{key}.xml"
    if not xml.exists():
        build_model(name)
    if xml.exists():
        return mujoco.MjSpec.from_string(xml.read_text())
    return _build_spec(name)[0]


def build_model(name: str = "iCubGazeboV2_5", *, use_cache: bool = True) -> mujoco.MjModel:
    """Return the MuJoCo model of the iCub ``name`` (an ``icub-models`` robot name)."""
    key = model_key(name)
    cdir = cache_dir()
    mjb = cdir / f"{name}-{key}.mjb"
    if use_cache and mjb.exists():
        try:
            return mujoco.MjModel.from_binary_path(str(mjb))
        except Exception:  # corrupt cache: rebuild
            pass
    spec, _ = _build_spec(name)
    model = spec.compile()
    if use_cache:
        cdir.mkdir(parents=True, exist_ok=True)
        tmp = mjb.with_suffix(f".{os.getpid()}.{time.monotonic_ns()}.tmp")
        mujoco.mj_saveModel(model, str(tmp), None)
        tmp.replace(mjb)
        (cdir / f"{name}-{key}.xml").write_text(spec.to_xml())
    return model


# ----------------------------------------------------------------------------- helpers
class TouchReader:
    """Each limb's touch in newtons: the normal force between its distal segment (hand or
    shin, pad included) and anything that is not the robot (floor, slope, obstacles)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.segment_limb = np.full(model.ngeom, -1)
        for k, body in enumerate(DISTAL_BODIES):
            self.segment_limb[model.geom_bodyid == model.body(body).id] = k
        root = model.body("root_link").id
        self.is_robot = model.body_rootid[model.geom_bodyid] == root
        self._limb_of = self.segment_limb.tolist()  # plain lists: a handful of contacts per
        self._robot = self.is_robot.tolist()  # step, where numpy's per-call cost dominates
        if model.opt.cone != mujoco.mjtCone.mjCONE_ELLIPTIC:
            raise ValueError("TouchReader needs the elliptic friction cone")

    def __call__(self, data: mujoco.MjData) -> np.ndarray:
        """Shape (4,), LIMBS order."""
        return np.array(self.forces(data))

    def forces(self, data: mujoco.MjData) -> list[float]:
        """The same as a list of 4 floats (what the robot's read-out needs every tick)."""
        out = [0.0, 0.0, 0.0, 0.0]
        if data.ncon == 0:
            return out
        limb_of, robot, force = self._limb_of, self._robot, data.efc_force
        for (g0, g1), adr in zip(data.contact.geom.tolist(), data.contact.efc_address.tolist(),
                                 strict=True):  # fmt: skip
            if limb_of[g0] >= 0 and not robot[g1]:
                k = limb_of[g0]
            elif limb_of[g1] >= 0 and not robot[g0]:
                k = limb_of[g1]
            else:
                continue
            if adr >= 0:  # with elliptic cones a contact's first row is its normal force
                out[k] += float(force[adr])
        return out


@dataclass(frozen=True)
class ModelInfo:
    """Static facts about a built iCub model (indices refer to ``model``)."""

    joint_names: tuple[str, ...]
    joint_limits: np.ndarray  # (32, 2) rad
    force_limits: np.ndarray  # (32,) N m, actuator forcerange upper bound
    qpos_adr: np.ndarray  # (32,)
    dof_adr: np.ndarray  # (32,)
    actuator_ids: np.ndarray  # (32,) actuator index per joint in joint_names order
    floor_geom: int
    torso_geoms: tuple[int, ...]  # collision geoms of root_link, torso_1/2 and chest
    head_geoms: tuple[int, ...]  # collision geoms of head
    total_mass: float

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> ModelInfo:
        jids = [model.joint(n).id for n in JOINT_NAMES]
        aids = np.array([model.actuator(n).id for n in JOINT_NAMES])

        def col_geoms(bodies):
            bids = {model.body(b).id for b in bodies}
            return tuple(
                g for g in range(model.ngeom)
                if model.geom_bodyid[g] in bids and model.geom_contype[g] != 0
            )  # fmt: skip

        def ro(a):
            a = np.array(a)
            a.setflags(write=False)
            return a

        return cls(
            joint_names=JOINT_NAMES,
            joint_limits=ro(model.jnt_range[jids]),
            force_limits=ro(model.actuator_forcerange[aids, 1]),
            qpos_adr=ro(model.jnt_qposadr[jids]),
            dof_adr=ro(model.jnt_dofadr[jids]),
            actuator_ids=ro(aids),
            floor_geom=model.geom("floor").id,
            torso_geoms=col_geoms(["root_link", "torso_1", "torso_2", "chest"]),
            head_geoms=col_geoms(["head"]),
            total_mass=float(model.body_subtreemass[0]),
        )
