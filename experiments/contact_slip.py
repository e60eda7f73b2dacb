"""Where a crawl loses its grip: hand and knee slip, load carried in swing, actuator saturation.

Crawls on the flat (seed 0) and, per limb and per oscillator phase (stance ``z < 0`` / swing),
weights each hand/shin floor contact by its normal force to give: the share of the limb's
normal impulse carried in that phase, the mean forward slip velocity of the contact point
(m/s, world x; the robot crawls towards +x), and the mean tangential/normal force ratio (how
much of the friction cone is used).  Also prints the floor's force on each limb at rest (first
0.3 s) and the fraction of time each actuator sits at its force limit.  The first 4 s (start-up)
are skipped.

    .venv/bin/python experiments/contact_slip.py [--duration 12] [--params JSON]
        [--posture JSON] [--kp-scale K]

``--params``: ``CrawlParams`` fields; ``--posture``: all-fours joint overrides (placement and
controller); ``--kp-scale``: multiplies the position gains of the leg, torso and arm servos
(damping by its square root).
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

from icub_cpg.behaviors.crawl import PITCH, Crawler, CrawlParams
from icub_cpg.behaviors.loop import run
from icub_cpg.robot.icub import LIMBS, POSTURES
from icub_cpg.robot.protocol import Reading
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.sim.model import TouchReader
from icub_cpg.sim.robot import SimRobot

SKIP_S = 4.0
REST_S = 0.3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=12.0)
    ap.add_argument("--params", default="{}", help="JSON of CrawlParams fields")
    ap.add_argument("--posture", default="{}", help="JSON of all-fours joint overrides")
    ap.add_argument("--kp-scale", type=float, default=1.0)
    args = ap.parse_args()
    posture = {**POSTURES["all_fours"], **json.loads(args.posture)}

    robot = SimRobot(seed=0, posture_joints=posture)
    m = robot.model
    for i in range(m.nu):
        name = m.actuator(i).name
        if "wrist" not in name and not name.startswith("neck"):
            m.actuator_gainprm[i, 0] *= args.kp_scale
            m.actuator_biasprm[i, 1] *= args.kp_scale
            m.actuator_biasprm[i, 2] *= args.kp_scale**0.5
    touch = TouchReader(m)
    crawler = Crawler(CrawlParams(**json.loads(args.params)), posture=posture)
    acc = np.zeros((2, 4, 4))  # phase, limb: sum Fn, Fn*vx, Fn*|vt|, Fn*Ft/Fn
    rest = np.zeros((4, 3))
    n_rest = 0
    saturated = []
    frc, vel = np.zeros(6), np.zeros(6)

    def limb_of(geom: np.ndarray) -> tuple[int, int]:
        """(limb, the limb's geom) of a limb-floor contact, else (-1, -1)."""
        lb = touch.segment_limb[geom]
        for side in (0, 1):
            if lb[side] >= 0 and not touch.is_robot[geom[1 - side]]:
                return int(lb[side]), int(geom[side])
        return -1, -1

    def hook(d: mujoco.MjData) -> None:
        nonlocal n_rest
        if d.time < REST_S:
            n_rest += 1
        elif d.time < SKIP_S:
            return
        for c in range(d.ncon):
            con = d.contact[c]
            k, g = limb_of(con.geom)
            if k < 0 or con.efc_address < 0:
                continue
            mujoco.mj_contactForce(m, d, c, frc)
            if d.time < REST_S:  # force on the limb, world frame
                sign = 1.0 if con.geom[0] == g else -1.0
                rest[k] -= sign * (con.frame.reshape(3, 3).T @ frc[:3])
                continue
            fn = d.efc_force[con.efc_address]
            if fn <= 1.0:
                continue
            body = m.geom_bodyid[g]
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, body, vel, 0)
            v = vel[3:] + np.cross(vel[:3], con.pos - d.xpos[body])  # contact-point velocity
            phase = 1 if crawler.mp.state["z"][PITCH[k]] > 0 else 0
            ratio = np.hypot(frc[1], frc[2]) / max(frc[0], 1e-9)
            acc[phase, k] += [fn, fn * v[0], fn * np.hypot(v[0], v[1]), fn * ratio]
        if d.time >= SKIP_S:
            saturated.append(np.abs(d.actuator_force) >= 0.99 * m.actuator_forcerange[:, 1])

    robot.add_step_hook(hook)
    xs = []

    def tick(reading: Reading) -> bool:
        xs.append((reading.time, reading.base_pos[0]))
        return robot.torso_or_head_on_floor()

    run(SafeRobot(robot), crawler, args.duration, on_tick=tick)
    xs = np.array(xs)
    after = xs[xs[:, 0] >= SKIP_S]
    print(f"ran {xs[-1, 0]:.2f} s; forward speed after {SKIP_S:g} s: "
          f"{(after[-1, 1] - after[0, 1]) / (after[-1, 0] - after[0, 0]):.4f} m/s")  # fmt: skip
    at_rest = {lb: np.round(rest[k] / max(n_rest, 1), 1).tolist() for k, lb in enumerate(LIMBS)}
    print("floor force on each limb at rest (x, y, z) N:", at_rest)
    for phase, label in ((0, "stance"), (1, "swing")):
        for k, lb in enumerate(LIMBS):
            f = acc[phase, k, 0]
            share = f / max(acc[:, k, 0].sum(), 1e-9)
            vx, vt, cone = acc[phase, k, 1:] / f
            print(f"{label:6s} {lb:9s}: load share {share:.2f}  slip vx {vx:+.4f} m/s  "
                  f"|v| {vt:.4f} m/s  Ft/Fn {cone:.2f}")  # fmt: skip
    sat = np.mean(saturated, axis=0)
    names = [m.actuator(i).name for i in range(m.nu)]
    limited = {n: round(float(s), 2) for n, s in zip(names, sat, strict=True) if s > 0.02}
    print("time at the force limit:", limited)


if __name__ == "__main__":
    main()
