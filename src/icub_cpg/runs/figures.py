"""Figures drawn from simulated crawls (they take a while: many runs on Dask)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from icub_cpg.runs.seeds import holdout
from icub_cpg.runs.sweep import SWEEP_SEEDS, run_many, speed_sweep

SLOPE_FIGURE_RUNS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("feedback, incline-aware steering (default)", {}),
    ("feedback, level-ground steering", {"roll_reversal_deg": 0.0}),
    ("open loop", {"feedback": False}),
)
"""The variants of the slope-steering figure (label, ``CrawlParams`` changes)."""


def _slope_job(job: tuple[dict[str, Any], int, float, float]) -> dict[str, Any]:
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import base_heading
    from icub_cpg.runs.crawl import crawl_once
    from icub_cpg.sim.worlds import Slope

    kw, seed, duration, degrees = job
    ep, crawler = crawl_once(CrawlParams(**kw), duration, world=Slope(degrees), seed=seed)
    a = ep.arrays()
    heading = np.unwrap(base_heading(a["base_quat"]))
    return {"params": kw, "seed": seed, "t": a["t"], "xy": a["base_pos"][:, :2],
            "heading_deg": np.degrees(heading - heading[0]), "fell_at_s": ep.ended_at_s,
            "incline": np.array(crawler.incline_log).reshape(-1, 2)}  # fmt: skip


def slope_steering_figure(
    seeds: Sequence[int] = SWEEP_SEEDS, duration: float = 20.0, degrees: float = 8.0
) -> Figure:
    """Crawl up the slope with each of :data:`SLOPE_FIGURE_RUNS` and draw paths, headings
    and the crawler's incline estimate."""
    from icub_cpg.analysis.gait_plots import slope_figure

    jobs = [(kw, s, duration, degrees) for _, kw in SLOPE_FIGURE_RUNS for s in seeds]
    res = run_many(jobs, fn=_slope_job, label="slope runs")
    n = len(seeds)
    groups = [(label, res[i * n : (i + 1) * n]) for i, (label, _) in enumerate(SLOPE_FIGURE_RUNS)]
    return slope_figure(groups, degrees)


def infant_features_figure() -> Figure:
    """Run the speed sweep and draw speed vs stance duration and swing duration vs speed."""
    from icub_cpg.analysis.gait_plots import infant_figure

    return infant_figure(speed_sweep())


ROBUSTNESS_DRAWS = 40
"""Draws of randomized physics in the robustness figure (the first of ``PHYSICS_SEEDS``)."""
ROBUSTNESS_S = 30.0
"""Length (s) of each crawl of the robustness figure."""


def robustness_figure() -> Figure:
    """The default crawl on randomized physics: speed and heading against friction and mass."""
    from icub_cpg.analysis.gait_plots import robustness_figure as draw
    from icub_cpg.runs.seeds import PHYSICS_SEEDS, holdout
    from icub_cpg.runs.sweep import CrawlJob

    draws = PHYSICS_SEEDS[:ROBUSTNESS_DRAWS]
    jobs = [CrawlJob({}, s, ROBUSTNESS_S, randomize=r)
            for s, r in zip(holdout(len(draws)), draws, strict=True)]  # fmt: skip
    return draw(run_many(jobs, label="randomized physics"), ROBUSTNESS_S)


TRANSITION_FIGURE_SIZE = (240, 180)
"""Pixels (width, height) of each snapshot of the transition figure."""


def transition_strip_figure(seed: int | None = None) -> Figure:
    """Snapshots of each transition (seed Fig. 12): the robot at the start of every keyframe
    and at the end, one row per direction, on a held-out start seed."""
    from icub_cpg.analysis.transition_plots import snapshot_strip
    from icub_cpg.runs.transition import summary, transition_once

    seed = holdout(1)[0] if seed is None else seed
    rows = []
    for start, end in (("sitting", "all_fours"), ("all_fours", "sitting")):
        run = transition_once(start, end, seed=seed, snapshots=TRANSITION_FIGURE_SIZE)
        out = summary(run)
        verdict = "success" if out["success"] else f"failed: {out['failure'][:60]}"
        rows.append((f"{start} -> {end}\n({verdict})", run.snapshots))
    return snapshot_strip(rows)


SCENARIO_FIGURE_SIZE = (640, 480)
"""Pixels (width, height) of the scenario's touch snapshot."""


def scenario_touch_figure(seed: int = 21) -> Figure:
    """The robot with its palm on the toy, from the issue's room (``examples/layouts/
    issue.yaml``, start seed 21: the seed's scenario run whole, from sitting)."""
    from pathlib import Path

    import matplotlib.pyplot as plt

    from icub_cpg.runs.layout import load_layout
    from icub_cpg.runs.scenario import run_scenario

    layout = Path(__file__).resolve().parents[3] / "examples" / "layouts" / "issue.yaml"
    if not layout.is_file():
        raise FileNotFoundError(f"{layout}: the figure needs the repository's example layouts")
    run = run_scenario(load_layout(layout), seed=seed, touch_snapshot=SCENARIO_FIGURE_SIZE)
    r = run.result
    fig, ax = plt.subplots(figsize=(6.4, 5.0))
    ax.axis("off")
    if run.touch_image is not None:
        ax.imshow(run.touch_image)
    verdict = "success" if r["success"] else f"failed: {str(r['failure'])[:60]}"
    touched = r.get("touched_s")
    when = f"at {touched:.1f} s, " if touched is not None else ""
    ax.set_title(f"The palm on the toy {when}{1000 * r['final_distance_m']:.0f} mm from it "
                 f"(physics); the run: {verdict}", fontsize=9)  # fmt: skip
    fig.tight_layout()
    return fig


SIM_FIGURES: dict[str, tuple[Any, str]] = {
    "infant-features": (infant_features_figure, "running the speed sweep (20 simulated runs)"),
    "slope-steering": (slope_steering_figure, "crawling up the 8 deg slope (12 simulated runs)"),
    "robustness": (robustness_figure, "crawling on randomized physics (40 simulated runs)"),
    "transition": (transition_strip_figure, "running both posture transitions (2 simulated runs)"),
    "scenario-touch": (scenario_touch_figure, "running the scenario in the issue's room (1 run)"),
}
"""Figures drawn from simulated runs: name -> (function returning the figure, what is printed
while it runs)."""
