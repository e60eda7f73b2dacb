"""Helpers of the browser tests (opening a page, typing into it, waiting)."""

from __future__ import annotations

import time
from collections.abc import Callable

from icub_cpg.gui.browser import VIEW_SHOWN

VIEWPORT = {"width": 960, "height": 720}
"""The tabs' size (smaller than a screen: Chromium renders the 3D view in software here)."""


OPENED: list = []
"""Tabs opened by the test running now: conftest closes them when it ends, passed or not (a
tab left open keeps rendering, in software, and slows every later test)."""


def open_tab(browser, port: int, wait_s: float = 30.0, keep: bool = False):
    """A new tab on the page at ``port``, once its 3D view shows (within ``wait_s``);
    ``keep``: the caller closes it (a fixture's tab shared by several tests)."""
    tab = browser.new_page(viewport=VIEWPORT, accept_downloads=True)
    if not keep:
        OPENED.append(tab)
    tab.goto(f"http://127.0.0.1:{port}")
    tab.wait_for_function(VIEW_SHOWN, timeout=wait_s * 1000)
    return tab


def click(locator) -> None:
    """Click, without waiting for a navigation (the pages never navigate: with the 3D view
    rendered in software, Playwright's wait for one can outlast its timeout)."""
    locator.click(no_wait_after=True)


def enter(box, text: str) -> None:
    """Type ``text`` into a number box and leave it (Enter, then away)."""
    box.fill(text)
    box.press("Enter", no_wait_after=True)
    box.blur()


def wait_for(what: Callable[[], bool], timeout: float, why: str) -> None:
    """Wait (wall s) until ``what()`` holds; fail with ``why`` after ``timeout``."""
    t0 = time.time()
    while not what():
        assert time.time() - t0 < timeout, why
        time.sleep(0.05)


def text_box(tab, label: str):
    """The text input of a viser text control labelled ``label`` (viser's label does not
    point at that input, so ``get_by_label`` cannot find it: its row's input instead)."""
    return tab.locator("label", has_text=label).locator("xpath=../../..").locator("input")
