"""The crawl's joint sets, derived from the joint names of :mod:`icub_cpg.robot.icub`.

Indices are positions in :data:`~icub_cpg.robot.icub.CRAWL_DOFS` (the network's DoFs) or in
:data:`~icub_cpg.robot.icub.LIMBS` (limb order: left_arm, right_arm, left_leg, right_leg).
"""

from __future__ import annotations

import numpy as np

from icub_cpg.robot.icub import CRAWL_DOFS, DIAGONALS, LIMBS


def _kind(limb: str) -> str:
    """``arm`` or ``leg``."""
    return limb.split("_")[1]


def _joint(limb: str, joint: str) -> str:
    """The official name of a limb's joint: ``_joint("left_leg", "hip_pitch")`` is
    ``l_hip_pitch``."""
    return f"{limb[0]}_{joint}"


_PITCH_JOINT = {"arm": "shoulder_pitch", "leg": "hip_pitch"}
"""The rhythmic joint of each kind of limb."""
_LIFTED = {"arm": ("shoulder_roll", "elbow"), "leg": ("hip_roll",)}
"""The joints each kind of limb lifts with its pitch oscillator (Eq 15 slaves)."""

PITCH = tuple(CRAWL_DOFS.index(_joint(limb, _PITCH_JOINT[_kind(limb)])) for limb in LIMBS)
"""The pitch oscillators (network DoFs) of the limbs, in LIMBS order."""
PITCH_SLICE = slice(PITCH[0], PITCH[-1] + 1, PITCH[1] - PITCH[0])
"""The same, as a slice (state views instead of copies)."""
assert tuple(range(len(CRAWL_DOFS))[PITCH_SLICE]) == PITCH, "pitch DoFs not evenly spaced"
STEER_DOFS = PITCH
"""The DoFs whose amplitudes the steering sets (a tuple: checked once by ``set_dofs``)."""

_SLAVES = [(CRAWL_DOFS.index(_joint(limb, j)), k, j)
           for k, limb in enumerate(LIMBS) for j in _LIFTED[_kind(limb)]]  # fmt: skip
SLAVE_DOFS = tuple(dof for dof, _, _ in _SLAVES)
"""The Eq 15 slaves (network DoFs): shoulder roll and elbow of each arm, hip roll of each leg."""
SLAVE_LIMBS = [k for _, k, _ in _SLAVES]
"""The limb (LIMBS index) whose pitch oscillator drives each of :data:`SLAVE_DOFS`."""
SLAVE_LIFT = tuple(f"lift_{j}" for _, _, j in _SLAVES)
"""The ``CrawlParams`` field giving each slave's lift at mid-swing."""
SLAVE_DOF_ARRAY, SLAVE_LIMB_ARRAY = np.array(SLAVE_DOFS), np.array(SLAVE_LIMBS)
"""The same as arrays (for indexing)."""

TORSO_ROLL = CRAWL_DOFS.index("torso_roll")
"""The DoF that steers."""
TORSO_ROLL_DOFS = (TORSO_ROLL,)

SIGN = np.ones(len(CRAWL_DOFS))
"""Joint angle = SIGN * oscillator output: -1 on hip pitch, so that swing (x decreasing) moves
the knee forward as it moves the hand forward on the shoulder."""
SIGN[[CRAWL_DOFS.index(_joint(limb, "hip_pitch")) for limb in LIMBS if _kind(limb) == "leg"]] = -1

ARMS = [k for k, limb in enumerate(LIMBS) if _kind(limb) == "arm"]
"""LIMBS indices of the arms."""
LEGS = [k for k, limb in enumerate(LIMBS) if _kind(limb) == "leg"]
"""LIMBS indices of the legs."""
OTHER_PAIR = {
    k: tuple(LIMBS.index(o) for o in next(d for d in DIAGONALS if limb not in d))
    for k, limb in enumerate(LIMBS)
}
"""Limb -> the limbs of the other diagonal pair (LIMBS indices)."""
START_PHASE = tuple(0.0 if limb in DIAGONALS[0] else 0.5 for limb in LIMBS)
"""Start phases (cycles): the first diagonal pair enters swing, the other stance (a trot)."""
SIDE_OF = tuple(0 if limb.startswith("left") else 1 for limb in LIMBS)
"""Each limb's side (0 left, 1 right), in LIMBS order: the steering scales a side's steps."""
SIDES = tuple(
    (LIMBS.index(f"{side}_arm"), LIMBS.index(f"{side}_leg")) for side in ("left", "right")
)
"""(hand limb, knee limb) of each side, for the incline estimate."""
