"""The incline estimate from kinematics and base orientation, and the roll's gain on it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from icub_cpg.behaviors.incline import INCLINE_DEAD_DEG, ROLL_SCALE_MIN, incline_sample, roll_scale


class Points:
    """Kinematics whose frames sit at fixed root-frame points (m)."""

    def __init__(self, where: dict[str, np.ndarray]) -> None:
        self.where = where

    def point(self, q: np.ndarray, frame: str, offset: np.ndarray) -> np.ndarray:
        return self.where[frame] + offset


# root frame: x backwards, so the hands (ahead) are at negative x
KIN = Points({"hand": np.array([-0.5, 0.0, 0.0]), "knee": np.array([0.0, 0.0, 0.0])})
SIDES = [("hand", np.zeros(3), "knee", np.zeros(3))] * 2


def pitched(deg: float) -> np.ndarray:
    """Root quaternion (w, x, y, z) pitched about y so that the hands rise by ``deg``."""
    a = math.radians(deg) / 2
    return np.array([math.cos(a), 0.0, math.sin(a), 0.0])


@pytest.mark.parametrize("deg", [-8.0, 0.0, 4.0, 8.0])
def test_the_sample_is_the_knee_to_hand_slope(deg: float) -> None:
    got = incline_sample(KIN, SIDES, pitched(deg), np.zeros(32), [True] * 4)
    assert got is not None and math.degrees(got) == pytest.approx(deg, abs=1e-9)


def test_a_diagonal_pair_down_gives_its_own_slope() -> None:
    # left hand 5 cm higher than the right one: the diagonals read the slope of their own line
    kin = Points({"lh": np.array([-0.5, 0.1, 0.05]), "rh": np.array([-0.5, -0.1, 0.0]),
                  "lk": np.zeros(3), "rk": np.zeros(3)})  # fmt: skip
    sides = [("lh", np.zeros(3), "lk", np.zeros(3)), ("rh", np.zeros(3), "rk", np.zeros(3))]
    q, quat = np.zeros(32), pitched(0.0)
    lh_rk = incline_sample(kin, sides, quat, q, [True, False, False, True])
    rh_lk = incline_sample(kin, sides, quat, q, [False, True, True, False])
    both = incline_sample(kin, sides, quat, q, [True] * 4)
    assert lh_rk == pytest.approx(math.atan2(0.05, 0.5), abs=1e-12)
    assert rh_lk == pytest.approx(0.0, abs=1e-12)
    assert both == pytest.approx(lh_rk / 2, abs=1e-12)  # both sides: the mean of their lines
    got = incline_sample(KIN, SIDES, pitched(6.0), q, [True, False, False, True])
    assert got is not None and math.degrees(got) == pytest.approx(6.0, abs=1e-9)


def test_no_sample_without_a_diagonal_pair_down_or_without_sensors() -> None:
    q, quat = np.zeros(32), pitched(4.0)
    for on in ([True, True, False, False], [True, False, True, False], [False] * 4,
               [False, True, False, True], [True, False, False, False]):  # fmt: skip
        assert incline_sample(KIN, SIDES, quat, q, on) is None, on
    assert incline_sample(None, SIDES, quat, q, [True] * 4) is None
    assert incline_sample(KIN, None, quat, q, [True] * 4) is None
    assert incline_sample(KIN, SIDES, None, q, [True] * 4) is None


def test_the_roll_scale_falls_from_the_dead_zone_through_the_reversal() -> None:
    mid = (INCLINE_DEAD_DEG + 3.8) / 2
    for deg, want in [(-8.0, 1.0), (INCLINE_DEAD_DEG, 1.0), (mid, 0.5), (3.8, 0.0),
                      (20.0, ROLL_SCALE_MIN)]:  # fmt: skip
        assert roll_scale(math.radians(deg), 3.8) == pytest.approx(want), deg
    assert roll_scale(math.radians(8.0), 0.0) == 1.0  # the schedule off
    assert roll_scale(math.radians(3.0), 3.8) * 20 == round(roll_scale(math.radians(3.0), 3.8) * 20)
