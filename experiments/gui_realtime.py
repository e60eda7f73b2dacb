"""Does the GUI's session keep real time with pages open?  For each world, starts a session
and its page, opens it in two Chromium tabs, clicks what sets the robot going, and measures
simulated seconds per wall second over SECONDS (1.0: real time; a session never runs ahead
of the wall clock).  Writes ``docs/results/gui-realtime.md``.

    MUJOCO_GL=egl .venv/bin/python experiments/gui_realtime.py [SECONDS]

Worlds: the drummer with vision on (``basic.yaml``); the flat floor, crawling (``start``);
room 0, the scenario (``go to the toy``: sitting up, looking round with the eyes, crawling).
"""

from __future__ import annotations

import platform
import sys
import time
from pathlib import Path

from icub_cpg.gui.browser import BROWSER, BROWSER_ARGS, VIEW_SHOWN
from icub_cpg.gui.page import CrawlPage, DrumPage
from icub_cpg.runs.layout import random_layout
from icub_cpg.runs.live import LiveDrums
from icub_cpg.runs.live_crawl import LiveCrawl

OUT = Path(__file__).resolve().parents[1] / "docs" / "results" / "gui-realtime.md"


def measure(world: str, seconds: float, browser) -> tuple[float, float]:
    """Simulated s per wall s of ``world``'s session over ``seconds``, two tabs open, and
    the 3D view's updates per wall s."""
    if world == "drums":
        live, click = LiveDrums(vision=True), None
        page = DrumPage(live, port=0)
    else:
        live = LiveCrawl(random_layout(0) if world == "room" else None)
        page = CrawlPage(live, port=0)
        click = "go to the toy" if world == "room" else "start"
    live.start()
    try:
        tabs = []
        for _ in range(2):
            tab = browser.new_page(viewport={"width": 1280, "height": 800})
            tab.goto(f"http://127.0.0.1:{page.port}")
            tab.wait_for_function(VIEW_SHOWN, timeout=20_000)
            tabs.append(tab)
        if click is not None:
            tabs[0].get_by_role("button", name=click, exact=True).click()
        time.sleep(1.0)
        s0, w0, v0 = live.reading.time, time.perf_counter(), page.view_updates
        time.sleep(seconds)
        s1, w1, v1 = live.reading.time, time.perf_counter(), page.view_updates
        for tab in tabs:
            tab.close()
    finally:
        page.close()
        live.stop()
    return (s1 - s0) / (w1 - w0), (v1 - v0) / (w1 - w0)


def main(seconds: float = 20.0) -> None:
    from playwright.sync_api import sync_playwright

    rows = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=BROWSER, args=list(BROWSER_ARGS))
        try:
            for world, what in (("drums", "playing basic.yaml, vision on"),
                                ("flat", "crawling"), ("room", "the scenario")):  # fmt: skip
                r, hz = measure(world, seconds, browser)
                print(f"{world}: {r:.3f} simulated s per wall s, {hz:.1f} view updates/s",
                      file=sys.stderr)  # fmt: skip
                rows.append(f"| {world} | {what} | {r:.3f} | {hz:.1f} |")
        finally:
            browser.close()
    OUT.write_text(
        "# The GUI in real time\n\n"
        "Written by `MUJOCO_GL=egl .venv/bin/python experiments/gui_realtime.py"
        f"{'' if seconds == 20.0 else f' {seconds:g}'}`: each world's session with its page "
        f"open in two Chromium tabs, simulated seconds per wall second over {seconds:g} s "
        "(1.000: real time; a session never runs ahead of the wall clock), and the 3D view's "
        "updates sent per wall second (asked: 25). Machine: "
        f"{platform.machine()}, {_cores()} cores, headless, software WebGL.\n\n"
        "| world | doing | sim s / wall s | view updates / s |\n|---|---|---|---|\n"
        + "\n".join(rows)
        + "\n"
    )
    print(f"wrote {OUT}", file=sys.stderr)


def _cores() -> int:
    import os

    return len(os.sched_getaffinity(0))


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 20.0)
