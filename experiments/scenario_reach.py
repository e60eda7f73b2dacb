"""Why the scenario's reach falls short: one run, then the reach's aim, the measured palm, and
each reaching-arm joint's goal against its reading at the end.

    PYTHONPATH=src .venv/bin/python experiments/scenario_reach.py \\
        [--layout examples/layouts/issue.yaml] [--seed 21] [--start all_fours]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from icub_cpg.behaviors.scenario import ReachToy
from icub_cpg.robot.icub import JOINT_NAMES
from icub_cpg.runs.layout import load_layout
from icub_cpg.runs.scenario import run_scenario

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--layout", default=str(ROOT / "examples" / "layouts" / "issue.yaml"))
    ap.add_argument("--seed", type=int, default=21)
    ap.add_argument("--start", default="all_fours", choices=("all_fours", "sitting"))
    args = ap.parse_args()
    run = run_scenario(load_layout(args.layout), seed=args.seed, start=args.start)
    r = run.result
    print({k: r[k] for k in ("success", "reached", "arrived", "final_distance_m", "failure")})
    phase = next(p for n, p in run.sequencer.phases if n == "reach")
    assert isinstance(phase, ReachToy)
    reach, last = phase.reach, run.episode.last
    if reach is None or last is None:
        print("the reach did not start")
        return
    print(f"hand {reach.hand}, aim {np.round(reach.target, 3)} (start frame, m), points passed "
          f"{phase.via}")  # fmt: skip
    print(f"measured palm at the end {np.round(reach.palm(last), 3)}")
    for t, err in phase.error_log[::50]:
        print(f"  t {t:6.2f} s  palm to aim {err:.3f} m")
    side = reach.hand[0]
    for j in (n for n in JOINT_NAMES if n.startswith(f"{side}_") and
              any(k in n for k in ("shoulder", "elbow", "wrist"))):  # fmt: skip
        i = JOINT_NAMES.index(j)
        goal = reach.log[-1][2][i] if reach.log else float("nan")
        print(f"  {j:18s} goal {goal:+.3f}  reading {last.q[i]:+.3f} rad")


if __name__ == "__main__":
    main()
