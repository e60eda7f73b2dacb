"""The beat schedule: beats sent ahead in order, a score change at the next bar, hit matching."""

from __future__ import annotations

import math

import pytest

from icub_cpg.behaviors.drum_schedule import MATCH_WINDOW, MIN_BEAT_GAP, BeatSchedule, Scheduled
from icub_cpg.behaviors.score import parse_score

SCORE = parse_score(
    "tempo: 1.5\nphase: {left_arm: 0.5}\nright_arm: [snare, rest, tom, snare]\n"
    "left_arm: [rest, tom]\nright_leg: [bass]\n"
)
LEAD = 0.6


def _sent(beats: BeatSchedule, part: str, until: float, dc: float = 0.01) -> list[tuple]:
    """(clock phase when sent, clock phase of the beat, what) of each beat sent up to ``until``."""
    out = []
    for k in range(round(until / dc) + 1):
        c = k * dc
        while (due := beats.due(part, c, LEAD)) is not None:
            out.append((c, *beats.beat(part, *due)))
    return out


def test_beats_are_sent_lead_beats_ahead_in_order() -> None:
    beats = BeatSchedule.starting(SCORE, 3.0)
    sent = _sent(beats, "right_arm", 7.0)
    assert [w for _, _, w in sent] == ["snare", "rest", "tom", "snare", "snare"]
    assert [c for _, c, _ in sent] == [3.0, 4.0, 5.0, 6.0, 7.0]
    assert all(0.0 <= at - (c - LEAD) < 0.01 + 1e-9 for at, c, _ in sent)
    left = _sent(BeatSchedule.starting(SCORE, 3.0), "left_arm", 5.0)
    assert [(c, w) for _, c, w in left] == [(3.5, "rest"), (4.5, "tom"), (5.5, "rest")]
    assert BeatSchedule.starting(SCORE, 3.0).next_drum("left_arm", 0, 0) == "tom"


def test_a_part_waits_for_its_previous_beat() -> None:
    beats = BeatSchedule.starting(SCORE, 3.0)
    assert beats.due("right_leg", 2.39, LEAD) is None
    assert beats.due("right_leg", 2.4, LEAD) == (0, 0)
    assert beats.due("right_leg", 3.4, LEAD) == (0, 1)
    beats.last_c["right_leg"] = 4.3  # e.g. a phase change put the last beat late
    assert beats.due("right_leg", 4.3 + MIN_BEAT_GAP - 0.01, LEAD) is None
    assert beats.due("right_leg", 4.3 + MIN_BEAT_GAP, LEAD) == (0, 2)


def test_score_change_starts_at_the_next_bar_and_resends_its_beats() -> None:
    beats = BeatSchedule.starting(SCORE, 3.0)
    _sent(beats, "right_arm", 6.5)  # sent up to the beat at 7.0 (the next bar's first)
    beats.scheduled = [Scheduled("right_arm", "snare", c, 1.5) for c in (6.0, 7.0)]
    beats.scheduled[0].time = 4.0
    new = parse_score("tempo: 2.0\nright_arm: [rest, tom]\n")
    start = beats.change(new, 5.2)
    assert start == 7.0  # the bar (4 beats) after the one playing at 5.2
    assert beats.tempo_at(6.9) == 1.5 and beats.tempo_at(7.0) == 2.0
    assert beats.ptr["right_arm"] == (1, 0)
    assert beats.beat("right_arm", 1, 0) == (7.0, "rest")
    assert [s.c for s in beats.scheduled] == [6.0]  # the untimed beat of the new bar is dropped
    assert beats.advance(0, 3) == (1, 0)


def test_a_hit_claims_the_nearest_unclaimed_beat_on_its_drum() -> None:
    beats = BeatSchedule.starting(SCORE, 3.0)
    beats.scheduled = [
        Scheduled("right_arm", "snare", 3.0, 1.5),
        Scheduled("right_arm", "snare", 4.0, 1.5),
        Scheduled("right_arm", "tom", 3.5, 1.5),
    ]
    assert beats.claim("snare", 3.8) is beats.scheduled[1]
    assert beats.claim("tom", 3.4) is beats.scheduled[2]
    assert beats.claim("snare", 3.3) is beats.scheduled[0]
    assert beats.claim("snare", 3.66) is beats.scheduled[1]  # 0.34 beat off, within the window
    assert beats.claim("snare", 4.0 + MATCH_WINDOW + 0.01) is None
    beats.scheduled[1].hit = 2.0
    assert beats.claim("snare", 3.8) is None  # the only beat in reach is taken
    assert beats.claim("bass", 3.0) is None


def test_passed_beats_get_interpolated_times() -> None:
    beats = BeatSchedule.starting(SCORE, 3.0)
    beats.scheduled = [Scheduled("right_leg", "bass", c, 1.5) for c in (3.0, 3.5)]
    beats.pass_clock(2.99, 3.005, 10.0, 0.01)
    assert beats.scheduled[0].time == pytest.approx(10.0 + 0.01 * 0.01 / 0.015)
    assert beats.scheduled[1].time is None
    assert math.isclose(beats.tempo_at(0.0), 1.5)


def test_a_hit_claims_the_beat_of_the_limb_that_struck() -> None:
    # both sticks on the tom on one beat: the right one heard first takes the right arm's beat
    beats = BeatSchedule.starting(SCORE, 3.0)
    left, right = Scheduled("left_arm", "tom", 3.0, 1.5), Scheduled("right_arm", "tom", 3.0, 1.5)
    beats.scheduled = [left, right]
    assert beats.claim("tom", 3.02, "right_arm") is right
    right.hit = 2.0
    assert beats.claim("tom", 3.03, "right_arm") is left  # its own is taken: any part's
    assert beats.claim("tom", 3.03) is left  # the limb not known: the nearest
