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


def test_a_palm_turned_to_face_a_direction_as_well_as_reaching_its_point() -> None:
    # on all fours, the left palm 0.25 m ahead of the shoulder and 0.2 m up, facing forward
    # (the pad's normal along the heading): the point alone leaves it facing ~20 deg off
    from icub_cpg.robot.icub import JOINT_NAMES

    robot = SimRobot(posture="all_fours", seed=0)
    k = robot.kinematics
    q0 = np.asarray(robot.read().q, dtype=float)
    m, d = robot.model, robot.data
    root = m.body("root_link").id
    R, o = d.xmat[root].reshape(3, 3), d.xpos[root]
    fwd = R.T @ np.array([1.0, 0.0, 0.0])  # the robot faces world +x at the start
    shoulder = d.xpos[m.body("l_shoulder_1").id]
    target = R.T @ (shoulder + np.array([0.25, 0.0, 0.2 - shoulder[2]]) - o)
    joints = [n for n in JOINT_NAMES if n.startswith("l_")
              and any(p in n for p in ("shoulder", "elbow", "wrist"))]  # fmt: skip

    def facing_error_deg(q: np.ndarray) -> float:
        _, rot = k.pose(q, "l_palm")
        return float(np.degrees(np.arccos(np.clip(rot[:, 2] @ fwd, -1.0, 1.0))))

    q_point = k.solve("l_palm", target, q0, joints)
    q_face = k.solve("l_palm", target, q0, joints, normal=fwd)
    assert np.linalg.norm(k.point(q_face, "l_palm") - target) < 2e-3
    assert facing_error_deg(q_face) < 2.0
    assert facing_error_deg(q_point) > 10.0
    with pytest.raises(ValueError, match="normal"):
        k.solve("l_palm", target, q0, joints, normal=np.zeros(3))
