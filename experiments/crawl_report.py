"""Every measurement behind the crawling results, in one run, on held-out seeds: writes
docs/results/crawl.json and docs/results/crawl.md (the targets table first, then every run).
About 5 min on 2 cores (``make report``):

    .venv/bin/python experiments/crawl_report.py [--scheduler tcp://HOST:PORT]
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from icub_cpg.analysis.gait import diagonal_gaps, phase_apart
from icub_cpg.analysis.gait_plots import infant_stats
from icub_cpg.analysis.records import plain, strict_json
from icub_cpg.runs.seeds import PHYSICS_SEEDS, TUNING_SEEDS, holdout
from icub_cpg.runs.sweep import INFANT_STANCES, SWEEP_RAMP_S, CrawlJob, run_many

OUT = Path(__file__).resolve().parent.parent / "docs" / "results"
LONG = holdout(8)  # the 60 s runs on the flat
PAIRED = holdout(10, first=8)  # feedback on and off, slope / push / flat
FEW = holdout(4, first=18)  # turns, touch faults (2 of them), the speed sweep
# and the randomized-physics runs: one per draw of runs.seeds.PHYSICS_SEEDS
PAIRS = {"LA-RL": ("left_arm", "right_leg"), "RA-LL": ("right_arm", "left_leg"),
         "LA-RA": ("left_arm", "right_arm"), "LL-RL": ("left_leg", "right_leg"),
         "LA-LL": ("left_arm", "left_leg"), "RA-RL": ("right_arm", "right_leg")}  # fmt: skip
Run = dict[str, Any]
STEER_LEVELS = tuple(k / 8 for k in range(-8, 9))
"""Turn inputs of the steering rows: -1 to 1 in steps of 1/8."""
STEER_S = 20.0
"""Duration (s) of a steering run; the turn is eased in from 3 to 5 s (``TURN_START_S``)."""
STEER_DRAWS = 10
"""Randomized-physics draws (the last of ``PHYSICS_SEEDS``) crawled at full left and right."""
FRICTION_BINS = ((0.5, 0.8), (0.8, 1.2), (1.2, 1.5))
"""Floor friction factors the randomized runs are grouped by."""


def jobs() -> tuple[list[CrawlJob], list[str]]:
    """Every run of the report and its group tag."""
    out: list[tuple[str, CrawlJob]] = []
    out += [("flat_60s", CrawlJob({}, s, 60.0)) for s in LONG]
    for fb in (True, False):
        for s in PAIRED:
            out.append((f"slope8_fb{int(fb)}", CrawlJob({"feedback": fb}, s, 20.0, 8.0)))
            out.append((f"push3_fb{int(fb)}", CrawlJob({"feedback": fb}, s, 20.0, push_ns=3.0)))
            out.append((f"flat_fb{int(fb)}", CrawlJob({"feedback": fb}, s, 20.0)))
    out += [("drift_60s", CrawlJob({"heading_gain": 0.0}, s, 60.0)) for s in LONG]
    out += [(f"steer{u:+.3f}", CrawlJob({"turn": u}, FEW[0], STEER_S)) for u in STEER_LEVELS]
    out += [(f"steer_random{u:+.0f}", CrawlJob({"turn": u}, s, STEER_S, randomize=r))
            for u in (1.0, -1.0)
            for s, r in zip(FEW * 3, PHYSICS_SEEDS[-STEER_DRAWS:], strict=False)]  # fmt: skip
    for limb in ("left_arm", "right_arm", "left_leg", "right_leg"):
        out += [(f"fault_{limb}", CrawlJob({}, s, 30.0, touch_fault=limb)) for s in FEW[:2]]
    for st in INFANT_STANCES:
        kw = {"stance_s": st, "ramp_s": SWEEP_RAMP_S}
        out += [(f"speed_{st}", CrawlJob(kw, s, 20.0)) for s in FEW]
    start = holdout(len(PHYSICS_SEEDS))  # a start seed per physics draw
    out += [("randomized_60s", CrawlJob({}, s, 60.0, randomize=r))
            for s, r in zip(start, PHYSICS_SEEDS, strict=True)]  # fmt: skip
    return [j for _, j in out], [t for t, _ in out]


def steer_rate(r: Run) -> float:
    """A steering run's mean heading rate (deg/s) while turning: its heading change over the
    run less the first 4 s (the turn starts at 3 s and is full at 5 s)."""
    return r["heading_change_deg"] / (STEER_S - 4.0)


def in_trot(r: Run) -> bool:
    """Both diagonal pairs touch down within 0.1 cycle of each other."""
    return all(d is not None and d <= 0.1 for d in diagonal_gaps(r["phase"]))


def _span(values: list[float], unit: str = "", decimals: int = 3) -> str:
    vals = [v for v in values if v is not None and math.isfinite(v)]
    if not vals:
        return "-"
    lo, hi = min(vals), max(vals)
    if lo == hi:
        return f"{lo:.{decimals}f}{unit}"
    return f"{lo:.{decimals}f} to {hi:.{decimals}f}{unit}"


def _paired(fb: list[Run], ol: list[Run]) -> tuple[float, float, int]:
    """Mean and standard error of feedback minus open-loop distance, and how often ahead."""
    d = np.array([a["distance_m"] - b["distance_m"] for a, b in zip(fb, ol, strict=True)])
    se = float(d.std(ddof=1) / math.sqrt(len(d))) if len(d) > 1 else math.nan
    return float(d.mean()), se, int((d > 0).sum())


def targets(by: dict[str, list[Run]], infant: dict[str, float]) -> list[tuple[str, str, bool]]:
    """(target, measured, met) for every crawling target."""
    rows: list[tuple[str, str, bool]] = []
    flat = by["flat_60s"]
    ok = [r for r in flat if not r["fell"] and r["speed_mps"] >= 0.05
          and abs(r["heading_change_deg"]) <= 10.0]  # fmt: skip
    rows.append((
        f"flat, defaults, 60 s ({len(flat)} seeds): no fall, >= 0.05 m/s, heading within "
        "+-10 deg",
        f"{len(ok)} of {len(flat)}; {sum(r['fell'] for r in flat)} falls; speed "
        f"{_span([r['speed_mps'] for r in flat], ' m/s')}; heading "
        f"{_span([r['heading_change_deg'] for r in flat], ' deg', 1)}",
        len(ok) == len(flat),
    ))  # fmt: skip
    fast = by["speed_0.8"]
    rows.append((
        "fastest setting (stance 0.8 s) >= 0.10 m/s without falling",
        f"{_span([r['speed_mps'] for r in fast], ' m/s')}; {sum(r['fell'] for r in fast)} falls",
        all(not r["fell"] and r["speed_mps"] >= 0.10 for r in fast),
    ))  # fmt: skip
    trot = [r for r in flat if not r["fell"]]
    lr = [phase_apart(r["phase"], *PAIRS[k]) for r in trot for k in ("LA-RA", "LL-RL")]
    fh = [phase_apart(r["phase"], *PAIRS[k]) for r in trot for k in ("LA-LL", "RA-RL")]
    gaps = [g for r in trot for g in diagonal_gaps(r["phase"])]
    good = sum(in_trot(r) for r in trot)
    sides_ok = all(v is not None and abs(v - 0.5) <= 0.1 for v in lr + fh)
    rows.append((
        "trot (60 s runs): diagonals within 0.1 cycle; left/right and fore/hind 0.5 +- 0.1",
        f"diagonals within 0.1 in {good} of {len(trot)} (gaps {_span(gaps)}); left/right "
        f"{_span(lr)}; fore/hind {_span(fh)}",
        good == len(trot) and sides_ok,
    ))  # fmt: skip
    lead = [r["hands_lead_s"] for r in flat]
    rows.append((
        "hands swing first (60 s runs)",
        f"hands lift {_span(lead, ' s')} before their diagonal knees",
        all(v is not None and v > 0 for v in lead),
    ))  # fmt: skip
    sweep = [r for k in by if k.startswith("speed_") for r in by[k]]
    duty = [v for r in sweep for v in r["duty_factor"].values()]
    rows.append((
        "duty factor >= 0.5 on every limb at every speed of the sweep",
        f"{_span(duty)} ({len(sweep)} runs)",
        all(v is not None and v >= 0.5 for v in duty),
    ))  # fmt: skip
    rows.append((
        "swing duration constant across speeds (CV <= 10 %)",
        f"CV {100 * infant['swing_cv']:.1f} % over stance {INFANT_STANCES[0]}-"
        f"{INFANT_STANCES[-1]} s ({infant['runs']} runs, {infant['fell']} falls)",
        infant["swing_cv"] <= 0.10,
    ))  # fmt: skip
    rows.append((
        "speed vs measured stance duration, Pearson r <= -0.9",
        f"r = {infant['pearson_speed_stance']:.2f}; speeds {infant['speed_min_mps']:.3f}-"
        f"{infant['speed_max_mps']:.3f} m/s",
        infant["pearson_speed_stance"] <= -0.9,
    ))  # fmt: skip
    rnd = by["randomized_60s"]
    heading_ok = sum(not r["fell"] and abs(r["heading_change_deg"]) <= 10.0 for r in rnd)
    slow = [r for r in rnd if r["fell"] or r["speed_mps"] < 0.08]
    rows.append((
        f"randomized physics ({len(rnd)} draws), 60 s: no fall",
        f"{sum(r['fell'] for r in rnd)} of {len(rnd)} fell",
        not any(r["fell"] for r in rnd),
    ))  # fmt: skip
    rows.append((
        f"randomized physics, 60 s: heading within +-10 deg in >= 90 % ({len(rnd)} draws)",
        f"{heading_ok} of {len(rnd)}; heading "
        f"{_span([r['heading_change_deg'] for r in rnd if not r['fell']], ' deg', 1)}",
        heading_ok >= 0.9 * len(rnd),
    ))  # fmt: skip
    rows.append((
        "randomized physics, 60 s: speed >= 0.08 m/s in every run",
        f"{len(rnd) - len(slow)} of {len(rnd)}; speed "
        f"{_span([r['speed_mps'] for r in rnd if not r['fell']], ' m/s')}",
        not slow,
    ))  # fmt: skip
    drift = by["drift_60s"]
    rates = [r["heading_change_deg"] for r in drift if not r["fell"]]  # deg per 60 s = deg/min
    rows.append((
        f"nominal physics, heading hold off, 60 s ({len(drift)} seeds): mean drift <= 10 deg/min",
        f"mean |drift| {np.mean(np.abs(rates)):.1f} deg/min (signed {np.mean(rates):+.1f}; "
        f"{_span(rates, ' deg', 1)}); {sum(r['fell'] for r in drift)} falls",
        len(rates) == len(drift) and float(np.mean(np.abs(rates))) <= 10.0,
    ))  # fmt: skip
    steer = [by[f"steer{u:+.3f}"][0] for u in STEER_LEVELS]
    rate = [steer_rate(r) for r in steer]
    monotone = all(b > a for a, b in itertools.pairwise(rate))
    full = [steer[0], steer[-1]]
    spun = all(abs(steer_rate(r)) >= 10.0 or (r["turning_radius_m"] or math.inf) <= 0.8
               for r in full)  # fmt: skip
    rows.append((
        f"steering, {len(steer)} turn inputs -1 to 1, {STEER_S:g} s: heading rate monotone, "
        "no fall",
        "rates " + ", ".join(f"{v:+.1f}" for v in rate) + f" deg/s; "
        f"{sum(r['fell'] for r in steer)} falls",
        monotone and not any(r["fell"] for r in steer),
    ))  # fmt: skip
    rows.append((
        "steering at full input: radius <= 0.8 m or >= 10 deg/s on the spot",
        "; ".join(f"turn {r['params']['turn']:+g}: {steer_rate(r):+.1f} deg/s, radius "
                  f"{_fmt(r['turning_radius_m'])} m" for r in full),
        spun,
    ))  # fmt: skip
    rnd_turn = [r for k in by if k.startswith("steer_random") for r in by[k]]
    rows.append((
        f"steering at full input on randomized physics ({len(rnd_turn)} runs): no fall",
        f"{sum(r['fell'] for r in rnd_turn)} fell; rates "
        f"{_span([abs(steer_rate(r)) for r in rnd_turn if not r['fell']], ' deg/s', 1)} "
        "(either way)",
        not any(r["fell"] for r in rnd_turn),
    ))  # fmt: skip
    for cond, label in (("slope8", "8 deg slope"), ("push3", "3 N s push"), ("flat", "flat")):
        fb, ol = by[f"{cond}_fb1"], by[f"{cond}_fb0"]
        mean, se, ahead = _paired(fb, ol)
        falls = sum(r["fell"] for r in fb), sum(r["fell"] for r in ol)
        rows.append((
            f"feedback pays, {label}, {len(fb)} seeds x 20 s: no falls, further than open loop",
            f"{np.mean([r['distance_m'] for r in fb]):.2f} m against "
            f"{np.mean([r['distance_m'] for r in ol]):.2f} m; paired difference {mean:+.3f} +- "
            f"{se:.3f} m, ahead on {ahead} of {len(fb)}; falls {falls[0]} and {falls[1]}",
            falls == (0, 0) and mean > 0,
        ))  # fmt: skip
    return rows


def _fmt(v: object) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def markdown(by: dict[str, list[Run]], rows: list[tuple[str, str, bool]]) -> str:
    """docs/results/crawl.md."""
    tuning = f"{TUNING_SEEDS[0]}-{TUNING_SEEDS[-1]}"
    used = sorted({r["seed"] for rs in by.values() for r in rs})
    lines = [
        "# Crawling results",
        "",
        "Written by `make report` (`.venv/bin/python experiments/crawl_report.py`); do not edit.",
        f"Seeds {used[0]}-{used[-1]}, held out (`icub_cpg.runs.seeds`): the defaults were "
        f"chosen on seeds {tuning}. Randomized physics: draws {PHYSICS_SEEDS[0]}-"
        f"{PHYSICS_SEEDS[-1]} of `icub-cpg crawl --randomize` (ranges: `icub_cpg.sim.randomize`).",
        "",
        "## Targets",
        "",
        "| target | measured | met |",
        "|---|---|---|",
    ]
    lines += [f"| {t} | {m} | {'yes' if ok else '**no**'} |" for t, m, ok in rows]
    lines += ["", "## Randomized physics by floor friction (60 s, defaults)", "",
              "Figure: `icub-cpg figure robustness` "
              "([../figures/robustness.png](../figures/robustness.png)).", "",
              "| friction factor | runs | falls | speed >= 0.08 m/s | heading within +-10 deg |",
              "|---|---|---|---|---|"]  # fmt: skip
    for lo, hi in FRICTION_BINS:
        rs = [r for r in by.get("randomized_60s", []) if lo <= r["physics"]["friction"] < hi]
        up = [r for r in rs if not r["fell"]]
        fast = sum(r["speed_mps"] >= 0.08 for r in up)
        straight = sum(abs(r["heading_change_deg"]) <= 10.0 for r in up)
        lines.append(f"| {lo:g}-{hi:g} | {len(rs)} | {len(rs) - len(up)} | {fast} | {straight} |")
    lines += ["", "## Every run", "",
              "| group | seed | distance m | speed m/s | heading deg | fell (s) | duty min | "
              "phase LA/RA/RL vs LL | hands lead s | radius m | rt factor | ctrl share |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for tag, rs in by.items():
        for r in rs:
            duty = [v for v in r["duty_factor"].values() if v is not None]
            ph = "/".join(_fmt(r["phase"][k]) for k in ("left_arm", "right_arm", "right_leg"))
            fell = _fmt(r["fell_at_s"]) if r["fell"] else "no"
            cells = [tag, r["seed"], _fmt(r["distance_m"]), _fmt(r["speed_mps"]),
                     _fmt(r["heading_change_deg"]), fell, _fmt(min(duty) if duty else None), ph,
                     _fmt(r["hands_lead_s"]), _fmt(r["turning_radius_m"]),
                     _fmt(r["realtime_factor"]), _fmt(r["controller_share"])]  # fmt: skip
            lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    lines += ["", "## Trot timing (defaults, 60 s): touchdown phase differences, cycles", "",
              "| seed | " + " | ".join(PAIRS) + " |", "|---" * (len(PAIRS) + 1) + "|"]  # fmt: skip
    for r in by["flat_60s"]:
        gaps = [_fmt(phase_apart(r["phase"], *PAIRS[k])) for k in PAIRS]
        lines.append(f"| {r['seed']} | " + " | ".join(gaps) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None, run: Callable[..., list[Run]] = run_many) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--scheduler", help="a running Dask scheduler (default: a local cluster)")
    ap.add_argument("--from-json", action="store_true",
                    help="rewrite the tables from crawl.json, run nothing")  # fmt: skip
    args = ap.parse_args(argv)
    if args.from_json:
        by: dict[str, list[Run]] = json.loads((OUT / "crawl.json").read_text())["runs"]
    else:
        todo, tags = jobs()
        results = [plain(r) for r in run(todo, label="crawl report", scheduler=args.scheduler)]
        by = {}
        for tag, r in zip(tags, results, strict=True):
            by.setdefault(tag, []).append(r)
    infant = infant_stats([r for k in by if k.startswith("speed_") for r in by[k]])
    rows = targets(by, infant)
    report = {"targets": [{"target": t, "measured": m, "met": ok} for t, m, ok in rows],
              "infant": infant, "runs": by}  # fmt: skip
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "crawl.json").write_text(strict_json(report, indent=1) + "\n")
    (OUT / "crawl.md").write_text(markdown(by, rows))
    print((OUT / "crawl.md").read_text().split("## Every run")[0])


if __name__ == "__main__":
    main()
