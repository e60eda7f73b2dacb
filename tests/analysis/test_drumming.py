"""Drumming metrics: heard hits matched to scheduled beats, edges of the run."""

from __future__ import annotations

import pytest

from icub_cpg.analysis.drumming import evaluate
from icub_cpg.behaviors.drum_schedule import Scheduled


def test_evaluation_counts_hits_and_edges_consistently() -> None:
    beats = [
        Scheduled("right_arm", "snare", c, 1.5, time=t) for c, t in ((0, 1.0), (1, 2.0), (2, 3.0))
    ]
    heard = [("snare", 1.004), ("snare", 2.03), ("tom", 2.5), ("snare", 2.995)]
    res = evaluate(beats, heard, end=3.0)
    assert res["scheduled"] == 2  # the beat at the very end is not owed
    assert res["missed"] == 0
    assert res["extra"] == 1  # the tom; the hit for the end beat is not extra
    assert res["timing_error_ms"]["max"] == pytest.approx(30.0)
    res = evaluate(beats, [("snare", 1.004)], end=3.0)
    assert res["missed"] == 1 and res["hit_rate"] == pytest.approx(0.5)
