"""The force field: its gradient, and the planner escaping the pure field's local minima."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors.steer import (
    ROBOT_RADIUS,
    Field,
    FieldPlanner,
    Peak,
    clearance,
    planar_run,
)

GAP = ((2.6, 0.0), [Peak((1.3, 0.3), 0.15), Peak((1.3, -0.3), 0.15)])
WALL = ((2.7, 0.0), [Peak((1.3, -0.5), 0.15), Peak((1.3, 0.0), 0.15), Peak((1.3, 0.5), 0.15)])


def test_gradient_matches_finite_differences() -> None:
    f = Field((2.5, 0.3), (Peak((1.2, 0.1), 0.15), Peak((0.8, -0.6), 0.2)))
    for p in ([0.3, 0.0], [1.0, 0.4], [2.0, -0.5]):
        h = 1e-6
        num = [(f.value(np.add(p, e)) - f.value(np.subtract(p, e))) / (2 * h)
               for e in (np.array([h, 0]), np.array([0, h]))]  # fmt: skip
        assert f.gradient(np.array(p)) == pytest.approx(num, abs=1e-5)


def test_the_field_pushes_away_from_an_obstacle_and_pulls_to_the_toy() -> None:
    c = np.array([1.2, 0.1])
    f = Field((2.5, 0.3), (Peak(tuple(c), 0.15),))
    s = Peak(tuple(c), 0.15).width
    for ang in np.linspace(0, 2 * np.pi, 12, endpoint=False):
        out = np.array([np.cos(ang), np.sin(ang)])
        p = c + 0.8 * s * out
        push = f.pushes(p)[0]
        assert push @ out == pytest.approx(np.linalg.norm(push))  # straight away from it
    far = Field((2.5, 0.3), (Peak((-5.0, -5.0), 0.15),))
    d = -far.gradient(np.array([0.0, 0.0]))
    assert d / np.linalg.norm(d) == pytest.approx(np.array([2.5, 0.3]) / np.hypot(2.5, 0.3),
                                                  abs=1e-3)  # fmt: skip
    # at the inflated radius in front of the obstacle the push beats the pull
    p = c - np.array([s, 0.0])
    assert (-f.gradient(p))[0] < 0


def test_a_too_narrow_gap_is_one_hill() -> None:
    target, peaks = GAP
    f = Field(target, tuple(peaks))
    ys = np.linspace(-0.6, 0.6, 61)
    u = f.value(np.stack([np.full_like(ys, 1.3), ys], axis=-1))
    # along the line through both obstacles the middle of the gap is no valley below the
    # crest the toy's cone alone would give: the gap's surface stays above 80 % of the peaks
    peaks_u = u[[np.argmin(abs(ys - 0.3)), np.argmin(abs(ys + 0.3))]]
    assert u[30] > 0.8 * peaks_u.min()


@pytest.mark.parametrize("case", [GAP, WALL], ids=["narrow_gap", "wall_of_three"])
def test_the_planner_goes_round_local_minima(case) -> None:
    target, peaks = case
    path = planar_run((0.1, 0.0), 0.0, target, peaks)
    assert np.hypot(*(path[-1, :2] - target)) < 0.46  # arrived
    assert clearance(path, peaks) > ROBOT_RADIUS  # never closer than the robot's half-width


@pytest.mark.parametrize("case", [GAP, WALL], ids=["narrow_gap", "wall_of_three"])
def test_the_pure_gradient_stalls_where_the_circulation_goes_sideways(case) -> None:
    target, peaks = case
    f = Field(target, tuple(peaks))
    p = np.array([0.0, 0.0])
    for _ in range(20000):  # gradient flow of the pure field from straight in front
        p = p - 0.002 * f.gradient(p)
    assert np.linalg.norm(f.gradient(p)) < 1e-3  # it stopped ...
    assert p[0] < 0.8 and np.hypot(*(p - target)) > 1.5  # ... in front, far from the toy
    v = f.direction(p, side=1)  # the circulation term there: sideways, to the left
    assert v[1] > 2 * abs(v[0])


def test_the_mouth_of_a_passable_gap_is_no_trap() -> None:
    # Tuning room 76: a 1.2 m gap between two obstacles, the toy beyond; the crawl entered
    # the gap's mouth heading right, where the two pushes beat the pull, and circled there.
    target = (2.925, -0.48)
    peaks = [Peak((1.438, 0.568), 0.1955), Peak((1.753, -1.056), 0.2115)]
    path = planar_run((0.16, -0.45), -1.0, target, peaks)
    assert np.hypot(*(path[-1, :2] - np.array(target))) < 0.46  # arrived ...
    assert len(path) * 0.05 < 30.0  # ... in 14 s (it circled for 120 s without the rule)
    assert clearance(path, peaks) > ROBOT_RADIUS


def test_the_way_round_is_the_shorter_one() -> None:
    peaks = [Peak((1.2, -0.1), 0.15)]
    assert FieldPlanner.side(np.zeros(2), np.array([2.5, 0.0]), peaks, [0]) == 1  # left
    peaks = [Peak((1.2, 0.1), 0.15)]
    assert FieldPlanner.side(np.zeros(2), np.array([2.5, 0.0]), peaks, [0]) == -1
