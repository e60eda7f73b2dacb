"""How far the body reaches over the floor while it gets from sitting onto all fours, each
way: per side, the farthest forward and sideways points (m, in the seated root's frame: x
forward, y left) that any robot collision geom covers, and the bodies that reach furthest
forward.  ``docs/scenario.md`` uses it: both rises reach 0.65-0.69 m ahead, so an obstacle
nearer than that in front is touched whichever way the robot rises.

Each run: nominal physics, a tuning start seed (``runs.seeds.TUNING_SEEDS``), the package's
sitting -> all fours (``right``) and its mirror image (``left``), as the scenario runs them.
Every 10 physics steps each robot collision geom (its segment for a capsule, its corners for
a box) is taken in the seated root's frame at the start.

    PYTHONPATH=src .venv/bin/python experiments/rise_sweep.py [SEED ...]   (default 4)
"""

from __future__ import annotations

import math
import sys

import mujoco
import numpy as np

from icub_cpg.behaviors.crawl import heading
from icub_cpg.behaviors.episode import run_episode
from icub_cpg.behaviors.transition import PostureTransition, mirrored, transition_between
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.transition import _Over
from icub_cpg.sim.robot import SimRobot


def geom_points(m: mujoco.MjModel, d: mujoco.MjData, g: int) -> list[tuple[float, float, float]]:
    """(x, y, radius) points (world, m) covering geom ``g`` seen from above."""
    pos, rot, size = d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3), m.geom_size[g]
    kind = m.geom_type[g]
    if kind in (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER):
        ends = [pos + s * size[1] * rot[:, 2] for s in (-1.0, 0.0, 1.0)]
        return [(float(p[0]), float(p[1]), float(size[0])) for p in ends]
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        corners = [pos + rot @ (np.array([i, j, k]) * size)
                   for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]  # fmt: skip
        return [(float(p[0]), float(p[1]), 0.0) for p in corners]
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return [(float(pos[0]), float(pos[1]), float(size[0]))]
    return [(float(pos[0]), float(pos[1]), float(m.geom_rbound[g]))]


def sweep(seed: int, side: str) -> tuple[list[tuple[float, float]], dict[str, tuple]]:
    """The covered points (x, y) of one rise, and per body its furthest-forward point
    (x, y, time s)."""
    robot = SimRobot(posture="sitting", seed=seed)
    m, d = robot.model, robot.data
    root = m.body("root_link").id
    geoms = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == root
             and m.geom_contype[g] | m.geom_conaffinity[g]]  # fmt: skip
    mujoco.mj_forward(m, d)
    p0 = d.xpos[root][:2].copy()
    psi = heading(d.xquat[root].copy())  # the behaviours' heading (the root's x points back)
    c, s = math.cos(psi), math.sin(psi)
    pts: list[tuple[float, float]] = []
    far: dict[str, tuple[float, float, float]] = {}
    count = [0]

    def hook(data: mujoco.MjData) -> None:
        count[0] += 1
        if count[0] % 10:
            return
        for g in geoms:
            body = m.body(m.geom_bodyid[g]).name
            for x, y, r in geom_points(m, data, g):
                dx, dy = x - p0[0], y - p0[1]
                lx, ly = c * dx + s * dy + r, -s * dx + c * dy
                pts.append((lx, ly))
                if lx > far.get(body, (-math.inf,))[0]:
                    far[body] = (lx, ly, float(data.time))

    robot.add_step_hook(hook)
    safe = SafeRobot(robot)
    plan = transition_between("sitting", "all_fours", safe.joint_limits)
    tr = PostureTransition(mirrored(plan) if side == "left" else plan)
    run_episode(safe, tr, 20.0, [_Over(lambda: tr.finished)], record=False)
    if not tr.succeeded:
        print(f"seed {seed} {side}: the transition failed: {tr.failure}", file=sys.stderr)
    robot.close()
    return pts, far


def main(seeds: list[int]) -> None:
    for side in ("right", "left"):
        for seed in seeds:
            pts, far = sweep(seed, side)
            xy = np.array(pts)
            top = sorted(far.items(), key=lambda kv: -kv[1][0])[:4]
            print(
                f"{side} seed {seed}: x {xy[:, 0].min():.2f}..{xy[:, 0].max():.2f} m, "
                f"y {xy[:, 1].min():.2f}..{xy[:, 1].max():.2f} m; furthest forward: "
                + ", ".join(f"{b} {x:.3f} (y {y:+.3f}, {t:.1f} s)" for b, (x, y, t) in top)
            )


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [4])
