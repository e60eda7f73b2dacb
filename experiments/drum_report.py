"""The drumming measurements, in one run, on held-out seeds: writes docs/results/drumming.md
and docs/results/drumming.json.  About 2 min on 2 cores (``make report``):

    .venv/bin/python experiments/drum_report.py [--duration 30] [--scheduler tcp://HOST:PORT]
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from icub_cpg.analysis.records import plain, strict_json
from icub_cpg.runs.seeds import TUNING_SEEDS, holdout
from icub_cpg.runs.sweep import run_many

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "results"
SCORES = ROOT / "examples" / "scores"


@dataclass(frozen=True)
class DrumJob:
    """One drum run: a label, a score file, a tempo to play it at instead (beats/s), flags."""

    label: str
    score: str
    tempo: float | None = None
    flags: dict[str, bool] = field(default_factory=dict)
    seed: int = 0
    duration: float = 30.0


def drum_job(job: DrumJob) -> dict[str, Any]:
    """Play one :class:`DrumJob`; its JSON result and the job's label."""
    from icub_cpg.behaviors.score import load_score
    from icub_cpg.runs.drum import drum_once

    score = load_score(SCORES / job.score)
    if job.tempo is not None:
        score = replace(score, tempo=job.tempo)
    run = drum_once(score, job.duration, seed=job.seed, **job.flags)
    return {"label": job.label, "seed": job.seed, **plain(run.result)}


def jobs(duration: float) -> list[DrumJob]:
    """Every run of the report."""
    out = []
    for seed in holdout(2):
        kw = {"seed": seed, "duration": duration}
        out += [
            DrumJob("basic.yaml", "basic.yaml", **kw),
            DrumJob("basic.yaml at 1.0 beats/s", "basic.yaml", tempo=1.0, **kw),
            DrumJob("basic.yaml at 2.0 beats/s", "basic.yaml", tempo=2.0, **kw),
            DrumJob("issue.yaml", "issue.yaml", **kw),
            DrumJob("moving tom", "basic.yaml", flags={"moving_drums": True}, **kw),
            DrumJob(
                "moving tom, no vision",
                "basic.yaml",
                flags={"moving_drums": True, "vision": False},
                **kw,
            ),
            DrumJob("no feedback", "basic.yaml", flags={"feedback": False}, **kw),
        ]
    return out


def _ms(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f}"


def markdown(results: list[dict[str, Any]], duration: float) -> str:
    """docs/results/drumming.md."""
    seeds = sorted({r["seed"] for r in results})
    lines = [
        "# Drumming results",
        "",
        "Written by `make report` (`.venv/bin/python experiments/drum_report.py`); do not edit.",
        f"{duration:g} s per run, seeds {', '.join(map(str, seeds))}, held out (the tuning "
        f"seeds are {TUNING_SEEDS[0]}-{TUNING_SEEDS[-1]}, `icub_cpg.runs.seeds`). Timing "
        "error: hit time minus scheduled time; extra: hits no beat asked for; rim: strikes on "
        "a rim; realtime: with two runs at once on two cores.",
        "",
        "| run | seed | hits | median / p95 / max (ms) | extra | rim | realtime |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in results:
        t = r["timing_error_ms"]
        heard = r["scheduled"] - r["missed"]
        rate = "-" if r["hit_rate"] is None else f"{100 * r['hit_rate']:.1f} %"
        lines.append(
            f"| {r['label']} | {r['seed']} | {heard}/{r['scheduled']} ({rate}) | "
            f"{_ms(t['median'])} / {_ms(t['p95'])} / {_ms(t['max'])} | {r['extra']} | "
            f"{len(r['rim_hits'])} | {r['realtime_factor']:.1f}x |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--duration", type=float, default=30.0, help="seconds per run (default 30)")
    ap.add_argument("--scheduler", help="a running Dask scheduler (default: a local cluster)")
    args = ap.parse_args(argv)
    results = run_many(jobs(args.duration), drum_job, label="drum report",
                       scheduler=args.scheduler)  # fmt: skip
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "drumming.json").write_text(strict_json({"runs": results}, indent=1) + "\n")
    (OUT / "drumming.md").write_text(markdown(results, args.duration))
    print((OUT / "drumming.md").read_text())


if __name__ == "__main__":
    main()
