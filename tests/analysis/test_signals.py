"""The signal measurements on sines whose period and phase are known."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.analysis.signals import crossings, cycle_distance, period, relative_phase

DT = 1e-3
T = np.arange(0, 10, DT)


def test_period_of_a_sine() -> None:
    assert period(np.sin(2 * np.pi * 0.7 * T + 0.3), DT) == pytest.approx(1 / 0.7, rel=1e-4)


def test_crossings_are_interpolated() -> None:
    t = crossings(np.sin(2 * np.pi * T - 0.1), DT)
    assert t[0] == pytest.approx(0.1 / (2 * np.pi), abs=1e-6)


@pytest.mark.parametrize("lag", [0.0, 0.1, 0.5, 0.9])
def test_relative_phase(lag: float) -> None:
    b = np.sin(2 * np.pi * T)
    a = np.sin(2 * np.pi * (T - lag))
    assert cycle_distance(relative_phase(a, b, DT), lag) < 1e-3


def test_cycle_distance_wraps() -> None:
    assert cycle_distance(0.98, 0.02) == pytest.approx(0.04)
    assert cycle_distance(0.25, 0.75) == pytest.approx(0.5)
