"""Scenario runs on tuning layouts (random layout seeds 0-999 with start seed = layout seed mod
20, both tuning sets): one line per run (seed, arrived, reached, success, palm to toy m,
collisions, failure, time, toy position, when the toy was first mapped, where the path ended),
then the counts.  The search scan (``SEARCH_PERIOD_S``,
the full neck-yaw sweep while the toy is unmapped) was chosen with layouts 0-7: 3 of 8 arrived
before (toy hidden behind an obstacle, then passed beside the robot out of the +-0.45 rad
scan), 8 of 8 after.

    PYTHONPATH=src .venv/bin/python experiments/scenario_tuning.py FIRST LAST
"""

from __future__ import annotations

import sys

from icub_cpg.runs.sweep import run_many


def job(s: int) -> tuple:
    """One tuning run of random layout ``s``."""
    from icub_cpg.runs.layout import random_layout
    from icub_cpg.runs.scenario import run_scenario

    lay = random_layout(s)
    r = run_scenario(lay, seed=s % 20)
    p = r.nav.path
    seen_t = next((t for t, m in r.nav.map_log if lay.target.marker_id in m), None)
    res = r.result
    return (s, res["arrived"], res["reached"], res["success"],
            round(res["final_distance_m"], 3), res["collisions"], res["failure"],
            round(res["time_s"], 1), lay.target.pos, seen_t,
            (round(p[-1][1], 2), round(p[-1][2], 2)) if p else None)  # fmt: skip


if __name__ == "__main__":
    first, last = int(sys.argv[1]), int(sys.argv[2])
    rows = run_many(list(range(first, last)), job, workers=2, label="tuning")
    for row in rows:
        print(row)
    print(
        f"arrived {sum(r[1] for r in rows)}, reached {sum(r[2] for r in rows)}, "
        f"success {sum(r[3] for r in rows)} of {len(rows)}"
    )
