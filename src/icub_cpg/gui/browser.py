"""Debian's Chromium, driven by Playwright: what takes the GUI's screenshot and runs its tests
(nothing is downloaded: the browser is the system's)."""

from __future__ import annotations

import time
from collections.abc import Sequence

BROWSER = "/usr/bin/chromium"
"""The browser ``--screenshot`` drives (Debian's Chromium; nothing is downloaded)."""
VIEW_SHOWN = (
    "() => [...document.querySelectorAll('canvas')].some(c => c.width > 0 && "
    "c.height > 0 && (c.getAttribute('data-engine') || '').startsWith('three.js'))"
)
"""JavaScript: true once the page shows its 3D view: three.js's canvas (marked
``data-engine``), with a size (the page's plots are canvases too)."""
NOTICE_CLOSE = ".mantine-Notification-closeButton"
"""The close buttons of the page's notices, closed before a screenshot."""
BROWSER_ARGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run",
                "--disable-domain-blocking-for-3d-apis")  # fmt: skip
"""Its flags: headless, and no connection to anything but the page; WebGL stays allowed on
127.0.0.1 after a page's graphics process restarted (Chromium otherwise blocks it for the
whole host, every port)."""


def screenshot(url: str, path: str, wait_s: float, clicks: Sequence[str] = ()) -> None:
    """Open ``url`` in :data:`BROWSER`, wait for the 3D view, click the buttons labelled
    ``clicks`` in turn, wait ``wait_s`` s and save a PNG."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=BROWSER, args=list(BROWSER_ARGS))
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            page.goto(url)
            page.wait_for_function(VIEW_SHOWN, timeout=20_000)
            for label in clicks:
                page.get_by_role("button", name=label, exact=True).click(timeout=20_000)
            time.sleep(wait_s)
            for close in page.locator(NOTICE_CLOSE).all():  # e.g. "software WebGL" notices
                close.click()
            page.screenshot(path=path)
        finally:
            browser.close()
