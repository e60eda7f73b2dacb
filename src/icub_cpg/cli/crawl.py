"""``icub-cpg crawl``: not written yet (this module registers nothing until it is)."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``crawl`` command (nothing yet)."""
