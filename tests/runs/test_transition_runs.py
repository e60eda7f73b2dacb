"""Posture transitions in simulation (short real runs, held-out start seeds)."""

from __future__ import annotations

import numpy as np
import pytest

import icub_cpg.behaviors.relay as relay_module
from icub_cpg.runs.seeds import holdout
from icub_cpg.runs.transition import (
    ALLOWED_ON_FLOOR,
    relay_once,
    summary,
    transition_once,
)
from icub_cpg.sim.robot import POSTURE_BANDS

SEED = holdout(1)[0]


def _ends_in(out: dict, posture: str) -> None:
    lo, hi = POSTURE_BANDS[posture]
    assert not out["fell"], out["failure"]
    assert lo <= out["torso_height_m"] <= hi
    assert set(out["floor_contacts"]) <= ALLOWED_ON_FLOOR[posture], out["floor_contacts"]
    assert out["success"] and out["final_posture"] == posture, out["failure"]


def test_all_fours_to_sitting_ends_seated_without_a_fall() -> None:
    out = summary(transition_once("all_fours", "sitting", seed=SEED))
    _ends_in(out, "sitting")
    assert out["duration_s"] <= 8.0
    names = [p["name"] for p in out["phases"]]
    assert names[0] == "frog_squat" and names[-1] == "sit"
    starts = [p["start_s"] for p in out["phases"]]
    assert starts == sorted(starts) and starts[1] > 0.3  # each keyframe waited on the body


def test_sitting_to_all_fours_ends_on_all_fours_without_a_fall() -> None:
    out = summary(transition_once("sitting", "all_fours", seed=SEED))
    _ends_in(out, "all_fours")
    assert out["duration_s"] <= 8.0
    names = [p["name"] for p in out["phases"]]
    assert names == ["fold_left", "spread_right", "fold_right", "side_sit", "all_fours"]
    starts = [p["start_s"] for p in out["phases"]]
    assert starts == sorted(starts) and starts[1] > 0.3  # each keyframe waited on the body


def test_the_mirrored_rise_ends_on_all_fours_turned_the_other_way() -> None:
    """The side-sit onto the left thigh: the root ends left of the seated start and turned
    left by about as much as the kept one turns it right."""
    import math

    from icub_cpg.behaviors.crawl import heading

    runs = {m: transition_once("sitting", "all_fours", seed=SEED, mirror=m) for m in (0, 1)}
    ends = {}
    for m, run in runs.items():
        _ends_in(summary(run), "all_fours")
        last = run.episode.last
        ends[m] = (float(last.base_pos[1]), math.degrees(heading(last.base_quat)))
    (y0, psi0), (y1, psi1) = ends[0], ends[1]
    assert y0 < -0.3 and psi0 < -45.0  # the kept rise: right of the start, turned right
    assert y1 > 0.3 and psi1 > 45.0  # its mirror image: left, turned left
    assert abs(psi1 + psi0) < 10.0 and abs(y1 + y0) < 0.08


@pytest.mark.xfail(strict=True, reason="the folded left leg presses the left arm (~100-180 N)")
def test_sitting_to_all_fours_keeps_self_contacts_below_20_n() -> None:
    out = summary(transition_once("sitting", "all_fours", seed=SEED))
    assert out["self_collision_peak_n"] <= 20.0


@pytest.mark.xfail(strict=True, reason="the legs brush the forearms as they swing in (~190-240 N)")
def test_all_fours_to_sitting_keeps_self_contacts_below_20_n() -> None:
    out = summary(transition_once("all_fours", "sitting", seed=SEED))
    assert out["self_collision_peak_n"] <= 20.0


class _Recording(relay_module.Relay):
    """A Relay that keeps what it sent every tick (before the safety layer)."""

    sent: list[np.ndarray]

    def update(self, reading):
        out = super().update(reading)
        self.sent.append(out.copy())
        return out


def test_crawl_stop_and_sit_down_hands_over_without_a_jump(monkeypatch) -> None:
    made: list[_Recording] = []

    def recording(stages):
        r = _Recording(stages)
        r.sent = []
        made.append(r)
        return r

    monkeypatch.setattr("icub_cpg.runs.transition.Relay", recording)
    run, relay = relay_once(10.0, start="all_fours", seed=SEED)
    out = summary(run)
    _ends_in(out, "sitting")
    names = [n for n, _ in relay.handovers]
    assert names == ["crawl", "stop", "all_fours_to_sitting"]
    sent = np.array(made[0].sent)
    step = np.abs(np.diff(sent, axis=0)).max(axis=1)  # largest target change per tick (rad)
    t = run.episode.arrays()["t"]
    crawling = step[(t[1:] > 2.0) & (t[1:] < 9.9)].max()
    for name, start in relay.handovers[1:]:
        k = int(np.searchsorted(t, start))
        around = step[max(0, k - 2) : k + 20].max()
        assert around <= crawling, f"{name}: {around:.3f} rad in one tick"
    # the sit-down starts from a still body: its first ticks move far less than the crawl
    k = int(np.searchsorted(t, relay.handovers[2][1]))
    assert step[max(0, k - 2) : k + 20].max() < 0.04
    stop_s = relay.handovers[2][1] - relay.handovers[1][1]
    assert 0.1 < stop_s < 5.0  # the rhythms decayed (mu < 0) before the hand-over


def test_sitting_all_fours_crawl_10_s_sitting_in_one_run_without_a_fall() -> None:
    run, relay = relay_once(10.0, start="sitting", seed=SEED)
    out = summary(run)
    assert [n for n, _ in relay.handovers] == ["sitting_to_all_fours", "crawl", "stop",
                                               "all_fours_to_sitting"]  # fmt: skip
    _ends_in(out, "sitting")
