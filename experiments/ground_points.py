"""Where each hand and shin meets the ground while crawling: ``sim.pads.GROUND_POINTS``.

Crawls with the defaults (tuning seed 0 unless told), on the flat and up a slope, and for each
limb averages the floor contacts of its pad's body (``sim.pads.PAD_BODY``), weighted by their
normal force, in that body's frame, over the run after the start-up (4 s).  Prints each
surface's points and their mean, as the ``GROUND_POINTS`` literal.

    .venv/bin/python experiments/ground_points.py [--seed 0] [--duration 20] [--slope 8]
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from icub_cpg.behaviors.crawl import CrawlParams
from icub_cpg.robot.icub import LIMBS
from icub_cpg.runs.crawl import crawl_once
from icub_cpg.sim.pads import PAD_BODY
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import Slope

SKIP_S = 4.0
"""Start-up skipped (s): the rhythms grow over the first cycles."""


def measure(seed: int, duration: float, slope: float) -> dict[str, np.ndarray]:
    """Force-weighted mean contact point (m) of each limb in its pad body's frame."""
    sums = {limb: np.zeros(3) for limb in LIMBS}
    weights = dict.fromkeys(LIMBS, 0.0)
    force = np.zeros(6)

    def hook(m: mujoco.MjModel, d: mujoco.MjData) -> None:
        if d.time < SKIP_S:
            return
        for i in range(d.ncon):
            c = d.contact[i]
            if floor not in (c.geom1, c.geom2):
                continue
            other = c.geom2 if c.geom1 == floor else c.geom1
            limb = by_body.get(int(m.geom_bodyid[other]))
            if limb is None:
                continue
            mujoco.mj_contactForce(m, d, i, force)
            fn = abs(force[0])
            body = bodies[limb]
            p = d.xmat[body].reshape(3, 3).T @ (c.pos - d.xpos[body])
            sums[limb] += fn * p
            weights[limb] += fn

    original = SimRobot.__init__

    def patched(self: SimRobot, *args: object, **kw: object) -> None:
        original(self, *args, **kw)
        nonlocal floor, by_body, bodies
        m = self.model
        floor = self.info.floor_geom
        bodies = {limb: m.body(PAD_BODY[limb]).id for limb in LIMBS}
        by_body = {b: limb for limb, b in bodies.items()}
        self.add_step_hook(lambda d: hook(m, d))

    floor, by_body, bodies = -1, {}, {}
    SimRobot.__init__ = patched  # type: ignore[method-assign]
    try:
        world = Slope(slope) if slope else None
        crawl_once(CrawlParams(), duration, world=world, seed=seed)
    finally:
        SimRobot.__init__ = original  # type: ignore[method-assign]
    return {limb: sums[limb] / max(weights[limb], 1e-9) for limb in LIMBS}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--slope", type=float, default=8.0)
    args = ap.parse_args()
    flat = measure(args.seed, args.duration, 0.0)
    up = measure(args.seed, args.duration, args.slope)
    for limb in LIMBS:
        gap = 1000 * np.linalg.norm(flat[limb] - up[limb])
        print(f"{limb}: flat {np.round(flat[limb], 3)}, {args.slope:g} deg {np.round(up[limb], 3)}"
              f" ({gap:.1f} mm apart)")  # fmt: skip
    print("GROUND_POINTS = {")
    for limb in LIMBS:
        mean = tuple(round(float(v), 3) + 0.0 for v in (flat[limb] + up[limb]) / 2)
        print(f'    "{limb}": ("{PAD_BODY[limb]}", {mean}),')
    print("}")


if __name__ == "__main__":
    main()
