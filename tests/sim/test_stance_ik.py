"""Whole-body IK on supports (sim.ik.StanceIK) through SimKinematics.solve_stance."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.robot.icub import LIMBS, PARTS
from icub_cpg.robot.protocol import StanceKinematics, find
from icub_cpg.sim.robot import SimRobot

JOINTS = [*PARTS["torso"], *PARTS["left_arm"], *PARTS["right_arm"][:4],
          *PARTS["left_leg"][:4], *PARTS["right_leg"][:4]]  # fmt: skip


@pytest.fixture(scope="module")
def start():
    robot = SimRobot(posture="all_fours", seed=21)
    r = robot.read()
    st = find(robot.kinematics, StanceKinematics)
    assert st is not None
    points = {x: st.world_point(r.q, r.base_pos, r.base_quat, st.support_frames[x]) for x in LIMBS}
    return robot, r, st, points


def test_palm_frame_is_the_simulated_palm(start) -> None:
    robot, _r, _st, points = start
    assert points["left_arm"] == pytest.approx(robot.palm_position("left"), abs=1e-9)
    assert points["right_arm"] == pytest.approx(robot.palm_position("right"), abs=1e-9)


def test_three_supports_held_while_the_palm_reaches_ahead(start) -> None:
    _robot, r, st, points = start
    three = [x for x in LIMBS if x != "left_arm"]
    tri = np.array([points[x][:2] for x in three])
    target = points["left_arm"] + np.array([0.15, 0.0, 0.0])
    target[2] = 0.0
    sol = st.solve_stance(r.q, r.base_pos, r.base_quat, JOINTS,
                          {st.support_frames[x]: points[x] for x in three},
                          reach=(st.support_frames["left_arm"], target), com_xy=tri.mean(axis=0),
                          com_polygon=tri, com_margin=0.03, iters=100)  # fmt: skip
    assert sol.error < 0.01
    assert sol.support_error < 1e-3
    for x in three:  # each support is where it was, with the solution's base
        p = st.world_point(sol.q, sol.base_pos, sol.base_quat, st.support_frames[x])
        assert np.linalg.norm(p - points[x]) < 1e-3
    com = st.com(sol.q, sol.base_pos, sol.base_quat)[:2]
    assert com == pytest.approx(sol.com[:2], abs=1e-6)
    # the centre of mass is inside the triangle, at least ~3 cm from each edge
    for a, b in zip(tri, np.roll(tri, -1, axis=0), strict=True):
        edge = b - a
        normal = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
        inward = normal if normal @ (tri.mean(axis=0) - a) > 0 else -normal
        assert inward @ (com - a) > 0.025
