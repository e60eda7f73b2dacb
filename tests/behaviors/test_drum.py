"""Drumming: hits on time from real contacts, freeze/resume on a hit, score change at a bar."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors.drum import DrumBehavior, evaluate
from icub_cpg.behaviors.loop import run
from icub_cpg.behaviors.score import parse_score
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand

SCORE = """
tempo: 1.5
phase: {left_arm: 0.5}
right_arm: [snare, rest, snare, snare]
left_arm:  [rest, tom, rest, tom]
right_leg: [bass, rest, bass, rest]
left_leg:  [rest, hihat, rest, hihat]
"""


@pytest.fixture(scope="module")
def played() -> tuple[SimRobot, DrumBehavior]:
    robot = SimRobot(DrumStand(), seed=0)
    b = DrumBehavior(parse_score(SCORE), vision=False)
    run(SafeRobot(robot), b, 8.0)
    return robot, b


def test_hits_on_the_right_drum_and_on_time(played) -> None:
    robot, b = played
    res = evaluate(b.scheduled, robot.hit_log, 8.0)
    assert res["scheduled"] >= 20
    assert res["hit_rate"] >= 0.95
    assert res["timing_error_ms"]["median"] <= 20.0
    assert res["extra"] <= 2
    assert len(b.dofs) == 19
    parts = {h["part"] for h in res["hits"] if h["scheduled_s"] is not None}
    assert parts == {"left_arm", "right_arm", "left_leg", "right_leg"}


def test_hits_come_from_contacts_of_the_playing_limb(played) -> None:
    robot, _ = played
    by_drum = {"snare": "right_arm", "tom": "left_arm", "bass": "right_leg", "hihat": "left_leg"}
    late = [h for h in robot.hit_log if h.time > 2.0]
    assert late and all(h.part == by_drum[h.drum] for h in late)


def test_hit_freezes_the_limb_and_it_resumes_in_phase(played) -> None:
    _, b = played
    lg = b.log
    t = np.asarray(lg.t)
    ii = b.part_idx["right_arm"]
    fr = np.asarray(lg.frozen)[:, ii].all(axis=1)
    x = np.asarray(lg.target)[:, ii]
    starts = np.flatnonzero(fr[1:] & ~fr[:-1]) + 1
    assert len(starts) >= 5
    for s in starts[1:4]:
        e = s + np.argmax(~fr[s:])
        assert 0.03 < t[e] - t[s] < 0.5  # held, then released by itself
        held = x[s + 1 : e]
        assert np.max(np.abs(held - held[0])) < 0.02  # stopped where it was (rad)
    # after the freezes the arm still strikes once per scheduled beat, on time (in phase)
    errs = [abs(s.hit - s.time) for s in b.scheduled if s.part == "right_arm" and s.hit]
    assert np.median(errs) < 0.02


def test_score_change_heard_from_next_bar_without_jump() -> None:
    robot = SimRobot(DrumStand(), seed=1)
    b = DrumBehavior(parse_score(SCORE), vision=False)
    new = parse_score("tempo: 1.5\nright_arm: [rest, snare, rest, snare]\nright_leg: [bass]\n")
    state = {"start": None}

    def tick(reading) -> None:
        if state["start"] is None and reading.time >= 4.1:
            state["start"] = b.set_score(new)

    run(SafeRobot(robot), b, 9.0, on_tick=tick)
    start = state["start"]
    assert start is not None
    t_bar = 2.0 + (start - 3.0) / 1.5  # clock starts at 0; bar 0 at 3 cycles (2 s)
    right = [s for s in b.scheduled if s.part == "right_arm" and s.time]
    before = [round((s.c - 3.0) % 4) for s in right if s.time < t_bar - 0.01]
    after = [round((s.c - start) % 4) for s in right if s.time >= t_bar - 0.01]
    assert set(before) == {0, 2, 3} and set(after) == {1, 3}
    bass = [s for s in b.scheduled if s.part == "right_leg" and s.time and s.time > t_bar]
    assert len(bass) >= 6  # bass on every beat from the new bar
    res = evaluate(b.scheduled, robot.hit_log, 9.0)
    assert res["hit_rate"] >= 0.95
    assert b.max_step < 0.05  # rad per 10 ms tick, over the whole run including the change


def test_evaluation_counts_hits_and_edges_consistently() -> None:
    from icub_cpg.behaviors.drum import Scheduled

    beats = [
        Scheduled("right_arm", "snare", c, 1.5, time=t) for c, t in ((0, 1.0), (1, 2.0), (2, 3.0))
    ]
    heard = [("snare", 1.004), ("snare", 2.03), ("tom", 2.5), ("snare", 2.995)]
    res = evaluate(beats, heard, end=3.0)
    assert res["scheduled"] == 2  # the beat at the very end is not owed
    assert res["missed"] == 0
    assert res["extra"] == 1  # the tom; the hit for the end beat is not extra
    assert res["timing_error_ms"]["max"] == pytest.approx(30.0)
    res = evaluate(beats, [("snare", 1.004)], end=3.0)
    assert res["missed"] == 1 and res["hit_rate"] == pytest.approx(0.5)
