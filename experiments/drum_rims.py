"""What strikes the rims: every rim strike of one drum run (the report's rim detector,
``sim.drums.HitDetector(zone="rim")``), told apart by the robot body that touches the drum's
shell there, whether that is the stick's tip (within ``TIP_M`` of the tip site) or its shaft,
and whether the contact is on the shell's top or on its side wall (more than ``SIDE_M`` below
the head), counted; then the first strikes with their times.

    PYTHONPATH=src .venv/bin/python experiments/drum_rims.py --random-score 105 [--seed 0]
        [--duration 30] [--list 20]

Random scores 100-119 and seed 0 are for looking (tuning); the report's scores 0-19 and
seeds 20-21 are held out.
"""

from __future__ import annotations

import argparse
import collections

import mujoco
import numpy as np

from icub_cpg.behaviors.score import random_score
from icub_cpg.runs import drum as drum_run
from icub_cpg.sim.drums import HitDetector
from icub_cpg.sim.robot import SimRobot

TIP_M = 0.025
"""A contact this close (m) to a stick's tip site is the tip's."""
SIDE_M = 0.005
"""A contact more than this (m) below the drum's head is on the shell's side wall."""


def classify(m: mujoco.MjModel, d: mujoco.MjData, drum: str) -> set[tuple[str, str, str]]:
    """(robot body or stick, tip/shaft/-, top/side) of each contact on ``drum``'s shell now."""
    shell = m.geom(f"{drum}_shell").id
    top = d.xpos[m.body(drum).id]
    out = set()
    for c in d.contact[: d.ncon]:
        if shell not in (c.geom1, c.geom2):
            continue
        other = c.geom2 if c.geom1 == shell else c.geom1
        name = m.geom(other).name or m.body(m.geom_bodyid[other]).name
        part = "-"
        for side in ("left", "right"):
            if name == f"stick_{side}":
                tip = d.site(f"stick_tip_{side}").xpos
                part = "tip" if np.linalg.norm(c.pos - tip) < TIP_M else "shaft"
        out.add((name, part, "side" if c.pos[2] - top[2] < -SIDE_M else "top"))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--random-score", type=int, required=True)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--list", type=int, default=20, help="strikes listed with their times")
    args = ap.parse_args()
    counts: collections.Counter = collections.Counter()
    strikes: list[tuple[float, str, tuple]] = []
    build = SimRobot.__init__

    def watched(self: SimRobot, *a, **kw) -> None:  # the run's robot, with a rim watch
        build(self, *a, **kw)
        m = self.model
        rims = HitDetector(m, threshold=self.HIT_THRESHOLD, zone="rim")

        def hook(d: mujoco.MjData) -> None:
            for drum, t, _f in rims.update(d):
                who = classify(m, d, drum) or {("?", "-", "-")}
                for w in who:
                    counts[(drum, *w)] += 1
                    strikes.append((t, drum, w))

        self.add_step_hook(hook)

    SimRobot.__init__ = watched  # type: ignore[method-assign]
    score = random_score(args.random_score)
    drum_run.drum_once(score, args.duration, seed=args.seed)
    print("score:", score.as_dict())
    print("| drum | body | tip/shaft | top/side | rim strikes |")
    print("|---|---|---|---|---|")
    for (drum, body, part, where), n in counts.most_common():
        print(f"| {drum} | {body} | {part} | {where} | {n} |")
    for t, drum, w in strikes[: args.list]:
        print(f"{t:7.3f} s  {drum}: {' '.join(w)}")


if __name__ == "__main__":
    main()
