"""Where the transitions' arms meet the body, from the kinematics alone: for each keyframe of
``data/transitions.yaml`` (and the start posture), the smallest distance between each arm and
the rest of the robot along the straight joint-space line from the previous goal to this one
(with equal rates the primitives move every joint the same fraction of its way, so the goals
travel on that line), and the body pair where it is smallest.  Negative: the goals
interpenetrate (the physics then pushes the two bodies apart: self-contact forces).

    PYTHONPATH=src .venv/bin/python experiments/transition_clearance.py [--samples 21]
        [TRANSITION ...]

No simulation is stepped; the numbers depend on the keyframes and the model only.
"""

from __future__ import annotations

import argparse

import numpy as np

from icub_cpg.behaviors.transition import load_transitions
from icub_cpg.robot.icub import posture_vector
from icub_cpg.sim.robot import SimRobot

ARMS = ("left_arm", "right_arm")
WITHIN_M = 0.05
"""Distances are measured up to this much (m); farther counts as clear."""


def path_clearance(kin, a: np.ndarray, b: np.ndarray, samples: int
                   ) -> list[tuple[float, str, str, float]]:  # fmt: skip
    """(distance m, arm body, other body, fraction along a -> b) of each arm-body pair that
    comes within :data:`WITHIN_M`, its smallest distance on the line, nearest first."""
    worst: dict[tuple[str, str], tuple[float, float]] = {}
    for s in np.linspace(0.0, 1.0, samples):
        q = a + s * (b - a)
        for arm in ARMS:
            d, x, y = kin.clearance(q, arm, WITHIN_M)
            if x and ((x, y) not in worst or d < worst[(x, y)][0]):
                worst[(x, y)] = (d, float(s))
    return sorted((d, x, y, s) for (x, y), (d, s) in worst.items())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("transitions", nargs="*", help="names (default: all)")
    ap.add_argument("--samples", type=int, default=21, help="points per keyframe line")
    args = ap.parse_args()
    robot = SimRobot(posture="sitting")
    kin = robot.kinematics
    limits = np.asarray(robot.joint_limits)
    for name, tr in load_transitions(limits).items():
        if args.transitions and name not in args.transitions:
            continue
        print(f"## {name}")
        print("| keyframe | nearest arm-body pairs on the way (cm, at fraction) |")
        print("|---|---|")
        start = posture_vector(tr.start, limits[:, 0], limits[:, 1])
        rows = [(f"{tr.start} (start posture)", start, start)]
        prev = start
        for k in tr.keyframes:
            rows.append((k.name, prev, k.goal))
            prev = k.goal
        for label, a, b in rows:
            pairs = path_clearance(kin, a, b, args.samples)[:3]
            text = "; ".join(f"{x}-{y} {100 * d:+.1f} at {s:.2f}" for d, x, y, s in pairs)
            print(f"| {label} | {text or 'clear'} |")
        print()
    robot.close()


if __name__ == "__main__":
    main()
