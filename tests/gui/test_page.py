"""The browser GUI in a real browser: Debian's Chromium driven by Playwright, on loopback.

The page must show the 3D view and the controls; the tempo and a score cell changed in the
page change what the simulated robot plays (measured from its hits); a bad value is refused
on the page and the robot goes on; two pages at once both see the session; a phase, a
DoF's rhythm and a score file set in the page are played; save downloads the score.  The
session is paced at 3x real time to keep the tests short (every time measured is the
simulation's): the GUI itself runs in real time.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from gui_helpers import click, open_tab, wait_for
from gui_helpers import enter as _enter

from icub_cpg.behaviors.score import parse_score
from icub_cpg.gui.page import BAR_LABEL, DOF_LABEL, DOF_RHYTHM_LABEL, TEMPO_LABEL, DrumPage
from icub_cpg.runs.live import LiveDrums


@pytest.fixture(scope="module")
def session(browser):
    live = LiveDrums(vision=False, speed=3.0)  # 3x real time: the GUI runs at 1x
    page = DrumPage(live, port=0)
    live.start()
    try:
        yield live, page, browser
    finally:
        page.close()
        live.stop()


def _open(session, wait_s: float = 30.0):
    return open_tab(session[2], session[1].port, wait_s)


def _wait_sim(live: LiveDrums, until: float, timeout: float = 30.0) -> None:
    t0 = time.time()
    while live.state().time_s < until:
        assert time.time() - t0 < timeout, "the session stopped advancing"
        time.sleep(0.05)


def _gaps(live: LiveDrums, drum: str, after: float) -> np.ndarray:
    times = [h.time for h in live.state().hits if h.drum == drum and h.time > after]
    return np.diff(times)


def test_the_page_shows_the_view_and_the_controls_within_10_s(session) -> None:
    t0 = time.time()
    tab = _open(session, wait_s=10.0)
    for label in (TEMPO_LABEL, "right_arm 2"):
        left = max(0.0, 10.0 - (time.time() - t0))
        tab.get_by_label(label).wait_for(state="visible", timeout=left * 1000)
    assert time.time() - t0 < 10.0
    tab.close()


def test_a_bad_tempo_is_refused_on_the_page_and_the_robot_plays_on(session) -> None:
    live = session[0]
    tab = _open(session)
    before = live.state()
    box = tab.get_by_label(TEMPO_LABEL)
    _enter(box, "9")
    t0 = time.time()
    while live.state().error is None:
        assert time.time() - t0 < 10.0, "the bad tempo never reached the session"
        time.sleep(0.05)
    tab.get_by_text("refused: the page: tempo: must be in", exact=False).wait_for(timeout=30_000)
    wait_for(lambda: box.input_value() == "1.5", 30.0, "the box never showed the tempo played")
    _wait_sim(live, before.time_s + 3.0)
    after = live.state()
    assert after.tempo == before.tempo
    assert len(after.hits) > len(before.hits) + 3  # still playing
    tab.close()


def test_the_tempo_set_in_the_page_is_played_within_a_bar(session) -> None:
    live = session[0]
    tab = _open(session)
    old = live.state().tempo
    assert old == pytest.approx(1.5)
    box = tab.get_by_label(TEMPO_LABEL)
    _enter(box, "2")
    t0 = time.time()
    while live.state().tempo != 2.0:
        assert time.time() - t0 < 5.0, "the tempo never reached the session"
        time.sleep(0.05)
    asked = live.state().time_s
    bar_old = 4 / old  # the score's bar: 4 beats
    _wait_sim(live, asked + bar_old + 3 * 2 / 2.0 + 0.5)
    # the bass plays beats 1 and 3: 2 beats apart, 1.33 s at 1.5 beats/s, 1.0 s at 2
    gaps = _gaps(live, "bass", asked + bar_old + 0.2)
    assert len(gaps) >= 2 and np.all(np.abs(gaps - 1.0) < 0.06), gaps
    _enter(box, "1.5")
    tab.close()


def test_a_score_cell_set_in_the_page_changes_the_drum_hit(session) -> None:
    live = session[0]
    tab = _open(session)
    cell = tab.get_by_label("right_arm 2")  # a rest in the first score
    click(cell)
    click(tab.get_by_role("option", name="tom", exact=True))
    t0 = time.time()
    while live.state().score["right_arm"][1] != "tom":
        assert time.time() - t0 < 5.0, "the cell never reached the session"
        time.sleep(0.05)
    asked = live.state().time_s
    _wait_sim(live, asked + 2 * 4 / live.state().tempo + 0.5)
    toms = [h for h in live.state().hits if h.drum == "tom" and h.part == "right_arm"]
    assert toms and toms[-1].time > asked
    tab.close()


def test_two_pages_at_once_both_see_the_session_and_one_may_close(session) -> None:
    a, b = _open(session), _open(session)
    texts = []
    for tab in (a, b):
        first = tab.get_by_text("hits:", exact=False).inner_text()
        time.sleep(1.0)
        texts.append((first, tab.get_by_text("hits:", exact=False).inner_text()))
    assert all(x != y for x, y in texts)  # the hit count and time move on in both
    a.close()  # closing a page leaves the server and the other page going
    first = b.get_by_text("hits:", exact=False).inner_text()
    time.sleep(1.0)
    assert b.get_by_text("hits:", exact=False).inner_text() != first
    b.close()


def _offsets(live: LiveDrums, drum: str, part: str, after: float) -> np.ndarray:
    """Time (s) from each bass hit to the next ``drum`` hit by ``part``, after ``after``."""
    hits = [h for h in live.state().hits if h.time > after]
    bass = [h.time for h in hits if h.drum == "bass"]
    other = [h.time for h in hits if h.drum == drum and h.part == part]
    out = [min((t - b for t in other if t > b), default=np.nan) for b in bass]
    return np.array([x for x in out if np.isfinite(x)])


def test_a_phase_set_in_the_page_shifts_that_limbs_hits(session) -> None:
    live = session[0]
    tab = _open(session)
    tempo = live.state().tempo
    t0 = live.state().time_s
    _wait_sim(live, t0 + 3 * 4 / tempo)
    before = np.median(_offsets(live, "tom", "left_arm", t0))
    _enter(tab.get_by_label("phase left_arm"), "0.25")  # was 0.5 (basic.yaml)
    _wait_for_score(live, lambda s: s.get("phase", {}).get("left_arm") == 0.25)
    asked = live.state().time_s
    _wait_sim(live, asked + 4 * 4 / tempo)
    after = np.median(_offsets(live, "tom", "left_arm", asked + 4 / tempo + 0.3))
    assert after - before == pytest.approx(-0.25 / tempo, abs=0.05), (before, after)
    _enter(tab.get_by_label("phase left_arm"), "0.5")
    _wait_for_score(live, lambda s: s.get("phase", {}).get("left_arm") == 0.5)
    tab.close()


def _wait_for_score(live: LiveDrums, ok, timeout: float = 5.0) -> None:
    t0 = time.time()
    while not ok(live.state().score):
        assert time.time() - t0 < timeout, "the change never reached the session"
        time.sleep(0.05)


def test_a_score_file_loaded_in_the_page_is_played_and_a_bad_one_refused(session, tmp_path) -> None:
    live = session[0]
    tab = _open(session)
    bad = tmp_path / "bad.yaml"
    bad.write_text("tempo: 1.2\nright_arm: [snare, gong]\n")
    tab.locator("input[type=file]").set_input_files(str(bad))
    tab.get_by_text("refused: bad.yaml", exact=False).wait_for(timeout=30_000)
    assert live.state().tempo == pytest.approx(1.5)
    good = tmp_path / "good.yaml"
    good.write_text("tempo: 1.0\nright_leg: [bass, rest, rest, rest]\n"
                    "right_arm: [snare, snare, snare, snare]\n")  # fmt: skip
    tab.locator("input[type=file]").set_input_files(str(good))
    _wait_for_score(live, lambda s: s["tempo"] == 1.0)
    assert live.state().score["right_arm"] == ["snare"] * 4
    asked = live.state().time_s
    _wait_sim(live, asked + 4 / 1.5 + 4.5)
    snares = [h.time for h in live.state().hits if h.drum == "snare" and h.time > asked + 3.0]
    gaps = np.diff(snares)
    assert len(gaps) >= 2 and np.all(np.abs(gaps - 1.0) < 0.08), gaps  # one a beat at 1/s
    assert tab.get_by_label(TEMPO_LABEL).input_value() == "1"  # the page shows the file's
    basic = Path(__file__).parents[2] / "examples" / "scores" / "basic.yaml"
    tab.locator("input[type=file]").set_input_files(str(basic))
    _wait_for_score(live, lambda s: s["tempo"] == 1.5)
    tab.close()


def test_save_in_the_page_downloads_the_score_playing(session) -> None:
    live = session[0]
    tab = _open(session)
    with tab.expect_download(timeout=30_000) as got:
        click(tab.get_by_role("button", name="save score", exact=True))
    text = Path(got.value.path()).read_text()
    assert parse_score(text, "download").as_dict() == live.state().score
    tab.close()


def test_a_dofs_rhythm_switched_off_in_the_page_stops_its_oscillation(session) -> None:
    live = session[0]
    tab = _open(session)
    assert live.watch("r_elbow") is None
    tempo = live.state().tempo
    _wait_sim(live, live.state().time_s + 4 / tempo + 0.2)
    tr = live.trace()
    before = np.median(np.abs(tr["target"] - tr["goal"])[-round(100 * 4 / tempo) :])
    click(tab.get_by_label(DOF_LABEL))
    click(tab.get_by_role("option", name="r_elbow", exact=True))
    tab.get_by_label(DOF_RHYTHM_LABEL).uncheck(no_wait_after=True)
    t0 = time.time()
    while live.dof("r_elbow")[1]:
        assert time.time() - t0 < 5.0, "the change never reached the session"
        time.sleep(0.05)
    asked = live.state().time_s
    _wait_sim(live, asked + 2 * 4 / tempo + 0.2)  # the next bar, then a whole bar of it
    tr = live.trace()
    after = np.median(np.abs(tr["target"] - tr["goal"])[-round(100 * 4 / tempo) :])
    assert before > 0.03 and after < 0.005, (before, after)
    tab.get_by_label(DOF_RHYTHM_LABEL).check(no_wait_after=True)
    t0 = time.time()
    while not live.dof("r_elbow")[1]:
        assert time.time() - t0 < 5.0, "the change never reached the session"
        time.sleep(0.05)
    tab.close()


def test_a_longer_bar_set_in_the_page_is_played(session) -> None:
    live = session[0]
    tab = _open(session)
    tempo = live.state().tempo
    _enter(tab.get_by_label(BAR_LABEL), "6")
    tab.get_by_label("right_arm 6").wait_for(timeout=30_000)  # the grid has grown
    _wait_for_score(live, lambda s: len(s["right_leg"]) == 6)
    asked = live.state().time_s
    _wait_sim(live, asked + 4 / tempo + 2 * 6 / tempo + 0.3)
    # bass on beats 1 and 3 of 6: 2 then 4 beats apart
    gaps = _gaps(live, "bass", asked + 4 / tempo + 0.2)
    assert np.any(np.abs(gaps - 4 / tempo) < 0.06) and np.any(np.abs(gaps - 2 / tempo) < 0.06)
    assert np.all((np.abs(gaps - 4 / tempo) < 0.06) | (np.abs(gaps - 2 / tempo) < 0.06)), gaps
    _enter(tab.get_by_label(BAR_LABEL), "4")
    _wait_for_score(live, lambda s: len(s["right_leg"]) == 4)
    tab.close()
