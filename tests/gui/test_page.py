"""The browser GUI in a real browser: Debian's Chromium driven by Playwright, on loopback.

The page must show the 3D view and the controls; the tempo and a score cell changed in the
page change what the simulated robot plays (measured from its hits); a bad value is refused
on the page and the robot goes on; two pages at once both see the session.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest

from icub_cpg.gui.browser import BROWSER, BROWSER_ARGS, VIEW_SHOWN

if not Path(BROWSER).exists():
    if os.environ.get("ICUB_CPG_REQUIRE_BROWSER"):
        raise RuntimeError(f"{BROWSER} is missing (.ci/run installs Debian's chromium)")
    pytest.skip(f"{BROWSER} is not installed (apt-get install -y chromium)",
                allow_module_level=True)  # fmt: skip

from icub_cpg.gui.page import TEMPO_LABEL, DrumPage
from icub_cpg.runs.live import LiveDrums


@pytest.fixture(scope="module")
def session():
    from playwright.sync_api import sync_playwright

    live = LiveDrums(vision=False)
    page = DrumPage(live, port=0)
    live.start()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=BROWSER, args=list(BROWSER_ARGS))
        try:
            yield live, page, browser
        finally:
            browser.close()
            page.close()
            live.stop()


def _open(session, wait_s: float = 10.0):
    _, page, browser = session
    tab = browser.new_page(viewport={"width": 1280, "height": 800})
    tab.goto(f"http://127.0.0.1:{page.port}")
    tab.wait_for_function(VIEW_SHOWN, timeout=wait_s * 1000)
    return tab


def _enter(box, text: str) -> None:
    """Type ``text`` into a number box and leave it (Enter, then away)."""
    box.fill(text)
    box.press("Enter")
    box.blur()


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
    tab.get_by_text("refused", exact=False).wait_for(timeout=10_000)
    assert "tempo" in tab.get_by_text("refused", exact=False).inner_text()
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
    cell.click()
    tab.get_by_role("option", name="tom", exact=True).click()
    t0 = time.time()
    while live.state().score["right_arm"][1] != "tom":
        assert time.time() - t0 < 5.0, "the cell never reached the session"
        time.sleep(0.05)
    asked = live.state().time_s
    _wait_sim(live, asked + 2 * 4 / live.state().tempo + 0.5)
    toms = [h for h in live.state().hits if h.drum == "tom" and h.part == "right_arm"]
    assert toms and toms[-1].time > asked
    tab.close()


def test_two_pages_at_once_both_see_the_session(session) -> None:
    a, b = _open(session), _open(session)
    texts = []
    for tab in (a, b):
        first = tab.get_by_text("hits:", exact=False).inner_text()
        time.sleep(1.0)
        texts.append((first, tab.get_by_text("hits:", exact=False).inner_text()))
    assert all(x != y for x, y in texts)  # the hit count and time move on in both
    a.close()
    b.close()
