"""Which way a commanded turn goes on inclines: the torso roll's steering reverses uphill.

For each incline (deg, uphill positive), crawls 20 s with ``turn = +0.3`` and ``-0.3`` on
seeds 0-3 and prints the heading change of each run (deg, positive = left; F marks a fall).
A variant (a JSON object of ``CrawlParams`` changes) applies to every run.  The figures in
``CrawlParams.roll_reversal_deg`` are from the steering without the incline schedule:

    .venv/bin/python experiments/slope_steering.py '{"roll_reversal_deg": 0}' --inclines 2 4 6 8
    .venv/bin/python experiments/slope_steering.py                  # the defaults, with it
"""

from __future__ import annotations

import argparse
import json

from icub_cpg.runs.sweep import CrawlJob, run_many


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("variant", nargs="?", default="{}", help="JSON object of CrawlParams changes")
    ap.add_argument("--inclines", type=float, nargs="+", default=[0.0, 4.0, 8.0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    args = ap.parse_args()
    variant = json.loads(args.variant)
    turns = (0.3, -0.3)
    jobs = [
        CrawlJob({**variant, "turn": t}, s, 20.0, incline)
        for incline in args.inclines
        for t in turns
        for s in args.seeds
    ]
    res = iter(run_many(jobs, label="slope steering"))
    print(f"variant {json.dumps(variant)}: heading change (deg) per seed {args.seeds}")
    for incline in args.inclines:
        cells = []
        for t in turns:
            rs = [next(res) for _ in args.seeds]
            runs = " ".join(
                f"{r['heading_change_deg']:+5.0f}{'F' if r['fell'] else ' '}" for r in rs
            )
            cells.append(f"turn {t:+.1f}: {runs}")
        print(f"incline {incline:+5.1f} deg | " + " | ".join(cells))


if __name__ == "__main__":
    main()
