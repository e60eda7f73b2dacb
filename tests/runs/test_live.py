"""The live sessions' changes, checked as a score file is, without a browser: what the GUI's
controls call (the pages' own tests drive them from Chromium, tests/gui)."""

from __future__ import annotations

import time

import pytest
import yaml

from icub_cpg.behaviors.score import parse_score
from icub_cpg.runs.live import DEFAULT_SCORE, LiveDrums
from icub_cpg.runs.live_crawl import LiveCrawl


@pytest.fixture(scope="module")
def drums():
    live = LiveDrums(vision=False)  # not started: changes are validated, not played
    yield live
    live.stop()


def test_the_bar_grows_with_rests_and_shrinks_by_cutting(drums: LiveDrums) -> None:
    assert drums.set_bar(6) is None
    s = drums.state().score
    assert s["right_arm"] == ["snare", "rest", "snare", "snare", "rest", "rest"]
    assert drums.set_bar(3) is None
    assert drums.state().score["right_arm"] == ["snare", "rest", "snare"]
    for bad in (0, 17, 2.5, "x", True):
        assert "beats per bar: expected 1 to 16" in drums.set_bar(bad)
    assert drums.set_bar(4) is None


def test_a_beat_of_a_short_part_is_set_in_its_bar(drums: LiveDrums) -> None:
    short = "tempo: 1.5\nright_leg: [bass]\nright_arm: [snare, rest, rest, rest]\n"
    assert drums.load(short) is None
    assert drums.set_beat("right_leg", 2, "rest") is None
    assert drums.state().score["right_leg"] == ["bass", "bass", "rest", "bass"]
    assert "beat must be 1 to 4" in drums.set_beat("right_leg", 4, "bass")
    assert "out of right_leg's reach" in drums.set_beat("right_leg", 0, "snare")


def test_phase_dof_and_file_changes_are_validated_and_saved(drums: LiveDrums) -> None:
    assert drums.load(yaml.safe_dump(DEFAULT_SCORE)) is None
    assert "phase.left_arm: expected cycles in [0, 1)" in drums.set_phase("left_arm", 1.5)
    assert "bass-drum leg is the phase reference" in drums.set_phase("right_leg", 0.25)
    assert drums.set_phase("left_arm", 0.25) is None
    assert "dofs.r_elbow.goal" in drums.set_dof("r_elbow", goal=0.9)
    assert "dofs.r_knee_x" in drums.set_dof("r_knee_x", rhythm=False)
    assert drums.set_dof("r_elbow", goal=-0.1, rhythm=False) is None
    assert drums.dof("r_elbow") == (-0.1, False)
    saved = drums.score_yaml()
    again = parse_score(saved, "saved")
    assert again.as_dict() == drums.state().score
    assert again.phase_of("left_arm") == 0.25 and not again.dof("r_elbow").rhythm
    why = drums.load("tempo: 1.5\nright_arm: [snare, gong]\n", "mine.yaml")
    assert why is not None and why.startswith("mine.yaml:2: right_arm[1]: unknown drum")
    assert drums.state().score == again.as_dict()  # the last good score stays


def test_crawl_commands_the_mode_cannot_take_are_refused_with_the_reason() -> None:
    live = LiveCrawl()  # on all fours, not started
    try:
        assert live.stop_crawl() == "stop: not crawling"
        assert live.all_fours() == "all_fours: already on all fours"
        assert "no toy on a flat floor" in live.go_to_toy()
        assert "stance_s: expected a number in [0.2, 5]" in live.set_input("stance_s", 9)
        assert "turn: expected a number in [-1, 1]" in live.set_input("turn", float("nan"))
        assert "input: expected one of stance_s, turn" in live.set_input("swing", 0.5)
        assert live.set_input("turn", 0.5) is None and live.params.turn == 0.5
        assert live.error is None
    finally:
        live.stop()


def test_a_long_crawling_session_keeps_a_bounded_log() -> None:
    from icub_cpg.runs import live_crawl

    live = LiveCrawl(speed=10.0)
    live.start()
    try:
        assert live.start_crawl() is None
        keep = round(live_crawl.LOG_KEEP_S / 0.01)
        t0 = live.status().time_s
        deadline = time.time() + 120
        while live.status().time_s < t0 + live_crawl.LOG_KEEP_S + 15 and time.time() < deadline:
            time.sleep(0.1)
        assert live.status().time_s > t0 + live_crawl.LOG_KEEP_S + 10
        assert live._crawler is not None
        n = len(live._crawler.log["t"])
        assert keep <= n <= keep + live_crawl.TRIM_EVERY  # trimmed, not growing without end
    finally:
        live.stop()
