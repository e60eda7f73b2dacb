"""Posture transitions (sitting <-> all fours) as sequences of whole-body keyframes.

A transition is what the seed calls a purely discrete task: every joint is a discrete motor
primitive (Eqs 3-5, ``mu < 0``: no rhythm) and a keyframe is a new goal for all of them at
once; the trajectories come from the primitives' goal dynamics, never from a hand-written
trajectory.  A keyframe ends when the body shows that it got there, measured:

* ``converged_rad``: every joint the keyframe moves is within this of its goal (``Reading.q``);
* ``steady_radps``: no joint moves faster than this (``Reading.dq``);
* ``loaded`` / ``unloaded``: these limbs' pads carry more (less) than ``contact_n`` newtons
  (``Reading.touch``): the weight is on the expected support;
* ``tilt_deg``: the root link's axis makes an angle with the vertical within this range
  (``Reading.base_quat``): the trunk is where the posture holds it;

all of them held for ``hold_s`` without a break.  A keyframe that does not get there within
its ``timeout_s`` ends the transition as failed, with the keyframe and the conditions that did
not hold as the reason, unless it has a ``recover``: joints (rad) changed on top of its goal
when it times out, once, after which it waits for the same conditions again (its phase is
recorded as ``name:recover``): a body stuck against the floor's friction moves its weight or
a limb and tries again, and a run that would have got there without it is not changed.  The
keyframes and their conditions are data (``data/transitions.yaml``, :func:`load_transitions`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from icub_cpg.behaviors.loop import mp_primitive
from icub_cpg.cpg import MotorPrimitives
from icub_cpg.data import load
from icub_cpg.robot.icub import JOINT_NAMES, LIMBS, POSTURES, posture_vector
from icub_cpg.robot.protocol import Reading, Robot

__all__ = [
    "Keyframe",
    "PostureTransition",
    "Transition",
    "Wait",
    "load_transitions",
    "mirrored",
    "parse_transitions",
    "transition_between",
]

MOVED_EPS = 1e-6
"""A joint whose goal changes by more than this (rad) is one the keyframe moves."""


def _number(field_name: str, value: Any, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{field_name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or not lo <= v <= hi:
        raise ValueError(f"{field_name}: expected {lo:g} to {hi:g}, got {value!r}")
    return v


@dataclass(frozen=True)
class Wait:
    """What must be measured before the next keyframe starts (None or empty: not asked).

    ``converged_rad``: largest error (rad, (0, 1]) of the joints the keyframe moves;
    ``steady_radps``: largest joint speed (rad/s, (0, 10]); ``loaded`` / ``unloaded``: limbs
    (``LIMBS`` names) whose pad force must be above / below the transition's ``contact_n``;
    ``tilt_deg``: (low, high) range (deg, 0-180) of the angle between the root link's z axis
    and the vertical; ``hold_s``: how long (s, 0-2) all of them must hold without a break."""

    converged_rad: float | None = None
    steady_radps: float | None = None
    loaded: tuple[str, ...] = ()
    unloaded: tuple[str, ...] = ()
    tilt_deg: tuple[float, float] | None = None
    hold_s: float = 0.0


@dataclass(frozen=True)
class Keyframe:
    """One whole-body goal: ``goal`` (rad, every joint of ``JOINT_NAMES``, inside the limits),
    reached through the primitives at ``rate`` (their go-command rate ``d``, 1/s, 0.1-5: a
    step reaches 98 % in about 1.2 s at 0.5, 0.75 s at 1), ended by ``wait`` within
    ``timeout_s`` (s, 0.1-10).  ``moved``: the joints whose goal differs from the previous
    keyframe's (the first: from the start posture), those ``converged_rad`` looks at.
    ``recover``: the goal tried once when the keyframe times out (None: fail then)."""

    name: str
    goal: np.ndarray
    rate: float
    wait: Wait
    timeout_s: float
    moved: np.ndarray
    recover: np.ndarray | None = None


@dataclass(frozen=True)
class Transition:
    """A named sequence of keyframes from posture ``start`` to posture ``end`` (names of
    ``POSTURES``); ``contact_n`` (N, 0-500) is the pad force above which a limb is loaded."""

    name: str
    start: str
    end: str
    keyframes: tuple[Keyframe, ...]
    contact_n: float


_WAIT_KEYS = {"converged_rad", "steady_radps", "loaded", "unloaded", "tilt_deg", "hold_s"}
_FRAME_KEYS = {"name", "base", "joints", "rate", "wait", "timeout_s", "recover"}
_TRANSITION_KEYS = {"start", "end", "contact_n", "keyframes"}


def joint_names_of(key: str, where: str) -> tuple[str, ...]:
    """The joints a keyframe key names: a full joint name, or a limb joint without its side
    (``hip_roll``: both ``l_hip_roll`` and ``r_hip_roll``)."""
    if key in JOINT_NAMES:
        return (key,)
    both = (f"l_{key}", f"r_{key}")
    if all(j in JOINT_NAMES for j in both):
        return both
    raise ValueError(f"{where}: unknown joint {key!r}")


def _limbs(where: str, value: Any) -> tuple[str, ...]:
    if not isinstance(value, list) or any(v not in LIMBS for v in value):
        raise ValueError(f"{where}: expected a list of limbs ({', '.join(LIMBS)}), got {value!r}")
    return tuple(value)


def _wait(where: str, doc: Any) -> Wait:
    if not isinstance(doc, dict):
        raise ValueError(f"{where}: expected a mapping of conditions, got {doc!r}")
    unknown = sorted(set(doc) - _WAIT_KEYS)
    if unknown:
        raise ValueError(f"{where}.{unknown[0]}: unknown condition (known: "
                         f"{', '.join(sorted(_WAIT_KEYS))})")  # fmt: skip
    conv = doc.get("converged_rad")
    steady = doc.get("steady_radps")
    tilt = doc.get("tilt_deg")
    if tilt is not None:
        if not isinstance(tilt, list) or len(tilt) != 2:
            raise ValueError(f"{where}.tilt_deg: expected [low, high] (deg), got {tilt!r}")
        lo = _number(f"{where}.tilt_deg", tilt[0], 0.0, 180.0)
        hi = _number(f"{where}.tilt_deg", tilt[1], 0.0, 180.0)
        if lo > hi:
            raise ValueError(f"{where}.tilt_deg: low {lo:g} above high {hi:g}")
        tilt = (lo, hi)
    w = Wait(
        converged_rad=None if conv is None else _number(f"{where}.converged_rad", conv, 1e-4, 1.0),
        steady_radps=None if steady is None else _number(f"{where}.steady_radps", steady, 1e-3, 10),
        loaded=_limbs(f"{where}.loaded", doc.get("loaded", [])),
        unloaded=_limbs(f"{where}.unloaded", doc.get("unloaded", [])),
        tilt_deg=tilt,
        hold_s=_number(f"{where}.hold_s", doc.get("hold_s", 0.0), 0.0, 2.0),
    )
    if set(w.loaded) & set(w.unloaded):
        raise ValueError(f"{where}: a limb cannot be both loaded and unloaded")
    return w


def _set_joints(goal: np.ndarray, joints: Any, where: str, lo: np.ndarray,
                hi: np.ndarray) -> None:  # fmt: skip
    if not isinstance(joints, dict):
        raise ValueError(f"{where}: expected a mapping of joint angles (rad)")
    for key, value in joints.items():
        for j in joint_names_of(key, where):
            k = JOINT_NAMES.index(j)
            v = _number(f"{where}.{key}", value, -math.pi, math.pi)
            if not lo[k] <= v <= hi[k]:
                raise ValueError(f"{where}.{key}: {v:g} rad is outside the joint's "
                                 f"limits [{lo[k]:.2f}, {hi[k]:.2f}]")  # fmt: skip
            goal[k] = v


def _transition(name: str, doc: Any, limits: np.ndarray) -> Transition:
    if not isinstance(doc, dict):
        raise ValueError(f"{name}: expected a mapping, got {doc!r}")
    unknown = sorted(set(doc) - _TRANSITION_KEYS)
    missing = sorted(_TRANSITION_KEYS - set(doc))
    if unknown:
        raise ValueError(f"{name}.{unknown[0]}: unknown key")
    if missing:
        raise ValueError(f"{name}.{missing[0]}: missing")
    for key in ("start", "end"):
        if doc[key] not in POSTURES:
            raise ValueError(f"{name}.{key}: unknown posture {doc[key]!r}")
    lo, hi = np.asarray(limits, float).T
    contact = _number(f"{name}.contact_n", doc["contact_n"], 0.0, 500.0)
    frames_doc = doc["keyframes"]
    if not isinstance(frames_doc, list) or not frames_doc:
        raise ValueError(f"{name}.keyframes: expected a non-empty list")
    goal = posture_vector(doc["start"], lo, hi)
    frames = []
    for i, f in enumerate(frames_doc):
        where = f"{name}.keyframes[{i}]"
        if not isinstance(f, dict):
            raise ValueError(f"{where}: expected a mapping, got {f!r}")
        bad = sorted(set(f) - _FRAME_KEYS)
        if bad:
            raise ValueError(f"{where}.{bad[0]}: unknown key")
        if not isinstance(f.get("name"), str) or not f["name"]:
            raise ValueError(f"{where}.name: expected a name")
        before = goal
        base = f.get("base")
        if base is not None:
            if base not in POSTURES:
                raise ValueError(f"{where}.base: unknown posture {base!r}")
            goal = posture_vector(base, lo, hi)
        else:
            goal = goal.copy()
        _set_joints(goal, f.get("joints", {}), f"{where}.joints", lo, hi)
        recover = None
        if "recover" in f:
            recover = goal.copy()
            _set_joints(recover, f["recover"], f"{where}.recover", lo, hi)
        frames.append(Keyframe(
            name=f["name"],
            goal=goal,
            rate=_number(f"{where}.rate", f.get("rate"), 0.1, 5.0),
            wait=_wait(f"{where}.wait", f.get("wait", {})),
            timeout_s=_number(f"{where}.timeout_s", f.get("timeout_s"), 0.1, 10.0),
            moved=np.abs(goal - before) > MOVED_EPS,
            recover=recover,
        ))  # fmt: skip
    return Transition(name=name, start=doc["start"], end=doc["end"], keyframes=tuple(frames),
                      contact_n=contact)  # fmt: skip


def parse_transitions(values: Mapping[str, Any], limits: np.ndarray) -> dict[str, Transition]:
    """The transitions of a ``transitions.yaml`` ``values`` mapping, checked against the joint
    ``limits`` (shape (32, 2), rad); a bad key or value raises ValueError naming the field."""
    if not isinstance(values, Mapping) or not values:
        raise ValueError("transitions: expected a mapping of named transitions")
    return {name: _transition(name, doc, limits) for name, doc in values.items()}


def load_transitions(limits: np.ndarray) -> dict[str, Transition]:
    """The package's transitions (``data/transitions.yaml``) for a body with joint ``limits``
    (shape (32, 2), rad)."""
    return parse_transitions(load("transitions")["values"], limits)


def transition_between(start: str, end: str, limits: np.ndarray) -> Transition:
    """The package's transition from posture ``start`` to ``end`` (ValueError if none)."""
    for t in load_transitions(limits).values():
        if (t.start, t.end) == (start, end):
            return t
    raise ValueError(f"transition: none from {start!r} to {end!r}")


MIRROR_NEGATED = ("torso_roll", "torso_yaw", "neck_roll", "neck_yaw")
"""The joints whose angle changes sign in the mirror image (left for right).  A limb joint
keeps its sign: the same angle on the left and the right joint gives mirror-image limbs on
this model (checked from the kinematics: the hands, forearms, shins and feet within 0.3 mm of
the mirror for each of the 13 limb joints)."""
_MIRROR_INDEX = np.array([
    JOINT_NAMES.index({"l_": "r_", "r_": "l_"}.get(j[:2], "") + j[2:] if j[:2] in ("l_", "r_")
                      else j)
    for j in JOINT_NAMES
])  # fmt: skip
_MIRROR_SIGN = np.array([-1.0 if j in MIRROR_NEGATED else 1.0 for j in JOINT_NAMES])
_MIRROR_LIMB = {"left_arm": "right_arm", "right_arm": "left_arm", "left_leg": "right_leg",
                "right_leg": "left_leg"}  # fmt: skip


def _mirror_q(q: np.ndarray) -> np.ndarray:
    return np.asarray(q, float)[_MIRROR_INDEX] * _MIRROR_SIGN


def mirrored(transition: Transition) -> Transition:
    """``transition`` left for right: every goal (and recovery) with the left and right joints
    swapped and :data:`MIRROR_NEGATED` negated, the loaded / unloaded limbs swapped.  Its start
    and end postures are their own mirror images, so it joins the same postures (the side-sit
    onto the other thigh, the robot ending turned the other way)."""
    frames = []
    for k in transition.keyframes:
        wait = replace(k.wait, loaded=tuple(_MIRROR_LIMB[x] for x in k.wait.loaded),
                       unloaded=tuple(_MIRROR_LIMB[x] for x in k.wait.unloaded))  # fmt: skip
        frames.append(replace(
            k, goal=_mirror_q(k.goal), moved=k.moved[_MIRROR_INDEX], wait=wait,
            recover=None if k.recover is None else _mirror_q(k.recover),
        ))  # fmt: skip
    return replace(transition, name=f"{transition.name}_mirrored", keyframes=tuple(frames))


def tilt_deg(quat: np.ndarray) -> float:
    """Angle (deg) between the z axis of a body with orientation ``quat`` (w, x, y, z) and the
    world's vertical."""
    _, x, y, _ = (float(v) for v in quat)
    cz = 1.0 - 2.0 * (x * x + y * y)  # the z component of the rotated z axis
    return math.degrees(math.acos(max(-1.0, min(1.0, cz))))


@dataclass
class Phase:
    """A keyframe as it ran: its name and when it started (s, the robot's clock)."""

    name: str
    start_s: float


@dataclass
class _Log:
    t: list[float] = field(default_factory=list)
    goal: list[np.ndarray] = field(default_factory=list)
    target: list[np.ndarray] = field(default_factory=list)


class PostureTransition:
    """Runs a :class:`Transition` (a behaviour for :func:`~icub_cpg.behaviors.loop.run`).

    The primitives start where the joints are in the first reading (pass a reading whose ``q``
    is the previous behaviour's last targets to take over without a jump).  ``finished``
    turns True when the last keyframe's conditions held (``succeeded``) or a keyframe timed
    out (``failure`` says which and why); the goals are held from then on."""

    def __init__(self, transition: Transition | str, control_dt: float = 0.01,
                 goal_tolerance: float = 1e-3) -> None:  # fmt: skip
        self._given = transition
        self.control_dt = control_dt
        self.goal_tolerance = goal_tolerance
        """How close (rad) the primitives' own output must be to a goal before the measured
        joints are compared with it: the trajectory has arrived."""
        self.transition: Transition | None = None
        self.mp: MotorPrimitives | None = None
        self.phases: list[Phase] = []
        self.failure: str | None = None
        self.succeeded = False
        self.finished_at: float | None = None
        self.log = _Log()
        self._k = -1
        self._t_frame = 0.0
        self._held_since: float | None = None
        self._moved = np.zeros(len(JOINT_NAMES), dtype=bool)
        self._recovering = False

    @property
    def finished(self) -> bool:
        """The transition is over (succeeded or failed)."""
        return self.succeeded or self.failure is not None

    @property
    def keyframe(self) -> Keyframe | None:
        """The keyframe running now (None before start)."""
        if self._k < 0 or self.transition is None:
            return None
        return self.transition.keyframes[self._k]

    def start(self, robot: Robot, reading: Reading) -> None:
        limits = np.asarray(robot.joint_limits)
        if isinstance(self._given, str):
            names = load_transitions(limits)
            if self._given not in names:
                raise ValueError(f"transition: unknown {self._given!r} (known: {', '.join(names)})")
            self.transition = names[self._given]
        else:
            self.transition = self._given
        lo, hi = limits.T
        q0 = np.clip(np.asarray(reading.q, float), lo, hi)
        self.mp = MotorPrimitives(n=len(q0), dt=self.control_dt)
        st = self.mp.state
        st["x"][:] = q0
        st["y"][:] = q0
        self.mp.set(goal=q0)
        self._goal = q0
        self._k = -1
        self._enter(0, reading.time)

    def _enter(self, k: int, now: float) -> None:
        assert self.transition is not None and self.mp is not None
        frame = self.transition.keyframes[k]
        self._moved = frame.moved
        self._goal = frame.goal.copy()
        self.mp.set(goal=self._goal, d=frame.rate)
        self._k = k
        self._t_frame = now
        self._held_since = None
        self._recovering = False
        self.phases.append(Phase(frame.name, now))

    def _recover(self, frame: Keyframe, now: float) -> None:
        assert self.mp is not None and frame.recover is not None
        self._moved = frame.moved | (np.abs(frame.recover - self._goal) > MOVED_EPS)
        self._goal = frame.recover.copy()
        self.mp.set(goal=self._goal, d=frame.rate)
        self._t_frame = now
        self._held_since = None
        self._recovering = True
        self.phases.append(Phase(f"{frame.name}:recover", now))

    def unmet(self, reading: Reading) -> list[str]:
        """The conditions of the current keyframe that do not hold in ``reading`` (empty: all
        hold)."""
        assert self.transition is not None and self.mp is not None
        frame = self.transition.keyframes[self._k]
        w = frame.wait
        out = []
        y = self.mp.state["y"]
        if np.any(np.abs(y - self._goal) > self.goal_tolerance):
            out.append("the primitives' trajectory has not arrived")
        if w.converged_rad is not None and self._moved.any():
            err = np.abs(np.asarray(reading.q) - self._goal)[self._moved]
            worst = float(err.max())
            if worst > w.converged_rad:
                j = JOINT_NAMES[int(np.flatnonzero(self._moved)[int(err.argmax())])]
                out.append(f"{j} {worst:.3f} rad from its goal (> {w.converged_rad:g})")
        if w.steady_radps is not None:
            speed = float(np.abs(np.asarray(reading.dq)).max())
            if speed > w.steady_radps:
                out.append(f"joints moving at {speed:.2f} rad/s (> {w.steady_radps:g})")
        c = self.transition.contact_n
        for limb in w.loaded:
            f = float(reading.touch.get(limb, 0.0))
            if f <= c:
                out.append(f"{limb} pad carries {f:.0f} N (needs > {c:g})")
        for limb in w.unloaded:
            f = float(reading.touch.get(limb, 0.0))
            if f > c:
                out.append(f"{limb} pad carries {f:.0f} N (needs <= {c:g})")
        if w.tilt_deg is not None:
            if reading.base_quat is None:
                out.append("no base orientation to check the trunk's tilt")
            else:
                tilt = tilt_deg(reading.base_quat)
                lo, hi = w.tilt_deg
                if not lo <= tilt <= hi:
                    out.append(f"trunk tilted {tilt:.0f} deg (needs {lo:g}-{hi:g})")
        return out

    def update(self, reading: Reading) -> np.ndarray:
        assert self.mp is not None and self.transition is not None, "start() first"
        if not self.finished:
            self._check(reading)
        out = self.mp.step()
        self.log.t.append(reading.time)
        self.log.goal.append(self._goal.copy())
        self.log.target.append(out.copy())
        return out

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed` (every joint is a DoF)."""
        return None if self.mp is None else mp_primitive(self.mp, joint)

    def _check(self, reading: Reading) -> None:
        assert self.transition is not None
        frame = self.transition.keyframes[self._k]
        now = reading.time
        unmet = self.unmet(reading)
        if not unmet:
            if self._held_since is None:
                self._held_since = now
            if now - self._held_since >= frame.wait.hold_s - 1e-9:
                if self._k + 1 < len(self.transition.keyframes):
                    self._enter(self._k + 1, now)
                else:
                    self.succeeded = True
                    self.finished_at = now
            return
        self._held_since = None
        if now - self._t_frame > frame.timeout_s:
            if frame.recover is not None and not self._recovering:
                self._recover(frame, now)
                return
            again = " (and after its recovery)" if self._recovering else ""
            self.failure = (f"keyframe {frame.name!r} timed out after {frame.timeout_s:g} s"
                            f"{again}: {'; '.join(unmet)}")  # fmt: skip
            self.finished_at = now


def keyframe_names(transition: Transition) -> Sequence[str]:
    """The names of a transition's keyframes, in order."""
    return [k.name for k in transition.keyframes]
