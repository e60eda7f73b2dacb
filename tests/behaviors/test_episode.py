"""Episodes: records, termination objects and the outcome, on bodies with a known motion."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors.episode import BodyWatch, Fell, run_episode
from icub_cpg.robot.protocol import Reading
from icub_cpg.robot.safety import SafeRobot


class Sinking:
    """A one-joint body whose root sinks 0.1 m per second from 0.40 m, with pads that read
    10, 20, 30 and 40 N."""

    joint_names = ("j",)
    joint_limits = np.array([[-1.0, 1.0]])
    velocity_limits = np.array([10.0])
    kinematics = None

    def __init__(self) -> None:
        self.t = 0.0
        self.sent: list[float] = []

    def read(self) -> Reading:
        touch = {"left_arm": 10.0, "right_arm": 20.0, "left_leg": 30.0, "right_leg": 40.0}
        return Reading(time=self.t, q=np.array([self.t]), dq=np.zeros(1), touch=touch,
                       base_pos=np.array([0.0, 0.0, 0.40 - 0.1 * self.t]),
                       base_quat=np.array([1.0, 0.0, 0.0, 0.0]))  # fmt: skip

    def command(self, targets: np.ndarray) -> None:
        self.sent.append(float(targets[0]))

    def advance(self, dt: float) -> None:
        self.t += dt

    def torso_height(self) -> float:
        return 0.40 - 0.1 * self.t

    def upright_cosine(self) -> float:
        return 1.0

    def torso_or_head_on_floor(self, allow=()) -> bool:
        return False


class Ramp:
    """Targets 2 t rad (beyond the joint's 1 rad limit after 0.5 s)."""

    def start(self, robot, reading) -> None:
        pass

    def update(self, reading) -> np.ndarray:
        return np.array([2.0 * reading.time])


def test_a_fall_ends_the_episode_with_its_reason() -> None:
    # 0.40 - 0.1 t leaves the 0.2-0.6 m band at 2 s (the clock sums 0.01 s steps: just after)
    body = Sinking()
    assert isinstance(body, BodyWatch)
    ep = run_episode(body, Ramp(), 5.0, [Fell()])
    assert ep.ended_by == "fell"
    assert ep.ended_at_s == pytest.approx(2.0, abs=1e-9)
    assert ep.end_reason == "torso height 0.20 m outside [0.2, 0.6]"
    assert len(ep.t) == 200 and ep.duration_s == ep.ended_at_s


def test_without_a_termination_it_runs_its_duration_and_records_every_tick() -> None:
    ep = run_episode(Sinking(), Ramp(), 1.0)
    a = ep.arrays()
    assert ep.ended_by is None and ep.end_reason is None and ep.ended_at_s is None
    assert a["t"].shape == (100,) and np.allclose(np.diff(a["t"]), 0.01)
    assert np.allclose(a["touch"], [10.0, 20.0, 30.0, 40.0])  # LIMBS order
    assert a["base_pos"][-1, 2] == pytest.approx(0.30)
    # no safety layer: the recorded target is what the behaviour sent, one tick behind the clock
    assert np.allclose(a["target"][:, 0], 2.0 * (a["t"] - 0.01))
    assert ep.last is not None and ep.last.time == pytest.approx(1.0)
    assert ep.realtime_factor > 1.0


def test_the_recorded_target_is_what_passed_the_safety_layer() -> None:
    ep = run_episode(SafeRobot(Sinking(), margin=0.0, speed_factor=100.0), Ramp(), 1.0)
    target = ep.arrays()["target"][:, 0]
    assert target.max() == pytest.approx(1.0)  # clamped to the joint limit
    assert np.allclose(target[:40], 2.0 * (ep.arrays()["t"][:40] - 0.01))


class Blind(Sinking):
    """The same body, but it cannot tell its height or tilt (no BodyWatch)."""

    torso_height = upright_cosine = torso_or_head_on_floor = None  # type: ignore[assignment]


def test_a_body_without_fall_sensing_never_falls() -> None:
    body = Blind()
    assert not isinstance(body, BodyWatch)
    ep = run_episode(body, Ramp(), 3.0, [Fell()])
    assert ep.ended_by is None and len(ep.t) == 300


@pytest.mark.parametrize(
    ("kw", "field"), [({"band_m": (0.6, 0.2)}, "band_m"), ({"max_tilt_deg": 95.0}, "max_tilt_deg")]
)
def test_fell_checks_its_options(kw: dict, field: str) -> None:
    with pytest.raises(ValueError, match=rf"^{field}:"):
        Fell(**kw)
