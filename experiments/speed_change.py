"""Changing speed while crawling: does the gait stumble when the stance duration changes?

Crawls 30 s per seed: the defaults for 10 s, then ``--fast`` (stance s) for 10 s, then
``--slow`` for 10 s, sent to the running crawler (``Crawler.set_params``, the CLI's
``--change``).  Per segment (its first 3 s left out, while the gait settles) it prints the
speed and the diagonal pairs' touchdown gaps, measured from touch and base pose; around each
change, the fastest any joint moved (measured angles; the commands themselves are rate
limited by the safety layer) and the lowest torso height in the 3 s after it, each against
the steady segments.  A stumble would show as a jerk of the joints, a dip of the torso, a
fall or a lost trot.

    .venv/bin/python experiments/speed_change.py                   # seeds 0-3
    .venv/bin/python experiments/speed_change.py --seeds 8 --fast 0.8 --slow 1.2
    .venv/bin/python experiments/speed_change.py --seeds 8 '{"arm_lead_slope": 0.233}'
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

SEGMENT_S = 10.0
SETTLE_S = 3.0


def _run(job: tuple[int, float, float, dict[str, Any]]) -> dict[str, Any]:
    from icub_cpg.analysis.gait import diagonal_gaps, summarize
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.runs.crawl import crawl_once

    seed, fast, slow, kw = job
    changes = [(SEGMENT_S, {"stance_s": fast}), (2 * SEGMENT_S, {"stance_s": slow})]
    rec, _ = crawl_once(CrawlParams(**kw), 3 * SEGMENT_S, seed=seed, changes=changes)
    a = rec.arrays()
    t = a["t"] - a["t"][0]
    speed = np.abs(np.diff(a["q"], axis=0)).max(axis=1) / np.diff(t)  # rad/s, fastest joint
    height = a["base_pos"][:, 2]
    out: dict[str, Any] = {"seed": seed, "fell_at_s": rec.fell_at_s, "segments": []}
    steady = np.zeros(len(t), bool)
    for k in range(3):
        seg = (t >= k * SEGMENT_S + SETTLE_S) & (t < (k + 1) * SEGMENT_S)
        steady |= seg
        if seg.sum() < 100:
            out["segments"].append(None)
            continue
        g = summarize(t[seg], a["touch"][seg], a["base_pos"][seg], a["base_quat"][seg])
        gaps = [x for x in diagonal_gaps(g.as_dict()["phase"]) if x is not None]
        out["segments"].append({"speed": g.speed_mps, "diagonal": max(gaps) if gaps else None})
    after = np.zeros(len(t), bool)
    for k in (1, 2):
        after |= (t >= k * SEGMENT_S) & (t < k * SEGMENT_S + SETTLE_S)
    out["joint_after"] = float(speed[after[1:]].max()) if after[1:].any() else None
    out["joint_steady"] = float(speed[steady[1:]].max())
    out["height_after"] = float(height[after].min()) if after.any() else None
    out["height_steady"] = float(height[steady].min())
    return out


def main() -> None:
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.runs.sweep import run_many

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("params", nargs="?", default="{}", help="JSON of CrawlParams changes")
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--fast", type=float, default=0.8, help="stance s of the second segment")
    ap.add_argument("--slow", type=float, default=1.2, help="stance s of the third segment")
    args = ap.parse_args()
    kw = json.loads(args.params)
    for v in (args.fast, args.slow):
        CrawlParams(**{**kw, "stance_s": v})  # exits with the field named on a bad value
    res = run_many([(s, args.fast, args.slow, kw) for s in range(args.seeds)], _run,
                   label="speed changes")  # fmt: skip
    d = CrawlParams().stance_s
    print(f"stance {d:g} s -> {args.fast:g} s at {SEGMENT_S:g} s -> {args.slow:g} s at "
          f"{2 * SEGMENT_S:g} s; per segment: speed m/s (diagonal gap, cycles)")  # fmt: skip
    for r in res:
        segs = "  ".join(
            "-"
            if s is None
            else f"{s['speed']:.3f} ({s['diagonal']:.2f})"
            if s["diagonal"] is not None
            else f"{s['speed']:.3f} (-)"
            for s in r["segments"]
        )
        fell = "no fall" if r["fell_at_s"] is None else f"FELL at {r['fell_at_s']:.1f} s"
        print(f"seed {r['seed']}: {segs} | fastest joint after changes "
              f"{r['joint_after']:.2f} rad/s (steady {r['joint_steady']:.2f}) | torso min after "
              f"{r['height_after']:.3f} m (steady {r['height_steady']:.3f}) | {fell}")  # fmt: skip


if __name__ == "__main__":
    main()
