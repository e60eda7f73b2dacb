"""The drumming measurements, in one run, on held-out seeds: writes docs/results/drumming.md
and docs/results/drumming.json.  The example scores, and the random scores 0-19 (``icub-cpg
drum --random-score K``; drawn, not chosen) with and without the moving tom.  The drumming
was tuned on random scores 100 on (``experiments/drum_tuning.py``); these were run once
before the changes of 2026-12-17, and score 2 was looked at for one cause
(``docs/drumming.md``).  About 5 min on 2 cores (``make report``):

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
    score: str | None = None
    tempo: float | None = None
    random_score: int | None = None
    flags: dict[str, bool] = field(default_factory=dict)
    seed: int = 0
    duration: float = 30.0


def drum_job(job: DrumJob) -> dict[str, Any]:
    """Play one :class:`DrumJob`; its JSON result and the job's label."""
    from icub_cpg.behaviors.score import ScoreError, load_score, random_score
    from icub_cpg.runs.drum import drum_once

    if job.random_score is not None:
        score = random_score(job.random_score)
    else:
        assert job.score is not None
        score = load_score(SCORES / job.score)
    if job.tempo is not None:
        score = replace(score, tempo=job.tempo)
    try:
        run = drum_once(score, job.duration, seed=job.seed, **job.flags)
    except ScoreError as exc:  # refused before playing: the arms would meet
        return {"label": job.label, "seed": job.seed, "refused": str(exc),
                "score": score.as_dict()}  # fmt: skip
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
    kw = {"seed": holdout(1)[0], "duration": duration}
    out += [DrumJob(f"random score {k}", random_score=k, **kw) for k in RANDOM_SCORES]
    out += [DrumJob(f"random score {k}, moving tom", random_score=k,
                    flags={"moving_drums": True}, **kw) for k in RANDOM_SCORES]  # fmt: skip
    return out


RANDOM_SCORES = range(20)
"""The random scores of the report (``--random-score``)."""


def meets(r: dict[str, Any]) -> dict[str, bool]:
    """Issue 18's targets for one run: hits >= 98 %, extra <= 2 %, timing median <= 20 ms and
    p95 <= 50 ms, rim strikes <= 2 % of the strokes, no self-contact above 5 N."""
    n = max(1, r["scheduled"])
    t = r["timing_error_ms"]
    strokes = max(1, r["scheduled"] - r["missed"] + r["extra"] + len(r["rim_hits"]))
    return {
        "hits": r["hit_rate"] is not None and r["hit_rate"] >= 0.98,
        "extra": r["extra"] <= 0.02 * n,
        "timing": t["median"] is not None and t["median"] <= 20.0 and t["p95"] <= 50.0,
        "rim": len(r["rim_hits"]) <= 0.02 * strokes,
        "contact": r["self_contact_peak_n"] <= 5.0,
    }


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
        "a rim; contact: the largest force (N) between two of the robot's bodies (arms, "
        "sticks, trunk); realtime: with two runs at once on two cores.  Random score K: "
        "`icub-cpg drum --random-score K` (`behaviors.score.random_score`); refused: the "
        "score's arms would meet (`behaviors.drum_plan.score_conflicts`), not played.",
        "",
    ]
    rnd = [r for r in results if r["label"].startswith("random score")]
    if rnd:
        lines += ["Issue 18's targets, per run (hits >= 98 %, extra <= 2 %, timing median <= 20 "
                  "ms and p95 <= 50 ms, rim <= 2 % of strokes, contact <= 5 N; moving tom: "
                  "hits >= 95 %):", "",
                  "| runs | n | refused | hits | extra | timing | rim | contact | every target |",
                  "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
        for name, moving in (("random scores", False), ("random scores, moving tom", True)):
            rs = [r for r in rnd if r["label"].endswith("moving tom") == moving]
            if not rs:
                continue
            played = [r for r in rs if "refused" not in r]
            m = [meets(r) for r in played]
            if moving:  # the bar with the tom moved: 95 % of the hits
                for r, x in zip(played, m, strict=True):
                    x["hits"] = r["hit_rate"] is not None and r["hit_rate"] >= 0.95
            cells = [str(sum(x[k] for x in m)) for k in ("hits", "extra", "timing", "rim",
                                                          "contact")]  # fmt: skip
            lines.append(f"| {name} | {len(rs)} | {len(rs) - len(played)} | "
                         f"{' | '.join(cells)} | {sum(all(x.values()) for x in m)} |")  # fmt: skip
        lines.append("")
    lines += [
        "| run | seed | hits | median / p95 / max (ms) | extra | rim | contact (N) | realtime |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        if "refused" in r:
            why = r["refused"].split("cannot play this score: ", 1)[-1]
            lines.append(f"| {r['label']} | {r['seed']} | refused: {why} | | | | | |")
            continue
        t = r["timing_error_ms"]
        heard = r["scheduled"] - r["missed"]
        rate = "-" if r["hit_rate"] is None else f"{100 * r['hit_rate']:.1f} %"
        lines.append(
            f"| {r['label']} | {r['seed']} | {heard}/{r['scheduled']} ({rate}) | "
            f"{_ms(t['median'])} / {_ms(t['p95'])} / {_ms(t['max'])} | {r['extra']} | "
            f"{len(r['rim_hits'])} | {r.get('self_contact_peak_n', 0.0):.1f} | "
            f"{r['realtime_factor']:.1f}x |"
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
