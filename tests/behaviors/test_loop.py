"""The control loop: timing and argument checks."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors.loop import run
from icub_cpg.robot.protocol import Reading


class Clock:
    """A body with one joint that only keeps time (for loop tests)."""

    joint_names = ("j",)
    joint_limits = np.array([[-1.0, 1.0]])
    velocity_limits = np.array([1.0])
    kinematics = None

    def __init__(self) -> None:
        self.t = 0.0
        self.commands: list[float] = []

    def read(self) -> Reading:
        return Reading(time=self.t, q=np.zeros(1), dq=np.zeros(1), touch={})

    def command(self, targets: np.ndarray) -> None:
        self.commands.append(self.t)

    def advance(self, dt: float) -> None:
        self.t += dt


class Still:
    def start(self, robot, reading) -> None:
        self.started = reading.time

    def update(self, reading) -> np.ndarray:
        return np.zeros(1)


def test_runs_at_the_control_rate() -> None:
    body = Clock()
    last = run(body, Still(), 1.0, control_dt=0.01)
    assert len(body.commands) == 100
    assert np.allclose(np.diff(body.commands), 0.01)
    assert last.time == pytest.approx(1.0)


def test_on_tick_can_stop_early() -> None:
    body = Clock()
    run(body, Still(), 1.0, on_tick=lambda r: r.time >= 0.25)
    assert len(body.commands) == 25


@pytest.mark.parametrize(
    ("kw", "field"),
    [({"duration": -1.0}, "duration"), ({"duration": 1.0, "control_dt": 0.5}, "control_dt")],
)
def test_arguments_are_checked(kw: dict, field: str) -> None:
    with pytest.raises(ValueError, match=rf"^{field}:"):
        run(Clock(), Still(), **kw)
