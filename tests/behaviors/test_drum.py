"""Drumming: hits on time from real contacts, freeze/resume on a hit, score change at a bar."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from icub_cpg.analysis.drumming import evaluate
from icub_cpg.behaviors.drum import DrumBehavior
from icub_cpg.behaviors.loop import run
from icub_cpg.behaviors.score import load_score, parse_score
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.seeds import HOLDOUT_SEEDS
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand, HitDetector, build_world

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
    robot = SimRobot(DrumStand(), seed=HOLDOUT_SEEDS[0])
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


def test_a_hit_does_not_hold_a_stick_whose_next_beat_is_on_another_drum() -> None:
    # the right stick goes snare, tom, snare, ...: each hit is heard, none freezes the arm (it
    # leaves at once, in phase); the left one plays the tom twice, then rests: it freezes
    robot = SimRobot(DrumStand(), seed=HOLDOUT_SEEDS[0])
    score = parse_score("tempo: 1.5\nright_arm: [snare, tom]\nleft_arm: [tom, tom, rest, rest]\n")
    b = DrumBehavior(score, vision=False)
    run(SafeRobot(robot), b, 8.0)
    fr = np.asarray(b.log.frozen)
    assert not fr[:, b.part_idx["right_arm"]].any()
    assert fr[:, b.part_idx["left_arm"]].any()
    res = evaluate(b.scheduled, robot.hit_log, 8.0)
    assert res["hit_rate"] >= 0.95 and res["extra"] == 0
    assert b.max_step < 0.05


def test_score_change_heard_from_next_bar_without_jump() -> None:
    robot = SimRobot(DrumStand(), seed=HOLDOUT_SEEDS[1])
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


def test_per_dof_rhythm_off_and_goal_offset_from_the_next_bar_without_jump() -> None:
    robot = SimRobot(DrumStand(), seed=HOLDOUT_SEEDS[1])
    b = DrumBehavior(parse_score(SCORE), vision=False)
    new = parse_score(SCORE + "dofs:\n  r_elbow: {rhythm: off}\n  l_elbow: {goal: -0.15}\n")
    state = {"start": None}

    def tick(reading) -> None:
        if state["start"] is None and reading.time >= 4.1:
            state["start"] = b.set_score(new)

    run(SafeRobot(robot), b, 10.0, on_tick=tick)
    t_bar = 2.0 + (state["start"] - 3.0) / 1.5
    bar = 4 / 1.5
    t, target = np.array(b.log.t), np.array(b.log.target)
    goal, q = np.array(b.log.goal), np.array(b.log.q)
    names = list(b.dofs)
    pre = (t > t_bar - bar) & (t < t_bar)
    post = (t > t_bar + bar) & (t < t_bar + 2 * bar)
    r, left = names.index("r_elbow"), names.index("l_elbow")
    # the right elbow's rhythm off: its target is its goal (no oscillation about it)
    assert np.median(np.abs(target[pre, r] - goal[pre, r])) > 0.03
    assert np.median(np.abs(target[post, r] - goal[post, r])) < 0.005
    # the left elbow's goals 0.15 rad lower; the measured elbow follows (the hits' freezes
    # shape the strokes, so its mean moves by less than the offset)
    assert np.mean(goal[post, left]) - np.mean(goal[pre, left]) == pytest.approx(-0.15, abs=0.01)
    shift = float(np.mean(q[post, left]) - np.mean(q[pre, left]))
    assert -0.2 < shift < -0.075, shift
    assert b.max_step < 0.05  # rad per tick: parameter changes, no jump


# ---------------------------------------------------------------------- issue-5 gaps
ROOT = Path(__file__).resolve().parents[2]
ARM_BODIES = ("shoulder", "upper_arm", "elbow", "forearm", "wrist", "hand")


def _play(score, duration: float, hook=None, vision: bool = False):
    robot = SimRobot(DrumStand(), seed=HOLDOUT_SEEDS[0])
    if hook is not None:
        robot.add_step_hook(lambda d: hook(robot, d))
    b = DrumBehavior(score, vision=vision)
    run(SafeRobot(robot), b, duration)
    return robot, b, evaluate(b.scheduled, robot.hit_log, duration)


def test_detector_hears_one_hit_per_contact() -> None:
    """A stick held on the head, its force wobbling about the threshold, is one hit; a stick
    that leaves the head and strikes again is two."""
    model = build_world(DrumStand())
    det = HitDetector(model, threshold=1.0)
    adr = model.sensor_adr[model.sensor("drum_snare").id]
    data = SimpleNamespace(sensordata=np.zeros(model.nsensordata), time=0.0)
    held = [0.0, 9.0, 4.0, 1.1, 0.9, 1.13, 0.75, 1.2, 2.4, 1.0]  # one stroke, then held
    again = [0.3] + [0.0] * 11 + [8.0, 3.0, 0.0]  # lifted off for 20 ms, struck again
    for k, f in enumerate(held + again):
        data.time = 0.002 * k
        data.sensordata[adr] = f
        det.update(data)
    assert [(n, round(t, 3)) for n, t, _ in det.hits] == [("snare", 0.002), ("snare", 0.044)]
    # dual-zone pads: a strike on the head loads both sensors, one on the rim only the pad's
    rim, head = HitDetector(model, threshold=1.0, zone="rim"), HitDetector(model, threshold=1.0)
    pad = model.sensor_adr[model.sensor("pad_snare").id]
    for k, (fh, fp) in enumerate([(0, 0), (8, 8), (2, 2), (0, 0), (0, 6), (0, 3), (0, 0)]):
        data.time = 0.002 * k
        data.sensordata[adr], data.sensordata[pad] = fh, fp
        rim.update(data)
        head.update(data)
    assert [round(t, 3) for _, t, _ in head.hits] == [0.002]
    assert [round(t, 3) for _, t, _ in rim.hits] == [0.008]


def test_slow_tempo_no_extra_hits_after_the_freeze() -> None:
    """At 1 beat/s the Eq 1-2 freeze holds a stick on the head for ~0.4 s (the force then
    wobbles about 1 N); it used to count as 30 % extra hits."""
    slow = parse_score(SCORE.replace("tempo: 1.5", "tempo: 1.0"))
    _, b, res = _play(slow, 14.0)
    assert res["scheduled"] >= 24
    assert res["hit_rate"] >= 0.98
    assert res["extra"] <= 0.02 * res["scheduled"]
    assert res["timing_error_ms"]["median"] <= 20.0
    # the stick did stay on the head after hits (so the case is exercised): some freezes last
    # more than 0.3 s
    fr = np.asarray(b.log.frozen)[:, b.part_idx["right_arm"]].all(axis=1)
    starts, ends = np.flatnonzero(fr[1:] & ~fr[:-1]), np.flatnonzero(~fr[1:] & fr[:-1])
    spans = [(e - s) * 0.01 for s in starts for e in ends[ends > s][:1]]
    assert max(spans) > 0.3


def test_issue_score_both_arms_share_the_tom_without_collisions() -> None:
    """The issue's example score: right stick on snare and tom, left stick on the tom half a
    beat earlier.  No arm touches the body or the other arm; the tips stay apart."""
    score = load_score(ROOT / "examples" / "scores" / "issue.yaml")
    assert score.beat("right_arm", 2) == "tom" and score.beat("left_arm", 1) == "tom"
    seen = {"touch": [], "gap": np.inf}

    def hook(robot, d) -> None:
        m = robot.model
        if d.time < 2.0:  # after the lead-in
            return
        for c in d.contact[: d.ncon]:
            b1, b2 = (m.body(m.geom_bodyid[g]).name for g in (c.geom1, c.geom2))
            arm = [b for b in (b1, b2) if b[:2] in ("l_", "r_") and any(a in b for a in ARM_BODIES)]
            body = any(k in b1 + b2 for k in ("chest", "torso", "root"))
            if (arm and body) or (len(arm) == 2 and b1[0] != b2[0]):  # the trunk, the other arm
                seen["touch"].append((round(d.time, 3), b1, b2))
        tl = d.site_xpos[m.site("stick_tip_left").id]
        tr = d.site_xpos[m.site("stick_tip_right").id]
        seen["gap"] = min(seen["gap"], float(np.linalg.norm(tl - tr)))

    _, _, res = _play(score, 12.0, hook)
    assert seen["touch"] == []
    assert seen["gap"] > 0.02  # the tips (1 cm radius) never meet
    tom = {h["part"] for h in res["hits"] if h["drum"] == "tom" and h["scheduled_s"] is not None}
    assert tom == {"left_arm", "right_arm"}
    assert res["scheduled"] >= 30
    assert res["hit_rate"] >= 0.98
    assert res["extra"] <= 0.02 * res["scheduled"]
    assert res["timing_error_ms"]["median"] <= 20.0


@pytest.mark.parametrize("vision", [True, False])
def test_moving_tom_followed_by_vision_missed_without(vision: bool) -> None:
    """``--moving-drums`` slides the tom 5 cm towards the snare: with vision the left stick
    follows it; without, it strikes the old spot, on the tom's rim, not its head."""
    from icub_cpg.runs.drum import MOVE_BY, MOVE_DRUM, drum_once

    assert MOVE_DRUM == "tom" and MOVE_BY[2] == 0.0 and np.hypot(*MOVE_BY[:2]) == 0.05
    score = load_score(ROOT / "examples" / "scores" / "basic.yaml")
    res = drum_once(score, 15.0, moving_drums=True, vision=vision, seed=HOLDOUT_SEEDS[0]).result
    moved = res["moved_drum"]
    after = [h for h in res["hits"] if h["drum"] == "tom" and (h["time_s"] > moved["to_s"])]
    rims = [h for h in res["rim_hits"] if h["drum"] == "tom" and h["time_s"] > moved["to_s"]]
    if vision:
        assert res["hit_rate"] >= 0.95
        assert len(after) >= 4 and rims == []  # back on the head after the slide
    else:
        assert res["hit_rate"] < 0.95
        assert after == [] and len(rims) >= 4  # the tom strokes after the slide hit its rim
    assert res["extra"] <= 0.02 * res["scheduled"]


def test_a_drum_run_reports_its_score_and_self_contact() -> None:
    """The JSON of a run says which score it played (a random one too) and how hard the
    robot's parts pressed on each other: none on the issue's score (its hook above checks the
    contacts one by one)."""
    from icub_cpg.behaviors.score import random_score
    from icub_cpg.runs.drum import drum_once

    run = drum_once(load_score(ROOT / "examples" / "scores" / "issue.yaml"), 6.0, vision=False)
    assert run.result["score"]["right_arm"] == ["snare", "rest", "tom", "snare"]
    assert run.result["self_contact_peak_n"] == 0.0
    score = random_score(3)
    assert drum_once(score, 0.5, vision=False).result["score"] == score.as_dict()


def test_a_score_whose_arms_would_cross_is_refused_before_playing() -> None:
    from icub_cpg.behaviors.score import ScoreError, random_score
    from icub_cpg.runs.drum import drum_once

    with pytest.raises(ScoreError, match=r"cannot play this score: beat 1 \(left_arm snare, "
                       r"right_arm tom\): l_hand and r_hand would meet"):  # fmt: skip
        drum_once(random_score(0), 5.0, vision=False)


@pytest.fixture(scope="module")
def random_score_2() -> dict:
    from icub_cpg.behaviors.score import random_score
    from icub_cpg.runs.drum import drum_once

    return drum_once(random_score(2), 10.0, vision=False).result


def test_a_random_score_that_passes_the_check_is_heard_in_full(random_score_2) -> None:
    # random score 2 (tempo 1.0): the left stick moves between the tom and the crash, 15 cm
    # higher, the right one between the snare, the tom and the ride
    res = random_score_2
    assert res["self_contact_peak_n"] <= 5.0
    assert res["hit_rate"] >= 0.98 and res["extra"] <= 0.02 * res["scheduled"]
    assert len(res["rim_hits"]) <= 0.02 * res["scheduled"]


@pytest.mark.xfail(
    strict=True,
    reason="issue 18: random score 2 in its first 10 s is heard with a timing error of median "
    "31 ms and p95 94 ms (targets 20 and 50 ms): the lags of its many kinds of stroke are "
    "still being learned",
)
def test_a_random_score_that_passes_the_check_is_played_on_time(random_score_2) -> None:
    timing = random_score_2["timing_error_ms"]
    assert timing["median"] <= 20.0 and timing["p95"] <= 50.0
