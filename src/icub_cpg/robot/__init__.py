"""The Robot protocol, the iCub joint map and postures, and the safety layer (no simulator)."""

from icub_cpg.robot.icub import (
    CRAWL_DOFS,
    DRUM_DOFS,
    JOINT_NAMES,
    LIMB_DOFS,
    LIMBS,
    PARTS,
    POSTURES,
    urdf_joint_limits,
)
from icub_cpg.robot.protocol import Reading, Robot
from icub_cpg.robot.safety import SafeRobot, SafetyReport

__all__ = [
    "CRAWL_DOFS",
    "DRUM_DOFS",
    "JOINT_NAMES",
    "LIMBS",
    "LIMB_DOFS",
    "PARTS",
    "POSTURES",
    "Reading",
    "Robot",
    "SafeRobot",
    "SafetyReport",
    "urdf_joint_limits",
]
