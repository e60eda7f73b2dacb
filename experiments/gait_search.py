"""Random search over the crawl parameters and the all-fours posture (how the defaults were found).

Each candidate perturbs the current defaults (``CrawlParams`` and ``POSTURES["all_fours"]``)
by Gaussian steps of ``--scale`` times each range, then crawls in every scenario below; one
JSON line per candidate (parameters, posture, per-scenario summary) goes to ``--out``.  The
defaults of this commit came from rounds of this kind: wide ones over the posture ranges below,
then local ones (scale 0.03-0.06) scored on surviving every scenario, the 60 s heading, the
diagonal phase difference, turning the commanded way and speed.  Runs take ~2-8 s of wall time
each on this 2-core machine (2 processes).

    .venv/bin/python experiments/gait_search.py --candidates 100 --out search.jsonl [--scale 0.05] \
        [--base '{"touchdown_from": 0.3}']
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from dataclasses import asdict
from typing import Any

PARAM_RANGES = {
    "stance_s": (0.45, 1.1), "swing_s": (0.3, 0.6), "step_amplitude": (0.2, 0.45),
    "lift_elbow": (0.3, 1.2), "lift_shoulder_roll": (0.0, 0.5), "lift_hip_roll": (-0.5, 0.0),
    "coupling": (0.6, 2.0), "arm_lead": (0.05, 0.3), "heading_gain": (0.3, 2.0),
    "heading_limit": (0.1, 0.3), "turn_ratio_gain": (-1.2, 0.0), "turn_roll_gain": (-1.0, 0.0),
    "touchdown_from": (0.25, 0.4),
}  # fmt: skip
POSTURE_RANGES = {
    "torso_pitch": (0.0, 0.3), "shoulder_pitch": (-1.0, -0.75), "shoulder_roll": (0.2, 0.55),
    "elbow": (0.15, 0.6), "hip_pitch": (0.95, 1.25), "hip_roll": (0.15, 0.5),
}  # fmt: skip
"""Posture values shared by both sides (``shoulder_pitch`` sets l_ and r_shoulder_pitch)."""
SCENARIOS: list[tuple[int, float, str | None, float, float, dict[str, float]]] = [
    (0, 60.0, None, 0.0, 0.0, {}),  # seed, duration, touch fault, slope deg, push N s, extra
    (1, 60.0, None, 0.0, 0.0, {}),
    (0, 20.0, "left_leg", 0.0, 0.0, {}),
    (0, 30.0, None, 0.0, 0.0, {"turn": 0.3}),
    (0, 30.0, None, 0.0, 0.0, {"turn": -0.3}),
]


def joint_values(posture: dict[str, float]) -> dict[str, float]:
    """Shared posture values as joint names."""
    out = {}
    for key, value in posture.items():
        if key == "torso_pitch":
            out[key] = value
        else:
            out[f"l_{key}"] = out[f"r_{key}"] = value
    return out


def run_job(job: tuple[dict[str, Any], dict[str, float], tuple]) -> dict[str, Any]:
    """One crawl with a posture override (in a worker process)."""
    kw, joints, (seed, duration, fault, slope, push, extra) = job
    from icub_cpg.analysis.gait import phase_apart
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.cli.crawl import crawl_once, summary
    from icub_cpg.robot import icub
    from icub_cpg.sim import model as sim_model
    from icub_cpg.sim.worlds import Flat, Slope

    icub.POSTURES["all_fours"].update(joints)  # placement and controller both use it
    sim_model.ALL_FOURS_POSTURE.update(joints)
    try:
        rec, _ = crawl_once(CrawlParams(**{**kw, **extra}), duration,
                            world=Slope(slope) if slope else Flat(), seed=seed,
                            touch_fault=fault, push_ns=push)  # fmt: skip
    except ValueError as exc:  # e.g. no trunk pitch puts hands and knees on the floor
        return {"error": str(exc)}
    s = summary(rec)

    keys = ("fell", "fell_at_s", "speed_mps", "heading_change_deg", "hands_lead_s")
    out: dict[str, Any] = {k: s[k] for k in keys}
    out["diagonals"] = [
        phase_apart(s["phase"], "left_arm", "right_leg"),
        phase_apart(s["phase"], "right_arm", "left_leg"),
    ]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--candidates", type=int, default=50)
    ap.add_argument("--out", required=True, help="JSON lines, appended")
    ap.add_argument("--scale", type=float, default=0.05, help="step, as a fraction of each range")
    ap.add_argument("--seed", type=int, default=0, help="random seed of the search")
    ap.add_argument("--base", default="{}", help="JSON CrawlParams changes to search around")
    args = ap.parse_args()
    from multiprocessing import get_context

    from tqdm import tqdm

    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import POSTURES

    base_kw = asdict(CrawlParams(**json.loads(args.base)))
    base_posture = {k: POSTURES["all_fours"][k if k == "torso_pitch" else f"l_{k}"]
                    for k in POSTURE_RANGES}  # fmt: skip
    rs = random.Random(args.seed)

    def step(value: float, lo: float, hi: float) -> float:
        return round(min(max(value + rs.gauss(0.0, args.scale * (hi - lo)), lo), hi), 3)

    cands = []
    for _ in range(args.candidates):
        kw = {k: step(base_kw[k], *r) for k, r in PARAM_RANGES.items()}
        posture = {k: step(base_posture[k], *r) for k, r in POSTURE_RANGES.items()}
        cands.append((kw, posture))
    jobs = [(kw, joint_values(p), sc) for kw, p in cands for sc in SCENARIOS]
    with get_context("spawn").Pool(2) as pool, open(args.out, "a") as f:
        res = list(tqdm(pool.imap(run_job, jobs), total=len(jobs), file=sys.stderr))
        n = len(SCENARIOS)
        for i, (kw, posture) in enumerate(cands):
            f.write(json.dumps({"params": kw, "posture": posture,
                                "runs": res[n * i : n * (i + 1)]}) + "\n")  # fmt: skip


if __name__ == "__main__":
    main()
