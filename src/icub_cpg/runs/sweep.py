"""Many simulated runs at once, on Dask: a local cluster on 127.0.0.1, or an existing one.

A job is any picklable value and a run a function of it (cloudpickle carries functions
defined in a script's ``__main__`` too); :func:`run_many` returns the results in job order,
with a progress bar on stderr.  The crawl job most sweeps use is :class:`CrawlJob`
(:func:`crawl_job`).
"""

from __future__ import annotations

import logging
import signal
import sys
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

from icub_cpg.runs.seeds import holdout

J = TypeVar("J")
R = TypeVar("R")


@dataclass(frozen=True)
class CrawlJob:
    """One crawl of a sweep: ``CrawlParams`` changes from the defaults, the start seed, the
    duration (s), the floor slope (deg, uphill > 0), a faulty pad's limb, a mid-run lateral
    push (N s), a seed of randomized physics (None: nominal), the all-fours joint angles (rad,
    by joint name) to start in and crawl about (None: ``POSTURES["all_fours"]``)."""

    params: dict[str, Any] = field(default_factory=dict)
    seed: int = 0
    duration: float = 20.0
    slope_deg: float = 0.0
    touch_fault: str | None = None
    push_ns: float = 0.0
    randomize: int | None = None
    posture: dict[str, float] | None = None


def crawl_job(job: CrawlJob) -> dict[str, Any]:
    """Run one :class:`CrawlJob`; its fields and the crawl's JSON summary."""
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.runs.crawl import crawl_once, summary
    from icub_cpg.sim.worlds import Flat, Slope

    world = Slope(job.slope_deg) if job.slope_deg else Flat()
    ep, _ = crawl_once(CrawlParams(**job.params), job.duration, world=world, seed=job.seed,
                       touch_fault=job.touch_fault, push_ns=job.push_ns,
                       randomize=job.randomize, posture=job.posture)  # fmt: skip
    return {"params": job.params, "seed": job.seed, "slope": job.slope_deg,
            "touch_fault": job.touch_fault, "push_ns": job.push_ns, "randomize": job.randomize,
            "posture": job.posture, **summary(ep)}  # fmt: skip


def local_cluster(workers: int = 2) -> Any:
    """A Dask ``LocalCluster`` of ``workers`` processes (one thread each) on 127.0.0.1, its
    dashboard on a free port.  Close it when done; ``run_many(scheduler=c.scheduler_address)``
    runs on it without starting a cluster of its own.

    The worker processes ignore Ctrl-C (SIGINT): a terminal sends it to every process of the
    group, and only this process should react, by closing the cluster, without a traceback
    from each worker."""
    from distributed import LocalCluster

    if workers < 1:
        raise ValueError(f"workers: expected at least 1, got {workers!r}")
    main = threading.current_thread() is threading.main_thread()
    before = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:  # (spawned while SIGINT is ignored, the workers keep ignoring it)
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            host="127.0.0.1", dashboard_address="127.0.0.1:0",
                            silence_logs=logging.ERROR)  # fmt: skip
    finally:
        if main:
            signal.signal(signal.SIGINT, before)


def run_many(
    jobs: Sequence[J],
    fn: Callable[[J], R] = crawl_job,  # type: ignore[assignment]
    workers: int = 2,
    label: str = "runs",
    scheduler: str | None = None,
) -> list[R]:
    """``fn(job)`` for every job, on Dask; results in job order.

    ``scheduler``: the address of a running Dask scheduler (``tcp://HOST:PORT``); None starts
    a local cluster of ``workers`` processes (one thread each) on 127.0.0.1 for this call."""
    from distributed import Client, as_completed
    from tqdm import tqdm

    if workers < 1:
        raise ValueError(f"workers: expected at least 1, got {workers!r}")
    if not jobs:
        return []
    cluster = local_cluster(workers) if scheduler is None else None
    client = Client(cluster if cluster is not None else scheduler)
    try:
        futures = client.map(fn, list(jobs), pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        out: list[Any] = [None] * len(futures)
        with tqdm(total=len(futures), desc=label, file=sys.stderr) as bar:
            for fut in as_completed(futures):
                out[index[fut.key]] = fut.result()
                bar.update(1)
        return out
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


INFANT_STANCES = (0.8, 0.904, 1.0, 1.1, 1.2)
"""Stance durations (s) of the speed sweep behind the infant-features figure."""
SWEEP_SEEDS = holdout(4)
"""Seeds of each stance setting in the sweep (20 runs in all): held out from tuning."""
SWEEP_RAMP_S = 3.0
"""The sweep's crawls grow their step over 3 s (``CrawlParams.ramp_s``), so that the fastest
setting does not start at full amplitude."""


def speed_sweep(seeds: Sequence[int] = SWEEP_SEEDS, duration: float = 20.0) -> list[dict[str, Any]]:
    """Crawls at several stance durations with the swing duration held (infant features)."""
    jobs = [
        CrawlJob({"stance_s": s, "ramp_s": SWEEP_RAMP_S}, seed, duration)
        for s in INFANT_STANCES
        for seed in seeds
    ]
    return run_many(jobs, label="speed sweep")
