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

from icub_cpg.behaviors.score import NOD, PARTS, REST, Score
from icub_cpg.robot.icub import LIMB_DOFS, LIMBS
from icub_cpg.robot.icub import PARTS as BODY_PARTS
from icub_cpg.robot.protocol import Clearance, DrumInfo, InverseKinematics, Kinematics, Robot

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
"""Stick stroke (m): from at least 12 cm above the head to 3 cm below it (the head stops it).
An arm's strokes all start at one height, its hover plane: ``ARM_TOP`` above the highest head
it plays in the score (:meth:`StrokePlanner.for_score`), so that a stick moving from a low
drum to a high one (a snare to a cymbal) passes over the high one's edge, not under it."""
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
CLEAR_M = 0.01
"""Distances (m) between an arm and the rest of the body are measured up to this much."""
MEET_M = 0.0
"""An arm nearer than this (m: touching) to the rest of the body: a stroke whose arm meets it
(at its top or where its tip meets the head, the other limbs where they start) is planned
again from another IK seed, up to :data:`CLEAR_ATTEMPTS` seeds, the clearest kept (a clear
first answer is kept as before: a stroke re-planned from its old top stays near it); two
poses of a score whose arms meet cannot be played."""
STROKE_CLEAR_M = 0.01
"""A stroke is planned again (as for :data:`MEET_M`) while its arm comes nearer than this (m)
to the rest of the body at its top or where its tip meets the head: a margin for the servos'
tracking error (``docs/drumming.md``, History)."""
CLEAR_ATTEMPTS = 10
"""IK seeds tried for a stroke while its arm meets the body (the first :data:`IK_ATTEMPTS`
first)."""
ABDUCT_STEPS = (0.15, 0.3)
"""Extra shoulder abduction (rad) of the seeds tried, in turn, after the first one's answer
comes within :data:`STROKE_CLEAR_M` of the body, before random seeds: the elbow a little
further out, the arm's pose otherwise kept (``docs/drumming.md``, History)."""
PATH_SAMPLES = 4
"""Points checked along an arm's move from one beat's pose to the next (joint space)."""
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

ARMS = ("left_arm", "right_arm")
"""The score parts that hold sticks."""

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
    rise: float = ARM_TOP
    """Height (m) of the striking point above the head at the stroke's top."""
    clearance: float = math.inf
    """Smallest distance (m, at most ``CLEAR_M``) from the arm to the rest of the body at the
    stroke's top and where its tip meets the head, the other limbs at their start (``inf``
    when the kinematics cannot say)."""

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
    hover: dict[str, float] = field(default_factory=dict)
    """Per arm, the height (m, root frame) of its strokes' tops; an arm not named starts each
    stroke :data:`ARM_TOP` above its drum's head."""

    def for_score(self, score: Score) -> StrokePlanner:
        """A planner for ``score``: each arm's hover plane :data:`ARM_TOP` above the highest
        head (``kit`` heights) it plays; the strokes planned here that still apply are kept."""
        hover = {}
        for arm in ARMS:
            zs = [float(self.kit[d].pos[2]) for k in range(score.bar)
                  if (d := score.beat(arm, k)) in self.kit]  # fmt: skip
            if zs:
                hover[arm] = max(zs) + ARM_TOP
        kept = {k: s for k, s in self.strokes.items()
                if k[0] not in ARMS or hover.get(k[0]) == self.hover.get(k[0])}  # fmt: skip
        return StrokePlanner(self.kin, self.joints, self.kit, kept, hover)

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
        if not pedal and part in self.hover:
            top = max(top, self.hover[part] - float(pos[2]))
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
        clear = kin if isinstance(kin, Clearance) and part in ELBOW_OUT_JOINT else None
        best = None
        met = False
        first = seed.copy()
        steps = ABDUCT_STEPS if part in ELBOW_OUT_JOINT else ()
        for attempt in range(CLEAR_ATTEMPTS if clear is not None else IK_ATTEMPTS):
            if 0 < attempt <= len(steps):
                seed = first.copy()
                ni = jn.names.index(ELBOW_OUT_JOINT[part])
                seed[jn.idx[ni]] = min(seed[jn.idx[ni]] + steps[attempt - 1], jn.hi[ni])
            elif attempt:
                rng = np.random.default_rng(attempt - len(steps))
                seed = jn.q_start.copy()
                seed[ji] = rng.uniform(jn.lo[jn.part_idx[part]], jn.hi[jn.part_idx[part]])
            q_top = kin.solve(frame, pos + top * up, seed, joints)
            q_bot = kin.solve(frame, pos - depth * up, q_top, joints)
            e = max(
                float(np.linalg.norm(kin.point(q_top, frame) - (pos + top * up))),
                float(np.linalg.norm(kin.point(q_bot, frame) - (pos - depth * up))),
            )
            c = math.inf
            if clear is not None:  # at the top and where the tip meets the head (the head
                # stops the stick: the bottom, 3 cm below it, is never reached)
                q_head = _at_head(q_top, q_bot, top, depth)
                c = min(clear.clearance(q, part, CLEAR_M)[0] for q in (q_top, q_head))
            # the first seed whose answer hits the head and keeps clear of the body; else the
            # one that hits it clearest, else the nearest miss
            rank = (e < IK_TOLERANCE and c >= STROKE_CLEAR_M, e < IK_TOLERANCE,
                    min(c, CLEAR_M), -e)  # fmt: skip
            if best is None or rank > best[0]:
                best = (rank, e, c, q_top, q_bot)
            met = met or c < STROKE_CLEAR_M
            if rank[0] or (attempt + 1 >= IK_ATTEMPTS and not met):
                break  # (more seeds only while an answer met the body)
        _, e, c, q_top, q_bot = best
        a, b = q_top[ji], q_bot[ji]
        goal, delta = (a + b) / 2, (b - a) / 2
        contact = self._contact(part, goal, delta, pos)
        return Stroke(goal, delta, contact, target.copy(), e, top, c)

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


def _drum_near(score: Score, arm: str, beat: int, step: int) -> str | None:
    """The first drum ``arm`` plays from ``beat + step`` on, going ``step`` (+1 or -1) beats at
    a time round the bar; None if it plays none."""
    for k in range(1, score.bar + 1):
        b = score.beat(arm, beat + step * k)
        if b not in (REST, NOD):
            return b
    return None


def _q_with(planner: StrokePlanner, pose: Mapping[str, np.ndarray]) -> np.ndarray:
    jn = planner.joints
    q = jn.q_start.copy()
    for arm, v in pose.items():
        q[jn.idx[jn.part_idx[arm]]] = v
    return q


def wait_pose(
    score: Score, planner: StrokePlanner, pos: Mapping[str, np.ndarray], arm: str, beat: int
) -> np.ndarray:
    """Where ``arm`` (its DoFs, rad) waits on a rest at ``beat``: the top of the stroke of the
    next drum it plays, unless there it would meet (nearer than :data:`MEET_M`) the other arm
    playing on that beat (:func:`stroke_poses`); then the top of the previous drum's stroke,
    then the start pose, the first that does not meet it or else the clearest.  (An arm asked
    to wait where the other one plays crossed it: random scores 1, 12 and 15, which now pass.)"""
    jn = planner.joints
    start = jn.q_start[jn.idx[jn.part_idx[arm]]]
    nxt, prev = _drum_near(score, arm, beat, 1), _drum_near(score, arm, beat, -1)
    cands = [planner.stroke(arm, d, pos[d]).top for d in (nxt, prev) if d is not None]
    cands.append(start)
    other = ARMS[1 - ARMS.index(arm)]
    what = score.beat(other, beat)
    kin = planner.kin
    if what in (REST, NOD) or not isinstance(kin, Clearance):
        return cands[0]
    playing = stroke_poses(planner.stroke(other, what, pos[what]))
    best = None
    for c in cands:
        gap = min(kin.clearance(_q_with(planner, {arm: c, other: o}), arm, CLEAR_M)[0]
                  for o in playing)  # fmt: skip
        if gap >= MEET_M:
            return c
        if best is None or gap > best[0]:
            best = (gap, c)
    assert best is not None
    return best[1]


def arm_poses(
    score: Score, planner: StrokePlanner, pos: Mapping[str, np.ndarray], beat: int
) -> dict[str, list[np.ndarray]]:
    """Each arm's joint angles (its DoFs, rad) on ``beat`` of ``score``'s bar: a stroke's top
    and where it meets the head (:func:`stroke_poses`), or, on a rest, where it waits
    (:func:`wait_pose`)."""
    out = {}
    for arm in ARMS:
        what = score.beat(arm, beat)
        if what in (REST, NOD):
            out[arm] = [wait_pose(score, planner, pos, arm, beat)]
        else:
            out[arm] = list(stroke_poses(planner.stroke(arm, what, pos[what])))
    return out


def stroke_poses(s: Stroke) -> tuple[np.ndarray, np.ndarray]:
    """A stroke's top and the pose where its tip meets the head (the head stops the stick
    there: the bottom, :data:`ARM_DEPTH` below, is never reached), the limb's DoFs (rad)."""
    return s.top, _at_head(s.top, s.goal + s.delta, s.rise, ARM_DEPTH)


def _at_head(q_top: np.ndarray, q_bot: np.ndarray, top: float, depth: float) -> np.ndarray:
    """The pose (rad) ``top / (top + depth)`` of the way from a stroke's top to its bottom."""
    return q_top + top / (top + depth) * (q_bot - q_top)


def score_conflicts(
    score: Score, planner: StrokePlanner, pos: Mapping[str, np.ndarray]
) -> list[str]:
    """Why ``score`` cannot be played with these strokes, beat by beat (empty: it can): on a
    beat, the two arms at their poses (:func:`arm_poses`, each of one with each of the other), or
    between a beat and the next (:data:`PATH_SAMPLES` points along both arms' moves), an arm
    nearer than :data:`MEET_M` to the other arm or the body (``Clearance``).  Drum positions
    ``pos`` (root frame, m) by name.  Parts sound at their own phase shifts; the check pairs
    beats by their index in the bar.  Without ``Clearance`` nothing is checked."""
    kin = planner.kin
    if not isinstance(kin, Clearance):
        return []
    problems = []

    def meet(pose: Mapping[str, np.ndarray]) -> tuple[float, str, str]:
        q = _q_with(planner, pose)
        return min((kin.clearance(q, arm, CLEAR_M) for arm in ARMS), key=lambda r: r[0])

    for k in range(score.bar):
        here, after = arm_poses(score, planner, pos, k), arm_poses(score, planner, pos, k + 1)
        worst = min((meet({"left_arm": a, "right_arm": b})
                     for a in here["left_arm"] for b in here["right_arm"]),
                    key=lambda r: r[0])  # fmt: skip
        where = f"beat {k + 1}"
        if worst[0] >= MEET_M:  # on the beat clear: the moves to the next beat
            a0, b0 = here["left_arm"][0], here["right_arm"][0]
            a1, b1 = after["left_arm"][0], after["right_arm"][0]
            for f in np.linspace(0.0, 1.0, PATH_SAMPLES + 2)[1:-1]:
                r = meet({"left_arm": a0 + f * (a1 - a0), "right_arm": b0 + f * (b1 - b0)})
                if r[0] < worst[0]:
                    worst = r
            where = f"from beat {k + 1} to beat {(k + 1) % score.bar + 1}"
        if worst[0] < MEET_M:
            plays = ", ".join(f"{arm} {score.beat(arm, k)}" for arm in ARMS)
            problems.append(f"{where} ({plays}): {worst[1]} and {worst[2]} would meet "
                            f"({100 * worst[0]:+.1f} cm)")  # fmt: skip
    return problems
