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
   builder version and the MuJoCo version.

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
* Collision: the URDF collision meshes are replaced by one primitive per link fitted to the
  link's mesh vertices (principal-axis bounding box; capsule when the box is elongated, box
  otherwise).  The URDF foot-sole boxes are kept.  Meshes remain as visual geoms (group 1),
  primitives are in group 3.  Reason: convex-hull mesh collision of the 39 link meshes is slow
  and the hulls overlap heavily (119 self contacts at the zero posture).
* Self-contacts: MuJoCo already filters parent/child bodies.  In addition, contacts are
  excluded between bodies at most ``EXCLUDE_TREE_DISTANCE`` joints apart in the kinematic
  tree (fixed links merged) and between any bodies that overlap at the zero posture.  Distant
  limbs (e.g. hands vs thighs/shins, left vs right leg) still collide.  All links keep floor
  contact.
* Touch pads: a box collision geom on each palm (0.05 x 0.08 m, on ``l_hand``/``r_hand``)
  and on the front of each shin below the knee (0.02 x 0.17 m, on ``l_lower_leg``/
  ``r_lower_leg``), meant to lie on the faces that point down in ``PAD_REFERENCE_POSTURE``.
  Known bug, kept because the crawl's gains were tuned with it: the pad frame is built
  left-handed (across = normal x along), so the quaternion it becomes turns the pads 58-75
  deg away from facing the floor, and on the shins' capsules the face is snapped to one of
  two arbitrary radial axes, so the knee pads differ between the legs; this asymmetry is the
  crawl's right drift (``experiments/symmetric_model.py``).  ``ICUB_CPG_PADS=facing``
  builds them right (:func:`pad_mode`); the gait needs a new search on it (README).  The
  model has no MuJoCo ``touch`` sensors: the Robot backend (``sim/robot.py``,
  :class:`TouchReader`) reports as each limb's touch the ground reaction of the whole hand
  or shin, pad included, because in the crawling posture a loaded hand also meets the
  ground with its edge, where a pad-sized touch sensor read 0 N (earlier builds had one).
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

__all__ = [
    "ALL_FOURS_POSTURE",
    "DISTAL_BODIES",
    "JOINT_NAMES",
    "LIMBS",
    "ModelInfo",
    "TouchReader",
    "build_model",
    "cache_dir",
    "model_key",
    "pad_mode",
    "robot_spec",
    "urdf_path",
]

BUILDER_VERSION = "7"
TIMESTEP = 2e-3
IMPRATIO = 100.0
EFFORT_CAP = 40.0
EFFORT_PLACEHOLDER_MIN = 1000.0  # URDF efforts at or above this (or <= 0) are placeholders
FLOOR_FRICTION = (1.0, 0.005, 0.0001)
EXCLUDE_TREE_DISTANCE = 2

DISTAL_BODIES: tuple[str, ...] = ("l_hand", "r_hand", "l_lower_leg", "r_lower_leg")
"""The segment whose ground reaction is each limb's touch reading (LIMBS order)."""
_PAD_BODY = {
    "left_arm": "l_hand", "right_arm": "r_hand",
    "left_leg": "l_lower_leg", "right_leg": "r_lower_leg",
}  # fmt: skip
HAND_PAD_SIZE = (0.05, 0.08)  # across palm, along fingers [m]
KNEE_PAD_SIZE = (0.02, 0.17)  # across shin, along shin [m]
PAD_THICKNESS = 0.01
PAD_MODES = ("legacy", "facing")
GROUND_POINTS: dict[str, dict[str, tuple[str, tuple[float, float, float]]]] = {
    "legacy": {
        "left_arm": ("l_hand", (0.188, -0.009, 0.049)),
        "right_arm": ("r_hand", (-0.189, -0.009, 0.046)),
        "left_leg": ("l_lower_leg", (0.148, 0.012, -0.066)),
        "right_leg": ("r_lower_leg", (0.146, -0.030, -0.065)),
    },
    "facing": {
        "left_arm": ("l_hand", (0.167, -0.010, 0.012)),
        "right_arm": ("r_hand", (-0.164, -0.013, 0.020)),
        "left_leg": ("l_lower_leg", (0.072, -0.019, 0.019)),
        "right_leg": ("r_lower_leg", (0.071, 0.021, 0.019)),
    },
}
"""Where each limb meets the ground on all fours, for each pad mode: a frame and a point (m)
in it (``SimRobot.ground_points``).  Measured: the mean position of the floor contacts of
each hand and shin in its link's frame, default crawl, 20 s, seed 0, on the flat and on an
8 deg slope (the two agree within 7 mm, the facing pads' right hand within 13 mm).  The
crawler uses them, with the kinematics and the base orientation, to estimate the incline it
crawls on."""

# The all-fours posture the robot is placed in (rad); within the URDF limits.
ALL_FOURS_POSTURE: Mapping[str, float] = POSTURES["all_fours"]  # read-only
# The pads are fixed to the body: they are placed once, on the faces that point down in the
# 2010 crawling code's all-fours posture, whatever posture the robot is later put in.
PAD_REFERENCE_POSTURE: dict[str, float] = {
    **{f"{s}_shoulder_pitch": -1.2 for s in "lr"},
    **{f"{s}_shoulder_roll": 0.35 for s in "lr"},
    **{f"{s}_shoulder_yaw": 0.26 for s in "lr"},
    **{f"{s}_elbow": 0.42 for s in "lr"},
    **{f"{s}_hip_pitch": 1.4 for s in "lr"},
    **{f"{s}_hip_roll": 0.4 for s in "lr"},
    **{f"{s}_knee": -2.0 for s in "lr"},
}
# root_link orientation with the trunk horizontal, belly down, head towards world +x.
ALL_FOURS_ROOT_QUAT = (0.0, np.sqrt(0.5), 0.0, np.sqrt(0.5))


def _gains(joint: str) -> tuple[float, float, float]:
    """(kp [N m/rad], kv [N m s/rad], armature [kg m^2]) for a joint."""
    if "wrist" in joint:
        return 20.0, 0.5, 0.01
    if joint.startswith("neck"):
        return 30.0, 0.5, 0.01
    if "shoulder" in joint or "elbow" in joint:
        return 150.0, 3.0, 0.05
    return 200.0, 5.0, 0.05  # legs and torso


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


# ----------------------------------------------------------------------------- geometry helpers
def _mat2quat(mat: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(mat, dtype=float).ravel())
    return q


def _quat2mat(q) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(q, dtype=float))
    return mat.reshape(3, 3)


def _mesh_verts_body(model: mujoco.MjModel, geom: int) -> np.ndarray:
    mid = model.geom_dataid[geom]
    a, n = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
    v = model.mesh_vert[a : a + n].astype(float)
    return v @ _quat2mat(model.geom_quat[geom]).T + model.geom_pos[geom]


def _fit_primitive(verts: np.ndarray):
    """Principal-axis bounding box of ``verts``; capsule if elongated, else box.

    Returns (type, size, pos, quat) in the body frame.
    """
    mean = verts.mean(axis=0)
    _, vecs = np.linalg.eigh(np.cov((verts - mean).T))
    axes = vecs[:, ::-1].copy()  # columns: principal axes, largest variance first
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1
    proj = (verts - mean) @ axes
    # trim isolated protrusions (cables, screws): 1st-99th percentile of the vertex cloud
    lo, hi = np.percentile(proj, 1.0, axis=0), np.percentile(proj, 99.0, axis=0)
    half = (hi - lo) / 2
    # re-sort by extent so axis 0 is the longest
    order = np.argsort(-half)
    axes, lo, hi, half = axes[:, order], lo[order], hi[order], half[order]
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1
    center = mean + axes @ ((lo + hi) / 2)
    if half[0] > 1.6 * half[1]:
        radial = np.linalg.norm(proj[:, order[1:]] - ((lo + hi) / 2)[1:], axis=1)
        radius = min(float(np.percentile(radial, 90.0)), half[1])
        halflen = max(half[0] - radius, 1e-3)
        # capsule axis is the geom z axis
        mat = np.column_stack([axes[:, 1], axes[:, 2], axes[:, 0]])
        return mujoco.mjtGeom.mjGEOM_CAPSULE, [radius, halflen, 0.0], center, _mat2quat(mat)
    return mujoco.mjtGeom.mjGEOM_BOX, list(half), center, _mat2quat(axes)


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
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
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


def _set_qpos(model, data, posture, root_quat=(1, 0, 0, 0), root_pos=(0, 0, 0)):
    data.qpos[:] = model.qpos0
    data.qpos[0:3] = root_pos
    data.qpos[3:7] = root_quat
    for name, val in posture.items():
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = val


def _body_chain(model: mujoco.MjModel) -> dict[int, list[int]]:
    """Path from each weld group to the world: list of weld ids (jointed bodies)."""
    paths = {}
    for b in range(model.nbody):
        path, w = [], model.body_weldid[b]
        while w != 0:
            path.append(w)
            w = model.body_weldid[model.body_parentid[w]]
        paths[b] = path
    return paths


def _tree_distance(paths, b1: int, b2: int) -> int:
    p1, p2 = paths[b1], paths[b2]
    s2 = set(p2)
    for i, w in enumerate(p1):
        if w in s2:
            return i + p2.index(w)
    return len(p1) + len(p2)


def _build_spec(name: str) -> tuple[mujoco.MjSpec, dict]:
    urdf = urdf_path(name)
    limits = _urdf_limits(name)
    spec = _base_spec(urdf)
    model0 = spec.compile()
    report: dict = {"urdf": str(urdf)}

    # --- collision primitives replacing the collision meshes
    spec_geoms = list(spec.geoms)
    collision_meshes = []
    for gid, g in enumerate(spec_geoms):
        if g.type == mujoco.mjtGeom.mjGEOM_MESH and g.contype != 0:
            collision_meshes.append((gid, g))
    fitted = {}
    for gid, g in collision_meshes:
        body = model0.body(model0.geom_bodyid[gid]).name
        gtype, size, pos, quat = _fit_primitive(_mesh_verts_body(model0, gid))
        spec.delete(g)
        prim = spec.body(body).add_geom(
            name=f"{body}_col", type=gtype, size=size, pos=pos, quat=quat, group=3,
            rgba=[0.8, 0.3, 0.3, 0.3], density=0.0,
        )  # fmt: skip
        prim.mass = 0.0
        fitted[body] = (gtype, size)
    for g in spec.geoms:
        if g.type == mujoco.mjtGeom.mjGEOM_BOX and g.contype != 0 and not g.name:
            g.name = f"{g.parent.name}_sole"
            g.group = 3
    report["fitted"] = fitted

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

    # --- touch pads: on the side pointing down in the reference posture (with the legacy
    # pads only meant to be: their frame is left-handed, see the module docstring)
    facing = pad_mode() == "facing"
    model1 = spec.compile()
    data1 = mujoco.MjData(model1)
    _set_qpos(model1, data1, PAD_REFERENCE_POSTURE, ALL_FOURS_ROOT_QUAT)
    mujoco.mj_kinematics(model1, data1)
    for limb, body in _PAD_BODY.items():
        b = model1.body(body).id
        rot = data1.xmat[b].reshape(3, 3)
        down = rot.T @ np.array([0.0, 0.0, -1.0])  # world -z in body frame
        cg = model1.geom(f"{body}_col").id
        gmat = _quat2mat(model1.geom_quat[cg])
        gpos = model1.geom_pos[cg].copy()
        gsize = model1.geom_size[cg]
        if model1.geom_type[cg] == mujoco.mjtGeom.mjGEOM_CAPSULE:
            half_ext = np.array([gsize[0], gsize[0], gsize[1] + gsize[0]])
        else:
            half_ext = gsize.copy()
        local_down = gmat.T @ down  # in primitive frame
        across, along = HAND_PAD_SIZE if limb.endswith("arm") else KNEE_PAD_SIZE
        capsule = model1.geom_type[cg] == mujoco.mjtGeom.mjGEOM_CAPSULE
        if facing and capsule:
            # a capsule (the shins) has no faces: the pad lies on the side that points down,
            # i.e. world down with its component along the capsule axis (geom z) removed
            radial = np.array([local_down[0], local_down[1], 0.0])
            normal = gmat @ (radial / np.linalg.norm(radial))
            depth, along_ax = float(gsize[0]), 2
        else:
            n_ax = int(np.argmax(np.abs(local_down)))  # the face nearest to facing down
            normal = gmat[:, n_ax] * np.sign(local_down[n_ax])  # outward, body frame
            depth = float(half_ext[n_ax])
            along_ax = max((i for i in range(3) if i != n_ax), key=lambda i: half_ext[i])
        # pad runs along the longest in-plane axis of the primitive (fingers / shin), pushed to
        # the end nearest the body origin (wrist for the palm, knee for the shin)
        along_dir = gmat[:, along_ax]
        if np.dot(along_dir, -gpos) < 0:
            along_dir = -along_dir
        shift = max(half_ext[along_ax] - along / 2, 0.0)
        center = gpos + normal * depth + along_dir * shift
        if facing:  # (across, along, normal) right-handed: the pad's z is its normal
            across_dir = np.cross(along_dir, normal)
        else:  # the original, left-handed frame (see the module docstring)
            across_dir = np.cross(normal, along_dir)
        pad_rot = np.column_stack([across_dir, along_dir, normal])
        pquat = _mat2quat(pad_rot)
        pad_center = center + normal * (PAD_THICKNESS / 2 - 0.002)
        sb = spec.body(body)
        sb.add_geom(
            name=f"pad_{limb}", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[across / 2, along / 2, PAD_THICKNESS / 2], pos=pad_center, quat=pquat,
            rgba=[0.2, 0.6, 1.0, 1.0], density=0.0, group=2,
        )  # fmt: skip

    # --- cameras on the head (forward = +z_head, up = +y_head, left = +x_head)
    head = spec.body("head")
    for side, x in (("left", 0.034), ("right", -0.034)):
        head.add_camera(name=f"{side}_eye", pos=[x, 0.10, 0.08], quat=[0, 0, 1, 0], fovy=60.0)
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
    model2 = spec.compile()
    paths = _body_chain(model2)
    excl: set[tuple[str, str]] = set()
    col_bodies = sorted(
        {int(model2.geom_bodyid[g]) for g in range(model2.ngeom) if model2.geom_contype[g]} - {0}
    )
    for i, b1 in enumerate(col_bodies):
        for b2 in col_bodies[i + 1 :]:
            if model2.body_weldid[b1] == model2.body_weldid[b2]:
                continue
            if _tree_distance(paths, b1, b2) <= EXCLUDE_TREE_DISTANCE:
                excl.add((model2.body(b1).name, model2.body(b2).name))
    data2 = mujoco.MjData(model2)
    overlap = set()
    # zero posture, both raw (qpos = 0) and clipped to the joint limits (elbow >= 0.26 rad)
    clipped = {jn: float(np.clip(0.0, *limits[jn][:2])) for jn in JOINT_NAMES}
    for posture in ({}, clipped):
        _set_qpos(model2, data2, posture, root_pos=(0, 0, 2.0))
        mujoco.mj_forward(model2, data2)
        for c in data2.contact[: data2.ncon]:
            b1, b2 = model2.geom_bodyid[c.geom1], model2.geom_bodyid[c.geom2]
            if b1 and b2:
                overlap.add(tuple(sorted((model2.body(b1).name, model2.body(b2).name))))
    excl |= overlap
    report["excluded_by_tree"] = len(excl - overlap)
    report["excluded_by_overlap"] = sorted(overlap)
    for b1, b2 in sorted(excl):
        spec.add_exclude(bodyname1=b1, bodyname2=b2)
    return spec, report


def pad_mode() -> str:
    """How the touch pads are placed: ``$ICUB_CPG_PADS``, ``legacy`` (default) or ``facing``.

    ``legacy`` is the builder the crawl's gains were tuned on (pads in a left-handed frame,
    not facing the floor); ``facing`` puts each pad, in a right-handed frame, on the side of
    its hand or shin that points down in ``PAD_REFERENCE_POSTURE``, the same on both sides.
    """
    mode = os.environ.get("ICUB_CPG_PADS", "legacy") or "legacy"
    if mode not in PAD_MODES:
        raise ValueError(f"ICUB_CPG_PADS: expected one of {', '.join(PAD_MODES)}, got {mode!r}")
    return mode


def _cache_key(name: str) -> str:
    h = hashlib.sha256()
    pads = pad_mode()
    if pads != "legacy":  # (legacy keys stay what they were)
        h.update(pads.encode())
    h.update(urdf_path(name).read_bytes())
    h.update(str(urdf_path(name)).encode())
    h.update(BUILDER_VERSION.encode())
    h.update(mujoco.__version__.encode())
    h.update(Path(__file__).read_bytes())
    return h.hexdigest()[:16]


def model_key(name: str) -> str:
    """Cache key of the robot model ``name`` (changes with URDF, builder and MuJoCo version)."""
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
