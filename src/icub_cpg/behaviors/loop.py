"""The one control loop every behaviour runs in.

sensors -> behaviour (manager + generator) -> safety layer -> actuators, at ``control_dt``
(default 10 ms, i.e. 100 Hz); the simulated physics steps at its own 2 ms underneath.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Protocol

import numpy as np

from icub_cpg.robot.protocol import Reading, Robot

CONTROL_DT = 0.01
"""Default control period (s): 100 Hz."""


class Behavior(Protocol):
    """A manager: reads sensors, sets primitive parameters, returns joint targets."""

    def start(self, robot: Robot, reading: Reading) -> None:
        """Called once before the first update."""
        ...

    def update(self, reading: Reading) -> np.ndarray:
        """Joint position targets (rad) for all of ``robot.joint_names``."""
        ...


class Probed(Protocol):
    """A behaviour that says what drives a joint now (what the GUI's Fig 5 plot shows)."""

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """``(goal, mu, omega)`` of the primitive driving robot joint ``joint`` (its index in
        ``robot.joint_names``) now: the goal (rad, in the robot's joint convention), the
        amplitude parameter ``mu`` (rad^2; above 0 the rhythm is on) and the frequency
        ``omega`` (rad/s).  None: no primitive of this behaviour drives that joint."""
        ...


WRAPPED = ("transition", "stop", "crawler", "reach", "hold")
"""Attributes through which a behaviour without :meth:`Probed.primitive` (a scenario phase)
holds the behaviour it runs, in the order :func:`probe` looks."""


def probe(behavior: object, joint: int) -> tuple[float, float, float] | None:
    """:meth:`Probed.primitive` of ``behavior``, or of the first behaviour it wraps
    (:data:`WRAPPED`) that has one; None if none does."""
    f = getattr(behavior, "primitive", None)
    if callable(f):
        return f(joint)
    for name in WRAPPED:
        inner = getattr(behavior, name, None)
        if inner is not None and not isinstance(inner, np.ndarray):
            got = probe(inner, joint)
            if got is not None:
                return got
    return None


def mp_primitive(mp: object, dof: int, sign: float = 1.0) -> tuple[float, float, float]:
    """``(goal, mu, omega)`` of DoF ``dof`` of a :class:`~icub_cpg.cpg.MotorPrimitives`
    network (``sign``: joint angle = sign * the DoF's output)."""
    get = mp.get  # type: ignore[attr-defined]
    return (sign * float(get("goal")[dof]), float(get("mu")[dof]), float(get("omega")[dof]))


def run(
    robot: Robot,
    behavior: Behavior,
    duration: float,
    control_dt: float = CONTROL_DT,
    progress: str | None = None,
    on_tick: Callable[[Reading], bool | None] | None = None,
    timing: dict[str, float] | None = None,
) -> Reading:
    """Run ``behavior`` on ``robot`` for ``duration`` s; returns the last reading.

    ``progress``: a label for a progress bar on stderr (None: no bar).  ``on_tick(reading)``
    is called every control period after the command; returning True stops the run early.
    ``timing``, if given, receives the wall seconds spent in the behaviour (``"behavior_s"``)
    and in the whole loop (``"total_s"``).
    """
    if not np.isfinite(duration) or duration < 0:
        raise ValueError(f"duration: expected a non-negative number of seconds, got {duration!r}")
    if not np.isfinite(control_dt) or not 1e-3 <= control_dt <= 0.05:
        raise ValueError(f"control_dt: expected 0.001 to 0.05 s, got {control_dt!r}")
    ticks = round(duration / control_dt)
    reading = robot.read()
    behavior.start(robot, reading)
    bar = None
    if progress is not None and ticks > 0:
        from tqdm import tqdm

        # counted in whole ticks (summed float steps overshoot the total), shown in sim s
        fmt = "{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}]"
        bar = tqdm(total=ticks, desc=progress, file=sys.stderr, mininterval=0.5,
                   bar_format=fmt, unit_scale=control_dt)  # fmt: skip
    t_start = time.perf_counter()
    spent = 0.0
    done = 0
    try:
        for k in range(ticks):
            t0 = time.perf_counter()
            targets = behavior.update(reading)
            spent += time.perf_counter() - t0
            robot.command(targets)
            robot.advance(control_dt)
            reading = robot.read()
            done = k + 1
            if bar is not None and done % 10 == 0:
                bar.update(10)
            if on_tick is not None and on_tick(reading):
                break
    finally:
        if bar is not None:
            bar.update(done - bar.n)  # the ticks since the last update
            bar.close()
        if timing is not None:
            timing["behavior_s"] = spent
            timing["total_s"] = time.perf_counter() - t_start
    return reading
