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
