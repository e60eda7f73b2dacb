"""How well the heading hold keeps the crawl straight: the whole 60 s, not only its end.

For each variant (a JSON object of ``CrawlParams`` changes; the defaults are always first),
crawls 60 s straight ahead on seeds 0-3 (or ``--seeds``) and prints, per seed, the heading
change at the end (``heading_change_deg``) and the largest heading excursion during the run
(deg), both with the root link's swing within each gait cycle averaged out, how far apart
(cycles) the limbs of the less synchronous diagonal pair touch down, and the speed.

    .venv/bin/python experiments/heading_hold.py '{"heading_limit": 0.25}' '{"heading_limit": 0.4}'
    .venv/bin/python experiments/heading_hold.py '{"heading_gain": 0}' --seeds 4 5 6 7
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

from icub_cpg.runs.sweep import run_many


def _run(job: tuple[dict[str, Any], int]) -> tuple[float, float, float, bool, float]:
    from icub_cpg.analysis.gait import diagonal_gaps
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import base_heading
    from icub_cpg.runs.crawl import crawl_once, summary

    kw, seed = job
    rec, _ = crawl_once(CrawlParams(**kw), 60.0, seed=seed)
    h = np.degrees(np.unwrap(base_heading(rec.arrays()["base_quat"])))
    h -= h[0]
    s = summary(rec)
    # the root link yaws +-25 deg within every cycle: average that out over one cycle
    n = max(1, round((s["cycle_s"] or 1.0) / 0.01))
    smooth = np.convolve(h, np.ones(n) / n, mode="valid")
    worst = max((d for d in diagonal_gaps(s["phase"]) if d is not None), default=float("nan"))
    return s["heading_change_deg"], float(np.abs(smooth).max()), s["speed_mps"], s["fell"], worst


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("variants", nargs="*", help="JSON objects of CrawlParams changes")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    args = ap.parse_args()
    variants = [{}] + [json.loads(v) for v in args.variants]
    seeds = args.seeds
    jobs = [(v, s) for v in variants for s in seeds]
    res = iter(run_many(jobs, _run, label="heading hold"))
    for v in variants:
        rs = [next(res) for _ in seeds]
        ends = " ".join(f"{r[0]:+6.1f}" for r in rs)
        peaks = " ".join(f"{r[1]:4.0f}" for r in rs)
        diags = " ".join(f"{r[4]:.2f}" for r in rs)
        speed, falls = np.mean([r[2] for r in rs]), sum(r[3] for r in rs)
        print(f"{json.dumps(v):40s} end {ends} | largest {peaks} | diagonal {diags} | "
              f"speed {speed:.3f} m/s, falls {falls}")  # fmt: skip


if __name__ == "__main__":
    main()
