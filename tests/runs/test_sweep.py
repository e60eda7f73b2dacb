"""Sweeps on a local Dask cluster: results in job order, crawl jobs, argument checks."""

from __future__ import annotations

import pytest

from icub_cpg.runs.sweep import CrawlJob, crawl_job, run_many


def _square_after(job: tuple[int, float]) -> dict[str, float]:
    import time

    value, wait = job
    time.sleep(wait)
    return {"value": value, "square": value * value}


def test_results_come_back_in_job_order() -> None:
    # the first job finishes last
    jobs = [(3, 0.6), (1, 0.0), (2, 0.1)]
    out = run_many(jobs, _square_after, workers=2, label="test")
    assert [r["value"] for r in out] == [3, 1, 2]
    assert [r["square"] for r in out] == [9, 1, 4]


def test_a_crawl_job_reports_its_settings_and_the_crawl() -> None:
    r = crawl_job(CrawlJob({"stance_s": 0.9}, seed=2, duration=2.0, push_ns=1.0))
    assert r["params"] == {"stance_s": 0.9} and r["seed"] == 2 and r["push_ns"] == 1.0
    assert r["fell"] is False and r["duration_s"] == pytest.approx(2.0)
    assert r["distance_m"] > 0.05


def test_no_jobs_and_bad_worker_counts() -> None:
    assert run_many([], _square_after) == []
    with pytest.raises(ValueError, match=r"^workers:"):
        run_many([(1, 0.0)], _square_after, workers=0)
