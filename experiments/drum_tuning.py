"""Random scores to tune the drumming on, away from the report's: ``--random-score`` 100 on
(the report plays 0-19), on a tuning seed, 30 s each, on Dask; prints per score issue 18's
targets and a summary line (nothing is written).

    .venv/bin/python experiments/drum_tuning.py [FIRST [LAST]] [--seed 0] [--no-check]

``--no-check`` plays the scores the crossing check refuses too (to see what they do).
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from drum_report import DrumJob, drum_job, meets

from icub_cpg.runs.seeds import TUNING_SEEDS
from icub_cpg.runs.sweep import run_many

FIRST, LAST = 100, 119
"""The tuning scores by default."""


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("first", type=int, nargs="?", default=FIRST)
    ap.add_argument("last", type=int, nargs="?", default=LAST)
    ap.add_argument("--seed", type=int, default=TUNING_SEEDS[0], choices=TUNING_SEEDS,
                    help="a tuning seed (default %(default)s)")  # fmt: skip
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--no-check", action="store_true", help="play refused scores too")
    ap.add_argument("--scheduler", help="a running Dask scheduler (default: a local cluster)")
    args = ap.parse_args(argv)
    if args.first < FIRST or args.last < args.first:
        ap.error(f"FIRST LAST: scores {FIRST} and above, FIRST <= LAST (the report plays 0-19)")
    flags = {"check": False} if args.no_check else {}
    jobs = [DrumJob(f"random score {k}", random_score=k, seed=args.seed,
                    duration=args.duration, flags=flags)
            for k in range(args.first, args.last + 1)]  # fmt: skip
    results = run_many(jobs, drum_job, label="drum tuning", scheduler=args.scheduler)
    keys = ("hits", "extra", "timing", "rim", "contact")
    played, rates = 0, []
    met = dict.fromkeys(keys, 0)
    every = 0
    for r in results:
        if "refused" in r:
            print(f"{r['label']}: refused")
            continue
        played += 1
        m = meets(r)
        for k in keys:
            met[k] += m[k]
        every += all(m.values())
        rates.append(r["hit_rate"] or 0.0)
        t = r["timing_error_ms"]
        print(f"{r['label']}: tempo {r['score']['tempo']} hits {100 * (r['hit_rate'] or 0):.1f} % "
              f"extra {r['extra']}/{r['scheduled']} timing {t['median']:.0f}/{t['p95']:.0f} ms "
              f"rim {len(r['rim_hits'])} contact {r['self_contact_peak_n']:.0f} N "
              f"realtime {r['realtime_factor']:.1f}x; fails: "
              f"{', '.join(k for k in keys if not m[k]) or '-'}")  # fmt: skip
    print(
        f"scores {args.first}-{args.last}, seed {args.seed}: {len(results) - played} refused, "
        f"{played} played, mean hits {100 * statistics.fmean(rates or [0]):.1f} %; met: "
        + ", ".join(f"{k} {met[k]}" for k in keys)
        + f"; every target {every}"
    )


if __name__ == "__main__":
    main()
