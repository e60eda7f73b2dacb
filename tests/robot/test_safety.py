"""The safety layer: no command outside the limits, too fast or non-finite ever gets through."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from icub_cpg.robot.protocol import GroundContact, Hearing, Hit, Instruments, Reading, find
from icub_cpg.robot.safety import SafeRobot

N = 5
LIMITS = np.array([[-1.0, 1.0], [0.0, 2.0], [-0.5, 0.1], [0.26, 1.85], [-0.01, 0.01]])
VMAX = np.array([2.0, 5.0, 1.0, 7.64, 3.0])


class RecordingRobot:
    """A stand-in body that records every command reaching it (for this test only)."""

    joint_names = tuple(f"j{i}" for i in range(N))
    joint_limits = LIMITS
    velocity_limits = VMAX

    def __init__(self) -> None:
        self.t = 0.0
        self.q = np.zeros(N)
        self.received: list[tuple[float, np.ndarray]] = []

    def read(self) -> Reading:
        return Reading(time=self.t, q=self.q.copy(), dq=np.zeros(N), touch={})

    def command(self, targets: np.ndarray) -> None:
        self.received.append((self.t, np.array(targets, dtype=float)))

    def advance(self, dt: float) -> None:
        self.t += dt


garbage = st.one_of(
    st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=N, max_size=N).map(
        np.array
    ),
    st.lists(st.floats(-1e6, 1e6), min_size=0, max_size=8).map(np.array),
    st.just("not a number"),
    st.none(),
    st.lists(st.floats(-3, 3), min_size=N, max_size=N).map(np.array),
)
actions = st.lists(st.tuples(garbage, st.floats(0.0, 0.05)), min_size=1, max_size=60)


@settings(max_examples=300, deadline=None)
@given(actions=actions, margin=st.floats(0.0, 0.1))
def test_nothing_unsafe_reaches_the_robot(actions: list, margin: float) -> None:
    body = RecordingRobot()
    safe = SafeRobot(body, margin=margin)
    lo, hi = safe.joint_limits.T
    last, last_t = np.clip(np.zeros(N), lo, hi), 0.0
    for targets, dt in actions:
        safe.command(targets)
        safe.advance(dt)
    for t, cmd in body.received:
        assert cmd.shape == (N,)
        assert np.all(np.isfinite(cmd))
        assert np.all(cmd >= LIMITS[:, 0]) and np.all(cmd <= LIMITS[:, 1])
        assert np.all(cmd >= lo - 1e-12) and np.all(cmd <= hi + 1e-12)
        assert np.all(np.abs(cmd - last) <= VMAX * (t - last_t) + 1e-9)
        last, last_t = cmd, t


def test_bad_commands_hold_the_last_safe_one_and_are_counted() -> None:
    body = RecordingRobot()
    safe = SafeRobot(body, margin=0.0)
    safe.advance(1.0)
    good = np.array([0.5, 1.0, 0.0, 1.0, 0.0])
    safe.command(good)
    safe.advance(0.01)
    safe.command(np.array([math.nan, 0, 0, 0, 0]))
    safe.command(np.zeros(3))
    assert np.array_equal(body.received[-1][1], good)
    assert np.array_equal(body.received[-2][1], good)
    assert safe.report.refused == 2


def test_clamp_and_rate_limit_values() -> None:
    body = RecordingRobot()
    safe = SafeRobot(body, margin=0.05)
    safe.advance(10.0)
    safe.command(np.array([5.0, -5.0, 0.0, 0.0, 0.0]))
    cmd = body.received[-1][1]
    assert cmd[0] == pytest.approx(0.95) and cmd[1] == pytest.approx(0.05)
    assert cmd[3] == pytest.approx(0.31)  # lower limit 0.26 + margin
    assert cmd[4] == pytest.approx(0.0)  # range narrower than two margins: its middle
    safe.advance(0.1)
    safe.command(np.array([-0.95, 0.05, 0.0, 0.31, 0.0]))
    assert body.received[-1][1][0] == pytest.approx(0.95 - 2.0 * 0.1)
    assert safe.report.clamped == 1 and safe.report.rate_limited == 1


@pytest.mark.parametrize(
    ("kw", "field"), [({"margin": -1}, "margin"), ({"speed_factor": 0}, "speed_factor")]
)
def test_parameters_are_checked(kw: dict, field: str) -> None:
    with pytest.raises(ValueError, match=rf"^{field}:"):
        SafeRobot(RecordingRobot(), **kw)


def test_the_compiled_filter_equals_the_numpy_formula() -> None:
    """Clamp then rate limit, entry by entry, exactly as np.minimum/np.maximum give it."""
    rng = np.random.default_rng(3)
    body = RecordingRobot()
    safe = SafeRobot(body, margin=0.05)
    for _ in range(50):
        dt = float(rng.uniform(0.0, 0.3))
        safe.advance(dt)
        t = rng.uniform(-2.0, 2.0, 5)
        last = safe.last_command
        c = np.minimum(np.maximum(t, safe.lower), safe.upper)
        step = safe.vmax * dt
        want = np.minimum(np.maximum(c, last - step), last + step)
        before = (safe.report.clamped, safe.report.rate_limited)
        safe.command(t)
        assert np.array_equal(body.received[-1][1], want)
        assert safe.report.clamped - before[0] == int((c != t).any())
        assert safe.report.rate_limited - before[1] == int((want != c).any())


class HearingRobot(RecordingRobot):
    """A stand-in body that hears one snare hit per advance (for this test only)."""

    def __init__(self) -> None:
        super().__init__()
        self._hits: list[Hit] = []

    def advance(self, dt: float) -> None:
        super().advance(dt)
        self._hits.append(Hit("snare", self.t, "right_arm"))

    def heard(self) -> list[Hit]:
        hits, self._hits = self._hits, []
        return hits


def test_optional_capabilities_are_found_through_the_wrapper() -> None:
    """``find`` reaches the wrapped body's hearing; a capability it lacks is None."""
    body = HearingRobot()
    safe = SafeRobot(body)
    ears = find(safe, Hearing)
    assert ears is body
    assert find(safe, Instruments) is None and find(safe, GroundContact) is None
    safe.advance(0.01)
    safe.advance(0.01)
    assert [round(h.time, 3) for h in ears.heard()] == [0.01, 0.02]
    assert ears.heard() == []  # each hit is heard once
