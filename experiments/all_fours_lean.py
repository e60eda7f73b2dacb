"""How far a lean of the body on all fours brings a floor mark within the arm's reach (issue 16).

From the all-fours start (``SimRobot(posture="all_fours")``, tuning seed 0 unless told), the
joint offsets of each lean (rad, by joint name; the four limbs stay on the floor) are ramped
in (a smoothstep over 1 s, held 0.8 s).  The script prints the left shoulder's position
(``l_shoulder_1``, start frame, m), the root link's tilt cosine (the crawl's fall rule fires
below 0.34), each limb's share of the measured pad load, whether the robot stayed up, and how
far ahead of the start palm the left palm can touch the floor with the arm alone from the
leaned body: the largest x - x0 over ``SAMPLES`` uniform samples of the 7 arm joints (within
their limits) whose palm lies 0-2 cm above the floor, within 5 cm of the start palm's y, its
normal within 60 deg of straight down.

    .venv/bin/python experiments/all_fours_lean.py [--seed N]
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

STEP_S = 0.01
SAMPLES = 15000
FORWARD = {"l_hip_pitch": -0.3, "r_hip_pitch": -0.3, "l_knee": 0.3, "r_knee": 0.3,
           "l_shoulder_pitch": 0.3, "r_shoulder_pitch": 0.3, "torso_pitch": -0.3}  # fmt: skip
LEANS: tuple[dict[str, float], ...] = (
    {},
    {k: 0.5 * v for k, v in FORWARD.items()},
    FORWARD,
    {k: 1.5 * v for k, v in FORWARD.items()},
    {"l_elbow": 0.5, "r_elbow": 0.5},
    {"l_elbow": 1.0, "r_elbow": 1.0},
    {**FORWARD, "l_elbow": 1.0, "r_elbow": 1.0},
    {"l_elbow": 1.1, "r_elbow": 1.1, "torso_pitch": 0.3},
    {"l_elbow": 1.1, "r_elbow": 1.1, "torso_pitch": 0.6},
    {"l_elbow": 0.8, "r_elbow": 0.8, "torso_pitch": 0.3},
)


def floor_reach_ahead(robot, q, base_pos, base_quat, frame, palm0, seed: int = 0) -> float:
    """Largest x ahead of ``palm0`` (start frame) the left palm touches the floor from this
    body by the arm alone (NaN when no sample does; see the module docstring)."""
    from icub_cpg.behaviors.reach import ARM, to_start

    kin = robot.kinematics
    m, d = kin.model, kin.data
    d.qpos[:] = kin._world_qpos(q, base_pos, base_quat)
    jid = [m.joint(f"l_{j}").id for j in ARM]
    lim = m.jnt_range[jid]
    adr = m.jnt_qposadr[jid]
    site = m.site("l_palm").id
    samples = np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], size=(SAMPLES, len(jid)))
    best = -np.inf
    for s in samples:
        d.qpos[adr] = s
        mujoco.mj_kinematics(m, d)
        p = to_start(frame, d.site_xpos[site])
        down = d.site_xmat[site].reshape(3, 3)[2, 2]
        if 0.0 <= p[2] <= 0.02 and abs(p[1] - palm0[1]) <= 0.05 and down <= -0.5:
            best = max(best, p[0] - palm0[0])
    kin._posed = None
    return float(best) if np.isfinite(best) else float("nan")


def lean(offsets: dict[str, float], seed: int, ramp_s: float = 1.0, hold_s: float = 0.8) -> str:
    from icub_cpg.behaviors.reach import start_frame, to_start
    from icub_cpg.robot.icub import JOINT_NAMES, LIMBS
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot(posture="all_fours", seed=seed)
    q0 = robot.data.ctrl[robot.info.actuator_ids].copy()
    r = robot.read()
    frame = start_frame(r.base_pos, r.base_quat)
    palm0 = to_start(frame, robot.palm_position("left"))
    goal = q0.copy()
    for name, dq in offsets.items():
        goal[JOINT_NAMES.index(name)] += dq
    lo, hi = robot.joint_limits.T
    goal = np.clip(goal, lo, hi)
    for i in range(round((ramp_s + hold_s) / STEP_S)):
        a = min(1.0, (i + 1) * STEP_S / ramp_s)
        robot.command(q0 + a * a * (3 - 2 * a) * (goal - q0))
        robot.advance(STEP_S)
    rd = robot.read()
    total = sum(rd.touch.values())
    shoulder = to_start(frame, robot.data.body("l_shoulder_1").xpos)
    ahead = floor_reach_ahead(robot, rd.q, rd.base_pos, rd.base_quat, frame, palm0, seed)
    lean_txt = ", ".join(f"{k} {v:+.2f}" for k, v in offsets.items()) or "(start posture)"
    loads = " / ".join(f"{rd.touch[x] / total:.2f}" for x in LIMBS)
    return (f"| {lean_txt} | {shoulder[0]:.3f}, {shoulder[2]:.3f} | "
            f"{robot.upright_cosine():.3f} | {loads} | {robot.stayed_up('all_fours')} | "
            f"{ahead:+.3f} |")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print("| lean (rad) | left shoulder x, z (m) | tilt cosine | loads LH / RH / LK / RK "
          "| stayed up | floor reach ahead of the palm (m) |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    for offsets in LEANS:
        print(lean(offsets, args.seed), flush=True)


if __name__ == "__main__":
    main()
