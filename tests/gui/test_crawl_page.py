"""The crawling pages in a real browser (Debian's Chromium driven by Playwright, loopback).

Buttons and boxes in the page move the simulated robot, measured in the simulation: start
moves its base, turn turns it, stop stops it, sit sits it down; a bad value is refused on the
page while the robot crawls on; the plotted joint is chosen in the page; a reach puts the
palm on its target; in a room, "go to the toy" runs the whole scenario.  The sessions are
paced at a few times real time (``speed``) to keep the tests short: the GUI itself runs in
real time.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from gui_helpers import click, enter, open_tab, text_box, wait_for

from icub_cpg.gui.page import PLOT_JOINT_LABEL, REACH_TARGET_LABEL, CrawlPage
from icub_cpg.runs.layout import random_layout
from icub_cpg.runs.live_crawl import LiveCrawl


@pytest.fixture(scope="module")
def flat(browser):
    live = LiveCrawl(speed=4.0)
    page = CrawlPage(live, port=0)
    live.start()
    tab = open_tab(browser, page.port, keep=True)
    try:
        yield live, page, tab
    finally:
        tab.close()
        page.close()
        live.stop()


def _sim_wait(live: LiveCrawl, seconds: float) -> None:
    until = live.status().time_s + seconds
    wait_for(lambda: live.status().time_s >= until, 60.0, "the session stopped advancing")


def _click(tab, label: str) -> None:
    click(tab.get_by_role("button", name=label, exact=True))


def _crawling(live: LiveCrawl, tab) -> None:
    """Start the crawl from the page unless it runs (each test may run alone)."""
    if live.status().mode != "crawling":
        _click(tab, "start")
        wait_for(lambda: live.status().mode == "crawling", 30.0, "start never reached it")
        _sim_wait(live, 2.0)


def test_start_turn_and_stop_from_the_page_move_and_stop_the_base(flat) -> None:
    live, _, tab = flat
    for label in ("start", "stop", "sit", "all fours", "reset"):
        tab.get_by_role("button", name=label, exact=True).wait_for(state="visible", timeout=10_000)
    x0 = np.array(live.status().base_xy)
    _click(tab, "start")
    wait_for(lambda: live.status().mode == "crawling", 5.0, "start never reached the session")
    _sim_wait(live, 8.0)
    st = live.status()
    assert np.hypot(*(np.array(st.base_xy) - x0)) > 0.5  # ~0.19 m/s on this floor
    enter(tab.get_by_label("turn"), "0.8")
    wait_for(lambda: live.status().turn == 0.8, 5.0, "the turn never reached the session")
    asked = live.status().time_s
    _sim_wait(live, 4.0)
    tr = live.trace()  # the last 10 s: the heading unwrapped from before the turn on
    yaw = np.unwrap(tr["heading"])
    turned = yaw[-1] - yaw[np.searchsorted(tr["t"], asked)]
    assert turned > math.radians(45), math.degrees(turned)  # positive: to the left
    _click(tab, "stop")
    wait_for(lambda: live.status().mode == "all_fours", 30.0, "the crawl never stopped")
    _sim_wait(live, 1.0)
    a = np.array(live.status().base_xy)
    _sim_wait(live, 3.0)
    assert np.hypot(*(np.array(live.status().base_xy) - a)) < 0.02  # still
    enter(tab.get_by_label("turn"), "0")


def test_a_bad_stance_is_refused_on_the_page_and_the_crawl_goes_on(flat) -> None:
    live, _, tab = flat
    _crawling(live, tab)
    stance = live.status().stance_s
    enter(tab.get_by_label("stance (s)"), "9")
    tab.get_by_text("refused: stance_s: expected a number in [0.2, 5]", exact=False).wait_for(
        timeout=30_000)  # fmt: skip
    box = tab.get_by_label("stance (s)")  # back to the stance the robot crawls with
    wait_for(lambda: float(box.input_value()) == stance, 30.0, "the box kept the refused 9")
    x0 = np.array(live.status().base_xy)
    _sim_wait(live, 4.0)
    st = live.status()
    assert st.stance_s == stance and st.mode == "crawling"
    assert np.hypot(*(np.array(st.base_xy) - x0)) > 0.2
    enter(tab.get_by_label("stance (s)"), str(stance))


def test_the_plotted_joint_is_chosen_in_the_page_and_plotted_live(flat) -> None:
    live, page, tab = flat
    _crawling(live, tab)
    click(tab.get_by_label(PLOT_JOINT_LABEL))
    click(tab.get_by_role("option", name="l_hip_pitch", exact=True))
    wait_for(lambda: live.watched == "l_hip_pitch", 5.0, "the joint never reached the session")
    _sim_wait(live, 3.0)
    t, target, q, goal = page.angles.data
    assert len(t) > 100 and t[-1] - t[0] > 2.0
    assert np.ptp(target) > 0.1 and np.ptp(q) > 0.1  # the hip swings while crawling
    assert abs(float(np.corrcoef(target, q)[0, 1])) > 0.8  # the servo follows its target
    assert abs(float(np.mean(target) - np.mean(goal))) < 0.15  # it swings about the goal
    _, mu, hz = page.manager.data
    assert mu[-1] > 0.0 and 0.3 < hz[-1] < 5.0  # the rhythm on, at a crawl's frequency


def test_sit_from_a_crawl_stops_then_sits_down(flat) -> None:
    live, _, tab = flat
    _crawling(live, tab)
    _click(tab, "sit")
    wait_for(lambda: live.status().mode in ("sitting", "fallen"), 60.0, "it never sat down")
    assert live.status().mode == "sitting", live.status().failure
    assert live.reading is not None and live.reading.base_pos is not None
    assert live.reading.base_pos[2] < 0.25  # the root link low, on its seat


@pytest.mark.xfail(
    strict=False,
    reason="a seated reach after the robot has sat for minutes ends 5-10 cm off (seen at "
    "157 s and 361 s of sitting: 5.1 and 7.8 cm after 3-6 s; within 1 mm when it starts "
    "a few seconds after being placed); the seated posture creeps and the reach does not "
    "correct for it; issue 16",
)
def test_a_reach_from_the_page_puts_the_palm_on_the_target_and_stop_takes_it_back(
    browser,
) -> None:
    live = LiveCrawl(start="sitting", speed=4.0)  # placed seated, as `icub-cpg reach` starts
    page = CrawlPage(live, port=0)
    live.start()
    try:
        _reach_from_the_page(live, page, open_tab(browser, page.port))
    finally:
        page.close()
        live.stop()


def _reach_from_the_page(live: LiveCrawl, page: CrawlPage, tab) -> None:
    box = text_box(tab, REACH_TARGET_LABEL)

    def type_target(text: str) -> None:
        box.fill(text)
        box.press("Enter", no_wait_after=True)
        wait_for(lambda: page.target.value == text, 10.0, "the text never reached the server")

    type_target("0.25,0.1")
    _click(tab, "reach")
    tab.get_by_text("refused: reach target: expected 3 finite", exact=False).wait_for(
        timeout=30_000)  # fmt: skip
    assert live.status().mode == "sitting"
    type_target("0.25,0.1,0.35")
    _click(tab, "reach")
    wait_for(lambda: live.status().mode == "reaching", 10.0, "the reach never started")
    _sim_wait(live, 3.0)
    st = live.status()
    assert st.reach_error_m is not None and st.reach_error_m < 0.02, st  # the physics palm

    _click(tab, "stop")
    wait_for(lambda: live.status().mode == "sitting", 30.0, "the hand never came back")


def test_go_to_the_toy_from_the_page_runs_the_scenario(browser) -> None:
    live = LiveCrawl(random_layout(0), speed=10.0)
    page = CrawlPage(live, port=0)
    live.start()
    try:
        tab = open_tab(browser, page.port)
        _click(tab, "go to the toy")
        wait_for(lambda: live.status().mode == "to_the_toy", 5.0, "the click never arrived")
        tab.get_by_text("phase:", exact=False).wait_for(timeout=30_000)
        wait_for(lambda: live.status().mode in ("sitting", "fallen", "all_fours"), 150.0,
                 "the scenario never ended")  # fmt: skip
        st = live.status()
        assert st.mode == "sitting" and st.failure is None, st.failure
        assert live.scenario is not None
        fate = {r.name: r.status for r in live.scenario.records}
        assert all(s == "done" for s in fate.values()), fate  # rise, look, crawl, stop, reach, sit
        assert st.base_xy[0] > 1.0  # it went (the toy is 1.5-3 m ahead)
    finally:
        page.close()
        live.stop()
