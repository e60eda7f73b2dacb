"""Which arm lead keeps the trot at which stance duration (``CrawlParams.arm_lead_slope``).

For each stance duration and each arm lead (cycles; ``arm_lead_slope`` 0, so the lead is
used as given), crawls 20 s on the seeds and prints, per seed, the larger of the two
diagonal pairs' touchdown gaps (cycles, from touch; the trot target is 0.1), how many runs
are in trot, the mean speed, the smallest lead of a hand's lift-off over its diagonal
knee's (the hands swing first when it is positive) and the falls.  With ``--schedule``
each stance runs with the lead the crawler's schedule gives it instead
(``Crawler.arm_lead_for``, with ``--slope`` as ``arm_lead_slope``).

    .venv/bin/python experiments/arm_lead_scan.py                          # the scan, seeds 0-3
    .venv/bin/python experiments/arm_lead_scan.py --schedule --seeds 4 5 6 7 8 9 10 11 \\
        --stances 0.8 0.85 0.95 1.0 1.05 1.1 1.15 1.2                       # held-out check
"""

from __future__ import annotations

import argparse
import math

import numpy as np


def main() -> None:
    from icub_cpg.analysis.gait import diagonal_gaps
    from icub_cpg.behaviors.crawl import Crawler, CrawlParams
    from icub_cpg.runs.sweep import CrawlJob, run_many

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stances", type=float, nargs="+",
                    default=[0.8, 0.85, 0.904, 0.95, 1.0, 1.1, 1.2])  # fmt: skip
    ap.add_argument("--leads", type=float, nargs="+",
                    default=[0.08, 0.1, 0.12, 0.14, 0.16, 0.18, 0.2, 0.22])  # fmt: skip
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--schedule", action="store_true", help="the crawler's own lead per stance")
    ap.add_argument(
        "--slope",
        type=float,
        default=0.233,
        help="arm_lead_slope of --schedule (default 0.233; the crawl's default is 0)",
    )
    args = ap.parse_args()
    if args.schedule:
        variants = [{"stance_s": s, "arm_lead_slope": args.slope} for s in args.stances]
    else:
        variants = [{"stance_s": s, "arm_lead": lead, "arm_lead_slope": 0.0}
                    for s in args.stances for lead in args.leads]  # fmt: skip
    for v in variants:
        CrawlParams(**v)  # bad values exit naming the field
    jobs = [CrawlJob(v, seed, 20.0) for v in variants for seed in args.seeds]
    res = iter(run_many(jobs, label="arm lead"))
    for v in variants:
        rows = [next(res) for _ in args.seeds]
        worst = [max(math.nan if g is None else g for g in diagonal_gaps(r["phase"]))
                 for r in rows]  # fmt: skip
        lead = Crawler.arm_lead_for(CrawlParams(**v))
        trot = sum(w <= 0.1 for w in worst)
        speed = np.mean([r["speed_mps"] for r in rows])
        leads = [r["hands_lead_s"] for r in rows if r["hands_lead_s"] is not None]
        hands = f"{min(leads):+.3f} s" if leads else "-"
        print(f"stance {v['stance_s']:5.3f} s  lead {lead:5.3f}: in trot {trot}/{len(rows)}  "
              f"diagonal gap {' '.join(f'{w:.2f}' for w in worst)}  speed {speed:.3f} m/s  "
              f"hands first by at least {hands}  falls {sum(r['fell'] for r in rows)}",
              flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
