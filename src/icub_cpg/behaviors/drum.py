"""Score-driven whole-body drumming (seed section "Drumming", Eqs 1-2, Figs 3-6).

Generator: one :class:`~icub_cpg.cpg.MotorPrimitives` network of the 19 drumming DoFs (4 per
limb, 3 in the head).  Every DoF is a discrete primitive (goal ``g``) with a Hopf oscillator on
it (amplitude on/off by ``mu``), all at the score's frequency ``omega = 2 pi tempo``, and every
limb DoF is coupled one way to the network's clock (``clock_coupling``), with a per-limb phase
lag (``clock_phase``) relative to the bass-drum leg.

Strokes: for a limb and a drum, IK (``robot.kinematics.solve``, mink in the simulator) gives
``q_top`` (stick tip / sole ``TOP`` above the head) and ``q_bot`` (``DEPTH`` below it, so a
stroke really strikes); the goal is their middle and the oscillation's amplitude per DoF is
half their difference (a DoF moving the other way runs half a cycle shifted), so one cycle of
the oscillator is one stroke through the head, lowest point at the limb's clock phase.  A stick
aims at a spot ``SPOT`` radii off the head's centre on its own side, so that both sticks can
share a drum; for a drum across the body's midline the IK is seeded with the elbow out
(``ELBOW_OUT``).  The phase at which the tip meets the head (found by forward kinematics along
the stroke) and the servo lag (learned from heard hits per kind of stroke, ``timing_gain``) are
subtracted so that the contact, not the lowest point, lands on the beat.

Manager: the clock's unwrapped phase counts beats.  ``SEND_LEAD`` beats before a part's beat it
sends that part's parameters for the beat (goal of the drum, amplitude on, or off for a rest;
phase lag), as the 2010 manager did once per beat.  Drum positions come from the head's eyes:
ArUco markers triangulated from both eye cameras (``perception.markers``) every
``vision_period`` s; a drum whose estimate moved re-plans its strokes.  Pedals are out of view:
their nominal kit positions are used.  A hit heard on a drum (the robot's
:class:`~icub_cpg.robot.protocol.Hearing`) goes to the part scheduled on it; with
``feedback`` that limb freezes (Eqs 1-2, ``MotorPrimitives.freeze``) and resumes by
itself in phase with the clock.

A score change (``set_score``, or a watched score file) takes effect at the next bar: the
clock-phase boundary after the request; beats of that bar already sent are sent again.  All
changes are parameter changes of the dynamical systems, so no joint target jumps.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from icub_cpg.behaviors.score import NOD, PARTS, REST, Score, ScoreError, load_score
from icub_cpg.cpg import MotorPrimitives
from icub_cpg.robot.icub import DRUM_DOFS, LIMB_DOFS
from icub_cpg.robot.icub import PARTS as BODY_PARTS
from icub_cpg.robot.protocol import DrumInfo, Eyes, Hearing, Instruments, Reading, Robot, find

LIMBS = ("left_arm", "right_arm", "left_leg", "right_leg")
PART_DOFS: dict[str, tuple[str, ...]] = {**LIMB_DOFS, "head": BODY_PARTS["head"]}
FRAMES = {
    "left_arm": "stick_tip_left",
    "right_arm": "stick_tip_right",
    "left_leg": "sole_left",
    "right_leg": "sole_right",
}
"""The point of each limb that strikes (site names of the simulated kit)."""

ARM_TOP, ARM_DEPTH = 0.12, 0.03
"""Stick stroke: from 12 cm above the head to 3 cm below it (the head stops it)."""
PEDAL_TOP, PEDAL_DEPTH = 0.03, 0.03
"""Foot stroke: from 3 cm above the pedal (the rest posture's gap) to 3 cm into it."""
A_NORM = 30.0
"""Hopf convergence rate ``a * |mu|`` (1/s): amplitude on/off within ~0.1 s."""
CLOCK_K = 6.0
"""One-way clock coupling (1/s): phase locking at rate ~K/2."""
DISCRETE = {"b": 40.0, "p": 1.0, "d": 20.0}
"""Discrete primitive (Eqs 3-5): the 2010 drumming code's go rate 20 and go max 1, b doubled
(b = 20 left a 0.3 rad move 10 % short after 0.3 s)."""
SEND_LEAD = 0.6
"""The manager sends a beat's parameters this many beats before it sounds."""
LEAD_IN = 2.0
"""Seconds before the first bar (head turns to the drums, eyes find them, limbs go to hover)."""
NOD_AMPLITUDE = 0.06
VISION_PERIOD = 2.0
RESTART = 0.1
REFRACTORY = 0.4
"""Beats after a limb's hit during which further hits of that limb do not freeze it again."""
SPOT = 0.4
"""Each stick strikes a drum this fraction of its radius off the centre, towards the stick's own
side (root y), as a drummer's two sticks do: two sticks on one drum (the right arm on the tom
while the left one waits over it or plays it half a beat apart) stay 2 * SPOT * radius (6 cm)
apart instead of meeting over the centre."""
ELBOW_OUT = 0.6
"""For a drum on the other side of the body's midline the arm's IK is seeded with the shoulder
abducted by this much (rad) more than the start posture.  With 4 joints placing a 3-D tip the
arm keeps one redundant DoF (the elbow's swivel); seeded with the start posture, mink's posture
task picks the elbow-in solution, and the right elbow then ran into the chest (200-600 N) when
the right stick reached over to the tom.  Seeded 0.6 rad out, the elbow's collision box stays
1.1 cm off the chest's over the whole stroke in the kinematics (0.4 rad: 0.6 cm, and the
elbow still touched the chest while playing; 0: 0.8 cm inside it)."""
TIMING_WINDOW = 0.08
"""Only hits this close (s) to their beat correct the learned lag."""
SERVO_LAG = 0.03
"""Initial guess (s) of how late a contact comes after the target passes the head."""


@dataclass
class Stroke:
    """Primitive parameters for one limb playing one drum."""

    goal: np.ndarray  # (4,)
    delta: np.ndarray  # (4,) bottom minus middle
    contact: float  # cycles from contact to the lowest point
    target: np.ndarray  # drum position the stroke was planned for
    error: float  # IK error (m), worst of top and bottom


@dataclass
class _Segment:
    start: float  # clock cycles
    score: Score


@dataclass
class Scheduled:
    """A beat a part must sound: ``c`` clock cycles; ``time`` once the clock has passed it."""

    part: str
    drum: str
    c: float
    tempo: float
    time: float | None = None
    hit: float | None = None
    stroke: tuple[str, str, str] | None = None  # (part, previous beat, drum): its learned lag


@dataclass
class DrumLog:
    """What the run did, for metrics and the seed's Fig. 5."""

    t: list[float] = field(default_factory=list)
    target: list[np.ndarray] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    mu: list[np.ndarray] = field(default_factory=list)
    goal: list[np.ndarray] = field(default_factory=list)
    omega: list[float] = field(default_factory=list)
    frozen: list[np.ndarray] = field(default_factory=list)
    heard: list[tuple[str, float, str | None]] = field(default_factory=list)
    score_changes: list[tuple[float, float]] = field(default_factory=list)  # (request t, bar t)
    sightings: list[tuple[float, str, np.ndarray]] = field(default_factory=list)


class DrumBehavior:
    """The drumming manager + generator (see the module docstring)."""

    def __init__(
        self,
        score: Score,
        control_dt: float = 0.01,
        feedback: bool = True,
        vision: bool = True,
        score_file: str | Path | None = None,
        vision_period: float = VISION_PERIOD,
        timing_gain: float = 0.3,
        log: bool = True,
    ) -> None:
        self.score = score
        self.control_dt = control_dt
        self.feedback = feedback
        self.vision = vision
        self.vision_period = vision_period
        self.timing_gain = timing_gain
        self.score_file = Path(score_file) if score_file is not None else None
        self._mtime = self._stat()
        self.log = DrumLog() if log else None
        self.dofs = DRUM_DOFS
        self.scheduled: list[Scheduled] = []
        self.messages: list[str] = []
        self.max_step = 0.0  # largest per-tick change of any driven target after the lead-in
        self.vision_frames = 0
        self.vision_failures = 0

    # ------------------------------------------------------------------ set-up
    def _stat(self) -> float | None:
        try:
            return self.score_file.stat().st_mtime_ns if self.score_file else None
        except OSError:
            return None

    def start(self, robot: Robot, reading: Reading) -> None:
        self.robot = robot
        self.kin = robot.kinematics
        names = list(robot.joint_names)
        self.idx = np.array([names.index(j) for j in self.dofs])
        self.part_idx = {p: np.array([self.dofs.index(j) for j in PART_DOFS[p]]) for p in PARTS}
        lo, hi = np.asarray(robot.joint_limits, float).T
        self.lo, self.hi = lo[self.idx], hi[self.idx]
        self.q_start = np.clip(np.asarray(reading.q, float), lo, hi)
        self.hold = self.q_start.copy()
        instruments = find(robot, Instruments)
        kit = instruments.drum_kit() if instruments is not None else ()
        self.kit: dict[str, DrumInfo] = {d.name: d for d in kit}
        self.ears = find(robot, Hearing)
        if self.ears is not None:
            self.ears.heard()  # hits before the start are not this run's
        self.est: dict[str, np.ndarray] = {n: d.pos.copy() for n, d in self.kit.items()}
        self.seen: set[str] = set()
        self.strokes: dict[tuple[str, str], Stroke] = {}
        self.lag = dict.fromkeys(LIMBS, SERVO_LAG)
        self.stroke_lag: dict[tuple[str, str, str], float] = {}
        self._lag_n: dict[tuple[str, str, str], int] = {}
        self._prev_beat = dict.fromkeys(LIMBS, REST)
        self._last_freeze = dict.fromkeys(LIMBS, -math.inf)
        self._setup_head()
        self._setup_vision()

        n = len(self.dofs)
        self.mp = MotorPrimitives(n, dt=self.control_dt, **DISCRETE)
        st = self.mp.state
        q0 = self.q_start[self.idx]
        st["x"][:] = q0
        st["y"][:] = q0
        self.goal = q0.copy()
        self.goal[self.part_idx["head"]] = self.gaze
        self.mu = np.full(n, -1.0)
        self.a = np.full(n, 50.0)
        self.cphase = np.zeros(n)
        self.mp.set(
            goal=self.goal, mu=self.mu, a=self.a, omega=2 * math.pi * self.score.tempo,
            clock_omega=2 * math.pi * self.score.tempo, clock_a=20.0, clock_coupling=0.0,
        )  # fmt: skip
        self.t0 = float(reading.time)
        self.t = self.t0
        self.c = 0.0  # unwrapped clock phase, cycles
        self._theta = 0.0
        c0 = math.ceil(LEAD_IN * self.score.tempo)
        self.segments = [_Segment(float(c0), self.score)]
        self.ptr = {p: (0, 0) for p in PARTS}  # (segment, beat j) of each part's next beat
        self.starts: list[tuple[float, str, Stroke, float]] = []  # rhythms to start from rest
        self._last_c = dict.fromkeys(PARTS, -math.inf)  # clock phase of each part's last beat
        self._last_target = q0.copy()
        self._next_vision = self.t0 + 0.8
        self._next_watch = self.t0 + 0.5
        self._tempo_now = self.score.tempo
        for p in LIMBS:  # go to the hover of each limb's first drum during the lead-in
            first = self._next_drum(p, 0, 0)
            if first is not None:
                s = self._stroke(p, first)
                self.goal[self.part_idx[p]] = s.goal - s.delta
        self.mp.set(goal=self.goal)

    def _setup_head(self) -> None:
        """Neck angles pointing the eyes at the middle of the drums (not the pedals)."""
        head = self.part_idx["head"]
        played = self.score.drums()
        drums = [d.pos for d in self.kit.values() if d.kind == "drum" and d.name in played]
        drums = drums or [d.pos for d in self.kit.values() if d.kind == "drum"]
        self.gaze = self.q_start[self.idx][head].copy()
        self.eyes = find(self.robot, Eyes)
        self.cams = None
        if self.eyes is not None:
            try:
                self.cams = (self.eyes.camera_info("left_eye"), self.eyes.camera_info("right_eye"))
            except ValueError:
                self.cams = None
        if not drums or self.cams is None or not hasattr(self.kin, "pose"):
            return
        aim = np.mean(drums, axis=0)
        q = self.q_start.copy()
        hj = self.idx[head]
        lo, hi = self.lo[head], self.hi[head]
        x = q[hj].copy()

        def err(v: np.ndarray) -> np.ndarray:
            qq = q.copy()
            qq[hj] = v
            p, R = self.kin.pose(qq, self.cams[0].frame)
            cp, cR = p + R @ self.cams[0].pos, R @ self.cams[0].rot
            d = (aim - cp) / np.linalg.norm(aim - cp)
            return d - cR[:, 2]  # optical axis towards the aim

        for _ in range(20):  # Gauss-Newton on neck pitch and yaw, roll kept
            e = err(x)
            J = np.zeros((3, 3))
            for k in (0, 2):
                dx = np.zeros(3)
                dx[k] = 1e-4
                J[:, k] = (err(x + dx) - e) / 1e-4
            step = np.linalg.lstsq(J[:, [0, 2]], -e, rcond=None)[0]
            x[[0, 2]] = np.clip(x[[0, 2]] + step, lo[[0, 2]] + 0.02, hi[[0, 2]] - 0.02)
            if np.linalg.norm(step) < 1e-5:
                break
        self.gaze = x

    def _setup_vision(self) -> None:
        self.locators = None
        if not self.vision or self.eyes is None or self.cams is None:
            return
        from icub_cpg.perception.markers import MarkerLocator

        sizes = {d.marker_id: d.marker_size for d in self.kit.values() if d.kind == "drum"}
        self.marker_drum = {d.marker_id: d.name for d in self.kit.values() if d.kind == "drum"}
        self.locators = (MarkerLocator(self.cams[0], sizes), MarkerLocator(self.cams[1], sizes))

    # ------------------------------------------------------------------ strokes
    def _stroke(self, part: str, drum: str) -> Stroke:
        key = (part, drum)
        pos = self.est[drum]
        s = self.strokes.get(key)
        if s is not None and np.linalg.norm(s.target - pos) < 0.003:
            return s
        s = self._plan(part, drum, pos, None if s is None else s)
        self.strokes[key] = s
        return s

    def _plan(self, part: str, drum: str, pos: np.ndarray, old: Stroke | None) -> Stroke:
        target = pos
        frame = FRAMES[part]
        joints = PART_DOFS[part]
        pedal = self.kit[drum].kind == "pedal"
        top, depth = (PEDAL_TOP, PEDAL_DEPTH) if pedal else (ARM_TOP, ARM_DEPTH)
        ji = self.idx[self.part_idx[part]]
        seed = self.q_start.copy()
        if not pedal:
            side = math.copysign(1.0, self.kin.point(self.q_start, frame)[1])
            pos = pos + np.array([0.0, side * SPOT * self.kit[drum].radius, 0.0])
            if old is None and target[1] * side < 0.0:  # across the midline: elbow out
                seed[ji[1]] += ELBOW_OUT
        if old is not None:
            seed[ji] = old.goal - old.delta
        up = np.array([0.0, 0.0, 1.0])
        best = None
        for attempt in range(3):
            if attempt:
                rng = np.random.default_rng(attempt)
                seed = self.q_start.copy()
                seed[ji] = rng.uniform(self.lo[self.part_idx[part]], self.hi[self.part_idx[part]])
            q_top = self.kin.solve(frame, pos + top * up, seed, joints)
            q_bot = self.kin.solve(frame, pos - depth * up, q_top, joints)
            e = max(
                float(np.linalg.norm(self.kin.point(q_top, frame) - (pos + top * up))),
                float(np.linalg.norm(self.kin.point(q_bot, frame) - (pos - depth * up))),
            )
            if best is None or e < best[0]:
                best = (e, q_top, q_bot)
            if e < 0.003:
                break
        e, q_top, q_bot = best
        a, b = q_top[ji], q_bot[ji]
        goal, delta = (a + b) / 2, (b - a) / 2
        # contact phase: tip height along the down-swing q(th) = goal + delta cos(th), th -pi..0
        q = self.q_start.copy()
        th = np.linspace(-math.pi, 0.0, 64)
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
            v = -math.pi / 2
        return Stroke(goal, delta, -v / (2 * math.pi), target.copy(), e)

    # ------------------------------------------------------------------ score handling
    def set_score(self, score: Score) -> float:
        """Play ``score`` from the next bar; returns the clock time (cycles) it starts at."""
        seg_i = max(i for i, s in enumerate(self.segments) if s.start <= max(self.c, 0.0)) if any(
            s.start <= self.c for s in self.segments) else 0  # fmt: skip
        seg = self.segments[seg_i]
        if self.c < seg.start:
            start = seg.start
            self.segments = self.segments[:seg_i]
        else:
            bar = seg.score.bar
            start = seg.start + bar * (math.floor((self.c - seg.start) / bar) + 1)
            self.segments = self.segments[: seg_i + 1]
        self.segments.append(_Segment(start, score))
        new_i = len(self.segments) - 1
        for p in PARTS:  # beats of the new bar already sent go again with the new score
            si, j = self.ptr[p]
            if si >= new_i or (si < len(self.segments) and self.segments[si].start + j >= start):
                self.ptr[p] = (new_i, 0)
            elif si >= len(self.segments):
                self.ptr[p] = (new_i, 0)
        self.scheduled = [s for s in self.scheduled if s.c < start or s.time is not None]
        self._pending_rollback(start)
        if self.log is not None:
            self.log.score_changes.append((self.t, start))
        return start

    def _pending_rollback(self, start: float) -> None:
        for p in PARTS:
            si, j = self.ptr[p]
            if si < len(self.segments) - 1 and self.segments[si].start + j >= start:
                self.ptr[p] = (len(self.segments) - 1, 0)

    def _beat(self, p: str, si: int, j: int) -> tuple[float, str]:
        seg = self.segments[si]
        return seg.start + j + seg.score.phase_of(p), seg.score.beat(p, j % seg.score.bar)

    def _advance(self, si: int, j: int) -> tuple[int, int]:
        j += 1
        if (
            si + 1 < len(self.segments)
            and self.segments[si].start + j >= self.segments[si + 1].start
        ):
            return si + 1, 0
        return si, j

    def _next_drum(self, p: str, si: int, j: int) -> str | None:
        """The next drum ``p`` plays from beat (si, j) on, within one bar."""
        seg = self.segments[si]
        for k in range(seg.score.bar):
            b = seg.score.beat(p, (j + k) % seg.score.bar)
            if b not in (REST, NOD):
                return b
        return None

    def _send(self, p: str, si: int, j: int) -> None:
        c_beat, what = self._beat(p, si, j)
        seg = self.segments[si]
        ii = self.part_idx[p]
        if p == "head":
            on = what == NOD
            k = ii[0]  # neck pitch nods
            self.mu[k] = NOD_AMPLITUDE**2 if on else -(NOD_AMPLITUDE**2)
            self.a[k] = A_NORM / NOD_AMPLITUDE**2
            self.cphase[k] = seg.score.phase_of(p)
            self.goal[ii] = self.gaze
            self._push()
            return
        if what == REST:
            nxt = self._next_drum(p, si, j)
            if nxt is not None:  # wait at the top of the next drum's stroke (clear of rims)
                s = self._stroke(p, nxt)
                self.goal[ii] = s.goal - s.delta
            amp2 = np.maximum(np.abs(self.mu[ii]), 1e-6)
            self.mu[ii] = -amp2
            self.a[ii] = A_NORM / amp2
            self._push()
            self._prev_beat[p] = REST
            return
        s = self._stroke(p, what)
        key = (p, self._prev_beat[p], what)
        self._prev_beat[p] = what
        self.scheduled.append(Scheduled(p, what, c_beat, seg.score.tempo, stroke=key))
        lag = s.contact + self.stroke_lag.get(key, self.lag[p]) * seg.score.tempo
        base = seg.score.phase_of(p) + lag
        if np.all(self.mu[ii] <= 0):
            # from rest: wait at the top of this stroke; the rhythm starts there, at the top of
            # its cycle, when the clock reaches that phase (see _start)
            self.goal[ii] = s.goal - s.delta
            self._push()
            self.starts.append((c_beat + lag - 0.5, p, s, base))
            return
        self._switch_on(p, s, base)

    def _switch_on(self, p: str, s: Stroke, base: float) -> None:
        ii = self.part_idx[p]
        amp = np.abs(s.delta)
        on = amp > 1e-3
        m = amp**2 / (1.0 + CLOCK_K / (2.0 * A_NORM))
        self.goal[ii] = s.goal
        self.mu[ii] = np.where(on, m, -np.maximum(m, 1e-6))
        self.a[ii] = A_NORM / np.maximum(m, 1e-6)
        self.cphase[ii] = (base + np.where(s.delta < 0, 0.5, 0.0)) % 1.0
        self._push(clock=ii)

    def _start(self, p: str, s: Stroke, base: float) -> None:
        """Switch a rhythm on from rest at the top of its cycle: the discrete state jumps to the
        stroke's middle while the output x stays where it is (x - y = -delta, z = 0)."""
        ii = self.part_idx[p]
        st = self.mp.state
        x = st["x"][ii].copy()
        self._switch_on(p, s, base)
        st["y"][ii] = s.goal
        st["v"][ii] = 0.0
        st["h"][ii] = DISCRETE["p"]
        st["x"][ii] = x
        st["z"][ii] = 0.0

    def _push(self, clock: np.ndarray | None = None) -> None:
        kc = self.mp.get("clock_coupling")
        if clock is not None:
            kc[clock] = CLOCK_K
        self.mp.set(goal=self.goal, mu=self.mu, a=self.a, clock_phase=self.cphase,
                    clock_coupling=kc)  # fmt: skip

    # ------------------------------------------------------------------ feedback
    def _hits(self, reading: Reading) -> None:
        hits = self.ears.heard() if self.ears is not None else ()
        for h in hits:
            drum, t, who = h[0], float(h[1]), (h[2] if len(h) > 2 else None)
            c_hit = self.c - (self.t - t) * self._tempo_now
            best = None
            for s in self.scheduled:
                if s.drum == drum and s.hit is None and abs(s.c - c_hit) < 0.35:
                    if best is None or abs(s.c - c_hit) < abs(best.c - c_hit):
                        best = s
            part = best.part if best is not None else who
            if best is not None:
                best.hit = t
                sched = best.time if best.time is not None else self.t + (best.c - self.c) / (
                    best.tempo)  # fmt: skip
                err = t - sched
                if part in self.lag and self.timing_gain > 0 and abs(err) < TIMING_WINDOW:
                    self._learn(part, best.stroke, err)
            if self.log is not None:
                self.log.heard.append((drum, t, part))
            if (
                self.feedback
                and part in LIMBS
                and (t - self._last_freeze[part] > REFRACTORY / self._tempo_now)
            ):
                self._last_freeze[part] = t
                mask = np.zeros(len(self.dofs), dtype=bool)
                mask[self.part_idx[part]] = True
                self.mp.freeze(mask)

    def _learn(self, part: str, key: tuple[str, str, str] | None, err: float) -> None:
        """Correct the learned lag of a stroke by a heard timing error ``err`` (s, late > 0).

        Each kind of stroke (part, previous beat, drum) has its own lag: the right arm's tom
        after a rest and its snare after the tom came 35 ms early and 40 ms late with one lag
        per limb.  A stroke's first hits set its lag to their mean (gain 1/n), later ones
        move it by ``timing_gain``; a stroke not yet heard uses its limb's lag."""
        if key is not None:
            n = self._lag_n.get(key, 0) + 1
            self._lag_n[key] = n
            lag = self.stroke_lag.get(key, self.lag[part]) - max(self.timing_gain, 1.0 / n) * err
            self.stroke_lag[key] = float(np.clip(lag, -0.1, 0.2))
        self.lag[part] = float(np.clip(self.lag[part] - self.timing_gain * err, -0.1, 0.2))

    def _look(self, reading: Reading) -> None:
        from icub_cpg.perception.markers import camera_pose, locate_stereo

        q = np.asarray(reading.q, float)
        imgs = (self.eyes.image("left_eye"), self.eyes.image("right_eye"))
        hp, hR = self.kin.pose(q, self.cams[0].frame)
        poses = (camera_pose(hp, hR, self.cams[0]), camera_pose(hp, hR, self.cams[1]))
        seen = locate_stereo(*self.locators, imgs, poses)
        self.vision_frames += 1
        if not seen:
            self.vision_failures += 1
        for mid, s in seen.items():
            name = self.marker_drum[mid]
            pos = s.position - self.kit[name].marker_offset
            if name not in self.seen:
                self.est[name] = pos.copy()
                self.seen.add(name)
            else:
                self.est[name] = self.est[name] + 0.7 * (pos - self.est[name])
            if self.log is not None:
                self.log.sightings.append((reading.time, name, pos.copy()))

    def _watch(self) -> None:
        m = self._stat()
        if m is None or m == self._mtime:
            return
        self._mtime = m
        try:
            score = load_score(self.score_file)
        except ScoreError as exc:
            msg = f"score file changed but is not valid, still playing the old one: {exc}"
            print(f"icub-cpg drum: {msg}", file=sys.stderr)
            self.messages.append(msg)
            return
        self.set_score(score)

    # ------------------------------------------------------------------ the loop
    def update(self, reading: Reading) -> np.ndarray:
        t = float(reading.time)
        self.t = t
        if self.score_file is not None and t >= self._next_watch:
            self._next_watch = t + 0.5
            self._watch()
        if self.locators is not None and t >= self._next_vision:
            self._next_vision = t + self.vision_period
            self._look(reading)
        self._hits(reading)
        # segment starts: tempo of the new score
        cur = [s for s in self.segments if s.start <= self.c + 1e-9]
        tempo = (cur[-1] if cur else self.segments[0]).score.tempo
        if tempo != self._tempo_now:
            self._tempo_now = tempo
            self.mp.set(omega=2 * math.pi * tempo, clock_omega=2 * math.pi * tempo)
        for p in PARTS:
            while True:
                si, j = self.ptr[p]
                c_beat, _ = self._beat(p, si, j)
                # not before the part's previous beat has sounded (a phase change at a bar
                # can bring a beat's send time before the last beat of the old bar)
                if self.c < max(c_beat - SEND_LEAD, self._last_c[p] + 0.25):
                    break
                self._last_c[p] = c_beat
                self._send(p, si, j)
                self.ptr[p] = self._advance(si, j)
        for item in [it for it in self.starts if self.c >= it[0]]:
            self.starts.remove(item)
            self._start(*item[1:])
        c_prev = self.c
        x = self.mp.step()
        xc, zc = self.mp.clock
        th = math.atan2(zc, xc)
        d = (th - self._theta + math.pi) % (2 * math.pi) - math.pi
        self._theta = th
        self.c += d / (2 * math.pi)
        # beats whose clock phase has just been passed get their time (interpolated)
        for s in self.scheduled:
            if s.time is None and c_prev <= s.c < self.c:
                s.time = t + (s.c - c_prev) / (self.c - c_prev) * self.control_dt
        target = self.hold.copy()
        target[self.idx] = np.clip(x, self.lo, self.hi)
        step = float(np.max(np.abs(target[self.idx] - self._last_target)))
        if t - self.t0 > LEAD_IN:
            self.max_step = max(self.max_step, step)
        self._last_target = target[self.idx].copy()
        if self.log is not None:
            lg = self.log
            lg.t.append(t)
            lg.target.append(target[self.idx].copy())
            lg.q.append(np.asarray(reading.q, float)[self.idx].copy())
            lg.mu.append(self.mu.copy())
            lg.goal.append(self.goal.copy())
            lg.omega.append(2 * math.pi * self._tempo_now)
            lg.frozen.append(self.mp.frozen.copy())
        return target


# ---------------------------------------------------------------------- metrics
def evaluate(
    scheduled: Sequence[Scheduled],
    heard: Sequence[Any],
    end: float,
    window: float = 0.15,
) -> dict[str, Any]:
    """Match heard hits (drum, time[, part]) to scheduled beats on the same drum.

    A scheduled beat is hit if a heard hit on its drum lies within ``window`` s (or a quarter
    beat, whichever is smaller) and is not matched to another beat.  Beats within that window
    of ``end`` are not owed (neither counted nor missed), but a hit for one of them is not an
    extra hit either.  Returns the ``icub-cpg drum`` JSON keys.
    """
    timed = [s for s in scheduled if s.time is not None]
    due = [(s, float(s.time)) for s in timed]
    if len(timed) >= 2:  # beats the clock had not yet passed: project them on its steady cycle
        slope, offset = np.polyfit([s.c for s in timed], [s.time for s in timed], 1)
        due += [(s, float(offset + slope * s.c)) for s in scheduled if s.time is None]
    due.sort(key=lambda st: st[1])
    heard_l = sorted(((h[0], float(h[1]), h[2] if len(h) > 2 else None) for h in heard),
                     key=lambda h: h[1])  # fmt: skip
    used = [False] * len(heard_l)
    hits, errors, missed = [], [], 0
    counted = 0
    for s, when in due:
        w = min(window, 0.25 / s.tempo)
        if when > end + w:
            continue
        at_edge = when > end - w  # too close to the end to be owed: neither counted nor missed
        best, bi = None, -1
        for i, (drum, t, _p) in enumerate(heard_l):
            if used[i] or drum != s.drum or abs(t - when) > w:
                continue
            if best is None or abs(t - when) < abs(best - when):
                best, bi = t, i
        if at_edge:
            if bi >= 0:
                used[bi] = True  # a hit for this beat is not an extra hit either
            continue
        counted += 1
        if bi < 0:
            missed += 1
            continue
        used[bi] = True
        errors.append(abs(best - when) * 1000.0)
        hits.append({"part": s.part, "drum": s.drum, "time_s": best, "scheduled_s": when})
    extra = []
    for i, (drum, t, p) in enumerate(heard_l):
        if not used[i] and t <= end:
            extra.append({"part": p, "drum": drum, "time_s": t, "scheduled_s": None})
    e = np.asarray(errors) if errors else np.asarray([np.nan])
    return {
        "hits": hits + extra,
        "timing_error_ms": {
            "median": float(np.median(e)),
            "p95": float(np.percentile(e, 95)),
            "max": float(np.max(e)),
        },
        "missed": missed,
        "extra": len(extra),
        "scheduled": counted,
        "hit_rate": (counted - missed) / counted if counted else float("nan"),
    }
