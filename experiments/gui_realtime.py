"""Does the GUI's session keep real time with pages open?  Starts a drumming session with
vision on and its page, opens it in two Chromium tabs, and prints simulated seconds per wall
second over 20 s (1.0: real time; the session never runs ahead of the wall clock).

    MUJOCO_GL=egl .venv/bin/python experiments/gui_realtime.py [SECONDS]
"""

from __future__ import annotations

import sys
import time

from icub_cpg.gui.browser import BROWSER, BROWSER_ARGS, VIEW_SHOWN
from icub_cpg.gui.page import DrumPage
from icub_cpg.runs.live import LiveDrums


def main(seconds: float = 20.0) -> None:
    from playwright.sync_api import sync_playwright

    live = LiveDrums(vision=True)
    page = DrumPage(live, port=0)
    live.start()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=BROWSER, args=list(BROWSER_ARGS))
            for _ in range(2):
                tab = browser.new_page(viewport={"width": 1280, "height": 800})
                tab.goto(f"http://127.0.0.1:{page.port}")
                tab.wait_for_function(VIEW_SHOWN, timeout=20_000)
            s0, w0 = live.state().time_s, time.perf_counter()
            time.sleep(seconds)
            s1, w1 = live.state().time_s, time.perf_counter()
            browser.close()
    finally:
        page.close()
        live.stop()
    print(f"simulated s per wall s, two tabs open, vision on, {seconds:g} s: "
          f"{(s1 - s0) / (w1 - w0):.3f}")  # fmt: skip


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 20.0)
