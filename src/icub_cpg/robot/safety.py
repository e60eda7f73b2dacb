"""A safety layer between every behaviour and every robot.

:class:`SafeRobot` wraps any :class:`~icub_cpg.robot.protocol.Robot` and is one itself.  Every
command passes three checks before it reaches the body:

1. NaN or infinite targets are refused: the last safe command is held, the event is counted.
2. Targets are clamped inside the joint limits, ``margin`` rad inside each end (or to the
   middle of the range where the range is narrower than two margins).
3. Changes are rate-limited to the joint velocity limits over the simulated time since the
   previous command reached the body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from icub_cpg.robot.protocol import Kinematics, Reading, Robot


@dataclass
class SafetyReport:
    """What the layer had to do so far."""

    refused: int = 0  # commands refused (non-finite or wrong shape)
    clamped: int = 0  # commands with at least one target moved inside the limits
    rate_limited: int = 0  # commands with at least one target slowed down

    def as_dict(self) -> dict[str, int]:
        return {"refused": self.refused, "clamped": self.clamped, "rate_limited": self.rate_limited}


@numba.njit(cache=True)
def _limit(t, lower, upper, last, vmax, elapsed, out):  # pragma: no cover - compiled
    """Checks 1-3 in one pass (the per-call cost of a few numpy operations on 32 entries
    was a third of the whole control tick's).  Writes the safe command into ``out``;
    returns 0 for a non-finite target (``out`` untouched), else 1 + 2 (clamped) + 4
    (rate-limited)."""
    n = t.shape[0]
    for i in range(n):
        if not math.isfinite(t[i]):
            return 0
    flags = 1
    for i in range(n):
        c = min(max(t[i], lower[i]), upper[i])
        if c != t[i]:
            flags |= 2
        step = vmax[i] * elapsed
        r = min(max(c, last[i] - step), last[i] + step)
        if r != c:
            flags |= 4
        out[i] = r
    return flags


class SafeRobot:
    """A :class:`Robot` whose commands are always finite, inside limits and speed-limited."""

    def __init__(self, robot: Robot, margin: float = 0.02, speed_factor: float = 1.0) -> None:
        if not np.isfinite(margin) or margin < 0:
            raise ValueError(f"margin: expected a finite value >= 0, got {margin!r}")
        if not np.isfinite(speed_factor) or speed_factor <= 0:
            raise ValueError(f"speed_factor: expected a finite value > 0, got {speed_factor!r}")
        self.robot = robot
        lim = np.asarray(robot.joint_limits, dtype=float)
        mid = lim.mean(axis=1)
        self.lower = np.minimum(lim[:, 0] + margin, mid)
        self.upper = np.maximum(lim[:, 1] - margin, mid)
        self.vmax = np.asarray(robot.velocity_limits, dtype=float) * speed_factor
        self.report = SafetyReport()
        q0 = np.asarray(robot.read().q, dtype=float)
        self._last = np.clip(q0, self.lower, self.upper)
        self._elapsed = 0.0
        # load the compiled filter now rather than in the first command of a timed loop
        _limit(self._last, self.lower, self.upper, self._last, self.vmax, 0.0, self._last.copy())

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.robot.joint_names

    @property
    def joint_limits(self) -> np.ndarray:
        return np.column_stack([self.lower, self.upper])

    @property
    def velocity_limits(self) -> np.ndarray:
        return self.vmax

    @property
    def kinematics(self) -> Kinematics:
        return self.robot.kinematics

    @property
    def last_command(self) -> np.ndarray:
        """The last command that reached the robot (a copy)."""
        return self._last.copy()

    def read(self) -> Reading:
        return self.robot.read()

    def filter(self, targets: np.ndarray) -> np.ndarray:
        """The command that would reach the robot for ``targets`` now (updates the report)."""
        try:
            t = np.asarray(targets, dtype=float)
        except (TypeError, ValueError):
            t = None
        if t is None or t.shape != self._last.shape:
            self.report.refused += 1
            return self._last.copy()
        r = np.empty_like(self._last)
        flags = _limit(t, self.lower, self.upper, self._last, self.vmax, self._elapsed, r)
        if flags == 0:
            self.report.refused += 1
            return self._last.copy()
        if flags & 2:
            self.report.clamped += 1
        if flags & 4:
            self.report.rate_limited += 1
        return r

    def command(self, targets: np.ndarray) -> None:
        safe = self.filter(targets)
        self.robot.command(safe)
        self._last = safe
        self._elapsed = 0.0

    def advance(self, dt: float) -> None:
        self.robot.advance(dt)
        self._elapsed += dt
