"""Measurements behind ``icub-cpg bench`` (timing lives here and in benchmarks/, never in tests).

Every figure is measured in the same run as its baseline, so ratios are fair on a busy machine.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from icub_cpg.behaviors.crawl_dofs import PITCH as CRAWL_PITCH
from icub_cpg.cpg import TROT, MotorPrimitives, embed
from icub_cpg.cpg import reference as R
from icub_cpg.robot.icub import CRAWL_DOFS as CRAWL_DOF_NAMES

CRAWL_DOFS = len(CRAWL_DOF_NAMES)
PITCH = list(CRAWL_PITCH)  # the four limb pitch oscillators, as in the crawler's network


def crawl_like_network(batch: int | None = None) -> MotorPrimitives:
    """The 22-DoF network of the crawler: 4 coupled pitch oscillators with Eq 14 swing/stance
    frequencies, 6 joints slaved to them by Eq 15 during swing, 12 discrete joints."""
    n = CRAWL_DOFS
    mp = MotorPrimitives(n=n, dt=1e-3, coupling=embed(TROT, PITCH, n), batch=batch)
    mu = np.full(n, -1.0)
    mu[PITCH] = 0.04
    slave = np.full(n, -1)
    gain = np.zeros(n)
    for limb, p in enumerate(PITCH):
        slave[p + 1] = p  # roll follows pitch
        gain[p + 1] = 2.0
        if limb < 2:
            slave[p + 3] = p  # elbow
            gain[p + 3] = 4.0
    om_stance = np.full(n, 2 * np.pi * 0.8)
    om_stance[PITCH] = 2 * np.pi * 0.4  # Eq 14 on the rhythmic joints only
    mp.set(
        mu=mu,
        omega_swing=2 * np.pi * 0.8,
        omega_stance=om_stance,
        goal=np.linspace(-0.5, 0.5, n),
        slave_to=slave,
        slave_gain=gain,
    )
    mp.state["x"][:] = 0.05
    return mp


def _time_per_call(fn: Callable[[], object], min_time: float = 0.3, repeats: int = 5) -> float:
    """Best-of-``repeats`` seconds per call of ``fn``."""
    fn()
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        el = time.perf_counter() - t0
        if el > min_time / repeats:
            break
        n *= 2
    best = el / n
    for _ in range(repeats - 1):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def bench_cpg(batch: int = 1024) -> dict[str, float]:
    """Per-step cost of one network and of a batch, numba kernel vs the numpy twin."""
    one = crawl_like_network()
    step_s = _time_per_call(one.step)
    ref1 = crawl_like_network()
    S, P, CL, C = ref1._S, ref1._P, ref1._CL, ref1._C

    def numpy_one() -> None:
        R.step(S, P, CL, C, ref1._h, ref1.substeps)

    step_np = _time_per_call(numpy_one)

    many = crawl_like_network(batch)
    batch_s = _time_per_call(many.step)
    refB = crawl_like_network(batch)
    SB, PB, CLB, CB = refB._S, refB._P, refB._CL, refB._C

    def numpy_batch() -> None:
        R.step(SB, PB, CLB, CB, refB._h, refB.substeps)

    batch_np = _time_per_call(numpy_batch, min_time=0.5, repeats=3)
    return {
        "cpg_step_us": step_s * 1e6,
        "cpg_step_numpy_us": step_np * 1e6,
        "cpg_step_speedup_vs_numpy": step_np / step_s,
        "cpg_batch_us_per_network": batch_s * 1e6 / batch,
        "cpg_batch_numpy_us_per_network": batch_np * 1e6 / batch,
        "cpg_batch_speedup_vs_numpy": batch_np / batch_s,
        "cpg_batch_size": float(batch),
    }


def bench_physics(duration: float = 10.0, repeats: int = 3) -> dict[str, float]:
    """The iCub holding all fours on the flat floor, physics only: sim s per wall s (best of)."""
    from icub_cpg.sim.robot import SimRobot

    best = 0.0
    for _ in range(repeats):
        robot = SimRobot(noise=0.0)
        robot.command(robot.read().q)
        t0 = time.perf_counter()
        robot.advance(duration)
        best = max(best, duration / (time.perf_counter() - t0))
    return {"physics_only_realtime_factor": best, "physics_timestep_s": robot.model.opt.timestep}


def bench_crawl(duration: float = 20.0, repeats: int = 3) -> dict[str, float | bool]:
    """Full crawl (physics + controller + sensing, no video): sim s per wall s, best of
    ``repeats`` runs (the same trajectory each time), like the physics-only figure; and the
    share of the wall time spent in the behaviour (manager + CPG), measured in that run."""
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.runs.crawl import crawl_once

    crawl_once(CrawlParams(), 1.0)  # load the jitted kernels and the model cache first
    runs = [crawl_once(CrawlParams(), duration)[0] for _ in range(repeats)]
    best = max(runs, key=lambda rec: rec.realtime_factor)
    return {
        "crawl_realtime_factor": best.realtime_factor,
        "crawl_controller_share": best.controller_share,
        "crawl_fell": best.ended_by is not None,
    }
