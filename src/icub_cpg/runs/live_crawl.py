"""A crawling session in real time, driven from the browser GUI: on all fours or sitting, crawl
at a speed and a turn, stop, and in a room the seed's scenario, "go to the toy".

:class:`LiveCrawl` is a :class:`~icub_cpg.runs.live.LiveSession` whose behaviour changes on
command.  Each mode runs one behaviour of :mod:`icub_cpg.behaviors`, and a new one starts
from the targets the last one sent (as :class:`~icub_cpg.behaviors.relay.Relay` does), so no
joint target jumps:

========================  ===========================================================
mode                      behaviour
========================  ===========================================================
``sitting``               ``PostureHold("sitting")``
``rising``                the sitting -> all fours transition (keyframes, measured waits)
``all_fours``             ``PostureHold("all_fours")``
``crawling``              ``Crawler`` (speed: stance duration, turn)
``stopping``              ``CrawlStop``: the rhythms switched off, decaying onto all fours
``sitting_down``          the all fours -> sitting transition
``to_the_toy``            the scenario's phases (room only): look, crawl, stop, reach, sit
``reaching``              ``Reach``: a palm on a target (from sitting or all fours); ``stop``
                          takes the hand back
``fallen``                the last behaviour, held; only ``reset`` is accepted
========================  ===========================================================

A command the mode cannot take is refused with the reason (:attr:`LiveSession.error`): e.g.
``start`` while sitting first goes on all fours, then crawls; ``sit`` while crawling stops
first.  Speed and turn are checked as ``CrawlParams`` checks them and apply to the running
crawl at once (the crawler slews them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from icub_cpg.behaviors.crawl import Crawler, CrawlParams
from icub_cpg.behaviors.loop import CONTROL_DT
from icub_cpg.behaviors.posture import PostureHold
from icub_cpg.behaviors.reach import Reach, to_world
from icub_cpg.behaviors.relay import STOP_TIMEOUT_S, CrawlStop
from icub_cpg.behaviors.scenario import Sequencer, navigation_phases
from icub_cpg.behaviors.transition import PostureTransition, transition_between
from icub_cpg.robot.protocol import Reading
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.crawl import CRAWL_FALL, DEFAULT_MODEL
from icub_cpg.runs.layout import Layout
from icub_cpg.runs.live import LiveSession
from icub_cpg.runs.scenario import catalogue, room_world
from icub_cpg.runs.transition import TRANSITION_FALL
from icub_cpg.sim.robot import SimRobot

__all__ = ["MODES", "CrawlStatus", "LiveCrawl"]

MODES = ("sitting", "rising", "all_fours", "crawling", "stopping", "sitting_down",
         "to_the_toy", "reaching", "fallen")  # fmt: skip
"""What a crawling session can be doing (see the module docstring)."""
LOG_KEEP_S = 60.0
"""Seconds of the running behaviour's own per-tick log (the crawler's oscillators, a reach's
goals) a session keeps: a GUI may run for hours, and those logs grow ~1 kB per tick."""
TRIM_EVERY = 1000
"""Ticks between two trims of those logs."""
SPEED_FIELDS = {"stance_s": "stance (s)", "turn": "turn"}
"""The crawl inputs the page changes, by ``CrawlParams`` field, with their labels."""


@dataclass
class CrawlStatus:
    """A snapshot of a crawling session: simulated time (s), mode, the root link's position
    (m, world) and heading (rad), the crawl inputs, the last refusal, what ended the last
    transition or scenario (None: nothing failed), the scenario's or the reach's phase now."""

    time_s: float
    mode: str
    base_xy: tuple[float, float]
    heading_rad: float
    stance_s: float
    turn: float
    error: str | None
    failure: str | None
    phase: str | None
    reach_error_m: float | None = None
    """While reaching: the simulated palm's distance to the target (m, from the physics)."""


class LiveCrawl(LiveSession):
    """A crawling session (see the module docstring).

    ``layout``: a room (:mod:`icub_cpg.runs.layout`, the robot starts sitting where it says);
    None: a flat floor, the robot starting in ``start`` (``all_fours`` or ``sitting``).
    ``seed``: the start posture's noise; ``randomize``: a seed of randomized physics;
    ``params``: the crawl's inputs to start from; ``speed``: simulated s per wall s.
    """

    def __init__(
        self,
        layout: Layout | None = None,
        start: str = "all_fours",
        seed: int = 0,
        randomize: int | None = None,
        params: CrawlParams | None = None,
        model: str = DEFAULT_MODEL,
        speed: float = 1.0,
    ) -> None:
        if start not in ("all_fours", "sitting"):
            raise ValueError(f"start: expected 'all_fours' or 'sitting', got {start!r}")
        self.layout = layout
        if layout is not None:
            world, _ = room_world(layout)
            start = "sitting"
        else:
            world = None
        self._make = lambda: SimRobot(world=world, model=model, seed=seed,
                                      randomize=randomize, posture=start)  # fmt: skip
        super().__init__(self._make(), speed, watch="r_shoulder_pitch")
        self.first = start
        self.params = params or CrawlParams()
        self.mode = start
        self.failure: str | None = None
        self._behavior_now: Any = None
        self._crawler: Crawler | None = None
        self._done: Callable[[Reading], bool] | None = None
        self._queue: list[str] = []
        self._last: np.ndarray | None = None
        self._since = 0.0
        self._fall = self._fall_checkers()
        self._ticks = 0
        self.reaching: Reach | None = None
        """The last reach (its ``hand``, ``phase``, ``target``)."""
        self._reach_args: tuple[np.ndarray, str] = (np.zeros(3), "auto")
        self.scenario: Sequencer | None = None
        """The last "go to the toy" run (its ``records`` say what became of each phase)."""

    # ------------------------------------------------------------------ commands
    def all_fours(self) -> str | None:
        """Go on all fours (from sitting); returns why not (None: accepted)."""
        return self._command("all_fours")

    def sit(self) -> str | None:
        """Sit down (a crawl stops first); returns why not (None: accepted)."""
        return self._command("sit")

    def start_crawl(self) -> str | None:
        """Crawl with the current speed and turn (sitting: on all fours first)."""
        return self._command("crawl")

    def stop_crawl(self) -> str | None:
        """Stop the crawl and stay on all fours."""
        return self._command("stop")

    def go_to_toy(self) -> str | None:
        """Run the scenario from here: look, crawl to the toy around the obstacles seen, stop,
        reach it, sit (a room only; from sitting or all fours)."""
        return self._command("toy")

    def reach(self, target: Any, hand: str = "auto") -> str | None:
        """Put a palm on ``target`` (``x,y,z`` in m, or 3 numbers: the robot's frame now, x
        forward, y left, z up, origin on the floor under the pelvis; ``hand`` left, right or
        auto), seated or on all fours; ``stop`` takes the hand back.  Returns why not."""
        if isinstance(target, str):
            parts = [p.strip() for p in target.split(",")]
            try:
                target = [float(p) for p in parts]
            except ValueError:
                return self._refuse(f"reach target: expected x,y,z in m, got {target!r}")
        try:
            goal = Reach._checked(target)
        except ValueError as exc:
            return self._refuse(f"reach {exc}")
        if hand not in ("auto", "left", "right"):
            return self._refuse(f"hand: expected auto, left or right, got {hand!r}")
        with self.lock:
            self._reach_args = (goal, hand)
        return self._command("reach")

    def set_input(self, name: str, value: Any) -> str | None:
        """Set a crawl input (``stance_s`` or ``turn``, :data:`SPEED_FIELDS`), checked as
        ``CrawlParams`` checks it; a running crawl takes it at once."""
        if name not in SPEED_FIELDS:
            return self._refuse(f"input: expected one of {', '.join(SPEED_FIELDS)}, got {name!r}")
        try:
            params = CrawlParams(**{**self.params.__dict__, name: value})
        except (TypeError, ValueError) as exc:
            return self._refuse(str(exc))
        with self.lock:
            self.params = params
            self.error = None
            if self.mode == "crawling" and self._crawler is not None:
                self._crawler.set_params(
                    self._crawler.with_changes(**{name: params.__dict__[name]})
                )
        return None

    def reset(self) -> str | None:
        """Start again: a new simulation, the robot placed as at the start (done by the loop
        before its next tick; at once if it is not running)."""
        if self.started:
            self.in_loop(self._reset)
        else:
            self._reset()
        return None

    def _reset(self) -> None:
        with self.lock:
            self.sim.close()
            self.sim = self._make()
            self.robot = SafeRobot(self.sim)
            self.failure = None
            self.error = None
            self._queue = []
            self._last = None
            self._fall = self._fall_checkers()
            self.reading = self.robot.read()
            self._begin(self.reading)

    def _command(self, what: str) -> str | None:
        with self.lock:
            why = self._plan(what)
            if why is not None:
                return self._refuse(why)
            self.error = None
            if self._queue and self.reading is not None:
                self._next(self.reading)
        return None

    def _plan(self, what: str) -> str | None:
        """Queue the modes ``what`` takes from the mode now; returns why not."""
        m = self.mode
        if m == "fallen":
            return f"the robot fell ({self.failure}): press reset"
        if m in ("rising", "sitting_down", "stopping", "to_the_toy"):
            return f"busy ({m.replace('_', ' ')}): wait until it is over"
        if m == "reaching":
            if what == "stop":
                self._queue = ["releasing"]
                return None
            return f"{what}: reaching: press stop to take the hand back first"
        plans = {
            ("all_fours", "sitting"): ["rising"],
            ("all_fours", "all_fours"): "already on all fours",
            ("all_fours", "crawling"): "crawling: press stop to stay on all fours",
            ("sit", "sitting"): "already sitting",
            ("sit", "all_fours"): ["sitting_down"],
            ("sit", "crawling"): ["stopping", "sitting_down"],
            ("crawl", "sitting"): ["rising", "crawling"],
            ("crawl", "all_fours"): ["crawling"],
            ("crawl", "crawling"): "already crawling",
            ("stop", "sitting"): "not crawling",
            ("stop", "all_fours"): "not crawling",
            ("stop", "crawling"): ["stopping"],
            ("toy", "sitting"): ["to_the_toy"],
            ("toy", "all_fours"): ["to_the_toy"],
            ("toy", "crawling"): "crawling: press stop first",
            ("reach", "sitting"): ["reaching"],
            ("reach", "all_fours"): ["reaching"],
            ("reach", "crawling"): "crawling: press stop first",
        }
        if what == "toy" and self.layout is None:
            return "go to the toy: there is no toy on a flat floor (start with --world room)"
        plan = plans[(what, m)]
        if isinstance(plan, str):
            return f"{what}: {plan}"
        self._queue = list(plan)
        return None

    # ------------------------------------------------------------------ modes
    def _fall_checkers(self) -> dict[str, Callable[[Reading], str | None]]:
        return {"crawl": CRAWL_FALL.checker(self.robot),
                "transition": TRANSITION_FALL.checker(self.robot)}  # fmt: skip

    def _enter(self, mode: str, behavior: Any, done: Callable[[Reading], bool] | None,
               reading: Reading) -> None:  # fmt: skip
        start = reading if self._last is None else _with_q(reading, self._last)
        behavior.start(self.robot, start)
        self.mode = mode
        self._behavior_now = behavior
        self._done = done
        self._since = reading.time

    def _hold(self, posture: str, reading: Reading) -> None:
        self._enter(posture, PostureHold(posture), None, reading)

    def _next(self, reading: Reading) -> None:
        """Start the next queued mode (or settle in the posture reached)."""
        limits = self.robot.joint_limits
        mode = self._queue.pop(0) if self._queue else None
        if mode is None:
            return
        if mode == "rising":
            tr = PostureTransition(transition_between("sitting", "all_fours", limits))
            self._enter(mode, tr, lambda r: tr.finished, reading)
        elif mode == "sitting_down":
            tr = PostureTransition(transition_between("all_fours", "sitting", limits))
            self._enter(mode, tr, lambda r: tr.finished, reading)
        elif mode == "crawling":
            self._crawler = Crawler(self.params)
            self._enter(mode, self._crawler, None, reading)
        elif mode == "stopping":
            assert self._crawler is not None
            stop = CrawlStop(self._crawler)
            self._enter(mode, stop, lambda r: stop.still or r.time - self._since >= STOP_TIMEOUT_S,
                        reading)  # fmt: skip
        elif mode == "reaching":
            goal, hand = self._reach_args
            self.reaching = Reach(goal, hand=hand, posture=self.mode)
            self._enter(mode, self.reaching, None, reading)
        elif mode == "releasing":  # the same behaviour, its hand taken back
            assert self.reaching is not None
            self.reaching.release(reading)
            self.mode = "reaching"
            self._done = lambda r: self.reaching is not None and self.reaching.released
        elif mode == "to_the_toy":
            assert self.layout is not None
            _, phases = navigation_phases(catalogue(self.layout), self.params, start=self.mode)
            seq = Sequencer(phases)
            self.scenario = seq
            self._enter(mode, seq, lambda r: seq.finished, reading)

    def _finished(self, reading: Reading) -> None:
        """The running mode says it is over: the posture it reached, or its failure."""
        b, m = self._behavior_now, self.mode
        why = getattr(b, "failure", None)
        if why is not None:
            self.failure = f"{m.replace('_', ' ')}: {why}"
            self._queue = []
        if m == "rising":
            if why is None:
                self._hold("all_fours", reading)
            else:
                self.mode = "sitting"  # the transition holds its goals; a new try may start
        elif m == "sitting_down":
            if why is None:
                self._hold("sitting", reading)
            else:
                self.mode = "all_fours"
        elif m == "stopping":
            self._hold("all_fours", reading)
        elif m == "reaching":
            assert self.reaching is not None
            self._hold(self.reaching.posture, reading)
        elif m == "to_the_toy":
            if why is None:
                self._hold("sitting", reading)
            else:  # the last targets stay held; the posture is the one the failed phase left
                self.mode = "sitting" if why.startswith("sit_to_all_fours") else "all_fours"
        self._next(reading)

    # ------------------------------------------------------------------ LiveSession
    def _begin(self, reading: Reading) -> None:
        self._hold(self.first, reading)

    def _behavior(self) -> object:
        return self._behavior_now

    def _tick(self, reading: Reading) -> np.ndarray:
        if self.mode != "fallen":
            on_fours = self.mode in ("all_fours", "crawling", "stopping") or (
                self.mode == "reaching" and self._behavior_now.posture == "all_fours"
            )
            which = "crawl" if on_fours else "transition"
            if self.mode == "to_the_toy":
                phase = self._behavior_now.current
                which = "transition" if phase in (None, "sit_to_all_fours", "sit") else "crawl"
            fell = self._fall[which](reading)
            if fell is not None:
                self.failure = f"fell while {self.mode.replace('_', ' ')}: {fell}"
                if self.mode == "to_the_toy":
                    self._behavior_now.end(f"fell: {fell}")
                self.mode = "fallen"
                self._queue = []
            elif self._done is not None and self._done(reading):
                self._done = None
                self._finished(reading)
        out = np.asarray(self._behavior_now.update(reading), float)
        self._last = out.copy()
        self._ticks += 1
        if self._ticks % TRIM_EVERY == 0:
            self._trim_logs()
        return out

    def _trim_logs(self) -> None:
        """Keep the last :data:`LOG_KEEP_S` s of the crawler's and the reach's logs."""
        keep = round(LOG_KEEP_S / CONTROL_DT)
        if self._crawler is not None:
            for column in self._crawler.log.values():
                del column[:-keep]
        if self.reaching is not None:
            del self.reaching.log[:-keep]

    def status(self) -> CrawlStatus:
        """A snapshot of the session now."""
        from icub_cpg.behaviors.crawl import heading

        with self.lock:
            r = self.reading
            pos = r.base_pos if r is not None and r.base_pos is not None else np.zeros(3)
            yaw = heading(r.base_quat) if r is not None and r.base_quat is not None else 0.0
            phase = self._behavior_now.current if self.mode == "to_the_toy" else None
            err = None
            if self.mode == "reaching" and self.reaching is not None:
                r = self.reaching
                phase = f"{r.hand} hand, {r.phase}"
                if r.hand is not None:
                    goal = to_world(r.frame, r.target)
                    err = float(np.linalg.norm(self.sim.palm_position(r.hand) - goal))
            return CrawlStatus(float(self.sim.data.time), self.mode, (float(pos[0]), float(pos[1])),
                               float(yaw), self.params.stance_s, self.params.turn, self.error,
                               self.failure, phase, err)  # fmt: skip


def _with_q(reading: Reading, q: np.ndarray) -> Reading:
    from dataclasses import replace

    return replace(reading, q=q.copy())
