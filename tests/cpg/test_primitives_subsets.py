"""The manager's per-tick paths of the motor primitives (``set_dofs``, ``transition_dofs``,
pickling) change the network exactly as the full-array calls do."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from icub_cpg.cpg import MotorPrimitives
from icub_cpg.cpg import kernel as K

DT = 1e-3


@pytest.mark.parametrize("restart", [True, False])
def test_set_dofs_equals_set_with_the_full_arrays(restart: bool) -> None:
    """The manager's per-tick path changes the network exactly as set() does: amplitudes
    (one rhythm switched on from rest), slave gains and a goal, with and without restart."""
    rng = np.random.default_rng(5)
    nets = []
    for _ in range(2):
        mp = MotorPrimitives(n=6, dt=0.01)
        mp.set(mu=[0.04, 0.09, -1.0, 0.01, -1.0, -1.0], goal=0.1, slave_to=[-1, -1, -1, -1, 0, 1])
        mp.run(0.37)
        nets.append(mp)
    a, b = nets
    mu = a.get("mu")
    mu[[0, 2, 3]] = rng.uniform(0.01, 0.1, 3)  # DoF 2 switches on from rest
    gain = a.get("slave_gain")
    gain[[4, 5]] = rng.uniform(-2, 2, 2)
    goal = a.get("goal")
    goal[1] += 0.05
    a.set(mu=mu, slave_gain=gain, goal=goal, restart=restart)
    b.set_dofs([0, 2, 3], mu=mu[[0, 2, 3]])
    b.set_dofs([4, 5], slave_gain=gain[[4, 5]])
    b.set_dofs([1], goal=[goal[1]], restart=restart)
    assert np.array_equal(a._P, b._P)
    assert np.array_equal(a._S, b._S)
    assert b.state["z"][2] != 0.0  # the rhythm was seeded
    assert np.array_equal(a.run(1.0), b.run(1.0))


def test_a_pickled_network_runs_and_set_dofs_changes_only_the_copy() -> None:
    a = MotorPrimitives(n=3, dt=0.01)
    a.set(mu=[0.04, 0.01, -1.0], goal=0.1)
    a.run(0.5)
    b = pickle.loads(pickle.dumps(a))
    assert np.array_equal(a.run(1.0), b.run(1.0))
    b.set_dofs([1], mu=[0.09])
    assert b.get("mu")[1] == 0.09 and a.get("mu")[1] == 0.01
    assert b._P[0, K.AMP, 1] == pytest.approx(0.3)  # the derived amplitude row


def test_set_dofs_with_a_tuple_twice_equals_a_list() -> None:
    """The second call with the same tuple of DoFs skips the index check: same effect."""
    a, b = MotorPrimitives(n=4, dt=0.01), MotorPrimitives(n=4, dt=0.01)
    for k in range(2):
        a.set_dofs([1, 3], mu=[0.04 + k, 0.09], slave_gain=[0.5, k])
        b.set_dofs((1, 3), mu=[0.04 + k, 0.09], slave_gain=[0.5, k])
        assert np.array_equal(a._P, b._P) and np.array_equal(a._S, b._S)
    with pytest.raises(ValueError, match=r"^dofs:"):
        b.set_dofs((1, 4), mu=[0.04, 0.04])
    with pytest.raises(ValueError, match=r"^dofs:"):
        b.set_dofs((1, 4), mu=[0.04, 0.04])  # a bad tuple is never remembered


def test_set_dofs_rejects_bad_input_and_changes_nothing() -> None:
    mp = MotorPrimitives(n=3)
    before = mp._P.copy()
    with pytest.raises(ValueError, match=r"^mu:"):
        mp.set_dofs([0, 1], mu=[0.04, float("nan")])
    with pytest.raises(ValueError, match=r"^goal:"):
        mp.set_dofs([0, 1], goal=[0.1])
    with pytest.raises(ValueError, match=r"^dofs:"):
        mp.set_dofs([3], mu=[0.04])
    with pytest.raises(ValueError, match=r"^dofs:"):
        mp.set_dofs([0, -1], mu=[0.04, 0.04])
    with pytest.raises(ValueError, match=r"^omega:"):
        mp.set_dofs([0], omega=[1.0])
    with pytest.raises(ValueError, match=r"^set_dofs:"):
        MotorPrimitives(n=3, batch=2).set_dofs([0], mu=[0.04])
    assert np.array_equal(mp._P, before)


def test_transition_dofs_equals_transition_with_the_full_array() -> None:
    """The manager's per-tick path for Eq 16 modes: same state as transition() with the
    other DoFs at NONE, including the sign a fast transition records and one kept going."""
    nets = []
    for _ in range(2):
        mp = MotorPrimitives(n=5, dt=0.01)
        mp.set(mu=[0.04, 0.09, 0.01, 0.04, -1.0], omega=np.pi)
        mp.state["z"][:] = [0.1, -0.2, 0.05, -0.1, 0.0]
        nets.append(mp)
    a, b = nets
    for modes in ([1, 2, 0, 1], [1, 0, 2, 1], [0, 1, 1, 2]):
        a.transition([*modes, 0])
        b.transition_dofs((0, 1, 2, 3), modes)
        assert np.array_equal(a._S, b._S)
        assert np.array_equal(a.run(0.2), b.run(0.2))
    with pytest.raises(ValueError, match=r"^mode:"):
        b.transition_dofs((0, 1), [1, 3])
    with pytest.raises(ValueError, match=r"^mode:"):
        b.transition_dofs((0, 1), [1])
    with pytest.raises(ValueError, match=r"^dofs:"):
        b.transition_dofs((0, 5), [1, 1])
    with pytest.raises(ValueError, match=r"^transition_dofs:"):
        MotorPrimitives(n=3, batch=2).transition_dofs([0], [1])
    assert np.array_equal(a._S, b._S)
