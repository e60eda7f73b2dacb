"""Debian's Chromium, driven by Playwright: what takes the GUI's screenshot and runs its tests
(nothing is downloaded: the browser is the system's)."""

from __future__ import annotations

import time

BROWSER = "/usr/bin/chromium"
"""The browser ``--screenshot`` drives (Debian's Chromium; nothing is downloaded)."""
VIEW_SHOWN = "() => [...document.querySelectorAll('canvas')].some(c => c.width > 0 && c.height > 0)"
"""JavaScript: true once the page shows its 3D view (a canvas with a size: the page also
holds an empty one)."""
BROWSER_ARGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run")  # fmt: skip
"""Its flags: headless, and no connection to anything but the page."""


def screenshot(url: str, path: str, wait_s: float) -> None:
    """Open ``url`` in :data:`BROWSER`, wait for the 3D view and ``wait_s`` s, save a PNG."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=BROWSER, args=list(BROWSER_ARGS))
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            page.goto(url)
            page.wait_for_function(VIEW_SHOWN, timeout=20_000)
            time.sleep(wait_s)
            page.screenshot(path=path)
        finally:
            browser.close()
