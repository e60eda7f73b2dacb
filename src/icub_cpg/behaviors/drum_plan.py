"""Strokes for the drummer: where each drumming DoF is, IK of a stroke through a head, and the
contact lag learned from heard hits.

A stroke of a limb on a drum is two IK solutions (``robot.kinematics.solve``, mink in the
simulator): ``q_top``, the striking point ``top`` m above the head (or pedal), and ``q_bot``,
``depth`` m below it, so that a stroke really strikes.  The primitive's goal is their middle
and its amplitude per DoF half their difference; :attr:`Stroke.contact` is where along the
down-swing the striking point meets the head, found by forward kinematics.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from icub_cpg.behaviors.score import PARTS
from icub_cpg.robot.icub import LIMB_DOFS, LIMBS
from icub_cpg.robot.icub import PARTS as BODY_PARTS
from icub_cpg.robot.protocol import DrumInfo, InverseKinematics, Kinematics, Robot

PART_DOFS: dict[str, tuple[str, ...]] = {**LIMB_DOFS, "head": BODY_PARTS["head"]}
"""The drumming DoFs of each score part: 4 per limb, the 3 neck joints."""
FRAMES = {
    "left_arm": "stick_tip_left",
    "right_arm": "stick_tip_right",
    "left_leg": "sole_left",
    "right_leg": "sole_right",
}
"""The point of each limb that strikes (site names of the simulated kit)."""
ELBOW_OUT_JOINT: dict[str, str] = {
    arm: next(j for j in LIMB_DOFS[arm] if j.endswith("_shoulder_roll"))
    for arm in ("left_arm", "right_arm")
}
"""The joint that swings each elbow away from the body: shoulder roll (abduction)."""

ARM_TOP, ARM_DEPTH = 0.12, 0.03
"""Stick stroke (m): from 12 cm above the head to 3 cm below it (the head stops it)."""
PEDAL_TOP, PEDAL_DEPTH = 0.03, 0.03
"""Foot stroke (m): from 3 cm above the pedal (the rest posture's gap) to 3 cm into it."""
SPOT = 0.4
"""Fraction of a drum's radius, in [0, 1), by which each stick strikes off the head's centre
towards its own side (root y), so that two sticks can share a drum 2 * SPOT * radius apart."""
ELBOW_OUT = 0.6
"""Extra shoulder abduction (rad) of the IK seed for a drum across the body's midline: the
4-DoF arm keeps the elbow's swivel free, and this picks the elbow-out solution, clear of the
chest."""
REPLAN_DISTANCE = 0.003
"""A drum whose estimate moved farther than this (m) from a stroke's target gets a new stroke."""
IK_TOLERANCE = 0.003
"""An IK solution whose striking point is within this (m) of its target is accepted."""
IK_ATTEMPTS = 3
"""IK tries per stroke: the seeded one, then random seeds in the joint limits (rng 1, 2, ...)."""
CONTACT_SAMPLES = 64
"""Points along the down-swing at which the striking point's height is evaluated."""

SERVO_LAG = 0.03
"""Initial guess (s) of how late a contact comes after the target passes the head."""
TIMING_GAIN = 0.3
"""Default fraction, in [0, 1], of a heard timing error that corrects the learned lag."""
TIMING_WINDOW = 0.08
"""Only hits this close (s) to their beat correct the learned lag."""
LAG_RANGE = (-0.1, 0.2)
"""Bounds (s) of a learned lag: a few odd hits cannot move strokes a large part of a beat."""

StrokeKey = tuple[str, str, str]
"""A kind of stroke: (part, the part's previous beat, drum)."""


class ArmKinematics(Kinematics, InverseKinematics, Protocol):
    """Forward and inverse kinematics: what stroke planning needs."""


@dataclass(frozen=True)
class DrumJoints:
    """The drumming DoFs (``names``, the order of every per-DoF array) on one robot.

    ``idx``: each DoF's index in ``robot.joint_names``; ``part_idx``: score part -> indices
    into ``names``; ``lo``, ``hi``: the DoFs' joint limits (rad); ``q_start``: every joint of
    the robot at the start, inside its limits (rad).
    """

    names: tuple[str, ...]
    idx: np.ndarray
    part_idx: dict[str, np.ndarray]
    lo: np.ndarray
    hi: np.ndarray
    q_start: np.ndarray

    @classmethod
    def of(cls, robot: Robot, names: tuple[str, ...], q: np.ndarray) -> DrumJoints:
        """The drumming DoFs ``names`` of ``robot`` whose joint angles are ``q`` (rad)."""
        joint_names = list(robot.joint_names)
        idx = np.array([joint_names.index(j) for j in names])
        part_idx = {p: np.array([names.index(j) for j in PART_DOFS[p]]) for p in PARTS}
        lo, hi = np.asarray(robot.joint_limits, float).T
        q_start = np.clip(np.asarray(q, float), lo, hi)
        return cls(names, idx, part_idx, lo[idx], hi[idx], q_start)


@dataclass
class Stroke:
    """Primitive parameters for one limb playing one drum.

    ``goal`` (rad, one per DoF of the limb): the stroke's middle; ``delta`` (rad): its lowest
    point minus its middle (the top is ``goal - delta``); ``contact`` (cycles, in [0, 0.5]):
    from the striking point meeting the head to the lowest point; ``target``: the drum
    position (root frame, m) it was planned for; ``error`` (m): the IK's worst miss, top or
    bottom.
    """

    goal: np.ndarray
    delta: np.ndarray
    contact: float
    target: np.ndarray
    error: float

    @property
    def top(self) -> np.ndarray:
        """Joint angles (rad) at the top of the stroke, where a limb waits."""
        return self.goal - self.delta


@dataclass
class StrokePlanner:
    """Strokes of each (part, drum), planned by IK and re-planned when a drum moves."""

    kin: ArmKinematics
    joints: DrumJoints
    kit: Mapping[str, DrumInfo]
    strokes: dict[tuple[str, str], Stroke] = field(default_factory=dict)

    def stroke(self, part: str, drum: str, pos: np.ndarray) -> Stroke:
        """``part``'s stroke on ``drum`` whose head is now at ``pos`` (root frame, m)."""
        key = (part, drum)
        s = self.strokes.get(key)
        if s is not None and np.linalg.norm(s.target - pos) < REPLAN_DISTANCE:
            return s
        s = self.plan(part, drum, pos, None if s is None else s)
        self.strokes[key] = s
        return s

    def plan(self, part: str, drum: str, pos: np.ndarray, old: Stroke | None) -> Stroke:
        """A new stroke of ``part`` on ``drum`` at ``pos`` (m); IK seeded from ``old``'s top."""
        jn, kin = self.joints, self.kin
        target = pos
        frame = FRAMES[part]
        joints = PART_DOFS[part]
        pedal = self.kit[drum].kind == "pedal"
        top, depth = (PEDAL_TOP, PEDAL_DEPTH) if pedal else (ARM_TOP, ARM_DEPTH)
        ji = jn.idx[jn.part_idx[part]]
        seed = jn.q_start.copy()
        if not pedal:
            side = math.copysign(1.0, kin.point(jn.q_start, frame)[1])
            pos = pos + np.array([0.0, side * SPOT * self.kit[drum].radius, 0.0])
            if old is None and target[1] * side < 0.0 and part in ELBOW_OUT_JOINT:
                # across the midline: elbow out
                seed[jn.idx[jn.names.index(ELBOW_OUT_JOINT[part])]] += ELBOW_OUT
        if old is not None:
            seed[ji] = old.top
        up = np.array([0.0, 0.0, 1.0])
        best = None
        for attempt in range(IK_ATTEMPTS):
            if attempt:
                rng = np.random.default_rng(attempt)
                seed = jn.q_start.copy()
                seed[ji] = rng.uniform(jn.lo[jn.part_idx[part]], jn.hi[jn.part_idx[part]])
            q_top = kin.solve(frame, pos + top * up, seed, joints)
            q_bot = kin.solve(frame, pos - depth * up, q_top, joints)
            e = max(
                float(np.linalg.norm(kin.point(q_top, frame) - (pos + top * up))),
                float(np.linalg.norm(kin.point(q_bot, frame) - (pos - depth * up))),
            )
            if best is None or e < best[0]:
                best = (e, q_top, q_bot)
            if e < IK_TOLERANCE:
                break
        e, q_top, q_bot = best
        a, b = q_top[ji], q_bot[ji]
        goal, delta = (a + b) / 2, (b - a) / 2
        return Stroke(goal, delta, self._contact(part, goal, delta, pos), target.copy(), e)

    def _contact(self, part: str, goal: np.ndarray, delta: np.ndarray, pos: np.ndarray) -> float:
        """Cycles from the striking point crossing the head's height to the stroke's lowest
        point, along the down-swing ``q(th) = goal + delta cos(th)``, ``th`` from -pi to 0."""
        jn = self.joints
        ji = jn.idx[jn.part_idx[part]]
        frame = FRAMES[part]
        q = jn.q_start.copy()
        th = np.linspace(-math.pi, 0.0, CONTACT_SAMPLES)
        z = []
        for v in th:
            q[ji] = goal + delta * math.cos(v)
            z.append(self.kin.point(q, frame)[2] - pos[2])
        z = np.asarray(z)
        below = np.flatnonzero(z <= 0.0)
        if below.size and below[0] > 0:
            i = below[0]
            v = th[i - 1] + (th[i] - th[i - 1]) * z[i - 1] / (z[i - 1] - z[i])
        else:
            v = -math.pi / 2  # never crosses: take the middle of the down-swing
        return -v / (2 * math.pi)


@dataclass
class ContactTiming:
    """How late (s) a contact comes after the stroke's target passes the head, learned from
    heard hits: one lag per limb and one per kind of stroke (:data:`StrokeKey`).

    ``gain`` in [0, 1]: the fraction of a timing error that corrects a lag (0: no learning).
    A kind of stroke's first hits set its lag to their mean (gain ``1/n``), later ones move it
    by ``gain``; a kind not yet heard uses its limb's lag.
    """

    gain: float = TIMING_GAIN
    limb: dict[str, float] = field(default_factory=lambda: dict.fromkeys(LIMBS, SERVO_LAG))
    stroke: dict[StrokeKey, float] = field(default_factory=dict)
    count: dict[StrokeKey, int] = field(default_factory=dict)

    def lag(self, part: str, key: StrokeKey) -> float:
        """The lag (s) to allow for a stroke of kind ``key`` played by limb ``part``."""
        return self.stroke.get(key, self.limb[part])

    def observe(self, part: str | None, key: StrokeKey | None, err: float) -> None:
        """A hit of ``part`` came ``err`` s late (early < 0) for a beat of stroke kind ``key``;
        learn from it if it is within :data:`TIMING_WINDOW`."""
        if part in self.limb and self.gain > 0 and abs(err) < TIMING_WINDOW:
            self.learn(part, key, err)

    def learn(self, part: str, key: StrokeKey | None, err: float) -> None:
        """Correct the lags of ``part`` and of stroke kind ``key`` by a timing error ``err``
        (s, late > 0)."""
        lo, hi = LAG_RANGE
        if key is not None:
            n = self.count.get(key, 0) + 1
            self.count[key] = n
            lag = self.stroke.get(key, self.limb[part]) - max(self.gain, 1.0 / n) * err
            self.stroke[key] = float(np.clip(lag, lo, hi))
        self.limb[part] = float(np.clip(self.limb[part] - self.gain * err, lo, hi))
