"""Where the weight goes on all fours when one joint moves (issue 16, reaching on all fours).

From the all-fours start (``SimRobot(posture="all_fours")``, tuning seed 0 unless told), each
joint's target is moved by -0.2 and +0.2 rad (a smoothstep over 0.6 s, held to 1.5 s) and the
script prints the change of each limb's share of the measured pad load (``Reading.touch``)
and of the centre of mass (``data.subtree_com`` of the root link, start frame, m) against the
unchanged posture.  With ``--raise`` it instead lifts one palm by the arm alone (the mink
point IK of ``SimKinematics.solve`` with the base where it is measured) and prints the loads
before (after 1 s on the start posture) and after.

    .venv/bin/python experiments/all_fours_loads.py               # the one-joint scan
    .venv/bin/python experiments/all_fours_loads.py --raise left  # one palm up by the arm
"""

from __future__ import annotations

import argparse

import numpy as np

JOINTS = ("torso_roll", "torso_yaw", "torso_pitch", "l_hip_roll", "r_hip_roll", "l_hip_pitch",
          "r_hip_pitch", "l_knee", "r_knee", "l_elbow", "r_elbow", "l_shoulder_pitch",
          "r_shoulder_pitch", "l_shoulder_roll", "r_shoulder_roll")  # fmt: skip
STEP_S = 0.01


def settle(offsets: dict[str, float], seed: int, hold_s: float = 1.5, ramp_s: float = 0.6):
    """Shares of the pad load per limb and the centre of mass after moving ``offsets``."""
    from icub_cpg.behaviors.reach import start_frame, to_start
    from icub_cpg.robot.icub import JOINT_NAMES, LIMBS
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot(posture="all_fours", seed=seed)
    root = robot.model.body("root_link").id
    q0 = robot.data.ctrl[robot.info.actuator_ids].copy()
    first = robot.read()
    frame = start_frame(first.base_pos, first.base_quat)
    goal = q0.copy()
    for name, dq in offsets.items():
        goal[JOINT_NAMES.index(name)] += dq
    lo, hi = robot.joint_limits.T
    goal = np.clip(goal, lo, hi)
    for i in range(round(hold_s / STEP_S)):
        a = min(1.0, (i + 1) * STEP_S / ramp_s)
        robot.command(q0 + a * a * (3 - 2 * a) * (goal - q0))
        robot.advance(STEP_S)
    r = robot.read()
    total = sum(r.touch.values())
    return {x: r.touch[x] / total for x in LIMBS}, to_start(frame, robot.data.subtree_com[root])


def raise_palm(hand: str, seed: int, dz: float = 0.05) -> None:
    from icub_cpg.behaviors.reach import ARM, _quat_matrix
    from icub_cpg.robot.icub import JOINT_NAMES, LIMBS
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot(posture="all_fours", seed=seed)
    q0 = robot.data.ctrl[robot.info.actuator_ids].copy()
    for _ in range(100):  # settle 1 s on the start posture first
        robot.command(q0)
        robot.advance(STEP_S)
    r = robot.read()
    sag = q0 - r.q
    side = hand[0]
    arm = [f"{side}_{j}" for j in ARM]
    idx = [JOINT_NAMES.index(j) for j in arm]
    R = _quat_matrix(r.base_quat)
    aim = R.T @ (robot.palm_position(hand) + np.array([0.0, 0.0, dz]) - r.base_pos)
    q = robot.kinematics.solve(f"{side}_palm", aim, r.q, arm)
    goal = q0.copy()
    goal[idx] = q[idx] + sag[idx]

    def shares() -> str:
        rd = robot.read()
        total = sum(rd.touch.values())
        return " ".join(f"{x} {rd.touch[x] / total:.3f}" for x in LIMBS)

    print(f"before: {shares()}")
    for i in range(80):
        a = min(1.0, (i + 1) / 50)
        robot.command(q0 + a * a * (3 - 2 * a) * (goal - q0))
        robot.advance(STEP_S)
    print(f"after raising the {hand} palm {dz} m by the arm (0.8 s): {shares()}, "
          f"palm z {robot.palm_position(hand)[2]:.3f} m, fell: "
          f"{not robot.stayed_up('all_fours')}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--raise", dest="hand", choices=("left", "right"))
    args = ap.parse_args()
    if args.hand:
        raise_palm(args.hand, args.seed)
        return
    base, com0 = settle({}, args.seed)
    print("unchanged: " + " ".join(f"{k} {v:.3f}" for k, v in base.items())
          + f"; com {np.round(com0, 3)}")  # fmt: skip
    print("| joint | change (rad) | left hand | right hand | left knee | right knee | com x, y |")
    print("|---|---|---|---|---|---|---|")
    for joint in JOINTS:
        for dq in (-0.2, 0.2):
            share, com = settle({joint: dq}, args.seed)
            d = [share[x] - base[x] for x in base]
            dc = com[:2] - com0[:2]
            print(f"| {joint} | {dq:+.1f} | " + " | ".join(f"{v:+.3f}" for v in d)
                  + f" | {dc[0]:+.3f}, {dc[1]:+.3f} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
