"""The jitted kernel and its plain-numpy twin compute the same trajectories."""

from __future__ import annotations

import numpy as np

from icub_cpg.cpg import TROT, MotorPrimitives, embed
from icub_cpg.cpg import reference as R


def _busy_network(batch: int) -> MotorPrimitives:
    """A crawling-like network using every feature: coupling, Eq 14, Eq 15, clock, modes."""
    n = 8
    rng = np.random.default_rng(7)
    mp = MotorPrimitives(n=n, dt=1e-3, coupling=embed(TROT, [0, 2, 4, 6], n), batch=batch)
    mu = np.where(np.arange(n) % 2 == 0, 0.04, -1.0)
    mp.set(
        mu=np.broadcast_to(mu, (batch, n)) * rng.uniform(0.8, 1.2, (batch, n)),
        omega_swing=2 * np.pi,
        omega_stance=np.pi,
        goal=rng.uniform(-0.3, 0.3, (batch, n)),
        slave_to=[-1, 0, -1, 2, -1, 4, -1, 6],
        slave_gain=[0, 2.0, 0, 1.5, 0, 2.0, 0, 1.5],
        clock_coupling=0.5,
        clock_phase=[0, 0, 0.5, 0, 0.5, 0, 0, 0],
        clock_omega=4.0,
    )
    mp.state["x"][:] = rng.uniform(-0.2, 0.2, (batch, n))
    return mp


def test_kernel_matches_numpy_reference() -> None:
    B = 5
    mp = _busy_network(B)
    S, P, CL, C = mp._S.copy(), mp._P.copy(), mp._CL.copy(), mp._C.copy()
    for k in range(3000):
        if k == 500:
            mp.transition(np.tile([1, 0, 2, 0, 0, 0, 1, 0], (B, 1)))
            S[:, :, :] = mp._S
        if k == 1500:
            mask = np.zeros((B, 8), bool)
            mask[:, 4] = True
            mp.freeze(mask)
            S[:, :, :] = mp._S
        mp.step()
        R.step(S, P, CL, C, mp._h, mp.substeps)
    assert np.allclose(mp._S[:, :5], S[:, :5], rtol=0, atol=1e-9)
    assert np.array_equal(mp._S[:, 8], S[:, 8])  # frozen flags agree
    assert np.allclose(mp._CL, CL, rtol=0, atol=1e-12)
