"""What the browser tests share: Debian's Chromium driven by Playwright (skipped without it,
unless ``ICUB_CPG_REQUIRE_BROWSER`` is set, as in CI) and opening a page."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from icub_cpg.gui.browser import BROWSER, BROWSER_ARGS


@pytest.fixture(scope="module")
def browser():
    """Chromium, headless; the tests that need it skip where it is missing (fail in CI)."""
    if not Path(BROWSER).exists():
        if os.environ.get("ICUB_CPG_REQUIRE_BROWSER"):
            raise RuntimeError(f"{BROWSER} is missing (.ci/run installs Debian's chromium)")
        pytest.skip(f"{BROWSER} is not installed (apt-get install -y chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=BROWSER, args=list(BROWSER_ARGS))
        try:
            yield b
        finally:
            b.close()


@pytest.fixture(autouse=True)
def _close_tabs():
    """Close the tabs a test opened, whatever its outcome."""
    from gui_helpers import OPENED

    yield
    while OPENED:
        tab = OPENED.pop()
        if not tab.is_closed():
            tab.close()
