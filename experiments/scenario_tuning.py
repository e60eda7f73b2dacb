"""Scenario runs on tuning layouts (random layout seeds 0-999 with start seed = layout seed mod
20, both tuning sets): one line per run (seed, arrived, reached, success, palm to toy m,
collisions, failure, time, toy position, when the toy was first mapped, where the path ended,
fell: also after a phase failed, e.g. a keyframe that timed out), then the counts.  The search
scan (``SEARCH_PERIOD_S``, the full neck-yaw sweep while the toy is unmapped) was chosen with
layouts 0-7: 3 of 8 arrived before (toy hidden behind an obstacle, then passed beside the
robot out of the +-0.45 rad scan), 8 of 8 after.

    PYTHONPATH=src .venv/bin/python experiments/scenario_tuning.py FIRST LAST [FRICTION]

With FRICTION (a factor, e.g. 1.25) room i runs on randomized physics: the i-th tuning draw
(``runs.seeds.TUNING_PHYSICS_SEEDS``, in order) whose floor friction factor is at least that,
the draws on which sitting down and getting up failed (the feet and knees grip the floor).
"""

from __future__ import annotations

import sys

from icub_cpg.runs.sweep import run_many


def grippy_draws(n: int, friction: float) -> list[int]:
    """The first ``n`` tuning physics draws whose friction factor is at least ``friction``."""
    from icub_cpg.runs.seeds import TUNING_PHYSICS_SEEDS
    from icub_cpg.sim.randomize import draw_physics
    from icub_cpg.sim.robot import SimRobot

    model = SimRobot().model
    out = [d for d in TUNING_PHYSICS_SEEDS if draw_physics(d, model).friction >= friction]
    return out[:n]


def job(s: int, draw: int | None = None) -> tuple:
    """One tuning run of random layout ``s`` (on physics draw ``draw``, None: nominal)."""
    from icub_cpg.runs.layout import random_layout
    from icub_cpg.runs.scenario import run_scenario

    lay = random_layout(s)
    r = run_scenario(lay, seed=s % 20, randomize=draw)
    p = r.nav.path
    seen_t = next((t for t, m in r.nav.map_log if lay.target.marker_id in m), None)
    res = r.result
    return (s, draw, res["arrived"], res["reached"], res["success"],
            round(res["final_distance_m"], 3), res["collisions"], res["failure"],
            round(res["time_s"], 1), lay.target.pos, seen_t,
            (round(p[-1][1], 2), round(p[-1][2], 2)) if p else None, res["fell"])  # fmt: skip


def job_pair(a: tuple[int, int | None]) -> tuple:
    """:func:`job` of (layout seed, draw)."""
    return job(*a)


if __name__ == "__main__":
    first, last = int(sys.argv[1]), int(sys.argv[2])
    rooms = list(range(first, last))
    draws: list[int | None] = [None] * len(rooms)
    if len(sys.argv) > 3:
        draws = list(grippy_draws(last, float(sys.argv[3]))[first:last])
    rows = run_many(list(zip(rooms, draws, strict=True)), job_pair, workers=2, label="tuning")
    for row in rows:
        print(row)
    print(
        f"arrived {sum(r[2] for r in rows)}, reached {sum(r[3] for r in rows)}, "
        f"success {sum(r[4] for r in rows)}, fell {sum(r[-1] for r in rows)} "
        f"of {len(rows)}"
    )
