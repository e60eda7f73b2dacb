"""The posture transitions measured against issue 16's targets, on held-out seeds: writes
docs/results/transitions.md (the table) and docs/results/transitions.json (a summary of every run).
Both directions on iCubGazeboV2_5 and iCubGazeboV2_7, 20 held-out start seeds each on the
nominal physics and 20 held-out randomized-physics draws each (160 short runs, a few minutes
on 2 cores):

    .venv/bin/python experiments/transition_report.py [--scheduler tcp://HOST:PORT]
"""

from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path
from typing import Any

from icub_cpg.analysis.records import strict_json
from icub_cpg.runs.seeds import PHYSICS_SEEDS, holdout
from icub_cpg.runs.sweep import run_many

OUT = Path(__file__).resolve().parent.parent / "docs" / "results"
MODELS = ("iCubGazeboV2_5", "iCubGazeboV2_7")
DIRECTIONS = (("sitting", "all_fours"), ("all_fours", "sitting"))
SEEDS = holdout(20)  # start seeds 20-39, never used to choose a keyframe
DRAWS = PHYSICS_SEEDS[:20]  # randomized physics 1000-1019, never looked at while tuning
MAX_S = 8.0
MAX_SELF_N = 20.0
NEED_NOMINAL = 19
NEED_RANDOM = 18


def job(spec: tuple[str, str, str, int, int | None]) -> dict[str, Any]:
    from icub_cpg.runs.transition import summary, transition_once

    start, end, model, seed, randomize = spec
    out = summary(transition_once(start, end, model=model, seed=seed, randomize=randomize))
    out.update(start=start, end=end, model=model, seed=seed, randomize=randomize)
    if out.get("physics"):
        out["physics"] = small_physics(out["physics"])
    return out


def small_physics(physics: dict[str, Any]) -> dict[str, Any]:
    """A randomized-physics draw without its per-link and per-joint factors (``each``): the
    draw's seed re-creates them (``sim.randomize.draw_physics``); the ranges stay."""
    return {k: ({kk: vv for kk, vv in v.items() if kk != "each"} if isinstance(v, dict) else v)
            for k, v in physics.items()}  # fmt: skip


def meets(r: dict[str, Any]) -> bool:
    """Every target of one run: ends in its posture (band, allowed bodies), in time, no fall,
    self-contacts within the limit."""
    return (bool(r["success"]) and not r["fell"] and r["duration_s"] <= MAX_S
            and r["self_collision_peak_n"] <= MAX_SELF_N)  # fmt: skip


def _key(r: dict[str, Any]) -> tuple[str, str, str, bool]:
    return r["start"], r["end"], r["model"], r["randomize"] is None


def table(results: list[dict[str, Any]]) -> str:
    rows = ["| direction | model | physics | ends in posture, no fall | <= 8 s | self-contact "
            "<= 20 N | all targets | target | duration s (median, max) | self-contact N "
            "(median, max) | most common failure |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for start, end in DIRECTIONS:
        for model in MODELS:
            for physics in ("nominal", "randomized"):
                key = (start, end, model, physics == "nominal")
                rs = [r for r in results if _key(r) == key]
                n = len(rs)
                ok = sum(bool(r["success"]) and not r["fell"] for r in rs)
                fast = sum(r["duration_s"] <= MAX_S for r in rs if r["success"])
                soft = sum(r["self_collision_peak_n"] <= MAX_SELF_N for r in rs)
                allt = sum(meets(r) for r in rs)
                need = NEED_NOMINAL if physics == "nominal" else NEED_RANDOM
                dur = sorted(r["duration_s"] for r in rs)
                sc = sorted(r["self_collision_peak_n"] for r in rs)
                fails = [str(r["failure"]).split(":")[0] for r in rs if r["failure"]]
                common = max(set(fails), key=fails.count) if fails else ""
                rows.append(
                    f"| {start} -> {end} | {model} | {physics} | {ok}/{n} | {fast}/{ok} | "
                    f"{soft}/{n} | **{allt}/{n}** | >= {need} | {dur[n // 2]:.2f}, {dur[-1]:.2f} "
                    f"| {sc[n // 2]:.0f}, {sc[-1]:.0f} | {common} |"
                )
    return "\n".join(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="a running Dask scheduler, tcp://HOST:PORT")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    specs = [(s, e, m, seed, None) for s, e in DIRECTIONS for m in MODELS for seed in SEEDS]
    specs += [(s, e, m, seed, draw) for s, e in DIRECTIONS for m in MODELS
              for seed, draw in zip(SEEDS, DRAWS, strict=True)]  # fmt: skip
    results = run_many(specs, fn=job, workers=args.workers, label="transitions",
                       scheduler=args.scheduler)  # fmt: skip
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True, check=False).stdout.strip()  # fmt: skip
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "transitions.json").write_text(strict_json({"runs": results}, indent=1) + "\n")
    text = f"""# Posture transitions (issue 16): measured

Written by `python experiments/transition_report.py` (commit {commit}); a summary of every
run is in `transitions.json`.  Start seeds {SEEDS[0]}-{SEEDS[-1]} (`runs.seeds.holdout(20)`:
held out, no keyframe was chosen on them; the keyframes were chosen on tuning
seeds 0-19); randomized physics: held-out draws {DRAWS[0]}-{DRAWS[-1]} (`runs.seeds.PHYSICS_SEEDS`;
tuning used draws 0-47), one per start seed.  A run meets the targets when it ends in its
posture (root height in
`sim.robot.POSTURE_BANDS`, only `runs.transition.ALLOWED_ON_FLOOR` bodies on the floor), in
<= {MAX_S:g} s, without a fall, and no robot-robot contact pressed harder than {MAX_SELF_N:g} N.
"ends in posture" counts runs that end there without a fall whatever their time and contacts;
"<= 8 s" is out of those.

{table(results)}
"""
    (OUT / "transitions.md").write_text(text)
    print(json.dumps({"runs": len(results), "meets": sum(meets(r) for r in results)}))


if __name__ == "__main__":
    main()
