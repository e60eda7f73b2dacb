"""Where a palm can touch on all fours, and facing which way: the arm's 7 joints alone (the
body held where it settled), the IK (``SimKinematics.solve``, mink) asked to put the left palm
at points ahead of the left shoulder (along the heading, at the shoulder's y) and heights
above the floor, its pad facing forward (the heading), down, or forward and down at 45 deg;
printed: how far the answer leaves the palm from the point (cm) and its facing from the one
asked (deg).  The numbers behind ``behaviors.scenario.REACH_SIDE_Z``.

    PYTHONPATH=src .venv/bin/python experiments/palm_facing.py [--seed 0]

Start seed 0 is a tuning seed (``runs.seeds``); nothing but the kinematics is evaluated.
"""

from __future__ import annotations

import argparse

import numpy as np

from icub_cpg.robot.icub import JOINT_NAMES
from icub_cpg.sim.robot import SimRobot

AHEAD_M = (0.10, 0.15, 0.20, 0.25, 0.30)
"""Distances (m) ahead of the shoulder along the heading."""
HEIGHTS_M = (0.10, 0.15, 0.20, 0.25)
"""Heights (m) above the floor."""
SETTLE_S = 1.0
"""Physics time (s) the robot stands on all fours before its pose is taken."""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    robot = SimRobot(posture="all_fours", seed=args.seed)
    for _ in range(round(SETTLE_S / 0.01)):
        robot.advance(0.01)
    m, d = robot.model, robot.data
    kin = robot.kinematics
    q = np.asarray(robot.read().q, dtype=float)
    root = m.body("root_link").id
    R, o = d.xmat[root].reshape(3, 3), d.xpos[root].copy()
    heading = -R[:, 0] + R[:, 2]  # as behaviors.reach.start_frame
    heading[2] = 0.0
    heading /= np.linalg.norm(heading)
    shoulder = d.xpos[m.body("l_shoulder_1").id].copy()
    joints = [n for n in JOINT_NAMES if n.startswith("l_")
              and any(k in n for k in ("shoulder", "elbow", "wrist"))]  # fmt: skip
    facings = {
        "forward": heading,
        "down": np.array([0.0, 0.0, -1.0]),
        "forward and down": (heading + np.array([0.0, 0.0, -1.0])) / np.sqrt(2.0),
    }
    print(f"left shoulder {np.round(shoulder, 3)} m (world), heading {np.round(heading, 2)}")
    for name, normal_w in facings.items():
        print(f"\n## palm facing {name}: palm miss (cm) / facing miss (deg)\n")
        print("| ahead of the shoulder (m) | " + " | ".join(f"z {z:.2f} m" for z in HEIGHTS_M)
              + " |")  # fmt: skip
        print("|---" * (len(HEIGHTS_M) + 1) + "|")
        normal = R.T @ normal_w
        for ahead in AHEAD_M:
            cells = []
            for z in HEIGHTS_M:
                target_w = shoulder + ahead * heading
                target_w[2] = z
                target = R.T @ (target_w - o)
                sol = kin.solve("l_palm", target, q, joints, normal=normal)
                p, rot = kin.pose(sol, "l_palm")
                miss = 100 * float(np.linalg.norm(p - target))
                turn = float(np.degrees(np.arccos(np.clip(rot[:, 2] @ normal, -1.0, 1.0))))
                cells.append(f"{miss:.1f} / {turn:.0f}")
            print(f"| {ahead:.2f} | " + " | ".join(cells) + " |")
    robot.close()


if __name__ == "__main__":
    main()
