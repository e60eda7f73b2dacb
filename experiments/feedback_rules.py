"""What each part of the touch feedback costs and buys: flat ground, the 8 deg slope, pushes.

For each variant (a JSON object of ``CrawlParams`` changes), crawls 20 s on seeds 0..N-1 on
the flat and on the 8 deg slope, and with lateral pushes at mid-run; prints falls, the mean
distance along the start heading and the mean absolute heading change.  With the default
pair (feedback on and off) it then compares the two seed by seed: the mean of the per-seed
distance differences (feedback minus open loop), its standard error, and on how many seeds
the feedback went further.

    .venv/bin/python experiments/feedback_rules.py                       # defaults, open loop
    .venv/bin/python experiments/feedback_rules.py '{"swing_end_stop": false}' \
        '{"max_stop_s": 0.15}' --push 3 25          # the runs behind the notes

The defaults and ``{"feedback": false}`` are always included unless ``--no-open-loop``.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from icub_cpg.runs.sweep import CrawlJob, run_many


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("variants", nargs="*", help="JSON objects of CrawlParams changes")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=0, help="seeds start here")
    ap.add_argument("--push", type=float, nargs="*", default=[3.0], help="impulses, N s")
    ap.add_argument("--no-open-loop", action="store_true", help="skip the default pair")
    ap.add_argument("--no-flat", action="store_true", help="only the pushes")
    args = ap.parse_args()
    variants = [] if args.no_open_loop else [{}, {"feedback": False}]
    variants += [json.loads(v) for v in args.variants]
    conditions = [] if args.no_flat else [("flat", 0.0, 0.0), ("slope 8 deg", 8.0, 0.0)]
    conditions += [(f"push {p:g} N s", 0.0, p) for p in args.push]
    jobs = [
        CrawlJob(v, s, 20.0, slope, None, push)
        for v in variants
        for _, slope, push in conditions
        for s in range(args.first_seed, args.first_seed + args.seeds)
    ]
    res = iter(run_many(jobs, label="feedback rules"))
    print(f"{'variant':32s} {'condition':14s} falls  distance m  |heading| deg")
    table: dict[tuple[str, str], list[dict]] = {}
    for v in variants:
        for name, _, _ in conditions:
            rs = [next(res) for _ in range(args.seeds)]
            table[json.dumps(v), name] = rs
            falls = sum(r["fell"] for r in rs)
            dist = np.mean([r["distance_m"] for r in rs])
            head = np.mean([abs(r["heading_change_deg"]) for r in rs])
            print(f"{json.dumps(v):32s} {name:14s} {falls:2d}/{len(rs):<3d} {dist:8.3f}"
                  f"  {head:10.1f}")  # fmt: skip
    if args.no_open_loop:
        return
    print(f"\nfeedback minus open loop, per seed ({args.seeds} seeds)")
    print(f"{'condition':14s} distance m (mean +- se)  feedback ahead  falls fb / open")
    for name, _, _ in conditions:
        fb, op = table["{}", name], table[json.dumps({"feedback": False}), name]
        diff = np.array([a["distance_m"] - b["distance_m"] for a, b in zip(fb, op, strict=True)])
        se = diff.std(ddof=1) / np.sqrt(len(diff)) if len(diff) > 1 else float("nan")
        ahead = int((diff > 0).sum())
        falls = f"{sum(r['fell'] for r in fb)} / {sum(r['fell'] for r in op)}"
        print(f"{name:14s} {diff.mean():+8.3f} +- {se:5.3f}        {ahead:2d}/{len(diff):<3d}"
              f"        {falls}")  # fmt: skip


if __name__ == "__main__":
    main()
