"""A drumming run's state: the unwrapped clock and the hit reflex's refractory time."""

from __future__ import annotations

import math

import pytest

from icub_cpg.behaviors.drum_state import REFRACTORY, BeatClock, HitReflex


def test_clock_phase_unwraps_into_beats() -> None:
    clock = BeatClock()
    step = 0.3  # rad per tick, well under half a turn
    for k in range(1, 101):
        th = k * step
        before = clock.c
        assert clock.follow(math.cos(th), math.sin(th)) == before
    assert clock.c == pytest.approx(100 * step / (2 * math.pi))


def test_a_limb_freezes_once_per_refractory_time() -> None:
    reflex = HitReflex()
    tempo = 1.5
    gap = REFRACTORY / tempo
    assert reflex.fires("right_arm", 1.0, tempo)
    assert not reflex.fires("right_arm", 1.0 + 0.9 * gap, tempo)  # the same stroke's chatter
    assert reflex.fires("left_arm", 1.01, tempo)  # another limb is not held back
    assert reflex.fires("right_arm", 1.0 + 1.1 * gap, tempo)
    assert not reflex.fires("head", 5.0, tempo) and not reflex.fires(None, 5.0, tempo)
