"""A drumming session in real time, changed while it plays: what the browser GUI runs.

:class:`LiveDrums` plays a score on the simulated drum stand in a thread of its own, paced to
the wall clock.  Changes (:meth:`LiveDrums.set_tempo`, :meth:`LiveDrums.set_beat`) are
validated as a score file is (``behaviors.score.parse_score``) and checked for arms that
would meet (``DrumBehavior.conflicts`` of the new score); a valid one is played from the next
bar (``DrumBehavior.set_score``), an invalid one is refused with its message and the robot
goes on with the last good score.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import Any

from icub_cpg.behaviors.drum import DrumBehavior
from icub_cpg.behaviors.loop import CONTROL_DT
from icub_cpg.behaviors.score import DEFAULT_REACH, PARTS, REST, Score, ScoreError, parse_score
from icub_cpg.robot.protocol import Hit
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


class LiveDrums:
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
        if not 0.0 < speed <= 10.0:
            raise ValueError(f"speed: expected simulated s per wall s in (0, 10], got {speed!r}")
        self.score = score if score is not None else parse_score(DEFAULT_SCORE, "default")
        self.speed = speed
        self.sim = SimRobot(DrumStand(), seed=seed)
        self.robot = SafeRobot(self.sim)
        self.behavior = DrumBehavior(self.score, vision=vision, log=False)
        self.lock = threading.RLock()
        """Held while the simulation steps: hold it to read ``sim.data`` consistently."""
        self.error: str | None = None
        self._pending: Score | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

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
        beats = list(data.get(part, [REST] * self.score.bar))
        if not isinstance(beat, int) or not 0 <= beat < len(beats):
            return self._refuse(f"{part}: beat must be 1 to {len(beats)}, got {beat!r}")
        beats[beat] = what
        data[part] = beats
        return self._ask(data)

    def choices(self, part: str) -> tuple[str, ...]:
        """What ``part`` may play on a beat: ``rest`` and the drums it reaches (or ``nod``)."""
        return (REST, *DEFAULT_REACH.get(part, ()))

    def _refuse(self, why: str) -> str:
        with self.lock:
            self.error = why
        return why

    def _ask(self, data: dict[str, Any]) -> str | None:
        try:
            score = parse_score(data, "the page")
        except ScoreError as exc:
            return self._refuse(str(exc))
        with self.lock:
            why = self.behavior.why_not(score) if self._thread is not None else []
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

    def start(self) -> None:
        """Start playing, in a thread of its own."""
        if self._thread is not None:
            raise RuntimeError("LiveDrums: already started")
        with self.lock:
            self.behavior.start(self.robot, self.robot.read())
        self._thread = threading.Thread(target=self._run, name="icub-cpg live", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop playing and close the simulation."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
        self.sim.close()

    def _run(self) -> None:
        wall0 = time.perf_counter()
        sim0 = float(self.sim.data.time)
        reading = self.robot.read()
        while not self._stop.is_set():
            with self.lock:
                if self._pending is not None:
                    self.behavior.set_score(self._pending)
                    self._pending = None
                targets = self.behavior.update(reading)
                self.robot.command(targets)
                self.robot.advance(CONTROL_DT)
                reading = self.robot.read()
                sim_t = float(reading.time)
            ahead = (sim_t - sim0) / self.speed - (time.perf_counter() - wall0)
            if ahead > 0:
                time.sleep(ahead)
            elif ahead < -MAX_LAG_S:  # starved: go on from now
                wall0, sim0 = time.perf_counter(), sim_t
