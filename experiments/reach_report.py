"""The reaching measurements of issue 16, on held-out seeds: writes docs/results/reaching.md
and docs/results/reaching.json.  A few minutes on 2 cores:

    .venv/bin/python experiments/reach_report.py [--workers 2] [--scheduler tcp://HOST:PORT]

Targets are sampled (seeded by ``TARGET_SEED``) relative to the reaching hand: seated, in
front of the chest at ``SIT_DISTANCE_M`` from the shoulder; on all fours, floor marks
``FLOOR_AHEAD_M`` ahead of the palm, up to ``FLOOR_ASIDE_M`` to either side.  Each run has its
own held-out start seed (``runs.seeds.holdout``); no constant of the reach manager was chosen
on these seeds or these targets (the constants were set on tuning seed 0 and hand-picked
targets).
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from icub_cpg.analysis.records import plain, strict_json
from icub_cpg.runs.seeds import holdout
from icub_cpg.runs.sweep import run_many

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "results"

TARGET_SEED = 16
"""Seed of the sampled targets (the issue's number)."""
N_TARGETS = 50
SIT_DISTANCE_M = (0.15, 0.35)
"""Seated targets: distance from the reaching shoulder (m)."""
SIT_AZIMUTH = (-0.3, 0.6)
"""Seated targets: direction about the vertical from straight ahead (rad), positive towards
the body's midline (mirrored for the right hand)."""
SIT_ELEVATION = (-0.5, 0.3)
"""Seated targets: elevation from the shoulder's height (rad)."""
FLOOR_AHEAD_M = (0.1, 0.3)
"""All fours: how far ahead of the palm a mark lies (m)."""
FLOOR_ASIDE_M = 0.05
"""All fours: largest sideways offset of a mark from the palm (m), either side."""
DURATION_S = 4.0
TIME_LIMIT_S = 3.0
"""A reach counts when the palm is within the tolerance by this time and at the end."""
SPEED_MPS = 0.05
"""The moving targets' speed (m/s)."""


@dataclass(frozen=True)
class ReachJob:
    """One reach: a label, where the target is (start frame, m), the hand, posture, etc."""

    label: str
    posture: str
    hand: str
    seed: int
    target: tuple[float, float, float] | None = None
    sample: tuple[float, float, float] | None = None  # relative sample, resolved in the job
    moving: tuple[float, float] | None = None
    duration: float = DURATION_S


def _start_points(posture: str, seed: int, hand: str) -> tuple[np.ndarray, np.ndarray]:
    """The shoulder and the palm of ``hand`` at the start (start frame, m)."""
    from icub_cpg.behaviors.reach import start_frame, to_start
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot(posture=posture, seed=seed)
    r = robot.read()
    frame = start_frame(r.base_pos, r.base_quat)
    side = hand[0]
    shoulder = robot.data.body(f"{side}_shoulder_1").xpos.copy()
    return to_start(frame, shoulder), to_start(frame, robot.palm_position(hand))


def resolve(job: ReachJob) -> tuple[float, float, float]:
    """The job's target: given, or its relative sample placed on this start."""
    if job.target is not None:
        return job.target
    assert job.sample is not None
    shoulder, palm = _start_points(job.posture, job.seed, job.hand)
    mirror = 1.0 if job.hand == "left" else -1.0
    if job.posture == "sitting":
        dist, az, el = job.sample
        az = -mirror * az  # towards the midline
        off = dist * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az),
                               math.sin(el)])  # fmt: skip
        return tuple(float(v) for v in shoulder + off)  # type: ignore[return-value]
    ahead, aside, _ = job.sample
    return (float(palm[0] + ahead), float(palm[1] + aside), 0.0)


def reach_job(job: ReachJob) -> dict[str, Any]:
    """Run one :class:`ReachJob`; its JSON summary with the job's description."""
    from icub_cpg.runs.reach import reach_once

    target = resolve(job)
    run = reach_once(target, hand=job.hand, posture=job.posture, moving=job.moving,
                     duration=job.duration, seed=job.seed)  # fmt: skip
    s = plain(run.summary)
    t = s.get("time_to_reach_s")
    s["counts"] = bool(s["reached"] and not s["fell"] and t is not None and t <= TIME_LIMIT_S)
    return {"label": job.label, "posture": job.posture, "seed": job.seed,
            "target": list(target), "moving": job.moving, **s}  # fmt: skip


def jobs() -> list[ReachJob]:
    """Every run of the report."""
    rng = np.random.default_rng(TARGET_SEED)
    seeds = iter(holdout(80))
    out: list[ReachJob] = []
    for _ in range(N_TARGETS):
        hand = str(rng.choice(["left", "right"]))
        sample = (rng.uniform(*SIT_DISTANCE_M), rng.uniform(*SIT_AZIMUTH),
                  rng.uniform(*SIT_ELEVATION))  # fmt: skip
        out.append(ReachJob("seated workspace", "sitting", hand, next(seeds), sample=sample))
    seeds = iter(holdout(80))  # all fours: the same held-out seeds, another posture
    for _ in range(N_TARGETS):
        hand = str(rng.choice(["left", "right"]))
        sample = (rng.uniform(*FLOOR_AHEAD_M), rng.uniform(-FLOOR_ASIDE_M, FLOOR_ASIDE_M), 0.0)
        out.append(ReachJob("floor marks on all fours", "all_fours", hand, next(seeds),
                            sample=sample))  # fmt: skip
    moving = holdout(5, first=50)
    for k, seed in enumerate(moving):
        y = 0.1 if k % 2 == 0 else -0.1
        hand = "left" if y > 0 else "right"
        v = (0.0, -math.copysign(SPEED_MPS, y))
        out.append(ReachJob("moving 5 cm/s in front of the seated robot", "sitting", hand, seed,
                            target=(0.25, y, 0.35), moving=v))  # fmt: skip
    for seed in holdout(3, first=55):
        out.append(ReachJob("moving 5 cm/s on the floor, all fours", "all_fours", "left", seed,
                            sample=(0.15, 0.0, 0.0), moving=(0.0, -SPEED_MPS)))  # fmt: skip
    for seed in holdout(3, first=60):
        out.append(ReachJob("unreachable, seated", "sitting", "auto", seed,
                            target=(0.9, 0.1, 0.35)))  # fmt: skip
        out.append(ReachJob("unreachable, all fours", "all_fours", "auto", seed,
                            target=(1.2, 0.2, 0.0)))  # fmt: skip
    return out


def _fmt(v: Any, digits: int = 3) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def write(results: list[dict[str, Any]], command: str) -> str:
    """docs/results/reaching.md's text."""
    lines = [
        "# Reaching (issue 16): measured",
        "",
        f"Written by `{command}`.  Each run has its own",
        "**held-out** start seed (`runs.seeds.holdout`: seeds 20-99, which no choice looked at);",
        f"the targets are sampled with seed {TARGET_SEED} and were not seen while the reach",
        "constants were set (on tuning seed 0 and hand-picked targets).  A target counts",
        f"when the simulated palm is within 2 cm of it by {TIME_LIMIT_S:g} s and at the end of",
        f"the {DURATION_S:g} s run, without a fall.  Seated targets: {SIT_DISTANCE_M[0]}-"
        f"{SIT_DISTANCE_M[1]} m from the shoulder, {SIT_AZIMUTH[0]}..{SIT_AZIMUTH[1]} rad about",
        f"the vertical (towards the midline), {SIT_ELEVATION[0]}..{SIT_ELEVATION[1]} rad of",
        f"elevation; all fours: floor marks {FLOOR_AHEAD_M[0]}-{FLOOR_AHEAD_M[1]} m ahead of the",
        f"palm, up to {FLOOR_ASIDE_M} m aside; the hand drawn at random.",
        "",
        "## Summary",
        "",
        "| case | runs | within 2 cm in <= 3 s, no fall | fell | median final error (m) "
        "| median time to reach (s) | median tracking error (m) | target of the issue |",
        "|---|---|---|---|---|---|---|---|",
    ]
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        groups.setdefault(r["label"], []).append(r)
    wants = {
        "seated workspace": ">= 95 % within 2 cm in <= 3 s, no fall",
        "floor marks on all fours": ">= 95 % within 2 cm in <= 3 s, no fall",
        "moving 5 cm/s in front of the seated robot": "median tracking error <= 3 cm",
        "moving 5 cm/s on the floor, all fours": "median tracking error <= 3 cm",
        "unreachable, seated": "reached false, closest point, no fall",
        "unreachable, all fours": "reached false, closest point, no fall",
    }
    for label, rs in groups.items():
        ok = sum(r["counts"] for r in rs)
        fell = sum(r["fell"] for r in rs)
        errs = [r["final_error_m"] for r in rs if r["final_error_m"] is not None]
        times = [r["time_to_reach_s"] for r in rs if r["time_to_reach_s"] is not None]
        track = [r["tracking_error_m"] for r in rs if r["tracking_error_m"] is not None]
        lines.append(
            f"| {label} | {len(rs)} | {ok} ({100 * ok / len(rs):.0f} %) | {fell} | "
            f"{_fmt(float(np.median(errs)) if errs else None)} | "
            f"{_fmt(float(np.median(times)) if times else None, 2)} | "
            f"{_fmt(float(np.median(track)) if track else None)} | {wants.get(label, '')} |"
        )
    lines += [
        "",
        "What falls short (read from the rows below): seated, 10 of 50 targets end 2-19 cm off,",
        "7 of them with the right hand, 6 of them low (z 0.21-0.26 m, over the thighs).  On all",
        "fours the reaching arm moves alone, the body held: no floor mark 0.1-0.3 m ahead of the",
        "palm is within the arm's reach (it touches the floor no farther ahead than where the",
        "palm rests, docs/results/all-fours-lean.md), so every floor mark, moving or not, ends",
        "reached false with the closest point the arm reaches, and no run falls.  Unreachable",
        "targets give reached false, the closest point and no fall in both postures.",
    ]
    lines += ["", "## Moving and unreachable targets", "",
              "| case | seed | target (m) | hand | tracking error (m) | final error (m) | "
              "reached | closest point (m) | fell |",
              "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in results:
        if r["label"].startswith(("moving", "unreachable")):
            cp = r.get("closest_point")
            lines.append(
                f"| {r['label']} | {r['seed']} | {', '.join(f'{v:.2f}' for v in r['target'])} "
                f"| {r['hand']} | {_fmt(r['tracking_error_m'])} | {_fmt(r['final_error_m'])} "
                f"| {r['reached']} | {', '.join(f'{v:.2f}' for v in cp) if cp else '-'} "
                f"| {r['fell']} |"
            )
    lines += ["", "## Every workspace target", "",
              "| case | seed | hand | target (m) | final error (m) | time to reach (s) | fell "
              "| counts |", "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in results:
        if r["label"] in ("seated workspace", "floor marks on all fours"):
            lines.append(
                f"| {r['label']} | {r['seed']} | {r['hand']} | "
                f"{', '.join(f'{v:.3f}' for v in r['target'])} | {_fmt(r['final_error_m'])} | "
                f"{_fmt(r['time_to_reach_s'], 2)} | {r['fell']} | {r['counts']} |"
            )
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--from-json", action="store_true",
                    help="rewrite reaching.md from reaching.json without running")  # fmt: skip
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if args.from_json:
        import json

        results = json.loads((OUT / "reaching.json").read_text())["runs"]
    else:
        results = run_many(jobs(), reach_job, workers=args.workers, label="reaches",
                           scheduler=args.scheduler)  # fmt: skip
        (OUT / "reaching.json").write_text(strict_json({"runs": results}, indent=1) + "\n")
    command = "python experiments/reach_report.py"
    (OUT / "reaching.md").write_text(write(results, command))
    print(f"wrote {OUT / 'reaching.md'}")


if __name__ == "__main__":
    main()
