"""Which seeds tuned the controller and which are held out, declared once.

A seed sets the simulated start (the joint noise of the start posture,
``SimRobot(seed=...)``).  Every default of the crawl and every posture was chosen by looking at
runs on :data:`TUNING_SEEDS`; results are reported, and behaviour is tested, on
:data:`HOLDOUT_SEEDS`, which no choice looked at.  Draws of randomized physics are split the
same way: :data:`TUNING_PHYSICS_SEEDS` for searches, :data:`PHYSICS_SEEDS` for reports.
"""

from __future__ import annotations

TUNING_SEEDS: tuple[int, ...] = tuple(range(20))
"""Seeds 0-19: used while choosing gains, postures and rules (searches, scans, comparisons)."""

HOLDOUT_SEEDS: tuple[int, ...] = tuple(range(20, 100))
"""Seeds 20-99: never used to choose anything; reports and tests use these."""


def holdout(n: int, first: int = 0) -> tuple[int, ...]:
    """``n`` held-out seeds, starting at the ``first``-th one (ValueError past the list)."""
    if n < 0 or first < 0 or first + n > len(HOLDOUT_SEEDS):
        raise ValueError(
            f"n: expected first + n <= {len(HOLDOUT_SEEDS)} held-out seeds, got {first} + {n}"
        )
    return HOLDOUT_SEEDS[first : first + n]


PHYSICS_SEEDS: tuple[int, ...] = tuple(range(1000, 1050))
"""Seeds of randomized physics (``SimRobot(randomize=...)``) that reports use; no choice of a
gain or posture has looked at them."""

TUNING_PHYSICS_SEEDS: tuple[int, ...] = tuple(range(1000))
"""Seeds 0-999 of randomized physics: the draws searches and scans may tune on (``icub-cpg
search``); disjoint from :data:`PHYSICS_SEEDS`."""
