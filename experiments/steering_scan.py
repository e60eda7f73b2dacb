"""Heading rate against the turn input: crawls at 8 turn levels each way (and straight), and
prints each level's heading rate (deg/s, positive = left, a straight-line fit of the
heading once the turn is full), turning radius, distance and whether it fell.

``--randomize K`` adds K randomized-physics crawls at full left and full right turn (draws
from ``--physics-first``; the report's draws are ``runs.seeds.PHYSICS_SEEDS``).

    .venv/bin/python experiments/steering_scan.py [--seeds 20] [--duration 20] \
        [--base '{"turn_side_gain": 1.5}'] [--randomize 10] [--json out.json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from typing import Any

import numpy as np

LEVELS = tuple(round(k / 8, 3) for k in range(-8, 9))
"""Turn inputs scanned: -1 to 1 in steps of 1/8."""


def run(job: tuple[dict[str, Any], float, int, float, int | None]) -> dict[str, Any]:
    from icub_cpg.analysis.gait import base_heading
    from icub_cpg.behaviors.crawl import TURN_RAMP_S, TURN_START_S, CrawlParams
    from icub_cpg.runs.crawl import crawl_once, summary

    base, turn, seed, duration, physics = job
    ep, _ = crawl_once(CrawlParams(**{**base, "turn": turn}), duration, seed=seed,
                       randomize=physics)  # fmt: skip
    s = summary(ep)
    a = ep.arrays()
    t, h = a["t"] - a["t"][0], np.unwrap(base_heading(a["base_quat"]))
    late = t >= TURN_START_S + TURN_RAMP_S + 1.0
    rate = (math.degrees(float(np.polyfit(t[late], h[late], 1)[0]))
            if late.sum() > 10 else math.nan)  # fmt: skip
    return {"turn": turn, "seed": seed, "randomize": physics, "fell": s["fell"],
            "rate_dps": rate, "radius_m": s["turning_radius_m"], "distance_m": s["distance_m"],
            "heading_change_deg": s["heading_change_deg"]}  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[20])
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--base", default="{}", help="JSON CrawlParams changes")
    ap.add_argument("--randomize", type=int, default=0, help="randomized draws per side")
    ap.add_argument("--physics-first", type=int, default=1000)
    ap.add_argument("--json", help="write every run as JSON")
    args = ap.parse_args()
    from icub_cpg.runs.sweep import run_many

    base = json.loads(args.base)
    jobs = [(base, u, s, args.duration, None) for u in LEVELS for s in args.seeds]
    jobs += [(base, u, args.seeds[k % len(args.seeds)], args.duration, args.physics_first + k)
             for k in range(args.randomize) for u in (-1.0, 1.0)]  # fmt: skip
    res = run_many(jobs, run, label="steering scan")
    print(f"{'turn':>6} {'rate deg/s':>10} {'radius m':>9} {'dist m':>7} fell")
    for r in res:
        tag = "" if r["randomize"] is None else f"  physics {r['randomize']}"
        radius = r["radius_m"] if r["radius_m"] is not None else math.inf
        print(f"{r['turn']:+6.3f} {r['rate_dps']:+10.2f} {radius:9.2f} {r['distance_m']:7.2f} "
              f"{r['fell']}{tag}")  # fmt: skip
    nominal = [r for r in res if r["randomize"] is None]
    by_level = [np.mean([r["rate_dps"] for r in nominal if r["turn"] == u]) for u in LEVELS]
    monotone = all(b > a for a, b in itertools.pairwise(by_level))
    print(
        f"mean rate monotone in the turn input: {monotone}; "
        f"falls: {sum(r['fell'] for r in res)} of {len(res)}"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
