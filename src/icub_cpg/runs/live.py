"""Sessions in real time, changed while they run: what the browser GUI runs.

:class:`LiveSession` steps a simulated robot and its behaviour in a thread of its own, paced
to the wall clock, and keeps the last :data:`TRACE_S` s of one joint (the seed's Fig 5: the
target sent, the angle measured, and the goal, ``mu`` and ``omega`` of the primitive driving
it) and of the pads' forces.  :class:`LiveDrums` plays a score on the simulated drum stand.
Changes (:meth:`LiveDrums.set_tempo`, :meth:`LiveDrums.set_beat`) are
validated as a score file is (``behaviors.score.parse_score``) and checked for arms that
would meet (``DrumBehavior.conflicts`` of the new score); a valid one is played from the next
bar (``DrumBehavior.set_score``), an invalid one is refused with its message and the robot
goes on with the last good score.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from icub_cpg.behaviors.crawl import heading
from icub_cpg.behaviors.drum import DrumBehavior
from icub_cpg.behaviors.loop import CONTROL_DT, probe
from icub_cpg.behaviors.score import (
    DEFAULT_REACH,
    MAX_BEATS,
    PARTS,
    REST,
    Score,
    ScoreError,
    parse_score,
)
from icub_cpg.robot.icub import JOINT_NAMES, LIMBS
from icub_cpg.robot.protocol import Hit, Reading
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand

DEFAULT_SCORE: dict[str, Any] = {
    "tempo": 1.5,
    "phase": {"left_arm": 0.5},
    "right_arm": ["snare", "rest", "snare", "snare"],
    "left_arm": ["rest", "tom", "rest", "tom"],
    "right_leg": ["bass", "rest", "bass", "rest"],
    "left_leg": ["rest", "hihat", "rest", "hihat"],
    "head": ["rest", "rest", "rest", "rest"],
}
"""The score a session starts with when none is given (``examples/scores/basic.yaml``)."""

TRACE_S = 10.0
"""Seconds of history a session keeps for the live plots."""
TRACE_FIELDS = ("t", "target", "q", "goal", "mu", "omega", *(f"touch_{limb}" for limb in LIMBS),
                "heading")  # fmt: skip
"""The columns of :meth:`LiveSession.trace`: time (s); the watched joint's target and measured
angle (rad); its primitive's goal (rad), ``mu`` (rad^2) and ``omega`` (rad/s), NaN when no
primitive drives it; each limb pad's normal force (N); the root link's crawling direction
(rad, in (-pi, pi]; NaN without a base pose)."""

MAX_LAG_S = 0.5
"""A session behind the wall clock by more than this (s) stops catching up and goes on from
now (the simulation runs at up to 10x real time, so it falls behind only when starved)."""


@dataclass
class LiveState:
    """A snapshot of a session: simulated time (s), the score playing (as data), the tempo
    asked for (beats/s), the hits heard so far, the last refused change's message."""

    time_s: float
    score: dict[str, Any]
    tempo: float
    hits: list[Hit] = field(default_factory=list)
    error: str | None = None


class LiveSession:
    """A simulated robot and its behaviour stepped in real time in a thread of its own.

    ``sim``: the simulated robot; ``speed``: simulated seconds per wall second (1: real time,
    in (0, 10]); ``watch``: the joint the trace follows first.  Subclasses give the behaviour
    of each tick (:meth:`_tick`) and what may be changed; every change is validated and either
    applied or refused with a message (:attr:`error`), the robot going on as before.
    """

    def __init__(self, sim: SimRobot, speed: float = 1.0, watch: str = "r_shoulder_pitch") -> None:
        if not 0.0 < speed <= 10.0:
            raise ValueError(f"speed: expected simulated s per wall s in (0, 10], got {speed!r}")
        if watch not in JOINT_NAMES:
            raise ValueError(f"watch: unknown joint {watch!r}")
        self.speed = speed
        self.sim = sim
        self.robot = SafeRobot(sim)
        self.lock = threading.RLock()
        """Held while the simulation steps: hold it to read ``sim.data`` consistently."""
        self.error: str | None = None
        self.watched = watch
        self._joint = JOINT_NAMES.index(watch)
        self._trace = np.full((round(TRACE_S / CONTROL_DT), len(TRACE_FIELDS)), np.nan)
        self._n = 0  # samples written to the ring so far
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._calls: list[Callable[[], None]] = []
        self.reading: Reading | None = None
        """The last reading (set by the loop)."""

    # ------------------------------------------------------------------ what subclasses give
    def _begin(self, reading: Reading) -> None:
        """Start the behaviour (called once, the lock held)."""
        raise NotImplementedError

    def _tick(self, reading: Reading) -> np.ndarray:
        """One control tick: the joint targets (called with the lock held)."""
        raise NotImplementedError

    def _behavior(self) -> object:
        """The behaviour running now (what the trace probes)."""
        raise NotImplementedError

    # ------------------------------------------------------------------ shared
    def _refuse(self, why: str) -> str:
        with self.lock:
            self.error = why
        return why

    def watch(self, joint: str) -> str | None:
        """Follow ``joint`` in the trace from now on; returns why not (None: done)."""
        if joint not in JOINT_NAMES:
            return self._refuse(f"joint: unknown {joint!r} (expected one of the robot's joints)")
        with self.lock:
            self.watched = joint
            self._joint = JOINT_NAMES.index(joint)
            self._trace[:] = np.nan
            self._n = 0
        return None

    def joints(self) -> Sequence[str]:
        """The joints that may be watched."""
        return JOINT_NAMES

    def trace(self) -> dict[str, np.ndarray]:
        """The last :data:`TRACE_S` s, oldest first, by :data:`TRACE_FIELDS` name."""
        with self.lock:
            n, ring = self._n, self._trace
            size = len(ring)
            rows = ring[:n] if n < size else np.roll(ring, -(n % size), axis=0)
            rows = rows.copy()
        return {name: rows[:, k] for k, name in enumerate(TRACE_FIELDS)}

    def _record(self, reading: Reading, targets: np.ndarray) -> None:
        j = self._joint
        prim = probe(self._behavior(), j)
        row = self._trace[self._n % len(self._trace)]
        row[0] = reading.time
        row[1] = targets[j]
        row[2] = reading.q[j]
        row[3:6] = prim if prim is not None else (np.nan, np.nan, np.nan)
        for k, limb in enumerate(LIMBS):
            row[6 + k] = float(reading.touch.get(limb, 0.0))
        row[10] = heading(reading.base_quat) if reading.base_quat is not None else np.nan
        self._n += 1

    def start(self) -> None:
        """Start running, in a thread of its own."""
        if self._thread is not None:
            raise RuntimeError(f"{type(self).__name__}: already started")
        with self.lock:
            self.reading = self.robot.read()
            self._begin(self.reading)
        self._thread = threading.Thread(target=self._run, name="icub-cpg live", daemon=True)
        self._thread.start()

    @property
    def started(self) -> bool:
        """:meth:`start` was called."""
        return self._thread is not None

    def stop(self) -> None:
        """Stop running and close the simulation (in the loop's thread: the eyes' renderer
        belongs to the thread that drew with it)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=10.0)
        else:
            self.sim.close()

    def in_loop(self, call: Callable[[], None]) -> None:
        """Run ``call`` in the loop's thread before its next tick, the lock held (what must
        not run elsewhere: closing or making a simulation)."""
        with self.lock:
            self._calls.append(call)

    def _run(self) -> None:
        try:
            self._loop()
        finally:
            with self.lock:
                self.sim.close()

    def _loop(self) -> None:
        wall0 = time.perf_counter()
        sim0 = float(self.sim.data.time)
        while not self._stop.is_set():
            with self.lock:
                while self._calls:
                    self._calls.pop(0)()
                    wall0, sim0 = time.perf_counter(), float(self.sim.data.time)
                reading = self.reading
                assert reading is not None
                targets = self._tick(reading)
                self._record(reading, targets)
                self.robot.command(targets)
                self.robot.advance(CONTROL_DT)
                self.reading = self.robot.read()
                sim_t = float(self.reading.time)
            ahead = (sim_t - sim0) / self.speed - (time.perf_counter() - wall0)
            if ahead > 0:
                time.sleep(ahead)
            else:  # behind (or as fast as it goes): let the pages' threads take the lock
                time.sleep(0)
                if ahead < -MAX_LAG_S:  # starved: go on from now
                    wall0, sim0 = time.perf_counter(), sim_t


class LiveDrums(LiveSession):
    """A drumming session in real time (see the module docstring).

    ``score``: the first score (default :data:`DEFAULT_SCORE`); ``seed``: the simulation's
    seed; ``vision``: drums located by the eyes; ``speed``: simulated seconds per wall second
    (1: real time, in (0, 10]).
    """

    def __init__(
        self,
        score: Score | None = None,
        seed: int = 0,
        vision: bool = True,
        speed: float = 1.0,
    ) -> None:
        super().__init__(SimRobot(DrumStand(), seed=seed), speed)
        self.score = score if score is not None else parse_score(DEFAULT_SCORE, "default")
        self.behavior = DrumBehavior(self.score, vision=vision, log=False)
        self._pending: Score | None = None

    # ------------------------------------------------------------------ changes
    def set_tempo(self, tempo: Any) -> str | None:
        """Ask for ``tempo`` (beats/s) from the next bar; returns why not (None: accepted)."""
        data = self.score.as_dict()
        data["tempo"] = tempo
        return self._ask(data)

    def set_beat(self, part: str, beat: int, what: str) -> str | None:
        """Ask for ``what`` (a drum, ``rest`` or ``nod``) on ``beat`` (0-based) of ``part``
        from the next bar; returns why not (None: accepted)."""
        if part not in PARTS:
            return self._refuse(f"part: expected one of {', '.join(PARTS)}, got {part!r}")
        data = self.score.as_dict()
        bar = self.score.bar  # a shorter part repeats within the bar: written out in full
        beats = [self.score.beat(part, k) for k in range(bar)]
        if isinstance(beat, bool) or not isinstance(beat, int) or not 0 <= beat < bar:
            return self._refuse(f"{part}: beat must be 1 to {len(beats)}, got {beat!r}")
        beats[beat] = what
        data[part] = beats
        return self._ask(data)

    def set_bar(self, beats: Any) -> str | None:
        """Make the bar ``beats`` beats long from the next bar: each part as long as the bar
        now gets rests at its end or is cut, a shorter part (it repeats within a bar) stays as
        it is unless longer than the new bar (then cut); returns why not (None: accepted)."""
        if isinstance(beats, float) and beats.is_integer():
            beats = int(beats)
        if isinstance(beats, bool) or not isinstance(beats, int) or not 1 <= beats <= MAX_BEATS:
            return self._refuse(f"beats per bar: expected 1 to {MAX_BEATS}, got {beats!r}")
        data = self.score.as_dict()
        for part in PARTS:
            if part in data and (len(data[part]) == self.score.bar or len(data[part]) > beats):
                data[part] = (list(data[part]) + [REST] * beats)[:beats]
        return self._ask(data)

    def set_phase(self, part: str, cycles: Any) -> str | None:
        """Shift ``part``'s beats by ``cycles`` (in [0, 1), relative to the bass-drum leg) from
        the next bar; returns why not (None: accepted)."""
        if part not in PARTS:
            return self._refuse(f"part: expected one of {', '.join(PARTS)}, got {part!r}")
        data = self.score.as_dict()
        phase = dict(data.get("phase", {}))
        phase[part] = cycles
        data["phase"] = {k: v for k, v in phase.items() if v != 0.0}
        if not data["phase"]:
            del data["phase"]
        return self._ask(data)

    def set_dof(self, name: str, goal: Any = None, rhythm: Any = None) -> str | None:
        """Set drumming DoF ``name``'s goal offset (rad) and/or rhythm (on/off) from the next
        bar (``Score.dofs``; None leaves it as it is); returns why not (None: accepted)."""
        data = self.score.as_dict()
        dofs = dict(data.get("dofs", {}))
        d = dict(dofs.get(name, {}))
        if goal is not None:
            d["goal"] = goal
        if rhythm is not None:
            d["rhythm"] = rhythm
        dofs[name] = d
        data["dofs"] = dofs
        return self._ask(data)

    def dof(self, name: str) -> tuple[float, bool]:
        """DoF ``name``'s goal offset (rad) and rhythm (on: True) in the score playing."""
        d = self.score.dof(name)
        return d.goal, d.rhythm

    def load(self, text: str, source: str = "the page") -> str | None:
        """Play the score file ``text`` (YAML) from the next bar; returns why not (None:
        accepted).  Messages name ``source``."""
        try:
            score = parse_score(text, source)
        except ScoreError as exc:
            return self._refuse(str(exc))
        return self._ask(score.as_dict(), source)

    def score_yaml(self) -> str:
        """The score playing as a score file (YAML, what :meth:`load` reads back)."""
        import yaml

        with self.lock:
            data = self.score.as_dict()
        return yaml.safe_dump(data, sort_keys=False, default_flow_style=None)

    def timing(self) -> tuple[np.ndarray, np.ndarray]:
        """(scheduled time s, heard minus scheduled s) of every heard beat so far."""
        with self.lock:
            got = [(b.time, b.hit - b.time) for b in self.behavior.scheduled
                   if b.time is not None and b.hit is not None]  # fmt: skip
        arr = np.array(got, float).reshape(-1, 2)
        return arr[:, 0], arr[:, 1]

    def choices(self, part: str) -> tuple[str, ...]:
        """What ``part`` may play on a beat: ``rest`` and the drums it reaches (or ``nod``)."""
        return (REST, *DEFAULT_REACH.get(part, ()))

    def _ask(self, data: dict[str, Any], source: str = "the page") -> str | None:
        try:
            score = parse_score(data, source)
        except ScoreError as exc:
            return self._refuse(str(exc))
        with self.lock:
            why = self.behavior.why_not(score) if self.started else []
            if why:
                return self._refuse("the robot cannot play this score: " + "; ".join(why))
            self.error = None
            self.score = score
            self._pending = score
        return None

    # ------------------------------------------------------------------ the loop
    def state(self) -> LiveState:
        """A snapshot of the session now."""
        with self.lock:
            return LiveState(float(self.sim.data.time), self.score.as_dict(), self.score.tempo,
                             list(self.sim.hit_log), self.error)  # fmt: skip

    def _begin(self, reading: Reading) -> None:
        self.behavior.start(self.robot, reading)

    def _behavior(self) -> object:
        return self.behavior

    def _tick(self, reading: Reading) -> np.ndarray:
        if self._pending is not None:
            self.behavior.set_score(self._pending)
            self._pending = None
        return self.behavior.update(reading)
