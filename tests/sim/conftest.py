"""Model-building tests use a fresh cache folder per module, so cold builds are exercised."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def fresh_cache(tmp_path_factory):
    """Point ``ICUB_CPG_CACHE`` at an empty folder for the module."""
    mp = pytest.MonkeyPatch()
    mp.setenv("ICUB_CPG_CACHE", str(tmp_path_factory.mktemp("icub_cache")))
    yield
    mp.undo()
