"""Episodes: a behaviour run on a robot for a time, until a termination condition holds.

:func:`run_episode` is the one entry every caller uses (command line, benchmark, tests,
experiments): sensors -> behaviour -> safety layer -> actuators at the control rate
(:func:`~icub_cpg.behaviors.loop.run`), recording each tick into an :class:`Episode` and
asking each :class:`Termination` after every tick whether the run is over (dm_control's
``should_terminate_episode``, as objects).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from icub_cpg.behaviors.loop import CONTROL_DT, Behavior, run
from icub_cpg.robot.icub import LIMBS
from icub_cpg.robot.protocol import Reading, Robot, find
from icub_cpg.robot.safety import SafeRobot

__all__ = [
    "BodyWatch",
    "Episode",
    "Fell",
    "Termination",
    "run_episode",
]


@runtime_checkable
class BodyWatch(Protocol):
    """Optional capability: what a fall check needs to know of the body."""

    def torso_height(self) -> float:
        """Height (m) of the root link above the floor."""
        ...

    def upright_cosine(self) -> float:
        """Cosine of the angle between the trunk's up axis and the world's vertical."""
        ...

    def torso_or_head_on_floor(self, allow: Sequence[str] = ()) -> bool:
        """Whether a torso or head body (other than those in ``allow``) touches the floor."""
        ...


class Termination(Protocol):
    """A condition that ends an episode early."""

    name: str
    """Short name of the condition, e.g. ``fell`` (the episode reports which one ended it)."""

    def checker(self, robot: Robot) -> Callable[[Reading], str | None]:
        """The check for ``robot``, made once per episode: called every tick with the
        reading, it returns a one-line reason if the episode must end now, else None."""
        ...


@dataclass(frozen=True)
class Fell:
    """The robot fell off all fours: torso or head on the floor, the root link outside
    ``band_m`` (m above the floor; on all fours it rests at 0.40 m), or the trunk tilted more
    than ``max_tilt_deg`` (deg, 0-90) from level.  Needs a robot offering :class:`BodyWatch`
    (through wrappers); on one that does not, it never fires.  ``allow``: torso bodies that may
    touch the floor (``root_link`` for a robot that sits on it)."""

    band_m: tuple[float, float] = (0.2, 0.6)
    max_tilt_deg: float = 70.0
    name: str = "fell"
    allow: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        lo, hi = self.band_m
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
            raise ValueError(f"band_m: expected 0 <= low < high, got {self.band_m!r}")
        if not 0.0 < self.max_tilt_deg <= 90.0:
            raise ValueError(f"max_tilt_deg: expected (0, 90] deg, got {self.max_tilt_deg!r}")

    def checker(self, robot: Robot) -> Callable[[Reading], str | None]:
        body = find(robot, BodyWatch)  # looked up once: a protocol check costs ~18 us
        lo, hi = self.band_m
        min_cos = math.cos(math.radians(self.max_tilt_deg))
        allow = self.allow

        def check(reading: Reading) -> str | None:
            if body is None:
                return None
            if body.torso_or_head_on_floor(allow):
                return "torso or head on the floor"
            height = body.torso_height()
            if not lo <= height <= hi:
                return f"torso height {height:.2f} m outside [{lo}, {hi}]"
            if body.upright_cosine() < min_cos:
                return f"trunk tilted more than {self.max_tilt_deg:g} deg"
            return None

        return check


@dataclass
class Episode:
    """What an episode recorded, one entry per control tick (after each command).

    ``touch``: pad forces (N) in ``LIMBS`` order; ``base_pos`` (m) and ``base_quat`` (w, x, y,
    z): the root link's pose in the world; ``q``: joint angles (rad); ``target``: the command
    that reached the robot (after the safety layer, rad).  ``ended_by``: the name of the
    :class:`Termination` that ended it early and ``end_reason`` its reason (None: it ran its
    full duration); ``ended_at_s``: the robot's clock then.  ``realtime_factor``: simulated
    per wall second; ``controller_share``: the share of the wall time spent in the behaviour.
    """

    t: list[float] = field(default_factory=list)
    touch: list[list[float]] = field(default_factory=list)
    base_pos: list[np.ndarray] = field(default_factory=list)
    base_quat: list[np.ndarray] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    target: list[np.ndarray] = field(default_factory=list)
    ended_by: str | None = None
    end_reason: str | None = None
    ended_at_s: float | None = None
    realtime_factor: float = math.nan
    controller_share: float = math.nan
    last: Reading | None = None
    physics: dict[str, object] | None = None
    """What the body ran on when the runner knows it (randomized physics), else None."""

    @property
    def duration_s(self) -> float:
        """Time (s) from the first to the last recorded tick's clock."""
        return self.t[-1] if self.t else 0.0

    def arrays(self) -> dict[str, np.ndarray]:
        """The per-tick records as arrays (first axis: tick)."""
        return {
            k: np.array(getattr(self, k))
            for k in ("t", "touch", "base_pos", "base_quat", "q", "target")
        }


def run_episode(
    robot: Robot,
    behavior: Behavior,
    duration: float,
    terminations: Sequence[Termination] = (),
    *,
    record: bool = True,
    on_tick: Callable[[Reading], None] | None = None,
    progress: str | None = None,
    control_dt: float = CONTROL_DT,
) -> Episode:
    """Run ``behavior`` on ``robot`` for ``duration`` s (``control_dt`` s per tick) or until
    one of ``terminations`` holds; returns the :class:`Episode`.

    ``record``: keep the per-tick records (False: only the outcome and timing).
    ``on_tick(reading)``: called every tick before the terminations are asked (e.g. to send
    the behaviour new inputs at set times).  ``progress``: a label for a progress bar on
    stderr (None: no bar)."""
    ep = Episode()
    if isinstance(robot, SafeRobot):
        last_command: Callable[[], np.ndarray] = lambda: robot.last_command  # noqa: E731
    else:  # no safety layer: what reached the robot is what the behaviour returned
        behavior = _Remembering(behavior)
        last_command = behavior.last_targets

    checks = [(term.name, term.checker(robot)) for term in terminations]

    def tick(reading: Reading) -> bool:
        if on_tick is not None:
            on_tick(reading)
        if record:
            ep.t.append(reading.time)
            touch = reading.touch
            ep.touch.append([touch[limb] for limb in LIMBS])
            ep.base_pos.append(reading.base_pos)
            ep.base_quat.append(reading.base_quat)
            ep.q.append(reading.q)
            ep.target.append(last_command())
        for name, check in checks:
            reason = check(reading)
            if reason:
                ep.ended_by, ep.end_reason, ep.ended_at_s = name, reason, reading.time
                return True
        return False

    timing: dict[str, float] = {}
    wall0 = time.perf_counter()
    ep.last = run(robot, behavior, duration, control_dt=control_dt, progress=progress,
                  on_tick=tick, timing=timing)  # fmt: skip
    wall = time.perf_counter() - wall0
    ep.realtime_factor = ep.last.time / wall if wall > 0 else math.nan
    total = timing.get("total_s", 0.0)
    ep.controller_share = timing["behavior_s"] / total if total > 0 else math.nan
    return ep


class _Remembering:
    """A behaviour that keeps a copy of the last targets it returned."""

    def __init__(self, behavior: Behavior) -> None:
        self.behavior = behavior
        self._last = np.zeros(0)

    def start(self, robot: Robot, reading: Reading) -> None:
        self.behavior.start(robot, reading)

    def update(self, reading: Reading) -> np.ndarray:
        self._last = np.array(self.behavior.update(reading), dtype=float)
        return self._last

    def last_targets(self) -> np.ndarray:
        return self._last.copy()
