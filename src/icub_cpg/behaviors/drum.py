"""Score-driven whole-body drumming (seed section "Drumming", Eqs 1-2, Figs 3-6).

Generator: one :class:`~icub_cpg.cpg.MotorPrimitives` network of the 19 drumming DoFs (4 per
limb, 3 in the head).  Every DoF is a discrete primitive (goal ``g``) with a Hopf oscillator on
it (amplitude on/off by ``mu``), all at the score's frequency ``omega = 2 pi tempo``, and every
limb DoF is coupled one way to the network's clock (:data:`CLOCK_K`), with a per-limb phase
lag (``clock_phase``) relative to the bass-drum leg.

Strokes (:mod:`~icub_cpg.behaviors.drum_plan`): for a limb and a drum, IK gives the top and the
bottom of a stroke through the head; the goal is their middle and the oscillation's amplitude
per DoF half their difference (a DoF moving the other way runs half a cycle shifted), so one
cycle of the oscillator is one stroke, lowest point at the limb's clock phase.  The phase at
which the striking point meets the head and the servo lag (learned from heard hits per kind of
stroke) are subtracted so that the contact, not the lowest point, lands on the beat.

Manager: the clock's unwrapped phase counts beats (:mod:`~icub_cpg.behaviors.drum_schedule`).
:data:`SEND_LEAD` beats before a part's beat it sends that part's parameters for the beat (goal
of the drum, amplitude on, or off for a rest; phase lag), as the 2010 manager did once per
beat.  Drum positions come from the head's eyes every ``vision_period`` s
(:mod:`~icub_cpg.behaviors.drum_vision`); a drum whose estimate moved re-plans its strokes.  A
hit heard on a drum (the robot's :class:`~icub_cpg.robot.protocol.Hearing`) goes to the part
scheduled on it; with ``feedback`` that limb freezes (Eqs 1-2, ``MotorPrimitives.freeze``) and
resumes by itself in phase with the clock, unless its next beat is on another drum: then the
stick leaves the head at once, its rhythm still locked to the clock.

A score change (``set_score``, or a watched score file) takes effect at the next bar: the
clock-phase boundary after the request; beats of that bar already sent are sent again.  All
changes are parameter changes of the dynamical systems, so no joint target jumps.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from icub_cpg.behaviors.drum_plan import (
    ARMS,
    PART_DOFS,
    TIMING_GAIN,
    ContactTiming,
    DrumJoints,
    Stroke,
    StrokePlanner,
    score_conflicts,
    wait_pose,
)
from icub_cpg.behaviors.drum_schedule import BeatSchedule, Scheduled
from icub_cpg.behaviors.drum_state import BeatClock, Drive, DrumLog, HitReflex, PendingStart
from icub_cpg.behaviors.drum_vision import FIRST_LOOK, VISION_PERIOD, DrumTracker
from icub_cpg.behaviors.loop import CONTROL_DT
from icub_cpg.behaviors.score import NOD, PARTS, REST, Score, ScoreError, load_score
from icub_cpg.cpg import MU_OFF, MotorPrimitives
from icub_cpg.robot.icub import DRUM_DOFS, LIMBS
from icub_cpg.robot.protocol import Eyes, Hearing, Instruments, Reading, Robot, find

__all__ = ["DrumBehavior", "DrumLog", "Scheduled", "Stroke"]

A_NORM = 30.0
"""Hopf convergence rate ``a * |mu|`` (1/s) of a playing DoF: amplitude on/off within ~0.1 s."""
A_REST = 50.0
"""Hopf rate ``a`` (1/(s rad^2)) of every DoF before its first beat (``mu`` = ``MU_OFF``)."""
CLOCK_K = 6.0
"""One-way clock coupling (1/s): phase locking at rate ~K/2."""
CLOCK_A = 20.0
"""Hopf rate ``a`` (1/s) of the clock's unit oscillator: its radius returns to 1 at ~2a."""
DISCRETE = {"b": 40.0, "p": 1.0, "d": 20.0}
"""Discrete primitive (Eqs 3-5): the 2010 drumming code's go rate ``d`` 20 and go max ``p`` 1,
and ``b`` 40 (1/s), twice that code's, so that a 0.3 rad goal change is followed within 0.3 s
(see docs/drumming.md, History)."""
SEND_LEAD = 0.6
"""The manager sends a beat's parameters this many beats before it sounds."""
LEAD_IN = 2.0
"""Seconds before the first bar (head turns to the drums, eyes find them, limbs go to hover)."""
NOD_AMPLITUDE = 0.06
"""Amplitude (rad) of the head's nod."""
NOD_JOINT = "neck_pitch"
"""The joint that nods."""
WATCH_PERIOD = 0.5
"""Time (s) between two checks of the score file for a change."""
MIN_AMPLITUDE = 1e-3
"""A DoF that moves less than this (rad) in a stroke does not oscillate in it."""
MU_FLOOR = 1e-6
"""Smallest ``|mu|`` (rad^2) sent, keeping ``a = A_NORM / |mu|`` finite."""


@dataclass
class _Playing:
    """Everything a started run holds (made by :meth:`DrumBehavior.start`)."""

    joints: DrumJoints
    tracker: DrumTracker
    planner: StrokePlanner
    timing: ContactTiming
    beats: BeatSchedule
    mp: MotorPrimitives
    drive: Drive
    gaze: np.ndarray
    ears: Hearing | None
    tempo: float  # beats/s now
    next_vision: float  # time (s) of the next look
    next_watch: float  # time (s) of the next check of the score file
    last_target: np.ndarray  # the drumming DoFs' previous targets (rad)
    offset: np.ndarray  # the score's goal offset per DoF (rad, Score.dofs)
    off: np.ndarray  # the score switches the DoF's rhythm off (bool)
    clock: BeatClock = field(default_factory=BeatClock)
    reflex: HitReflex = field(default_factory=HitReflex)
    starts: list[PendingStart] = field(default_factory=list)
    prev_beat: dict[str, str] = field(default_factory=lambda: dict.fromkeys(LIMBS, REST))


class DrumBehavior:
    """The drumming manager + generator (see the module docstring).

    ``score``: what to play; ``control_dt`` (s): the control period; ``feedback``: freeze a
    limb on its hits (Eqs 1-2); ``vision``: locate the drums with the eyes (else nominal kit
    positions); ``score_file``: a file watched for a new score; ``vision_period`` (s): time
    between looks; ``timing_gain`` in [0, 1]: how much of a heard timing error corrects the
    learned lag (0: none); ``log``: keep a :class:`DrumLog`.
    """

    def __init__(
        self,
        score: Score,
        control_dt: float = CONTROL_DT,
        feedback: bool = True,
        vision: bool = True,
        score_file: str | Path | None = None,
        vision_period: float = VISION_PERIOD,
        timing_gain: float = TIMING_GAIN,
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
        self.messages: list[str] = []
        self.max_step = 0.0  # largest per-tick change (rad) of any driven target after the lead-in
        self.vision_frames = 0
        self.vision_failures = 0
        self.t0 = 0.0  # start time (s)
        self.t = 0.0  # time of the last update (s)
        self._p: _Playing | None = None

    @property
    def scheduled(self) -> list[Scheduled]:
        """Every beat sent so far, in the order sent."""
        return self._p.beats.scheduled if self._p is not None else []

    @property
    def part_idx(self) -> dict[str, np.ndarray]:
        """Score part -> indices of its DoFs in :attr:`dofs` (after :meth:`start`)."""
        return self._playing.joints.part_idx

    @property
    def _playing(self) -> _Playing:
        if self._p is None:
            raise RuntimeError("DrumBehavior: call start() first")
        return self._p

    # ------------------------------------------------------------------ set-up
    def _stat(self) -> float | None:
        try:
            return self.score_file.stat().st_mtime_ns if self.score_file else None
        except OSError:
            return None

    def conflicts(self, robot: Robot, reading: Reading) -> list[str]:
        """Why :attr:`score` cannot be played on ``robot`` from ``reading``'s posture, with
        the kit where the robot is told it is (empty: it can;
        :func:`~icub_cpg.behaviors.drum_plan.score_conflicts`)."""
        joints = DrumJoints.of(robot, self.dofs, reading.q)
        instruments = find(robot, Instruments)
        kit = {d.name: d for d in (instruments.drum_kit() if instruments is not None else ())}
        planner = StrokePlanner(robot.kinematics, joints, kit).for_score(self.score)
        return score_conflicts(self.score, planner, {n: d.pos for n, d in kit.items()})

    def why_not(self, score: Score) -> list[str]:
        """Why ``score`` cannot be played from now on, with the drums where the eyes put them
        (empty: it can; :func:`~icub_cpg.behaviors.drum_plan.score_conflicts`)."""
        p = self._playing
        return score_conflicts(score, p.planner.for_score(score), p.tracker.est)

    def start(self, robot: Robot, reading: Reading) -> None:
        """Set the generator up at ``reading``'s posture; limbs go to their first hover."""
        joints = DrumJoints.of(robot, self.dofs, reading.q)
        instruments = find(robot, Instruments)
        kit = instruments.drum_kit() if instruments is not None else ()
        ears = find(robot, Hearing)
        if ears is not None:
            ears.heard()  # hits before the start are not this run's
        kin = robot.kinematics
        tracker = DrumTracker(kit, find(robot, Eyes), kin, self.vision)
        gaze = tracker.gaze(joints, self.score.drums())
        n = len(self.dofs)
        mp = MotorPrimitives(n, dt=self.control_dt, **DISCRETE)
        st = mp.state
        q0 = joints.q_start[joints.idx]
        st["x"][:] = q0
        st["y"][:] = q0
        drive = Drive(q0.copy(), np.full(n, MU_OFF), np.full(n, A_REST), np.zeros(n))
        drive.goal[joints.part_idx["head"]] = gaze
        omega = 2 * math.pi * self.score.tempo
        mp.set(goal=drive.goal, mu=drive.mu, a=drive.a, omega=omega, clock_omega=omega,
               clock_a=CLOCK_A, clock_coupling=0.0)  # fmt: skip
        self.t0 = float(reading.time)
        self.t = self.t0
        bar0 = math.ceil(LEAD_IN * self.score.tempo)  # the first bar's clock phase (cycles)
        self._p = p = _Playing(
            joints=joints,
            tracker=tracker,
            planner=StrokePlanner(kin, joints, tracker.kit).for_score(self.score),
            timing=ContactTiming(self.timing_gain),
            beats=BeatSchedule.starting(self.score, float(bar0)),
            mp=mp,
            drive=drive,
            gaze=gaze,
            ears=ears,
            tempo=self.score.tempo,
            next_vision=self.t0 + FIRST_LOOK,
            next_watch=self.t0 + WATCH_PERIOD,
            last_target=q0.copy(),
            offset=np.zeros(n),
            off=np.zeros(n, dtype=bool),
        )
        for limb in LIMBS:  # go to the hover of each limb's first drum during the lead-in
            first = p.beats.next_drum(limb, 0, 0)
            if first is not None:
                drive.goal[joints.part_idx[limb]] = self._stroke(limb, first).top
        mp.set(goal=drive.goal)

    def _stroke(self, part: str, drum: str) -> Stroke:
        p = self._playing
        return p.planner.stroke(part, drum, p.tracker.est[drum])

    # ------------------------------------------------------------------ score handling
    def set_score(self, score: Score) -> float:
        """Play ``score`` from the next bar; returns the clock time (cycles) it starts at."""
        p = self._playing
        start = p.beats.change(score, p.clock.c)
        p.planner = p.planner.for_score(score)
        if self.log is not None:
            self.log.score_changes.append((self.t, start))
        return start

    def _send(self, part: str, si: int, j: int) -> None:
        """Send ``part``'s parameters for its beat ``j`` of segment ``si``."""
        p = self._playing
        dr = p.drive
        c_beat, what = p.beats.beat(part, si, j)
        seg = p.beats.segments[si]
        ii = p.joints.part_idx[part]
        for k in ii:  # the score's per-DoF settings, from this beat of its segment on
            d = seg.score.dof(p.joints.names[k])
            p.offset[k], p.off[k] = d.goal, not d.rhythm
        if part == "head":
            k = ii[PART_DOFS["head"].index(NOD_JOINT)]
            dr.mu[k] = NOD_AMPLITUDE**2 if what == NOD else -(NOD_AMPLITUDE**2)
            dr.a[k] = A_NORM / NOD_AMPLITUDE**2
            dr.cphase[k] = seg.score.phase_of(part)
            dr.goal[ii] = p.gaze
            self._push()
            return
        if p.prev_beat[part] != what:  # another drum or a rest: a freeze's hold ends here
            mask = np.zeros(len(self.dofs), dtype=bool)
            mask[ii] = True
            p.mp.thaw(mask)
        if what == REST:
            if part in ARMS:  # the next drum's top, unless the other stick plays there
                dr.goal[ii] = wait_pose(seg.score, p.planner, p.tracker.est, part, j)
            elif (nxt := p.beats.next_drum(part, si, j)) is not None:
                dr.goal[ii] = self._stroke(part, nxt).top  # over the next pedal (clear of rims)
            amp2 = np.maximum(np.abs(dr.mu[ii]), MU_FLOOR)
            dr.mu[ii] = -amp2
            dr.a[ii] = A_NORM / amp2
            self._push()
            p.prev_beat[part] = REST
            return
        s = self._stroke(part, what)
        key = (part, p.prev_beat[part], what)
        p.prev_beat[part] = what
        p.beats.scheduled.append(Scheduled(part, what, c_beat, seg.score.tempo, stroke=key))
        lag = s.contact + p.timing.lag(part, key) * seg.score.tempo
        base = seg.score.phase_of(part) + lag
        if np.all(dr.mu[ii] <= 0):
            # from rest: wait at the top of this stroke; the rhythm starts there, at the top of
            # its cycle (half a cycle before the lowest point), when the clock reaches it
            dr.goal[ii] = s.top
            self._push()
            p.starts.append(PendingStart(c_beat + lag - 0.5, part, s, base))
            return
        self._switch_on(part, s, base)

    def _switch_on(self, part: str, s: Stroke, base: float) -> None:
        """Oscillate ``part`` through stroke ``s``, its lowest point ``base`` cycles behind the
        clock."""
        dr = self._playing.drive
        ii = self._playing.joints.part_idx[part]
        amp = np.abs(s.delta)
        on = amp > MIN_AMPLITUDE
        # the clock coupling adds to the radius: mu is lowered so the amplitude is |delta|
        m = amp**2 / (1.0 + CLOCK_K / (2.0 * A_NORM))
        dr.goal[ii] = s.goal
        dr.mu[ii] = np.where(on, m, -np.maximum(m, MU_FLOOR))
        dr.a[ii] = A_NORM / np.maximum(m, MU_FLOOR)
        # a DoF whose lowest point is at its negative end runs half a cycle shifted
        dr.cphase[ii] = (base + np.where(s.delta < 0, 0.5, 0.0)) % 1.0
        self._push(clock=ii)

    def _start(self, part: str, s: Stroke, base: float) -> None:
        """Switch a rhythm on from rest at the top of its cycle: the discrete state jumps to the
        stroke's middle while the output x stays where it is (x - y = -delta, z = 0).  A DoF
        whose rhythm the score switches off keeps its state: its goal is followed by the
        discrete primitive alone."""
        p = self._playing
        part_ii = p.joints.part_idx[part]
        ii = part_ii[~p.off[part_ii]]
        st = p.mp.state
        x = st["x"][ii].copy()
        self._switch_on(part, s, base)
        st["y"][ii] = s.goal[~p.off[part_ii]] + p.offset[ii]
        st["v"][ii] = 0.0
        st["h"][ii] = DISCRETE["p"]
        st["x"][ii] = x
        st["z"][ii] = 0.0

    def _push(self, clock: np.ndarray | None = None) -> None:
        """Send the drive to the generator; couple the DoFs ``clock`` to the clock."""
        p = self._playing
        kc = p.mp.get("clock_coupling")
        if clock is not None:
            kc[clock] = CLOCK_K
        dr = p.drive
        goal, mu = self._sent(dr)
        p.mp.set(goal=goal, mu=mu, a=dr.a, clock_phase=dr.cphase, clock_coupling=kc)

    def _sent(self, dr: Drive) -> tuple[np.ndarray, np.ndarray]:
        """The goal and ``mu`` sent for the drive: the score's per-DoF goal offsets added,
        the rhythms it switches off with ``mu`` below zero (the same ``|mu|``)."""
        p = self._playing
        off_mu = -np.maximum(np.abs(dr.mu), MU_FLOOR)
        return dr.goal + p.offset, np.where(p.off, off_mu, dr.mu)

    # ------------------------------------------------------------------ feedback
    def _hear(self) -> None:
        """Match the hits heard since the last tick to beats, learn their timing, freeze."""
        p = self._playing
        if p.ears is None:
            return
        for h in p.ears.heard():
            drum, t, who = h.drum, float(h.time), h.part
            c_hit = p.clock.c - (self.t - t) * p.tempo
            best = p.beats.claim(drum, c_hit, who)
            part = best.part if best is not None else who
            if best is not None:
                best.hit = t
                sched = best.time if best.time is not None else self.t + (best.c - p.clock.c) / (
                    best.tempo)  # fmt: skip
                p.timing.observe(part, best.stroke, t - sched)
            if self.log is not None:
                self.log.heard.append((drum, t, part))
            stays = part in p.beats.ptr and p.beats.beat(part, *p.beats.ptr[part])[1] in (
                drum, REST)  # fmt: skip
            if self.feedback and stays and p.reflex.fires(part, t, p.tempo):
                mask = np.zeros(len(self.dofs), dtype=bool)
                mask[p.joints.part_idx[part]] = True
                p.mp.freeze(mask)

    def _look(self, reading: Reading) -> None:
        sightings = self._playing.tracker.look(np.asarray(reading.q, float))
        self.vision_frames += 1
        if not sightings:
            self.vision_failures += 1
        if self.log is not None:
            for name, pos in sightings:
                self.log.sightings.append((reading.time, name, pos.copy()))

    def _watch(self) -> None:
        m = self._stat()
        if m is None or m == self._mtime:
            return
        self._mtime = m
        try:
            score = load_score(self.score_file)
            why = self.why_not(score)
            if why:
                raise ScoreError(f"{self.score_file}: the robot cannot play this score: "
                                 + "; ".join(why))  # fmt: skip
        except ScoreError as exc:
            msg = f"score file changed but is not valid, still playing the old one: {exc}"
            print(f"icub-cpg drum: {msg}", file=sys.stderr)
            self.messages.append(msg)
            return
        self.set_score(score)

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed`: the goal and ``mu`` the manager sent
        for the drumming DoF on ``joint`` and the score's frequency (None before
        :meth:`start` or for a joint that does not drum)."""
        if self._p is None:
            return None
        hit = np.flatnonzero(self._p.joints.idx == joint)
        if not hit.size:
            return None
        i = int(hit[0])
        goal, mu = self._sent(self._p.drive)
        return float(goal[i]), float(mu[i]), 2 * math.pi * self._p.tempo

    # ------------------------------------------------------------------ the loop
    def update(self, reading: Reading) -> np.ndarray:
        """One control tick: joint targets (rad) for every joint of the robot."""
        p = self._playing
        t = float(reading.time)
        self.t = t
        if self.score_file is not None and t >= p.next_watch:
            p.next_watch = t + WATCH_PERIOD
            self._watch()
        if p.tracker.sees and t >= p.next_vision:
            p.next_vision = t + self.vision_period
            self._look(reading)
        self._hear()
        tempo = p.beats.tempo_at(p.clock.c)  # a new segment brings its score's tempo
        if tempo != p.tempo:
            p.tempo = tempo
            p.mp.set(omega=2 * math.pi * tempo, clock_omega=2 * math.pi * tempo)
        for part in PARTS:
            while (due := p.beats.due(part, p.clock.c, SEND_LEAD)) is not None:
                self._send(part, *due)
        ready = [it for it in p.starts if p.clock.c >= it.c]
        p.starts = [it for it in p.starts if not p.clock.c >= it.c]
        for it in ready:
            self._start(it.part, it.stroke, it.base)
        x = p.mp.step()
        xc, zc = p.mp.clock
        c_prev = p.clock.follow(xc, zc)
        p.beats.pass_clock(c_prev, p.clock.c, t, self.control_dt)
        jn = p.joints
        target = jn.q_start.copy()
        target[jn.idx] = np.clip(x, jn.lo, jn.hi)
        step = float(np.max(np.abs(target[jn.idx] - p.last_target)))
        if t - self.t0 > LEAD_IN:
            self.max_step = max(self.max_step, step)
        p.last_target = target[jn.idx].copy()
        if self.log is not None:
            lg = self.log
            lg.t.append(t)
            lg.target.append(target[jn.idx].copy())
            lg.q.append(np.asarray(reading.q, float)[jn.idx].copy())
            goal, mu = self._sent(p.drive)
            lg.mu.append(mu)
            lg.goal.append(goal)
            lg.omega.append(2 * math.pi * p.tempo)
            lg.frozen.append(p.mp.frozen.copy())
        return target
