"""IK (mink) of the stick tips and soles on the drum stand, through the Kinematics protocol."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.robot.icub import LIMB_DOFS
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand


@pytest.fixture(scope="module")
def robot() -> SimRobot:
    return SimRobot(DrumStand(), noise=0.0)


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("drum", ["snare", "tom"])
@pytest.mark.parametrize("dz", [0.12, -0.03])
def test_sticks_reach_snare_and_tom(robot: SimRobot, side: str, drum: str, dz: float) -> None:
    k = robot.kinematics
    q0 = robot.read().q
    target = k.point(q0, drum) + np.array([0.0, 0.0, dz])
    joints = LIMB_DOFS[f"{side}_arm"]
    q = k.solve(f"stick_tip_{side}", target, q0, joints)
    assert np.linalg.norm(k.point(q, f"stick_tip_{side}") - target) < 1e-3
    moved = np.flatnonzero(np.abs(q - q0) > 1e-9)
    assert set(np.asarray(robot.joint_names)[moved]) <= set(joints)  # only the 4 arm joints
    lo, hi = robot.joint_limits.T
    assert np.all(q >= lo) and np.all(q <= hi)


def test_sole_presses_pedal(robot: SimRobot) -> None:
    k = robot.kinematics
    q0 = robot.read().q
    target = k.point(q0, "bass") - np.array([0.0, 0.0, 0.03])
    q = k.solve("sole_right", target, q0, LIMB_DOFS["right_leg"])
    assert np.linalg.norm(k.point(q, "sole_right") - target) < 1e-3


def test_a_frozen_joint_at_its_limit_neither_blocks_the_solve_nor_moves() -> None:
    # the neck pitched up to 0.01 rad from its limit (the scenario's gaze) while an arm
    # reaches: inside mink's limit margin, a frozen joint made the QP infeasible
    robot = SimRobot(noise=0.0)
    k = robot.kinematics
    q0 = robot.read().q.copy()
    names = list(robot.joint_names)
    i = names.index("neck_pitch")
    q0[i] = robot.joint_limits[i, 1] - 0.01
    joints = LIMB_DOFS["left_arm"]
    palm = k.point(q0, "l_hand")
    target = palm + np.array([0.03, 0.0, 0.03])
    q = k.solve("l_hand", target, q0, joints)
    assert np.linalg.norm(k.point(q, "l_hand") - target) < 1e-3
    assert q[i] == q0[i]  # given back as it was
    moved = np.flatnonzero(np.abs(q - q0) > 1e-9)
    assert set(np.asarray(names)[moved]) <= set(joints)
