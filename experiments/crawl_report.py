"""Every measurement behind the crawling results, in one run: writes docs/results/crawl.json
and docs/results/crawl.md.  Takes 1-2 min on 2 cores:

    .venv/bin/python experiments/crawl_report.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from icub_cpg.analysis.gait import diagonal_gaps, phase_apart
from icub_cpg.analysis.gait_plots import infant_stats
from icub_cpg.runs.sweep import INFANT_STANCES, SWEEP_RAMP_S, SWEEP_SEEDS, CrawlJob, run_many

OUT = Path(__file__).resolve().parent.parent / "docs" / "results"
SEEDS10 = tuple(range(10))


def _rate(rs: list[dict]) -> dict:
    return {
        "runs": len(rs),
        "falls": sum(r["fell"] for r in rs),
        "distance_m_mean": float(np.mean([r["distance_m"] for r in rs])),
        "distance_m_min": float(np.min([r["distance_m"] for r in rs])),
        "in_trot": sum(_in_trot(r) for r in rs if not r["fell"]),
        "cycle_s_mean": float(np.nanmean([r["cycle_s"] or math.nan for r in rs])),
    }


_PAIRS = {"LA-RL": ("left_arm", "right_leg"), "RA-LL": ("right_arm", "left_leg"),
          "LA-RA": ("left_arm", "right_arm"), "LL-RL": ("left_leg", "right_leg"),
          "LA-LL": ("left_arm", "left_leg"), "RA-RL": ("right_arm", "right_leg")}  # fmt: skip


def _trot(r: dict) -> dict:
    """Phase difference (cycles, 0-0.5) of each limb pair, from the touchdown phases."""
    return {name: phase_apart(r["phase"], a, b) for name, (a, b) in _PAIRS.items()}


def _in_trot(r: dict) -> bool:
    """Both diagonal pairs touch down within 0.1 cycle of each other."""
    return all(d is not None and d <= 0.1 for d in diagonal_gaps(r["phase"]))


def main() -> None:
    jobs, tags = [], []

    def add(tag: str, kw: dict, seed: int, T: float, slope: float = 0.0, fault=None, push=0.0):
        jobs.append(CrawlJob(kw, seed, T, slope, fault, push))
        tags.append(tag)

    for s in (0, 1, 2, 3):
        add("default_60s", {}, s, 60.0)
    for fb in (True, False):
        for s in SEEDS10:
            add(f"slope8_fb{int(fb)}", {"feedback": fb}, s, 20.0, slope=8.0)
            add(f"push3_fb{int(fb)}", {"feedback": fb}, s, 20.0, push=3.0)
            add(f"flat_fb{int(fb)}", {"feedback": fb}, s, 20.0)
    for t in (0.3, -0.3):
        for s in (0, 1, 2, 3):
            add(f"turn{t:+.1f}", {"turn": t}, s, 30.0)
    for limb in ("left_arm", "right_arm", "left_leg", "right_leg"):
        for s in (0, 1):
            add(f"fault_{limb}", {}, s, 30.0, fault=limb)
    for st in INFANT_STANCES:
        for s in SWEEP_SEEDS:
            add(f"speed_{st}", {"stance_s": st, "ramp_s": SWEEP_RAMP_S}, s, 20.0)
    results = run_many(jobs, label="crawl report")
    by: dict[str, list[dict]] = {}
    for tag, r in zip(tags, results, strict=True):
        by.setdefault(tag, []).append(r)
    report = {"runs": by}
    compared = ("slope8", "push3", "flat_fb")
    report["feedback_pays"] = {k: _rate(by[k]) for k in by if k.startswith(compared)}
    report["infant"] = infant_stats([r for k in by if k.startswith("speed_") for r in by[k]])
    report["trot"] = {tag: [_trot(r) for r in by[tag]] for tag in ("default_60s",)}
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "crawl.json").write_text(json.dumps(report, indent=1, default=str))

    def fmt(v):
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return "-"
        return f"{v:.3g}" if isinstance(v, float) else str(v)

    lines = [
        "# Crawling results",
        "",
        "Produced by `.venv/bin/python experiments/crawl_report.py`.",
        "",
        "| runs | seed | distance m | speed m/s | heading deg | fell (s) | duty min | "
        "phase LA/RA/RL vs LL | hands lead s | radius m | rt factor | ctrl share |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for tag, rs in by.items():
        for r in rs:
            duty = [v for v in r["duty_factor"].values() if v is not None]
            ph = "/".join(fmt(r["phase"][k]) for k in ("left_arm", "right_arm", "right_leg"))
            fell = fmt(r["fell_at_s"]) if r["fell"] else "no"
            cells = [tag, r["seed"], fmt(r["distance_m"]), fmt(r["speed_mps"]),
                     fmt(r["heading_change_deg"]), fell, fmt(min(duty) if duty else None), ph,
                     fmt(r["hands_lead_s"]), fmt(r["turning_radius_m"]),
                     fmt(r["realtime_factor"]), fmt(r["controller_share"])]  # fmt: skip
            lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    lines += ["", "## Feedback on vs off (10 seeds, 20 s)", "",
              "In trot: runs whose diagonal pairs both touch down within 0.1 cycle.", "",
              "| condition | falls | mean distance m | in trot | mean cycle s |",
              "|---|---|---|---|---|"]  # fmt: skip
    for k, v in report["feedback_pays"].items():
        trot = f"{v['in_trot']}/{v['runs'] - v['falls']}"
        lines.append(f"| {k} | {v['falls']}/{v['runs']} | {v['distance_m_mean']:.3f} | "
                     f"{trot} | {v['cycle_s_mean']:.2f} |")  # fmt: skip
    lines += ["", "## Trot timing (defaults, 60 s): phase differences in cycles, touchdowns", "",
              "| seed | LA-RL | RA-LL | LA-RA | LL-RL | LA-LL | RA-RL |",
              "|---|---|---|---|---|---|---|"]  # fmt: skip
    for r, tr in zip(by["default_60s"], report["trot"]["default_60s"], strict=True):
        lines.append(f"| {r['seed']} | " + " | ".join(fmt(tr[k]) for k in _PAIRS) + " |")
    lines += ["", "## Infant features (speed sweep)", "", json.dumps(report["infant"], indent=1)]
    (OUT / "crawl.md").write_text("\n".join(lines) + "\n")
    print((OUT / "crawl.md").read_text())


if __name__ == "__main__":
    main()
