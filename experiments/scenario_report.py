"""The scenario's navigation measured on held-out layouts and seeds: writes
docs/results/scenario.md and docs/results/scenario.json.

30 random layouts (layout seeds 1000-1029, start seeds 21-50) on nominal physics, the same 30
on randomized physics (draws 1000-1029), the two local-minimum layouts and the issue's example
(start seeds 21-23).  The navigation's constants were chosen on the three example layouts with
start seed 20 and on the planar stand-in; no random layout was looked at before this report.

    PYTHONPATH=src .venv/bin/python experiments/scenario_report.py [--n 30] [--workers 2]
        [--scheduler tcp://HOST:PORT]
"""

from __future__ import annotations

import argparse
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from icub_cpg.analysis.records import plain, strict_json
from icub_cpg.runs.sweep import run_many

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "results"
LAYOUTS = ROOT / "examples" / "layouts"
LAYOUT_SEED0 = 1000
"""First held-out random layout seed (layout draws 0-999 are for tuning)."""
START_SEED0 = 21
"""First start seed of the report (held out: ``runs.seeds.HOLDOUT_SEEDS``; 20 was used while
choosing the constants)."""


@dataclass(frozen=True)
class ScenarioJob:
    """One scenario run: a label, a layout file or a random-layout seed, the start seed, a
    seed of randomized physics (None: nominal)."""

    label: str
    layout_file: str | None = None
    layout_seed: int | None = None
    seed: int = 0
    randomize: int | None = None


def scenario_job(job: ScenarioJob) -> dict[str, Any]:
    """Run one :class:`ScenarioJob`; its JSON result with the job's fields."""
    from icub_cpg.runs.layout import load_layout, on_line, random_layout
    from icub_cpg.runs.scenario import run_scenario

    if job.layout_file is not None:
        layout = load_layout(LAYOUTS / job.layout_file)
    else:
        assert job.layout_seed is not None
        layout = random_layout(job.layout_seed)
    run = run_scenario(layout, seed=job.seed, randomize=job.randomize)
    return {"label": job.label, "layout_file": job.layout_file, "layout_seed": job.layout_seed,
            "seed": job.seed, "randomize": job.randomize, "obstacles": len(layout.obstacles),
            "on_line": on_line(layout), **plain(run.result)}  # fmt: skip


def jobs(n: int) -> list[ScenarioJob]:
    """Every run of the report."""
    out = []
    for k in range(n):
        out.append(ScenarioJob("random", layout_seed=LAYOUT_SEED0 + k, seed=START_SEED0 + k))
    for k in range(n):
        out.append(ScenarioJob("random, randomized physics", layout_seed=LAYOUT_SEED0 + k,
                               seed=START_SEED0 + k, randomize=1000 + k))  # fmt: skip
    for k, f in enumerate(("narrow_gap.yaml", "wall_of_three.yaml", "issue.yaml")):
        out.append(ScenarioJob(f.removesuffix(".yaml"), layout_file=f, seed=START_SEED0 + k))
    return out


def _median(xs: list[float]) -> float | None:
    return statistics.median(xs) if xs else None


def _fmt(v: object, digits: int = 3) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def arrive_time(r: dict[str, Any]) -> float:
    """When the crawl had stopped within reach (s): the reach phase's start, else the end."""
    for p in r["phases"]:
        if p["name"] == "reach" and p["start_s"] is not None:
            return float(p["start_s"])
    return float(r["time_s"])


def summarize(rows: list[dict[str, Any]], label: str) -> dict[str, Any]:
    """Counts and medians of the rows with ``label``."""
    rs = [r for r in rows if r["label"] == label]
    arrived = [r for r in rs if r["arrived"]]
    return {
        "label": label,
        "runs": len(rs),
        "on_line": sum(r["on_line"] for r in rs),
        "arrived": len(arrived),
        "success": sum(r["success"] for r in rs),
        "reached": sum(r["reached"] for r in rs),
        "final_distance_median_m": _median([r["final_distance_m"] for r in arrived]),
        "no_collision": sum(r["collisions"] == 0 for r in rs),
        "fell": sum(r["fell"] for r in rs),
        "map_error_median_m": _median(
            [r["map_error_m"] for r in rs if r["map_error_m"] is not None]
        ),
        "time_to_arrive_median_s": _median([arrive_time(r) for r in arrived]),
        "time_to_arrive_max_s": max((arrive_time(r) for r in arrived), default=None),
        "realtime_median": _median([r["realtime_factor"] for r in rs]),
        "toy_contact_runs": sum(r["toy_contacts"] > 0 for r in rs),
    }


def write(rows: list[dict[str, Any]], n: int) -> None:
    """docs/results/scenario.md and .json."""
    labels = ["random", "random, randomized physics", "narrow_gap", "wall_of_three", "issue"]
    sums = [summarize(rows, lab) for lab in labels]
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "scenario.json").write_text(strict_json({"summary": sums, "runs": rows}) + "\n")
    lines = [
        "# Scenario: crawl to the toy around the obstacles the robot sees",
        "",
        "Written by `PYTHONPATH=src .venv/bin/python experiments/scenario_report.py` "
        f"(n = {n}); the runs are in `scenario.json`.",
        f"Random layouts: layout seeds {LAYOUT_SEED0}-{LAYOUT_SEED0 + n - 1}, start seeds "
        f"{START_SEED0}-{START_SEED0 + n - 1} (held out); randomized physics: draws "
        f"1000-{999 + n}.  The example layouts: start seeds {START_SEED0}-{START_SEED0 + 2} "
        "(the issue's room with start seed 21 was looked at while the reach was made: "
        "`behaviors.scenario.FACING_BLENDS`; the random layouts and draws were not).",
        "",
        "Every run starts sitting: the side-sit transition onto all fours is its first phase.  "
        "`success` needs the reach (tried after the stop: `reached`: the robot found its palm "
        "on the toy and, from the physics, the palm was within 2 cm of the toy's box then) and "
        "the sitting down after it, without a fall; palm to toy: `final_distance_m` (the nearer "
        "palm site to the toy's box, from the physics, when the reach found the palm on the toy "
        "or ended) of the runs that arrived; `arrived`: the robot got onto "
        "all fours, the crawl stopped, not fallen, with the toy's footprint within 0.25 m of a "
        "shoulder and ahead of it (from the physics).  Collisions: robot-obstacle contact "
        "events from the physics; toy contacts (the hands touching the toy) are counted apart. "
        "Map error: the median over the mapped objects of |mapped - true| at the end of a run, "
        "then the median over runs.  Realtime: simulated s per wall s, vision on, two runs at "
        "once on the 2 cores (shared with other work).",
        "",
        "| runs | n | obstacle on the line | arrived | reached | success | palm to toy, median "
        "(m) | no collision | fell | map error (m) | time to arrive, median / max (s) | "
        "realtime | toy touched |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in sums:
        lines.append(
            f"| {s['label']} | {s['runs']} | {s['on_line']} | {s['arrived']} | "
            f"{s['reached']} | {s['success']} | {_fmt(s['final_distance_median_m'])} | "
            f"{s['no_collision']} | {s['fell']} | {_fmt(s['map_error_median_m'])} | "
            f"{_fmt(s['time_to_arrive_median_s'])} / {_fmt(s['time_to_arrive_max_s'])} | "
            f"{_fmt(s['realtime_median'])} | {s['toy_contact_runs']} |"
        )
    lines += ["", "## Every run", "",
              "| runs | layout | seed | obstacles | arrived | reached | success | palm to toy (m) "
              "| collisions | fell | time (s) | map error (m) | failure |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows:
        lay = r["layout_file"] or r["layout_seed"]
        lines.append(
            f"| {r['label']} | {lay} | {r['seed']} | {r['obstacles']} | {r['arrived']} | "
            f"{r['reached']} | {r['success']} | {_fmt(r['final_distance_m'])} | "
            f"{r['collisions']} | {r['fell']} | {_fmt(r['time_s'])} | "
            f"{_fmt(r['map_error_m'])} | {r['failure'] or ''} |"
        )
    (OUT / "scenario.md").write_text("\n".join(lines) + "\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=30, help="random layouts (default 30)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scheduler", help="a running Dask scheduler, tcp://HOST:PORT")
    args = ap.parse_args()
    rows = run_many(jobs(args.n), scenario_job, workers=args.workers, label="scenario",
                    scheduler=args.scheduler)  # fmt: skip
    write(rows, args.n)
    print(f"wrote {OUT / 'scenario.md'}")


if __name__ == "__main__":
    main()
