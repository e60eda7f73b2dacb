"""Gait measurements on synthetic touch signals whose timing is known exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest

from icub_cpg.analysis.gait import (
    clean,
    contacts,
    cycle_heading,
    diagonal_gaps,
    lag_cycles,
    summarize,
)
from icub_cpg.robot.icub import base_heading

DT = 0.01


def _touch(t: np.ndarray, period: float, duty: float, lag: float) -> np.ndarray:
    """100 N while in stance: stance starts at phase `lag` and lasts `duty` of the cycle."""
    ph = (t / period - lag) % 1.0
    return np.where(ph < duty, 100.0, 0.0)


def _quat_for_heading(h: float) -> np.ndarray:
    # root x points backwards: the robot heads along -x_root; yaw of the root = h + pi
    yaw = h + math.pi
    return np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


def test_summary_of_a_trot() -> None:
    t = np.arange(0, 20, DT)
    period, duty = 1.2, 0.7
    lags = {"left_arm": 0.5, "right_arm": 0.0, "left_leg": 0.0, "right_leg": 0.5}
    touch = np.column_stack([_touch(t, period, duty, lags[k]) for k in lags])
    pos = np.column_stack([0.06 * t, np.zeros_like(t), np.full_like(t, 0.38)])
    quat = np.tile(_quat_for_heading(0.0), (len(t), 1))
    s = summarize(t, touch, pos, quat)
    assert s.speed_mps == pytest.approx(0.06, rel=1e-6)
    assert s.distance_m == pytest.approx(0.06 * t[-1], rel=1e-6)
    assert abs(s.heading_change_deg) < 1e-6
    assert s.cycle_s == pytest.approx(period, abs=DT)
    for limb in lags:
        assert s.duty_factor[limb] == pytest.approx(duty, abs=0.02)
        assert s.stance_s[limb] == pytest.approx(duty * period, abs=2 * DT)
        assert s.swing_s[limb] == pytest.approx((1 - duty) * period, abs=2 * DT)
        d = (s.phase[limb] - lags[limb]) % 1.0
        assert min(d, 1 - d) < 0.02


def test_turning_radius_of_a_circle() -> None:
    t = np.arange(0, 30, DT)
    R, w = 1.5, 0.05  # m, rad/s
    h = w * t
    pos = np.column_stack([R * np.sin(h), R * (1 - np.cos(h)), np.full_like(t, 0.38)])
    quat = np.array([_quat_for_heading(x) for x in h])
    touch = np.full((len(t), 4), 100.0)
    s = summarize(t, touch, pos, quat)
    assert s.heading_change_deg == pytest.approx(math.degrees(w * t[-1]), abs=0.1)
    assert s.turning_radius_m == pytest.approx(R, rel=0.01)


def test_cycle_heading_removes_the_swing_within_a_cycle() -> None:
    n = 120
    k = np.arange(10 * n)
    steady = 0.002 * k  # rad per sample
    swing = math.radians(25) * np.sin(2 * np.pi * k / n + 0.7)
    assert cycle_heading(steady + swing, n) == pytest.approx(steady[-1], abs=1e-9)
    assert abs(swing[-1]) > math.radians(10)  # the last sample alone would be far off
    assert cycle_heading(steady[:150], n) == steady[149]  # too short: the last sample


def test_heading_change_of_a_crawl_that_yaws_within_each_step() -> None:
    t = np.arange(0, 30, DT)
    period, w = 1.2, -0.01  # s, rad/s: a slow right turn ...
    swing = math.radians(25) * np.sin(2 * np.pi * t / period + 1.6) * (t > 1.0)  # +-25 deg
    h = w * t + swing  # from rest (the reference) into a slow turn swinging with every step
    lags = {"left_arm": 0.5, "right_arm": 0.0, "left_leg": 0.0, "right_leg": 0.5}
    touch = np.column_stack([_touch(t, period, 0.7, lags[k]) for k in lags])
    pos = np.column_stack([0.06 * t, np.zeros_like(t), np.full_like(t, 0.38)])
    quat = np.array([_quat_for_heading(x) for x in h])
    s = summarize(t, touch, pos, quat)
    assert s.heading_change_deg == pytest.approx(math.degrees(w * t[-1]), abs=0.5)
    assert abs(math.degrees(h[-1] - h[0] - w * t[-1])) > 20  # what the last sample says


def test_hysteresis_and_chatter() -> None:
    f = np.array([0, 12, 8, 6, 4, 6, 12, 0, 0], float)
    assert contacts(f, on_n=10, off_n=5).tolist() == [0, 1, 1, 1, 0, 0, 1, 0, 0]
    flag = np.array([1, 1, 1, 0, 1, 1, 1, 0, 0, 0, 0], bool)
    assert clean(flag, 2).tolist() == [1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0]


def test_lag_and_heading_helpers() -> None:
    ref = np.arange(0, 10, 1.0)
    assert lag_cycles(ref + 0.25, ref) == pytest.approx(0.25)
    assert base_heading(_quat_for_heading(0.3)) == pytest.approx(0.3)


def test_diagonal_gaps_are_the_two_trot_pairs() -> None:
    ph = {"left_arm": 0.45, "right_arm": 0.97, "left_leg": 0.0, "right_leg": 0.52}
    assert diagonal_gaps(ph) == pytest.approx([0.07, 0.03])
    assert diagonal_gaps({**ph, "right_leg": None}) == [None, pytest.approx(0.03)]


def _straight_trot(duration: float) -> tuple[np.ndarray, ...]:
    """A trot along +x at 0.06 m/s, sampled as the crawl records it (from the first tick)."""
    t = np.arange(1, round(duration / DT) + 1) * DT
    lags = {"left_arm": 0.5, "right_arm": 0.0, "left_leg": 0.0, "right_leg": 0.5}
    touch = np.column_stack([_touch(t, 1.2, 0.7, lags[k]) for k in lags])
    pos = np.column_stack([0.06 * t, np.zeros_like(t), np.full_like(t, 0.38)])
    quat = np.tile(_quat_for_heading(0.0), (len(t), 1))
    return t, touch, pos, quat


@pytest.mark.parametrize("duration", [1.0, 2.0, 3.0, 3.9])
def test_a_run_too_short_has_no_gait_figures_and_a_speed_that_matches_its_distance(
    duration: float,
) -> None:
    t, touch, pos, quat = _straight_trot(duration)
    s = summarize(t, touch, pos, quat)
    assert s.distance_m == pytest.approx(0.06 * (t[-1] - t[0]), rel=1e-9)
    assert s.speed_mps == pytest.approx(s.distance_m / (t[-1] - t[0]), rel=1e-9)
    assert s.speed_mps > 0
    for key in ("duty_factor", "swing_s", "stance_s", "phase"):
        assert all(math.isnan(v) for v in getattr(s, key).values())
    assert math.isnan(s.cycle_s) and math.isnan(s.hands_lead_s)
    assert math.isnan(s.turning_radius_m)
    assert any("run too short for gait figures" in w for w in s.warnings)
    d = s.as_dict()
    assert d["cycle_s"] is None and set(d["phase"].values()) == {None}


def test_a_run_just_long_enough_has_its_gait_figures() -> None:
    t, touch, pos, quat = _straight_trot(4.0)
    s = summarize(t, touch, pos, quat)
    assert not any("too short" in w for w in s.warnings)
    assert s.speed_mps == pytest.approx(0.06, rel=1e-6)
    assert all(0.6 < v < 0.8 for v in s.duty_factor.values())


def test_the_summary_as_json_is_strict_and_says_why_a_value_is_null() -> None:
    import json

    def refuse(name: str) -> None:
        raise ValueError(f"not strict JSON: {name}")

    t, touch, pos, quat = _straight_trot(20.0)
    s = summarize(t, touch, pos, quat)
    assert s.turning_radius_m == math.inf  # a straight path
    d = json.loads(json.dumps(s.as_dict()), parse_constant=refuse)
    assert d["turning_radius_m"] is None
    assert any(w.startswith("turning_radius_m: a straight path") for w in d["warnings"])
    assert d["cycle_s"] == pytest.approx(1.2, abs=DT)
