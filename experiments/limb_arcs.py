"""How a posture's hands and knees rise or sink along their stroke (the all-fours posture check).

Places the iCub on all fours (the simulator's placement, then 2 s at rest), then moves one
hip or shoulder pitch at a time by -A, 0, +A in the *swing* direction (knee or hand forward),
kinematics only, and prints the height of that limb's lowest collision point above the floor.
A posture whose hand or knee sinks as it moves forward drags it through the end of swing
(an early touchdown) and lifts it at the end of stance; one with a level arc touches down where
the swing ends.  Optional ``--posture '{"l_hip_pitch": 1.1, ...}'`` overrides joint values.

    .venv/bin/python experiments/limb_arcs.py [--amplitude 0.25] [--posture JSON]
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping

import mujoco
import numpy as np

from icub_cpg.robot.icub import JOINT_NAMES, POSTURES
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import lowest_point

LIMB = {
    "left_leg": ("l_hip_pitch", "l_lower_leg", 1.0),
    "left_arm": ("l_shoulder_pitch", "l_hand", -1.0),
}
"""limb: (pitch joint, distal body, sign of the joint change that moves the limb forward)."""


def arcs(amplitude: float, posture: Mapping[str, float] | None = None) -> dict[str, list[float]]:
    """Lowest-point height (mm) of the left hand and knee at -A, 0, +A along the swing, in the
    all-fours placement of ``posture`` (joint angles, rad; default ``POSTURES["all_fours"]``)."""
    robot = SimRobot(seed=0, posture_joints=posture)
    m, d0 = robot.model, robot.data
    d = mujoco.MjData(m)
    adr = robot.info.qpos_adr
    up = np.array([0.0, 0.0, 1.0])
    out = {}
    for limb, (joint, body, forward) in LIMB.items():
        bid = m.body(body).id
        geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == bid and m.geom_contype[g]]
        row = []
        for dq in (-amplitude, 0.0, amplitude):
            d.qpos[:] = d0.qpos
            d.qpos[adr[JOINT_NAMES.index(joint)]] += forward * dq
            mujoco.mj_kinematics(m, d)
            row.append(round(1000 * lowest_point(m, d, up, geoms), 1))
        out[limb] = row
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--amplitude", type=float, default=0.25, help="pitch change (rad)")
    ap.add_argument("--posture", default="{}", help="JSON of joint overrides")
    args = ap.parse_args()
    posture = {**POSTURES["all_fours"], **json.loads(args.posture)}
    for limb, (back, mid, fwd) in arcs(args.amplitude, posture).items():
        print(f"{limb}: lowest point {back:+.1f} mm (back) {mid:+.1f} (mid) {fwd:+.1f} (forward)")


if __name__ == "__main__":
    main()
