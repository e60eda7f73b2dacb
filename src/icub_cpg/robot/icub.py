"""The iCub joint map: official joint names, parts, the seed's DoF sets, named postures.

Joint limits come from the official URDF of ``icub-models`` (:func:`urdf_joint_limits`); this
module parses XML only and imports no simulator.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import MappingProxyType

import numpy as np

from icub_cpg.data import load

PARTS: dict[str, tuple[str, ...]] = {
    "torso": ("torso_pitch", "torso_roll", "torso_yaw"),
    "head": ("neck_pitch", "neck_roll", "neck_yaw"),
    "left_arm": (
        "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",
        "l_wrist_prosup", "l_wrist_pitch", "l_wrist_yaw",
    ),
    "right_arm": (
        "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
        "r_wrist_prosup", "r_wrist_pitch", "r_wrist_yaw",
    ),
    "left_leg": (
        "l_hip_pitch", "l_hip_roll", "l_hip_yaw", "l_knee", "l_ankle_pitch", "l_ankle_roll",
    ),
    "right_leg": (
        "r_hip_pitch", "r_hip_roll", "r_hip_yaw", "r_knee", "r_ankle_pitch", "r_ankle_roll",
    ),
}  # fmt: skip
"""Body parts and their joints, in the iCub's own order."""

JOINT_NAMES: tuple[str, ...] = tuple(j for part in PARTS.values() for j in part)
"""The 32 revolute joints of iCubGazeboV2_5 / V2_7, official names."""

LIMBS: tuple[str, ...] = ("left_arm", "right_arm", "left_leg", "right_leg")
"""Limb order everywhere (the seed's Table 1)."""

DIAGONALS: tuple[tuple[str, str], ...] = (("left_arm", "right_leg"), ("right_arm", "left_leg"))
"""The limb pairs that touch down together in a trot."""

LIMB_DOFS: dict[str, tuple[str, ...]] = {limb: PARTS[limb][:4] for limb in LIMBS}
"""The 4 actively controlled joints per limb: shoulder pitch/roll/yaw + elbow, hip
pitch/roll/yaw + knee (the seed's crawling and drumming sets)."""

CRAWL_DOFS: tuple[str, ...] = (
    *(j for limb in LIMBS for j in LIMB_DOFS[limb]),
    *PARTS["torso"],
    *PARTS["head"],
)
"""The seed's 22 crawling DoFs: 4 per limb, 3 torso, 3 head."""

DRUM_DOFS: tuple[str, ...] = (*(j for limb in LIMBS for j in LIMB_DOFS[limb]), *PARTS["head"])
"""The seed's 19 drumming DoFs: 4 per limb and 3 in the head."""

VELOCITY_CAP = 5.0
"""Speed limit (rad/s) used where the URDF holds a placeholder (arms, torso, head say 50000)."""

PostureLike = str | Mapping[str, float]
"""A posture: a name of :data:`POSTURES`, or joint angles (rad) by joint name."""


def _read_postures() -> Mapping[str, Mapping[str, float]]:
    found = load("postures")["values"]
    out = {}
    for name, joints in found.items():
        unknown = [j for j in joints if j not in JOINT_NAMES]
        if unknown:
            raise ValueError(f"postures.yaml: {name}: unknown joint names {unknown}")
        out[name] = MappingProxyType({j: float(v) for j, v in joints.items()})
    return MappingProxyType(out)


POSTURES: Mapping[str, Mapping[str, float]] = _read_postures()
"""Named postures (rad), read-only, from the package's ``data/postures.yaml`` (its provenance
block says where each came from); joints not named stay at 0 (clipped into their limits).
To use another posture, pass its joint mapping where a posture is taken
(:func:`posture_vector`, ``SimRobot(posture_joints=...)``, ``Crawler(posture=...)``)."""


@dataclass(frozen=True)
class JointLimits:
    """Position and velocity limits of the 32 joints, in :data:`JOINT_NAMES` order."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


def urdf_path(model: str) -> Path:
    """The official URDF of an ``icub-models`` robot name."""
    import icub_models

    if model not in icub_models.get_robot_names():
        known = ", ".join(sorted(icub_models.get_robot_names()))
        raise ValueError(f"model: unknown iCub model {model!r} (known: {known})")
    return Path(icub_models.get_model_file(model))


@cache
def urdf_joint_limits(model: str = "iCubGazeboV2_5") -> JointLimits:
    """Limits of the 32 joints as the official URDF gives them (placeholder speeds capped)."""
    root = ET.parse(urdf_path(model)).getroot()
    found: dict[str, tuple[float, float, float, float]] = {}
    for j in root.findall("joint"):
        lim = j.find("limit")
        if j.get("type") == "revolute" and lim is not None:
            found[j.get("name", "")] = (
                float(lim.get("lower", "nan")),
                float(lim.get("upper", "nan")),
                float(lim.get("velocity", "nan")),
                float(lim.get("effort", "nan")),
            )
    missing = [n for n in JOINT_NAMES if n not in found]
    if missing:
        raise ValueError(f"model: the URDF of {model!r} lacks joints {missing}")
    arr = np.array([found[n] for n in JOINT_NAMES])
    vel = np.where((arr[:, 2] > 0) & (arr[:, 2] < 1000), arr[:, 2], VELOCITY_CAP)
    return JointLimits(lower=arr[:, 0], upper=arr[:, 1], velocity=vel, effort=arr[:, 3])


def posture_angles(posture: PostureLike) -> Mapping[str, float]:
    """The joint angles (rad, by joint name) of a posture given by name or as a mapping;
    an unknown name or joint raises ValueError."""
    if isinstance(posture, str):
        if posture not in POSTURES:
            known = ", ".join(POSTURES)
            raise ValueError(f"posture: unknown posture {posture!r} (known: {known})")
        return POSTURES[posture]
    unknown = [j for j in posture if j not in JOINT_NAMES]
    if unknown:
        raise ValueError(f"posture: unknown joint names {unknown}")
    for joint, value in posture.items():
        if not isinstance(value, int | float) or not math.isfinite(value):
            raise ValueError(f"posture: {joint}: expected a finite angle (rad), got {value!r}")
    return MappingProxyType({j: float(v) for j, v in posture.items()})


def posture_vector(posture: PostureLike, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """A posture (a name of :data:`POSTURES` or a joint mapping) as a full joint vector
    (JOINT_NAMES order), clipped into the limits."""
    q = np.zeros(len(JOINT_NAMES))
    for joint, value in posture_angles(posture).items():
        q[JOINT_NAMES.index(joint)] = value
    return np.clip(q, lower, upper)


def base_heading(quat: np.ndarray) -> np.ndarray:
    """Crawling direction (rad, about the vertical) of root-link quaternions (w, x, y, z),
    shape (4,) or (T, 4): the iCub's root link has its x axis pointing backwards."""
    w, x, y, z = np.asarray(quat, float).T
    return np.arctan2(-(2.0 * (x * y + w * z)), -(1.0 - 2.0 * (y * y + z * z)))


def indices(names: tuple[str, ...] | list[str]) -> np.ndarray:
    """Positions of joint names in :data:`JOINT_NAMES`."""
    unknown = [n for n in names if n not in JOINT_NAMES]
    if unknown:
        raise ValueError(f"joints: unknown joint names {unknown}")
    return np.array([JOINT_NAMES.index(n) for n in names], dtype=int)
