"""Tests for icub_cpg.sim.util (number checks, rotations, setting joint angles)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

mujoco = pytest.importorskip("mujoco")

from icub_cpg.sim.util import finite, mat2quat, quat2mat  # noqa: E402


@given(st.floats(-10.0, 10.0))
def test_finite_passes_values_in_range(value: float) -> None:
    assert finite("x", value, -10.0, 10.0) == value


@given(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.text(), st.none()))
def test_finite_refuses_the_rest_naming_the_field(value: object) -> None:
    try:
        ok = -1.0 <= float(value) <= 1.0  # type: ignore[arg-type]
    except (TypeError, ValueError):
        ok = False
    if ok:
        assert finite("speed", value, -1.0, 1.0) == float(value)  # type: ignore[arg-type]
    else:
        with pytest.raises(ValueError, match=r"^speed must be"):
            finite("speed", value, -1.0, 1.0)


@settings(max_examples=50)
@given(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4))
def test_quaternion_and_matrix_round_trip(q: list[float]) -> None:
    q = np.asarray(q)
    if np.linalg.norm(q) < 1e-3:
        return
    q = q / np.linalg.norm(q)
    mat = quat2mat(q)
    np.testing.assert_allclose(mat @ mat.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(mat) == pytest.approx(1.0)
    back = mat2quat(mat)
    assert min(np.linalg.norm(back - q), np.linalg.norm(back + q)) < 1e-9  # q and -q alike


def test_quarter_turn_about_z() -> None:
    q = (math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4))
    np.testing.assert_allclose(quat2mat(q) @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-12)
