"""The iCub joint map: official joint names, parts, the seed's DoF sets, named postures.

Joint limits come from the official URDF of ``icub-models`` (:func:`urdf_joint_limits`); this
module parses XML only and imports no simulator.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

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

POSTURES: dict[str, dict[str, float]] = {
    # The 2010 crawling code's all-fours values (shoulder pitch -1.2, elbow 0.42, hip pitch
    # 1.4, torso straight) saturate this model's 40 N m torso pitch and shoulder pitch
    # actuators (40 % and 28 % of the time while crawling) and put 72 % of the weight on the
    # knees.  A first search (peak torque use) chose shoulder pitch -1.2, elbow 0.26, hip pitch
    # 0.8, torso pitch 0.2.  In that posture a knee sank 20 mm as it swung forward and a hand
    # rose 55 mm (``experiments/limb_arcs.py``: lowest point at -0.25/0/+0.25 rad along the
    # swing): knees dragged through the end of swing (35-42 % of their load carried in swing)
    # and landed early, hands landed late, so diagonal limbs touched down ~0.3 cycle apart
    # and the crawl stayed at 0.06 m/s.  The posture below was searched together with the
    # crawl parameters (``behaviors.crawl.CrawlParams``: 4 seeds on the flat, touch faults,
    # slope, push, turns); its knee arc is level (+16/+2/+4 mm) and the hand rises 33 mm.
    "all_fours": {
        "torso_pitch": 0.245,
        **{f"{s}_shoulder_pitch": -0.922 for s in "lr"},
        **{f"{s}_shoulder_roll": 0.505 for s in "lr"},
        **{f"{s}_shoulder_yaw": 0.26 for s in "lr"},
        **{f"{s}_elbow": 0.46 for s in "lr"},
        **{f"{s}_hip_pitch": 1.124 for s in "lr"},
        **{f"{s}_hip_roll": 0.417 for s in "lr"},
        **{f"{s}_hip_yaw": 0.0 for s in "lr"},
        **{f"{s}_knee": -2.0 for s in "lr"},
        "neck_pitch": 0.35,  # the original 0.4 is beyond this model's 0.384 rad limit
    },
    # seated on the floor, legs forward and apart, trunk leaning forward onto the hips
    "sitting": {
        "torso_pitch": 0.3,
        **{f"{s}_hip_pitch": 1.45 for s in "lr"},
        **{f"{s}_hip_roll": 0.35 for s in "lr"},
        **{f"{s}_knee": -0.3 for s in "lr"},
        **{f"{s}_shoulder_pitch": -0.3 for s in "lr"},
        **{f"{s}_shoulder_roll": 0.4 for s in "lr"},
        **{f"{s}_elbow": 0.5 for s in "lr"},
    },
}
"""Named postures (rad); joints not named stay at 0 (clipped into their limits)."""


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


def posture_vector(name: str, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """A named posture as a full joint vector (JOINT_NAMES order), clipped into the limits."""
    if name not in POSTURES:
        raise ValueError(f"posture: unknown posture {name!r} (known: {', '.join(POSTURES)})")
    q = np.zeros(len(JOINT_NAMES))
    for joint, value in POSTURES[name].items():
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
