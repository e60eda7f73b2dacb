"""Behaviour of the motor primitives against the analytic properties of the seed's equations."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.analysis.signals import cycle_distance, period, relative_phase
from icub_cpg.cpg import TROT, MotorPrimitives, embed

DT = 1e-3


@pytest.mark.parametrize(("mu", "omega"), [(0.04, 2 * np.pi), (0.25, np.pi), (0.01, 4 * np.pi)])
def test_hopf_amplitude_and_frequency(mu: float, omega: float) -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.state["x"][:] = 0.01
    mp.set(mu=mu, omega=omega, goal=0.0)
    X = mp.run(15.0)[-5000:, 0]
    amp = (X.max() - X.min()) / 2
    assert amp == pytest.approx(np.sqrt(mu), rel=0.02)
    assert period(X, DT) == pytest.approx(2 * np.pi / omega, rel=0.02)


def test_negative_mu_settles_on_goal() -> None:
    mp = MotorPrimitives(n=3, dt=DT)
    mp.state["x"][:] = [0.3, -0.2, 0.1]
    mp.state["z"][:] = [0.1, 0.2, -0.3]
    mp.set(mu=-1.0, goal=[0.5, -0.4, 0.0])
    X = mp.run(8.0)
    assert np.max(np.abs(X[-1] - [0.5, -0.4, 0.0])) < 1e-3
    assert np.max(np.abs(mp.state["z"])) < 1e-3


def test_hopf_bifurcation_at_zero() -> None:
    """Just above m = 0 an orbit persists; just below, the state collapses onto y."""
    amps = {}
    for mu in (-0.01, 0.01):
        mp = MotorPrimitives(n=1, dt=DT, a=50.0)
        mp.state["x"][:] = 0.1
        mp.set(mu=mu, omega=2 * np.pi)
        X = mp.run(20.0)[-2000:, 0]
        amps[mu] = (X.max() - X.min()) / 2
    assert amps[-0.01] < 1e-4
    assert amps[0.01] == pytest.approx(0.1, rel=0.02)


def test_rhythm_switched_on_from_rest_starts() -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=-1.0, goal=0.3)
    mp.run(5.0)  # at rest on the goal: (x - y, z) = (0, 0)
    x_before = mp.state["x"][0]
    mp.set(mu=0.04, omega=2 * np.pi)
    assert mp.state["x"][0] == x_before  # the seed goes into z, the output does not move
    mp.run(4.0)
    X = mp.run(2.0)[:, 0]
    assert (X.max() - X.min()) / 2 == pytest.approx(0.2, rel=0.02)


def test_discrete_primitive_is_monotone_bell_shaped() -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=-1.0, goal=0.8)
    y = []
    for _ in range(6000):
        mp.step()
        y.append(mp.state["y"][0])
    y = np.array(y)
    vel = np.diff(y) / DT
    assert y[-1] == pytest.approx(0.8, abs=1e-4)
    assert (y.max() - 0.8) / 0.8 < 0.01  # overshoot < 1 %
    assert np.all(vel >= -1e-9)  # monotone
    big = vel > 0.05 * vel.max()
    dv = np.diff(vel[big])
    assert np.sum((dv[:-1] > 0) & (dv[1:] <= 0)) == 1  # a single velocity peak
    assert vel[0] < 0.01 * vel.max()  # starts at rest: bell shape, not a step


def test_new_goal_resets_go_command() -> None:
    mp = MotorPrimitives(n=2, dt=DT)
    mp.set(goal=[0.5, 0.5])
    mp.run(3.0)
    assert np.all(mp.state["h"] > 3.0)
    mp.set(goal=[0.5, -0.5])  # only DoF 1 gets a new goal
    assert mp.state["h"][0] > 3.0
    assert mp.state["h"][1] == 0.0


def test_combined_primitive_oscillates_around_goal() -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.04, omega=2 * np.pi, goal=0.6)
    mp.state["x"][:] = 0.05
    X = mp.run(15.0)[-3000:, 0]
    assert (X.max() + X.min()) / 2 == pytest.approx(0.6, abs=0.02 * 0.2)
    assert (X.max() - X.min()) / 2 == pytest.approx(0.2, rel=0.02)


def test_trot_from_random_initial_states() -> None:
    rng = np.random.default_rng(1)
    for trial in range(20):
        mp = MotorPrimitives(n=4, dt=DT, coupling=TROT)
        mp.set(mu=0.04, omega=2 * np.pi * 0.5)
        mp.state["x"][:] = rng.uniform(-0.3, 0.3, 4)
        mp.state["z"][:] = rng.uniform(-0.3, 0.3, 4)
        X = mp.run(30.0)[-8000:]
        la, ra, ll, rl = X.T
        ph = {
            "la-rl": relative_phase(la, rl, DT),
            "ra-ll": relative_phase(ra, ll, DT),
            "la-ra": relative_phase(la, ra, DT),
            "ll-rl": relative_phase(ll, rl, DT),
            "la-ll": relative_phase(la, ll, DT),
        }
        assert cycle_distance(ph["la-rl"], 0.0) < 0.05, (trial, ph)
        assert cycle_distance(ph["ra-ll"], 0.0) < 0.05, (trial, ph)
        for k in ("la-ra", "ll-rl", "la-ll"):
            assert cycle_distance(ph[k], 0.5) < 0.05, (trial, ph)


def test_trot_coupling_amplitude_follows_averaged_theory() -> None:
    """Locked in trot, Eq 13 feeds each oscillator kappa*z (kappa = sum |k| gain) and the
    averaged radius obeys r^2 = m + kappa/(2a); the phase locking does not depend on it."""
    for gain in (0.1, 0.3):
        mp = MotorPrimitives(n=4, dt=DT, coupling=gain * TROT, a=50.0)
        mp.set(mu=0.04, omega=2 * np.pi)
        mp.state["x"][:] = [0.2, -0.2, -0.2, 0.2]
        mp.run(20.0)
        r2 = np.mean((mp.state["x"] - mp.state["y"]) ** 2 + mp.state["z"] ** 2)
        rr = []
        for _ in range(1000):
            mp.step()
            rr.append(np.mean((mp.state["x"] - mp.state["y"]) ** 2 + mp.state["z"] ** 2))
        r2 = float(np.mean(rr))
        assert r2 == pytest.approx(0.04 + 3 * gain / (2 * 50.0), rel=0.05)


def _phase_durations(z: np.ndarray, dt: float) -> tuple[float, float]:
    """Mean durations (s) of complete z > 0 (swing) and z < 0 (stance) runs."""
    swing = z > 0
    edges = np.nonzero(np.diff(swing.astype(int)))[0] + 1
    runs = np.split(swing, edges)[1:-1]  # drop the partial first and last runs
    sw = [len(r) * dt for r in runs if r[0]]
    st = [len(r) * dt for r in runs if not r[0]]
    return float(np.mean(sw)), float(np.mean(st))


@pytest.mark.parametrize(
    ("osw", "ost"),
    [(2 * np.pi, np.pi), (2 * np.pi * 0.8, 2 * np.pi * 0.2), (np.pi, np.pi), (4.0, 2.5)],
)
def test_swing_stance_durations_follow_eq14(osw: float, ost: float) -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.04, omega_swing=osw, omega_stance=ost)
    mp.state["x"][:] = 0.2
    mp.run(5.0)
    z = []
    for _ in range(20000):
        mp.step()
        z.append(mp.state["z"][0])
    swing, stance = _phase_durations(np.array(z), DT)
    assert stance / swing == pytest.approx(osw / ost, rel=0.05)
    assert swing == pytest.approx(np.pi / osw, rel=0.05)
    assert stance == pytest.approx(np.pi / ost, rel=0.05)


def test_setting_omega_sets_both_frequencies() -> None:
    mp = MotorPrimitives(n=2)
    mp.set(omega_swing=3.0, omega_stance=1.0)
    mp.set(omega=2.0)
    assert np.all(mp.get("omega_swing") == 2.0)
    assert np.all(mp.get("omega_stance") == 2.0)


@pytest.mark.parametrize("factor", [2.0, 0.3, 0.1])
def test_kicked_state_returns_to_limit_cycle(factor: float) -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.04, omega=2 * np.pi)
    mp.state["x"][:] = 0.2
    mp.run(5.0)
    mp.state["x"][:] *= factor
    mp.state["z"][:] *= factor
    mp.run(3.0)  # three cycles
    r = np.hypot(mp.state["x"][0] - mp.state["y"][0], mp.state["z"][0])
    assert r == pytest.approx(0.2, rel=0.02)


@pytest.mark.parametrize(
    "change",
    [{"goal": 1.0}, {"mu": 0.25}, {"mu": -1.0}, {"omega": 6 * np.pi}, {"omega_stance": 0.5}],
)
def test_parameter_jump_gives_no_jump_in_output(change: dict) -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.04, omega=2 * np.pi, goal=0.0)
    mp.state["x"][:] = 0.2
    before = mp.run(3.0)[:, 0]
    mp.set(**change)
    after = mp.run(2.0)[:, 0]
    steps = np.abs(np.diff(np.concatenate([before[-1:], after])))
    # the output moves by at most 15 mrad in any 1 ms step (switching off with mu = -1 is
    # the fastest: 10 mrad); a discontinuous change would move it by 0.2-1 rad at once
    assert steps.max() < 0.015
    assert steps[0] < 0.015


def test_fast_transition_shortens_current_phase_and_stop_holds_it() -> None:
    def swing_duration(mode: int | None) -> float:
        mp = MotorPrimitives(n=1, dt=DT)
        mp.set(mu=0.04, omega=np.pi)  # 1 s per phase
        mp.state["x"][:] = 0.2
        mp.state["z"][:] = 1e-6  # swing starts now
        t_swing = None
        for k in range(4000):
            if mode is not None and k == 300:
                mp.transition(mode)
            if mode is not None and k == 1300:
                mp.transition(0)
            mp.step()
            if mp.state["z"][0] < 0.0:
                t_swing = (k + 1) * DT
                break
        assert t_swing is not None
        return t_swing

    free = swing_duration(None)
    fast = swing_duration(1)
    assert free == pytest.approx(1.0, rel=0.02)
    assert fast < 0.35  # switched ~0.3 s in: the swing ends within a few ms

    # stop, near the end of swing: the rotation and couplings are cancelled, the oscillator
    # slides to the swing/stance boundary and waits there; the swing does not end
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.04, omega=np.pi)
    mp.state["x"][:] = -0.2 * np.cos(0.05 * 2 * np.pi)  # 0.05 cycle before end of swing
    mp.state["z"][:] = 0.2 * np.sin(0.05 * 2 * np.pi)
    ph0 = mp.phase()[0]
    mp.transition(2)
    phases = []
    for _ in range(2000):
        mp.step()
        phases.append(mp.phase()[0])
    phases = np.array(phases)
    assert np.all(phases >= ph0 - 1e-9) and np.all(phases < 0.5)  # held in swing for 2 s
    assert np.all(np.diff(phases) >= -1e-9)
    mp.transition(0)
    t_end = None
    for k in range(1000):
        mp.step()
        if mp.state["z"][0] < 0.0:
            t_end = (k + 1) * DT
            break
    assert t_end is not None and t_end < 0.1 + 0.05 * 2.0  # then the swing ends at once


def test_fast_transition_ends_by_itself_when_phase_changes() -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.04, omega=np.pi)
    mp.state["x"][:] = 0.0
    mp.state["z"][:] = -0.2  # mid stance
    mp.transition(1)
    for _ in range(100):
        mp.step()
        if mp.modes[0] == 0:
            break
    assert mp.modes[0] == 0
    assert mp.state["z"][0] >= 0.0  # now in swing
    r = np.hypot(mp.state["x"][0], mp.state["z"][0])
    mp.run(3.0)
    assert np.hypot(mp.state["x"][0], mp.state["z"][0]) == pytest.approx(0.2, rel=0.02)
    assert r < 0.2


def test_drum_hit_freeze_holds_and_resumes_in_phase() -> None:
    ref = MotorPrimitives(n=1, dt=DT)
    hit = MotorPrimitives(n=1, dt=DT)
    for mp in (ref, hit):
        mp.set(mu=0.09, omega=2 * np.pi, goal=0.1)
        mp.state["x"][:] = 0.4
        mp.run(4.0)
    # hit on the way down, a quarter cycle before the bottom
    while not (hit.state["z"][0] > 0 and hit.state["x"][0] - 0.1 < 0.0):
        ref.step()
        hit.step()
    x_hat = hit.state["x"][0]
    hit.freeze(np.array([True]))
    held = []
    while hit.frozen[0]:
        ref.step()
        held.append(hit.step()[0])
        assert len(held) < 2000
    held = np.array(held)
    # held within 2 % of the amplitude for the whole freeze (about half a cycle)
    assert np.max(np.abs(held - x_hat)) < 0.02 * 0.3
    assert 0.3 < len(held) * DT < 0.7
    ref.run(0.5)
    hit.run(0.5)
    assert cycle_distance(hit.phase()[0], ref.phase()[0]) < 0.01
    assert hit.state["x"][0] == pytest.approx(ref.state["x"][0], abs=0.01)


def test_thaw_ends_a_freeze_where_the_dof_is_and_the_rest_goes_to_the_goal() -> None:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.09, omega=2 * np.pi, goal=0.1)
    mp.state["x"][:] = 0.4
    mp.run(4.0)
    prev = mp.state["x"][0]
    while not (mp.state["x"][0] - 0.1 > 0.25 and mp.state["x"][0] < prev):  # past the top
        prev = mp.state["x"][0]
        mp.step()
    mp.freeze(np.array([True]))
    mp.run(0.05)
    x_held = mp.state["x"][0]
    # a rest: the rhythm off and a new goal below the held position; the freeze's copy, going
    # down to it, never comes back past the held position (without thaw: held for good)
    mp.set(mu=-0.09, a=10.0 / 0.09, goal=-0.3)
    mp.thaw(np.array([True]))
    assert not mp.frozen[0]
    x = [mp.step()[0] for _ in range(int(2.0 / DT))]
    assert abs(x[0] - x_held) < 0.01  # no jump
    assert np.max(np.abs(np.diff(x))) < 0.01
    assert x[-1] == pytest.approx(-0.3, abs=0.005)  # it got to the goal


def test_eq15_goal_follows_source_during_swing_only() -> None:
    mp = MotorPrimitives(n=2, dt=DT)
    mp.set(mu=[0.04, -1.0], omega=np.pi, goal=[0.0, 0.3], slave_to=[-1, 0], slave_gain=[0, 2.0])
    mp.state["x"][:] = [0.2, 0.3]
    mp.run(5.0)
    ys, zs = [], []
    for _ in range(4000):
        mp.step()
        ys.append(mp.state["y"][1])
        zs.append(mp.state["z"][0])
    ys, zs = np.array(ys), np.array(zs)
    expected = 0.3 + 2.0 * np.maximum(zs, 0.0)
    # y tracks the slaved goal like a critically damped system with the double pole
    # lam = p^4 b / 2 = 640 /s, i.e. with a lag of 2 / lam = 3.1 ms on a ramp
    lag = round(2.0 / (4.0**4 * 5.0 / 2.0) / DT)
    err = np.abs(ys[lag:] - expected[:-lag])
    assert np.max(err) < 0.01 * 0.4  # within 1 % of the 0.4 rad lift
    assert np.allclose(ys[lag:][zs[:-lag] < -0.01], 0.3, atol=1e-3)


def test_clock_coupling_sets_phase_and_survives_phase_reset() -> None:
    mp = MotorPrimitives(n=2, dt=DT)
    om = 2 * np.pi * 0.75
    mp.set(mu=0.04, omega=om, clock_omega=om, clock_coupling=4.0, clock_phase=[0.0, 0.25])
    mp.state["x"][:] = [-0.2, 0.0]
    mp.state["z"][:] = [0.0, 0.2]
    mp.run(10.0)

    def lag_behind_clock(i: int) -> float:
        xc, zc = mp.clock
        return (
            (np.arctan2(zc, xc) - np.arctan2(mp.state["z"][i], mp.state["x"][i]))
            / (2 * np.pi)
            % 1.0
        )

    assert cycle_distance(lag_behind_clock(0), 0.0) < 0.05
    assert cycle_distance(lag_behind_clock(1), 0.25) < 0.05
    mp.set(mu=[-1.0, 0.04])  # DoF 0 off: phase lost (Hopf bifurcation)
    mp.run(2.0)
    mp.state["x"][0] = 0.01
    mp.state["z"][0] = 0.0
    mp.set(mu=0.04)
    mp.run(4.0)
    assert cycle_distance(lag_behind_clock(0), 0.0) < 0.05


def test_batch_equals_single_runs_exactly() -> None:
    B, n = 70, 4  # >= 64: the parallel kernel
    rng = np.random.default_rng(3)
    mu = rng.uniform(0.01, 0.1, (B, n))
    om = rng.uniform(1.0, 8.0, (B, n))
    goal = rng.uniform(-0.5, 0.5, (B, n))
    x0 = rng.uniform(-0.3, 0.3, (B, n))
    batch = MotorPrimitives(n=n, dt=DT, coupling=TROT, batch=B)
    batch.set(mu=mu, omega_swing=om, omega_stance=om / 2, goal=goal)
    batch.state["x"][:] = x0
    for _ in range(500):
        batch.step()
    Xb = batch.run(0.5)
    for b in range(0, B, 7):
        one = MotorPrimitives(n=n, dt=DT, coupling=TROT)
        one.set(mu=mu[b], omega_swing=om[b], omega_stance=om[b] / 2, goal=goal[b])
        one.state["x"][:] = x0[b]
        for _ in range(500):
            one.step()
        X1 = one.run(0.5)
        assert np.array_equal(X1, Xb[:, b, :])


def test_long_dt_uses_substeps_and_matches_fine_steps() -> None:
    coarse = MotorPrimitives(n=1, dt=0.01)
    assert coarse.substeps == 10
    fine = MotorPrimitives(n=1, dt=1e-3)
    for mp in (coarse, fine):
        mp.set(mu=0.04, omega=2 * np.pi, goal=0.3)
        mp.state["x"][:] = 0.2
    Xc = coarse.run(3.0)
    Xf = fine.run(3.0)
    assert np.array_equal(Xc[:, 0], Xf[9::10, 0])


def test_embed_places_trot_block() -> None:
    C = embed(TROT, [0, 4, 8, 12], 22, gain=0.5)
    assert C.shape == (22, 22)
    assert C[0, 4] == -0.5 and C[0, 12] == 0.5
    assert np.count_nonzero(C) == 12
    mp = MotorPrimitives(n=22, coupling=C)
    assert np.array_equal(mp.get("coupling"), C)


@pytest.mark.parametrize("lead", [0.1, -0.2])
def test_phase_biased_coupling_sets_the_lead(lead: float) -> None:
    k = np.array([[0.0, 1.0], [1.0, 0.0]])
    phase = np.array([[0.0, lead], [-lead, 0.0]])
    mp = MotorPrimitives(n=2, dt=DT, coupling=k, coupling_phase=phase)
    mp.set(mu=0.04, omega=2 * np.pi)
    mp.state["x"][:] = [0.2, -0.1]
    X = mp.run(20.0)[-5000:]
    # DoF 0 leads: DoF 1 lags behind it by `lead` cycles
    assert cycle_distance(relative_phase(X[:, 1], X[:, 0], DT), lead % 1.0) < 0.02


def test_zero_phase_bias_is_the_seed_coupling() -> None:
    a = MotorPrimitives(n=4, dt=DT, coupling=TROT)
    b = MotorPrimitives(n=4, dt=DT, coupling=TROT, coupling_phase=np.zeros((4, 4)))
    for mp in (a, b):
        mp.set(mu=0.04, omega=np.pi)
        mp.state["x"][:] = [0.1, -0.2, 0.05, 0.2]
    assert np.array_equal(a.run(3.0), b.run(3.0))
