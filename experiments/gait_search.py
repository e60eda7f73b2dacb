"""Random search over the crawl parameters and the all-fours posture (how the defaults were found).

Each candidate perturbs a starting point (the current ``CrawlParams`` and
``POSTURES["all_fours"]``, changed by ``--base``, or a candidate of an earlier search with
``--around FILE:LINE``) by Gaussian steps of ``--scale`` times each range, then crawls in
every scenario of the chosen screen; one JSON line per candidate (parameters, posture,
per-scenario summary) goes to ``--out``.  The defaults of this commit came from rounds of
this kind: wide ones over the posture ranges below, then local ones (scale 0.02-0.06)
scored on surviving every scenario, the 60 s heading, the diagonal phase difference,
turning the commanded way and speed.

``--screen quick`` (5 runs per candidate, ~10 s of wall time on this 2-core machine) is the
one the defaults came from; ``--screen wide`` (28 runs, ~25 s when the machine is quiet) adds what
the issue measures: 6 seeds on the flat, left turns on 4 seeds, a 3 N s push with and without
feedback, the 8 deg slope and a 6-run speed sweep.  ``--rank FILE`` prints the candidates
of a wide search that meet every target, and the nearest misses.

    .venv/bin/python experiments/gait_search.py --candidates 100 --out search.jsonl [--scale 0.05] \
        [--base '{"touchdown_from": 0.3}' | --around search.jsonl:17] [--screen wide]
    .venv/bin/python experiments/gait_search.py --rank search.jsonl

With ``--pads facing`` the candidates crawl on the model with the touch pads facing the floor
(``sim.pads``) instead of the legacy pads.
"""

from __future__ import annotations

import argparse
import json
import random
from dataclasses import asdict
from pathlib import Path
from typing import Any

PARAM_RANGES = {
    "stance_s": (0.45, 1.1), "swing_s": (0.3, 0.6), "step_amplitude": (0.2, 0.45),
    "lift_elbow": (0.3, 1.2), "lift_shoulder_roll": (0.0, 0.5), "lift_hip_roll": (-0.5, 0.0),
    "coupling": (0.6, 2.0), "arm_lead": (-0.1, 0.3), "heading_gain": (0.3, 2.0),
    "heading_limit": (0.1, 0.3), "turn_ratio_gain": (-1.2, 1.2), "turn_roll_gain": (-1.0, 1.0),
    "touchdown_from": (0.25, 0.4), "hopf_rate": (25.0, 60.0), "max_stop_s": (0.0, 0.3),
}  # fmt: skip
POSTURE_RANGES = {
    "torso_pitch": (0.0, 0.3), "shoulder_pitch": (-1.0, -0.75), "shoulder_roll": (0.2, 0.55),
    "elbow": (0.15, 0.6), "hip_pitch": (0.95, 1.25), "hip_roll": (0.15, 0.5),
}  # fmt: skip
"""Posture values shared by both sides (``shoulder_pitch`` sets l_ and r_shoulder_pitch)."""
Scenario = tuple[str, tuple[int, float, str | None, float, float, dict[str, Any]]]
SCENARIOS: list[Scenario] = [
    ("flat60", (0, 60.0, None, 0.0, 0.0, {})),  # seed, duration, fault, slope, push N s, extra
    ("flat60", (1, 60.0, None, 0.0, 0.0, {})),
    ("fault", (0, 20.0, "left_leg", 0.0, 0.0, {})),
    ("turn+", (0, 30.0, None, 0.0, 0.0, {"turn": 0.3})),
    ("turn-", (0, 30.0, None, 0.0, 0.0, {"turn": -0.3})),
]
WIDE: list[Scenario] = (
    [("flat60", (s, 60.0, None, 0.0, 0.0, {})) for s in range(6)]
    + [("turn+", (s, 30.0, None, 0.0, 0.0, {"turn": 0.3})) for s in range(4)]
    + [("turn-", (0, 30.0, None, 0.0, 0.0, {"turn": -0.3}))]
    + [("push_fb", (s, 20.0, None, 0.0, 3.0, {})) for s in range(4)]
    + [("push_open", (s, 20.0, None, 0.0, 3.0, {"feedback": False})) for s in range(4)]
    + [("slope_fb", (s, 20.0, None, 8.0, 0.0, {})) for s in range(2)]
    + [("fault", (0, 30.0, "left_leg", 0.0, 0.0, {}))]
    + [("sweep", (s, 20.0, None, 0.0, 0.0, {"stance_s": st, "ramp_s": 3.0}))
       for st in (0.8, 1.0, 1.2) for s in (0, 1)]
)  # fmt: skip


def _mean(d: dict[str, float | None]) -> float:
    vals = [v for v in d.values() if v is not None]
    return sum(vals) / len(vals) if vals else float("nan")


def joint_values(posture: dict[str, float]) -> dict[str, float]:
    """Shared posture values as joint names."""
    out = {}
    for key, value in posture.items():
        if key == "torso_pitch":
            out[key] = value
        else:
            out[f"l_{key}"] = out[f"r_{key}"] = value
    return out


def run_job(job: tuple[dict[str, Any], dict[str, float], tuple, str]) -> dict[str, Any]:
    """One crawl with a posture override (in a worker process) on the ``pads`` touch pads."""
    kw, joints, (seed, duration, fault, slope, push, extra), pads = job
    from icub_cpg.analysis.gait import diagonal_gaps
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import POSTURES
    from icub_cpg.runs.crawl import crawl_once, summary
    from icub_cpg.sim.worlds import Flat, Slope

    posture = {**POSTURES["all_fours"], **joints}  # placement and controller both use it
    try:
        rec, _ = crawl_once(CrawlParams(**{**kw, **extra}), duration,
                            world=Slope(slope) if slope else Flat(), seed=seed,
                            touch_fault=fault, push_ns=push, pads=pads,
                            posture=posture)  # fmt: skip
    except ValueError as exc:  # e.g. no trunk pitch puts hands and knees on the floor
        return {"error": str(exc)}
    s = summary(rec)

    keys = ("fell", "fell_at_s", "speed_mps", "heading_change_deg", "hands_lead_s", "distance_m")
    out: dict[str, Any] = {k: s[k] for k in keys}
    out["stance_mean_s"] = _mean(s["stance_s"])
    out["diagonals"] = diagonal_gaps(s["phase"])
    return out


def rank(path: str) -> list[str]:
    """Lines describing the candidates of a wide search: those meeting every target first."""
    import numpy as np

    rows = []
    for i, line in enumerate(Path(path).read_text().splitlines()):
        runs: dict[str, list[dict[str, Any]]] = {}
        for r in json.loads(line)["runs"]:
            runs.setdefault(r.get("tag", "?"), []).append(r)
        if any(
            k not in runs for k in ("flat60", "turn+", "turn-", "push_fb", "push_open", "sweep")
        ):
            continue
        falls = sum(r["fell"] for k, rs in runs.items() if k != "push_open" for r in rs)
        heading = max(abs(r["heading_change_deg"]) for r in runs["flat60"])
        diag = max(max((d for d in r["diagonals"] if d is not None), default=1.0)
                   for r in runs["flat60"])  # fmt: skip
        turns = all(r["heading_change_deg"] > 5 for r in runs["turn+"]) and all(
            r["heading_change_deg"] < -5 for r in runs["turn-"]
        )
        push = [
            float(np.mean([r["distance_m"] for r in runs[k]])) for k in ("push_fb", "push_open")
        ]
        sw = [r for r in runs["sweep"] if not r["fell"]]
        pearson = float(np.corrcoef([r["speed_mps"] for r in sw],
                                    [r["stance_mean_s"] for r in sw])[0, 1])  # fmt: skip
        ok = falls == 0 and heading <= 10 and diag <= 0.1 and turns and pearson <= -0.9
        ok = ok and push[0] > push[1]
        rows.append((not ok, falls, diag, i, f"{path}:{i} {'MEETS ALL' if ok else 'misses'}: "
                     f"falls {falls}, |heading| <= {heading:.1f} deg, diagonals <= {diag:.3f}, "
                     f"turns {'ok' if turns else 'wrong'}, sweep r {pearson:+.2f}, "
                     f"push {push[0]:.2f} m (open loop {push[1]:.2f})"))  # fmt: skip
    return [r[-1] for r in sorted(rows)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rank", metavar="FILE", help="rank the candidates of a wide search")
    ap.add_argument("--candidates", type=int, default=50)
    ap.add_argument("--out", help="JSON lines, appended")
    ap.add_argument("--scale", type=float, default=0.05, help="step, as a fraction of each range")
    ap.add_argument("--seed", type=int, default=0, help="random seed of the search")
    ap.add_argument("--base", default="{}", help="JSON CrawlParams changes to search around")
    ap.add_argument("--around", metavar="FILE:LINE", help="search around an earlier candidate")
    ap.add_argument("--screen", choices=("quick", "wide"), default="quick")
    ap.add_argument("--scheduler", help="a running Dask scheduler (default: a local cluster)")
    ap.add_argument("--pads", choices=("legacy", "facing"), default="legacy",
                    help="touch pad build of the model (default: legacy)")  # fmt: skip
    args = ap.parse_args()
    if args.rank:
        print("\n".join(rank(args.rank)[:20]))
        return
    if not args.out:
        ap.error("--out is required (or --rank FILE)")

    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import POSTURES
    from icub_cpg.runs.sweep import run_many

    base_kw = asdict(CrawlParams(**json.loads(args.base)))
    base_posture = {k: POSTURES["all_fours"][k if k == "torso_pitch" else f"l_{k}"]
                    for k in POSTURE_RANGES}  # fmt: skip
    if args.around:
        file, _, line = args.around.rpartition(":")
        start = json.loads(Path(file).read_text().splitlines()[int(line)])
        base_kw.update(start["params"])
        base_posture.update(start["posture"])
    rs = random.Random(args.seed)

    def step(value: float, lo: float, hi: float) -> float:
        return round(min(max(value + rs.gauss(0.0, args.scale * (hi - lo)), lo), hi), 3)

    cands = []
    for _ in range(args.candidates):
        kw = {k: step(base_kw[k], *r) for k, r in PARAM_RANGES.items()}
        posture = {k: step(base_posture[k], *r) for k, r in POSTURE_RANGES.items()}
        cands.append((kw, posture))
    screen = WIDE if args.screen == "wide" else SCENARIOS
    jobs = [(kw, joint_values(p), sc, args.pads) for kw, p in cands for _, sc in screen]
    res = run_many(jobs, run_job, label="gait search", scheduler=args.scheduler)
    with open(args.out, "a") as f:
        n = len(screen)
        for i, (kw, posture) in enumerate(cands):
            runs = [{"tag": tag, **r} for (tag, _), r in zip(screen, res[n * i : n * (i + 1)],
                                                           strict=True)]  # fmt: skip
            f.write(json.dumps({"params": kw, "posture": posture, "runs": runs}) + "\n")


if __name__ == "__main__":
    main()
