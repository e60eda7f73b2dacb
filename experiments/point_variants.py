"""Score variants of a search's best candidate on the probe screen, as the search would.

    .venv/bin/python experiments/point_variants.py docs/results/search/2026-12-17-probes.jsonl \\
        '{"lead0.1": {"params": {"arm_lead": 0.1}}, "ankle0.2": {"posture": {"ankle_pitch": 0.2}}}'

Each variant is the best line of the JSON-lines file with some ``params`` / ``posture`` values
changed; it crawls the screen of ``icub-cpg search --physics-seeds 4 --seeds 1 --duration 30
--drift-seeds 2 --slope-seeds 1 --stance-probe`` (tuning seeds only) and is scored by
``runs.search.objective``; the unchanged best point is scored too ("best").  Prints one line
of terms per variant and each run's worse diagonal gap and hands lead.
"""

from __future__ import annotations

import argparse
import json

from icub_cpg.runs import search as S
from icub_cpg.runs.sweep import run_many


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("jsonl", help="a search's output file")
    ap.add_argument("variants", help='JSON: {name: {"params": {...}, "posture": {...}}}')
    args = ap.parse_args()
    best = max(S.read_lines(args.jsonl), key=lambda x: x["objective"])
    screen = S.Screen.first(4, 1, 30.0, drift_seeds=2, slope_seeds=1, stance_probe=True)
    points = [("best", {g: dict(best[g]) for g in S.SPACE})]
    for name, ch in json.loads(args.variants).items():
        points.append((name, {g: {**best[g], **ch.get(g, {})} for g in S.SPACE}))
    jobs = [job for _, p in points for job in screen.jobs(p)]
    results = run_many(jobs, S.search_job, label="variants")
    n, kinds = len(screen), screen.kinds()
    for i, (name, _) in enumerate(points):
        runs = [
            S.run_record(r, k) for r, k in zip(results[i * n : (i + 1) * n], kinds, strict=True)
        ]
        value, terms = S.objective(runs)
        shown = {k: round(v, 3) if isinstance(v, float) else v for k, v in terms.items()}
        print(f"{name}: objective {value:+.3f} {shown}")
        gaps = [max(0.5 if g is None else g for g in r["diagonals"]) for r in runs]
        leads = [None if r["hands_lead_s"] is None else round(r["hands_lead_s"], 3) for r in runs]
        print(f"    worse diagonal gap {[round(g, 2) for g in gaps]}; hands lead s {leads}")


if __name__ == "__main__":
    main()
