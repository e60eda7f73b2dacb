"""Strict JSON of results: NaN and infinities become null with a warning naming the key."""

from __future__ import annotations

import json
import math

import numpy as np

from icub_cpg.analysis.records import plain, strict_json


def _refuse(name: str) -> None:
    raise AssertionError(f"not strict JSON: {name}")


def test_non_finite_values_become_null_and_are_named() -> None:
    result = {
        "speed_mps": math.nan,
        "phase": {"left_arm": np.float64(0.25), "right_arm": math.inf},
        "q": np.array([1.0, np.nan]),
        "fell": np.bool_(False),
        "warnings": ["short run"],
    }
    out = json.loads(strict_json(result), parse_constant=_refuse)
    assert out["speed_mps"] is None and out["phase"] == {"left_arm": 0.25, "right_arm": None}
    assert out["q"] == [1.0, None] and out["fell"] is False
    assert out["warnings"] == [
        "short run",
        "speed_mps: not measured (nan)",
        "phase.right_arm: not measured (inf)",
        "q[1]: not measured (nan)",
    ]


def test_nothing_to_warn_about_leaves_no_warnings_key() -> None:
    assert json.loads(strict_json({"a": 1, "b": [0.5, "x", None]})) == {
        "a": 1,
        "b": [0.5, "x", None],
    }
    assert plain((1, 2.0)) == [1, 2.0]
