"""Property tests of the parameter checks at the MotorPrimitives boundary."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from icub_cpg.cpg import PARAMETERS, MotorPrimitives

N = 4
MATRIX_PARAMS = ("coupling", "coupling_phase")
ARRAY_PARAMS = [p for p in PARAMETERS if p not in (*MATRIX_PARAMS, "clock_omega", "clock_a")]
POSITIVE = {"a", "b", "p", "d"}
NON_NEGATIVE = {"omega", "omega_swing", "omega_stance", "f", "F", "alpha_x", "alpha_y"}

bad_numbers = st.sampled_from([math.nan, math.inf, -math.inf])


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(ARRAY_PARAMS), bad=bad_numbers, where=st.integers(0, N - 1))
def test_non_finite_values_are_refused_by_name(name: str, bad: float, where: int) -> None:
    mp = MotorPrimitives(n=N)
    before = mp.snapshot()
    value = np.ones(N)
    value[where] = bad
    with pytest.raises(ValueError, match=rf"^{name}:"):
        mp.set(**{name: value})
    assert np.array_equal(mp.snapshot()["S"], before["S"])


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(ARRAY_PARAMS),
    shape=st.lists(st.integers(1, 6), min_size=1, max_size=3).filter(lambda s: s != [N]),
)
def test_wrong_shapes_are_refused_by_name(name: str, shape: list[int]) -> None:
    mp = MotorPrimitives(n=N)
    with pytest.raises(ValueError, match=rf"^{name}:"):
        mp.set(**{name: np.zeros(shape)})


@settings(max_examples=40, deadline=None)
@given(
    name=st.sampled_from(MATRIX_PARAMS),
    shape=st.lists(st.integers(1, 6), min_size=1, max_size=3).filter(lambda s: s != [N, N]),
)
def test_matrix_parameters_refuse_wrong_shapes(name: str, shape: list[int]) -> None:
    mp = MotorPrimitives(n=N)
    with pytest.raises(ValueError, match=rf"^{name}:"):
        mp.set(**{name: np.zeros(shape)})


@settings(max_examples=40, deadline=None)
@given(name=st.text(min_size=1, max_size=12).filter(lambda s: s not in PARAMETERS))
def test_unknown_names_are_refused(name: str) -> None:
    mp = MotorPrimitives(n=N)
    with pytest.raises(ValueError, match="unknown parameter"):
        mp.set(**{name: 1.0})


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(sorted(POSITIVE | NON_NEGATIVE)),
    value=st.floats(max_value=-1e-12, allow_nan=False, allow_infinity=False),
)
def test_out_of_range_values_are_refused(name: str, value: float) -> None:
    mp = MotorPrimitives(n=N)
    kept = mp.get(name)
    with pytest.raises(ValueError, match=rf"^{name}:"):
        mp.set(**{name: value})
    assert np.array_equal(mp.get(name), kept)


@settings(max_examples=60, deadline=None)
@given(
    mu=st.floats(-2, 2, allow_nan=False),
    goal=st.floats(-3, 3, allow_nan=False),
    omega=st.floats(0, 20, allow_nan=False),
)
def test_valid_values_are_taken(mu: float, goal: float, omega: float) -> None:
    mp = MotorPrimitives(n=N)
    mp.set(mu=mu, goal=goal, omega=omega)
    assert np.all(mp.get("mu") == mu) and np.all(mp.get("goal") == goal)
    x = mp.step()
    assert x.shape == (N,) and np.all(np.isfinite(x))


def test_one_bad_value_among_good_ones_changes_nothing() -> None:
    mp = MotorPrimitives(n=N)
    with pytest.raises(ValueError, match=r"^b:"):
        mp.set(mu=0.04, goal=0.5, b=-1.0)
    assert np.all(mp.get("mu") == -1.0) and np.all(mp.get("goal") == 0.0)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"n": 0}, "n"),
        ({"n": 2.5}, "n"),
        ({"n": 3, "dt": 0.0}, "dt"),
        ({"n": 3, "dt": math.nan}, "dt"),
        ({"n": 3, "batch": 0}, "batch"),
        ({"n": 3, "coupling": np.eye(4)}, "coupling"),
        ({"n": 3, "slave_to": [0, 1, 1]}, "slave_to"),
        ({"n": 3, "slave_to": [5, -1, -1]}, "slave_to"),
    ],
)
def test_constructor_checks(kwargs: dict, field: str) -> None:
    with pytest.raises(ValueError, match=rf"^{field}:"):
        MotorPrimitives(**kwargs)


def test_batch_accepts_per_network_arrays() -> None:
    mp = MotorPrimitives(n=N, batch=3)
    mp.set(mu=np.full((3, N), 0.04), clock_omega=[1.0, 2.0, 3.0])
    assert mp.get("clock_omega").tolist() == [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match=r"^mu:"):
        mp.set(mu=np.zeros((2, N)))
    assert mp.step().shape == (3, N)


def test_feedback_and_modes_are_checked() -> None:
    mp = MotorPrimitives(n=N)
    with pytest.raises(ValueError, match=r"^u:"):
        mp.feedback([1.0, math.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"^mode:"):
        mp.transition([0, 3, 0, 0])
    with pytest.raises(ValueError, match=r"^mask:"):
        mp.freeze([1, 0, 0, 0])
