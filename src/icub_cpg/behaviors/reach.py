"""Reaching: a Cartesian target -> inverse kinematics -> goals of the discrete primitives.

The seed's "Reaching" paragraph: the target's position "is transformed into joint angles
through the inverse kinematics module" (iKin there, ``mink`` here through the robot's
kinematics), and "when stopping or reaching, the oscillations are switched off and all the
produced trajectories are discrete": every joint is a discrete primitive (Eqs 3-5, ``mu`` =
``MU_OFF``) and the manager only sets goals; the primitives produce the trajectories.

Frames.  A target is given in the robot's *start frame*: x forward, y left, z up, origin on
the floor (z = 0 of the world in which the robot reports ``Reading.base_pos``) under the root
link at the start (:func:`start_frame`).  A target at z = 0 is a mark on the floor.  The palm
is the point of the hand that must touch the target: the robot's ``support_frames`` of the
arms (in simulation the centre of the hand pad's outer face, ``sim.pads.PALM_SITE``).

Sitting: one arm's seven joints move, and the three torso joints where the arm alone falls
short (:class:`~icub_cpg.robot.protocol.InverseKinematics`, the base held).  On all fours the
reaching arm alone moves too, the body held on its four-limb posture (a lean of the body
towards the mark was not followed by the simulated body and fell: ``docs/reaching.md``,
Limits):

1. ``lift``: the palm raised ``RAISE_M`` straight up (this alone unloads the hand, measured);
   the next phase starts once its pad carries at most ``LIFT_LOAD`` of the measured total pad
   load (``Reading.touch``) and the primitives have arrived (``SETTLED_RAD``), or after
   ``SHIFT_TIMEOUT_S`` (then ``warnings`` says so);
2. ``touch``: the palm sent to the mark; a mark out of the arm's reach gives the farthest point
   of the segment from the lifted palm to the mark that the arm reaches.

In the last phase (``reach`` when sitting, ``touch`` on all fours) the target is followed:
:meth:`Reach.set_target` moves it, and every tick the IK is re-solved from its previous
solution (warm start) and the goals move without restarting the primitives' go command
(``restart=False``), so the joint targets move smoothly.  The palm's measured position (the
joint readings through the kinematics and the base pose) closes the loop: its error is
integrated into the point the IK aims at (``CORRECTION_GAIN``, at most ``CORRECTION_MAX_M``).
A target out of reach gives the closest point the limits allow (the IK's least-squares
answer): :attr:`Reach.closest_point` and ``reachable`` False.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from icub_cpg.behaviors.loop import mp_primitive
from icub_cpg.cpg import MU_OFF, MotorPrimitives
from icub_cpg.robot.icub import JOINT_NAMES, LIMBS, PARTS, posture_vector
from icub_cpg.robot.protocol import (
    InverseKinematics,
    Kinematics,
    Reading,
    Robot,
    StanceKinematics,
    find,
)

__all__ = [
    "HANDS",
    "REACH_TOL",
    "Reach",
    "start_frame",
    "to_start",
    "to_world",
]

HANDS = ("left", "right")
REACH_TOL = 0.02
"""A target is reached when the palm is within this distance of it (m)."""
GO_RATE = 1.5
"""The discrete primitives' go-command rate ``d`` (1/s, Eq 3) while reaching: a movement
arrives (99 %) in ~0.6 s, against ~1.3 s at the seed's ``d = 0.5`` (measured on one
primitive, 10 ms steps), so that shifting, lifting and touching fit in 3 s."""
GO_RATE_ALL_FOURS = 1.0
"""The go-command rate on all fours (1/s): a movement arrives in ~0.8 s; the whole body
rocked onto the hands and off again at ``GO_RATE`` (tuning seed 0)."""
SETTLED_RAD = 0.01
"""A phase's movement has arrived when every primitive is this close to its goal (rad)."""
LIFT_LOAD = 0.05
"""Largest share of the measured total pad load on the reaching hand at which it may lift."""
SHIFT_TIMEOUT_S = 1.5
"""Longest wait for the weight to leave the lifted hand (s); then it moves on anyway."""
RETRACT_POINTS = 4
"""On all fours the way back to the lifted point goes by this many points on the straight line
to it, each the arm's IK answer from the one before, so that the joints' straight way between
two answers does not swing the hand forward into what it touched; each point is sent once the
previous one has been reached (:data:`SETTLED_RAD`) or after :data:`RETRACT_POINT_S`."""
RETRACT_POINT_S = 0.75
"""Longest wait (s) at each point of the way back (:data:`RETRACT_POINTS`)."""
RAISE_M = 0.05
"""On all fours the palm first goes this far straight up (m): by the arm alone it takes the
hand's load to 0 % without a fall (``experiments/all_fours_loads.py --raise``, seed 0)."""
CORRECTION_GAIN = 2.0
"""Integral gain of the measured palm error into the IK's aim point (1/s)."""
CORRECTION_MAX_M = 0.05
"""Largest correction of the aim point (m)."""
FLOOR_PRESS_M = 0.01
"""On all fours the corrected aim point stays at most this far below the floor (m): the
floor stops the palm, and a correction integrated further down only drove the arm's IK
answer far from the mark (the palm swept 0.2 m over the floor, tuning seed 0, a mark under
the palm)."""
CORRECTION_DELAY_S = 0.8
"""The correction starts this long after the last phase began (s): the transient is over."""

LINE_BISECTIONS = 8
"""Halvings of the shoulder -> target segment when the target is out of reach (1/256 of it)."""
TORSO_AFTER_M = 0.02
"""A seated reach moves the torso only when the arm alone ends farther than this (m) from
the target: the torso's lean tips the seated body (the pelvis rolled back 20 deg and 6 cm
when the IK used it freely, tuning seed 0)."""

SIT_ARM = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow")
"""An arm's shoulder and elbow joints (the seed's 4 actively controlled arm DoFs)."""
ARM = (*SIT_ARM, "wrist_prosup", "wrist_pitch", "wrist_yaw")
"""The arm joints a reach moves: with the wrists the palm gets near the chest (0.15 m from
the shoulder), where the 4 shoulder and elbow joints alone fall short by up to 19 cm."""


_UP = np.array([0.0, 0.0, 1.0])


def _quat_matrix(quat: np.ndarray) -> np.ndarray:
    w, x, y, z = np.asarray(quat, dtype=float) / np.linalg.norm(quat)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip


def start_frame(base_pos: np.ndarray, base_quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The start frame of a robot whose root link is at ``base_pos`` / ``base_quat`` (world):
    (origin, 3x3 rotation whose columns are the frame's x, y, z in the world).  x is the
    robot's heading (the horizontal part of the root link's -x + z: forward whether seated,
    where -x points forward, or on all fours, where z does), z the world's up."""
    R = _quat_matrix(base_quat)
    fwd = -R[:, 0] + R[:, 2]
    heading = math.atan2(fwd[1], fwd[0])
    c, s = math.cos(heading), math.sin(heading)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    origin = np.array([base_pos[0], base_pos[1], 0.0])
    return origin, rot


def to_world(frame: tuple[np.ndarray, np.ndarray], p: np.ndarray) -> np.ndarray:
    """A start-frame point in the world."""
    origin, rot = frame
    return origin + rot @ np.asarray(p, dtype=float)


def to_start(frame: tuple[np.ndarray, np.ndarray], p: np.ndarray) -> np.ndarray:
    """A world point in the start frame."""
    origin, rot = frame
    return rot.T @ (np.asarray(p, dtype=float) - origin)


def _side(hand: str) -> str:
    return "l" if hand == "left" else "r"


class Reach:
    """Reach ``target`` (m, start frame) with a palm, seated or on all fours (module docstring).

    ``hand``: ``left``, ``right`` or ``auto`` (the one whose IK answer ends nearer the target,
    the nearer palm on a tie within ``REACH_TOL``); ``posture``: ``sitting`` or
    ``all_fours``, the posture the robot starts in and whose joint angles the joints not used
    for reaching keep.  After :meth:`start`: :attr:`hand`, :attr:`phase`, :attr:`reachable`
    (the IK's answer within ``REACH_TOL`` of the target), :attr:`closest_point` (start frame),
    :attr:`support_limbs`, :attr:`warnings`, and per tick :attr:`log` (time, phase, the
    goals of every joint, the primitives' outputs).
    """

    def __init__(
        self,
        target: Sequence[float],
        hand: str = "auto",
        posture: str = "sitting",
        control_dt: float = 0.01,
        facing: Sequence[float] | None = None,
    ) -> None:
        if hand not in (*HANDS, "auto"):
            raise ValueError(f"hand: expected left, right or auto, got {hand!r}")
        if posture not in ("sitting", "all_fours"):
            raise ValueError(f"posture: expected sitting or all_fours, got {posture!r}")
        self.target = self._checked(target)
        self.facing: np.ndarray | None = None
        """Start-frame direction the palm should face while it goes to the target (its pad's
        outward normal: the palm pressed on a surface faces into it), or None: the point only.
        On all fours it applies from the touch phase on (the lift keeps the hand as it is)."""
        self.set_facing(facing)
        self.requested_hand = hand
        self.posture = posture
        self.control_dt = float(control_dt)
        self.hand: str | None = None
        self.phase = "start"
        self.reachable = True
        self.closest_point: np.ndarray | None = None
        self.support_limbs: list[str] = list(LIMBS)
        self.warnings: list[str] = []
        self.log: list[tuple[float, str, np.ndarray]] = []
        self.mp: MotorPrimitives | None = None

    @staticmethod
    def _checked(target: Sequence[float]) -> np.ndarray:
        t = np.asarray(target, dtype=float)
        if t.shape != (3,) or not np.all(np.isfinite(t)):
            raise ValueError(f"target: expected 3 finite coordinates (m), got {target!r}")
        return t

    def set_target(self, target: Sequence[float]) -> None:
        """Move the target (m, start frame); followed from the next tick on."""
        self.target = self._checked(target)

    def set_facing(self, facing: Sequence[float] | None) -> None:
        """Set :attr:`facing` (any non-zero length; None: the point only)."""
        if facing is None:
            self.facing = None
            return
        f = np.asarray(facing, dtype=float)
        n = float(np.linalg.norm(f)) if f.shape == (3,) else math.nan
        if not (math.isfinite(n) and n > 1e-9):
            raise ValueError(f"facing: expected a non-zero direction (3 numbers), got {facing!r}")
        self.facing = f / n
        self._last_aim = None  # the next tick solves again

    def _normal_root(self, facing: np.ndarray | None) -> np.ndarray | None:
        """A start-frame direction (a facing) in the root frame of the start, or None."""
        if facing is None:
            return None
        _, quat = self._base0
        return _quat_matrix(quat).T @ (self.frame[1] @ facing)

    # ------------------------------------------------------------------ start
    def start(self, robot: Robot, reading: Reading) -> None:
        if reading.base_pos is None or reading.base_quat is None:
            raise ValueError("robot: reaching needs the base pose (Reading.base_pos/base_quat)")
        kin: Kinematics = robot.kinematics
        self._kin = kin
        self.frame = start_frame(reading.base_pos, reading.base_quat)
        self._base0 = (np.array(reading.base_pos), np.array(reading.base_quat))
        lo, hi = np.asarray(robot.joint_limits, dtype=float).T
        self._lo, self._hi = lo, hi
        self.hold = posture_vector(self.posture, lo, hi)
        q = np.asarray(reading.q, dtype=float)
        # the servos' error under the load at the start (the posture held minus where the joints
        # are): kept in every goal, so that an IK answer computed from the measured angles is
        # commanded where the servos put the joints there
        self._sag = self.hold - q
        n = len(JOINT_NAMES)
        rate = GO_RATE if self.posture == "sitting" else GO_RATE_ALL_FOURS
        self.mp = MotorPrimitives(n=n, dt=self.control_dt, mu=MU_OFF, d=rate)
        st = self.mp.state
        st["x"][:] = q
        st["y"][:] = q
        self.mp.set(goal=self.hold)
        self._goal = self.hold.copy()
        self._t0 = reading.time
        self._phase_t = reading.time
        self._correction = np.zeros(3)
        self._last_aim: np.ndarray | None = None
        self._fixed_aim: np.ndarray | None = None
        self._q_ik = q.copy()
        self._retract: list[np.ndarray] = []  # the way back's points still to go (all fours)
        if self.posture == "sitting":
            ik = find(kin, InverseKinematics)
            if ik is None:
                raise ValueError("robot: a seated reach needs InverseKinematics")
            self._ik = ik
            self._frames = {h: self._palm_frame(kin, h) for h in HANDS}
            self.support_limbs = []
            self._start_sitting(q)
        else:
            stance = find(kin, StanceKinematics)
            if stance is None:
                raise ValueError("robot: a reach on all fours needs StanceKinematics")
            self._stance = stance
            self._frames = {h: stance.support_frames[f"{h}_arm"] for h in HANDS}
            self._start_all_fours(q, reading)

    @staticmethod
    def _palm_frame(kin: Kinematics, hand: str) -> str:
        stance = find(kin, StanceKinematics)
        if stance is not None:
            return stance.support_frames[f"{hand}_arm"]
        return f"{_side(hand)}_hand"

    # ------------------------------------------------------------------ sitting
    def _sit_joints(self, hand: str, torso: bool | None = None) -> list[str]:
        arm = [f"{_side(hand)}_{j}" for j in ARM]
        use = self._use_torso if torso is None else torso
        return arm + list(PARTS["torso"]) if use else arm

    def _target_root(self, target_start: np.ndarray) -> np.ndarray:
        """A start-frame point in the root frame of the start (the seated base stays put)."""
        pos, quat = self._base0
        R = _quat_matrix(quat)
        return R.T @ (to_world(self.frame, target_start) - pos)

    def _root_to_start(self, p_root: np.ndarray) -> np.ndarray:
        pos, quat = self._base0
        return to_start(self.frame, pos + _quat_matrix(quat) @ p_root)

    def _solve_sit(self, hand: str, q0: np.ndarray, aim: np.ndarray,
                   torso: bool | None = None,
                   facing: np.ndarray | None = None) -> np.ndarray:  # fmt: skip
        """The IK answer for ``aim`` (start frame), the palm also turned to ``facing`` (a unit
        start-frame direction; None: the point only)."""
        joints = self._sit_joints(hand, torso)
        root = self._target_root(aim)
        normal = self._normal_root(facing)
        if normal is None:
            return np.asarray(self._ik.solve(self._frames[hand], root, q0, joints))
        return np.asarray(self._ik.solve(self._frames[hand], root, q0, joints, normal=normal))

    def _closest_on_line(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The IK answer for the farthest point of the segment shoulder -> target that the
        arm reaches (within ``REACH_TOL / 4``), by ``LINE_BISECTIONS`` halvings."""
        hand = self.hand or "left"
        shoulder = self._root_to_start(self._kin.point(q, f"{_side(hand)}_shoulder_1"))
        return self._bisect(q, shoulder, warm=False)

    def _bisect(
        self, q: np.ndarray, start: np.ndarray, warm: bool
    ) -> tuple[np.ndarray, np.ndarray]:
        """The IK answer (arm alone) and its palm for the farthest point of ``start`` -> target
        reached within ``REACH_TOL / 4``, by ``LINE_BISECTIONS`` halvings; ``warm``: each solve
        starts from the last one that reached (else from ``q``)."""
        hand = self.hand or "left"
        lo, hi = 0.0, 1.0
        best = (q.copy(), self._root_to_start(self._kin.point(q, self._frames[hand])))
        for _ in range(LINE_BISECTIONS):
            mid = 0.5 * (lo + hi)
            aim = start + mid * (self.target - start)
            q0 = best[0] if warm else q
            sol = self._solve_sit(hand, q0, aim, torso=False, facing=self.facing)
            if self._sit_error(hand, sol, aim) <= REACH_TOL / 4:
                lo = mid
                best = (sol, self._root_to_start(self._kin.point(sol, self._frames[hand])))
            else:
                hi = mid
        return best

    def _sit_error(self, hand: str, sol: np.ndarray, aim: np.ndarray) -> float:
        palm = self._root_to_start(self._kin.point(sol, self._frames[hand]))
        return float(np.linalg.norm(palm - aim))

    def _start_sitting(self, q: np.ndarray) -> None:
        answers = {}
        self._use_torso = False
        torso = {}
        for hand in HANDS if self.requested_hand == "auto" else (self.requested_hand,):
            # the arm alone first; the torso joins only where the arm falls short
            # (and only if that makes the target reachable: a torso leaning out at a target
            # out of reach tipped the seated body, tuning seed 0)
            sol = self._solve_sit(hand, q, self.target, torso=False)
            torso[hand] = False
            if self._sit_error(hand, sol, self.target) > TORSO_AFTER_M:
                leaning = self._solve_sit(hand, q, self.target, torso=True)
                if self._sit_error(hand, leaning, self.target) <= REACH_TOL:
                    sol, torso[hand] = leaning, True
            palm = self._root_to_start(self._kin.point(sol, self._frames[hand]))
            start_palm = self._root_to_start(self._kin.point(q, self._frames[hand]))
            answers[hand] = (sol, palm, float(np.linalg.norm(palm - self.target)),
                             float(np.linalg.norm(start_palm - self.target)))  # fmt: skip
        self.hand = _pick(answers)
        self._use_torso = torso[self.hand]
        sol, palm, err, _ = answers[self.hand]
        self._note_reach(palm, err)
        if not self.reachable:  # aim at the farthest reachable point on the way to the target
            sol, palm = self._closest_on_line(q)
            self.closest_point = palm
            self._fixed_aim = palm
        self._q_ik = sol
        self._set_goal(sol, self._sit_joints(self.hand), restart=True)
        self.phase = "reach"
        self._phase_t = self._t0

    # ------------------------------------------------------------------ all fours
    def _start_all_fours(self, q: np.ndarray, reading: Reading) -> None:
        ik = find(self._kin, InverseKinematics)
        if ik is None:
            raise ValueError("robot: a reach on all fours needs InverseKinematics")
        self._ik = ik
        self._use_torso = False  # the arm alone: the body stays on its four-limb posture
        st = self._stance
        pos, quat = reading.base_pos, reading.base_quat
        points = {limb: st.world_point(q, pos, quat, st.support_frames[limb]) for limb in LIMBS}
        target_w = to_world(self.frame, self.target)
        if self.requested_hand == "auto":  # the palm nearer the mark; both are on the floor
            d = {h: float(np.linalg.norm(points[f"{h}_arm"][:2] - target_w[:2])) for h in HANDS}
            self.hand = min(HANDS, key=lambda h: d[h])
        else:
            self.hand = self.requested_hand
        limb = f"{self.hand}_arm"
        self.support_limbs = [x for x in LIMBS if x != limb]
        # lift: the palm straight up by the arm alone (it unloads the hand, no weight shift:
        # docs/reaching.md, Limits)
        self._lifted = to_start(self.frame, points[limb]) + RAISE_M * _UP
        sol = self._solve_sit(self.hand, q, self._lifted, torso=False)
        self._q_ik = sol
        self._set_goal(sol, self._sit_joints(self.hand), restart=True)
        self.phase = "lift"

    def _plan_touch(self) -> None:
        """The arm's answer for the mark from the lifted palm (body held); out of the arm's
        reach, the farthest point of the segment lifted palm -> mark that it reaches."""
        hand = self.hand or "left"
        q = self._q_ik
        sol = self._solve_sit(hand, q, self.target, torso=False, facing=self.facing)
        err = self._sit_error(hand, sol, self.target)
        self._note_reach(self._root_to_start(self._kin.point(sol, self._frames[hand])), err)
        if not self.reachable:
            sol, palm = self._closest_on_segment(q, self._lifted)
            self._note_reach(palm, float(np.linalg.norm(palm - self.target)))
            if not self.reachable:
                self._fixed_aim = palm
        self._q_ik = sol
        self._set_goal(sol, self._sit_joints(hand), restart=True)

    def _closest_on_segment(
        self, q: np.ndarray, start: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The IK answer (arm alone) for the farthest point of ``start`` -> target reached
        within ``REACH_TOL / 4``, by ``LINE_BISECTIONS`` halvings, each solve warm-started
        from the last one that reached (the point IK is local)."""
        return self._bisect(q, start, warm=True)

    # ------------------------------------------------------------------ common
    def _note_reach(self, palm_start: np.ndarray, err: float) -> None:
        self.reachable = err <= REACH_TOL
        self.closest_point = np.asarray(palm_start, dtype=float)

    def _set_goal(self, q_ik: np.ndarray, joints: Sequence[str], restart: bool) -> None:
        idx = [JOINT_NAMES.index(j) for j in joints]
        goal = self._goal.copy()
        goal[idx] = q_ik[idx] + self._sag[idx]
        goal = np.clip(goal, self._lo, self._hi)
        assert self.mp is not None
        self.mp.set(goal=goal, restart=restart)
        self._goal = goal

    def _settled(self) -> bool:
        assert self.mp is not None
        st = self.mp.state
        return float(np.max(np.abs(st["y"] - self._goal))) < SETTLED_RAD

    def palm(self, reading: Reading) -> np.ndarray:
        """The reaching palm (m, start frame) as the robot measures it: the joint readings
        through the kinematics, and the base pose."""
        return self._palm_now(reading)

    def _palm_now(self, reading: Reading) -> np.ndarray:
        """The palm from the readings (joint angles, base pose), start frame."""
        stance = find(self._kin, StanceKinematics)
        frame = self._frames[self.hand]
        if stance is not None and reading.base_pos is not None:
            w = stance.world_point(reading.q, reading.base_pos, reading.base_quat, frame)
        else:
            R = _quat_matrix(reading.base_quat)
            w = reading.base_pos + R @ self._kin.point(reading.q, frame)
        return to_start(self.frame, w)

    def _corrected_aim(self, reading: Reading) -> np.ndarray:
        goal = self.target if self._fixed_aim is None else self._fixed_aim
        if reading.time - self._phase_t >= CORRECTION_DELAY_S:
            err = goal - self._palm_now(reading)
            c = self._correction + CORRECTION_GAIN * self.control_dt * err
            norm = float(np.linalg.norm(c))
            c = c if norm <= CORRECTION_MAX_M else c * CORRECTION_MAX_M / norm
            if self.posture == "all_fours":  # the floor stops the hand: no wind-up below it
                c[2] = max(c[2], -FLOOR_PRESS_M - goal[2])
            self._correction = c
        return goal + self._correction

    def miss(self, aim: Sequence[float], facing: Sequence[float] | None) -> float:
        """How far (m) the arm's IK answer (the reaching arm alone, from the present answer)
        leaves the palm from ``aim`` (start frame) with the palm facing ``facing`` (start
        frame; None: the point only), without moving anything: for choosing a way to face."""
        hand = self.hand or "left"
        f = None if facing is None else np.asarray(facing, float) / float(np.linalg.norm(facing))
        a = self._checked(aim)
        sol = self._solve_sit(hand, self._q_ik, a, torso=False, facing=f)
        return self._sit_error(hand, sol, a)

    # ------------------------------------------------------------------ release
    def release(self, reading: Reading) -> None:
        """Take the hand back (from the next tick): on all fours first to the point it was
        lifted to, by :data:`RETRACT_POINTS` points on the way (the arm's IK, the points only:
        phase ``retract``), then, once there, every joint to the posture
        held at the start (phase ``release``: the palm back on the floor); seated straight to
        that posture.  All through the primitives' goals, so no target jumps."""
        self._begin("retract", reading)
        if self.posture == "all_fours":
            palm = self._palm_now(reading)
            n = RETRACT_POINTS
            self._retract = [palm + (k / n) * (self._lifted - palm) for k in range(1, n + 1)]
            self._retract_next()
        else:
            self._home(reading)

    def _retract_next(self) -> None:
        """Send the palm to the next point of the way back (:data:`RETRACT_POINTS`)."""
        point = self._retract.pop(0)
        hand = self.hand or "left"
        sol = self._solve_sit(hand, self._q_ik, point, torso=False)
        self._q_ik = sol
        self._set_goal(sol, self._sit_joints(hand), restart=True)

    def _home(self, reading: Reading) -> None:
        assert self.mp is not None
        self._begin("release", reading)
        self._goal = self.hold.copy()
        self.mp.set(goal=self._goal, restart=True)

    @property
    def released(self) -> bool:
        """The hand is back: phase ``release`` and the primitives at the start posture."""
        return self.phase == "release" and self._settled()

    # ------------------------------------------------------------------ update
    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed` (every joint is a DoF)."""
        return None if self.mp is None else mp_primitive(self.mp, joint)

    def update(self, reading: Reading) -> np.ndarray:
        assert self.mp is not None, "start() first"
        if self.phase == "retract":
            if self._settled() or reading.time - self._phase_t >= RETRACT_POINT_S:
                if self._retract:
                    self._begin("retract", reading)
                    self._retract_next()
                else:
                    self._home(reading)
        elif self.phase == "release":
            pass
        elif self.posture == "sitting":
            self._update_sitting(reading)
        else:
            self._update_all_fours(reading)
        out = self.mp.step()
        self.log.append((reading.time, self.phase, self._goal.copy(), out.copy()))
        return out

    def _update_sitting(self, reading: Reading) -> None:
        aim = self._corrected_aim(reading)  # out of reach: to the closest point
        if self._last_aim is not None and np.allclose(aim, self._last_aim, rtol=0, atol=1e-6):
            return  # the same aim: the same answer (an unreachable one would drift)
        self._last_aim = aim.copy()
        sol = self._solve_sit(self.hand, self._q_ik, aim, facing=self.facing)
        if self._fixed_aim is None:
            palm = self._root_to_start(self._kin.point(sol, self._frames[self.hand]))
            self._note_reach(palm, float(np.linalg.norm(palm - aim)))
        self._q_ik = sol
        self._set_goal(sol, self._sit_joints(self.hand), restart=False)

    def _update_all_fours(self, reading: Reading) -> None:
        t = reading.time - self._phase_t
        limb = f"{self.hand}_arm"
        if self.phase == "lift":
            total = sum(reading.touch.values())
            light = reading.touch[limb] <= LIFT_LOAD * total
            if (self._settled() and light) or t >= SHIFT_TIMEOUT_S:
                if not light:
                    share = reading.touch[limb] / total if total > 0 else float("nan")
                    self.warnings.append(
                        f"the {self.hand} hand still carried {share:.0%} of the load after "
                        f"{SHIFT_TIMEOUT_S:g} s; moved on anyway"
                    )
                self._begin("touch", reading)
                self._plan_touch()
        elif self.phase == "touch":
            self._update_sitting(reading)  # the arm alone, aim corrected by the measured palm

    def _begin(self, phase: str, reading: Reading) -> None:
        self.phase = phase
        self._phase_t = reading.time

    @property
    def arm_joints(self) -> tuple[str, ...]:
        """The reaching arm's joints (shoulder pitch/roll/yaw, elbow), for plots."""
        s = _side(self.hand or "left")
        return tuple(f"{s}_{j}" for j in SIT_ARM)


def _pick(answers: dict[str, tuple[np.ndarray, np.ndarray, float, float]]) -> str:
    """The hand whose IK answer ends nearest the target; within REACH_TOL both: the nearer."""
    ok = [h for h, a in answers.items() if a[2] <= REACH_TOL]
    if len(ok) > 1:
        return min(ok, key=lambda h: answers[h][3])
    return min(answers, key=lambda h: answers[h][2])
