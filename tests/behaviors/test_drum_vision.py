"""The drum tracker: the eyes are pointed at the drums; without eyes the kit's positions stay."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors.drum_plan import DrumJoints
from icub_cpg.behaviors.drum_vision import EYES, GAZE_JOINTS, DrumTracker
from icub_cpg.robot.icub import DRUM_DOFS
from icub_cpg.robot.icub import PARTS as BODY_PARTS
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand


@pytest.fixture(scope="module")
def robot() -> SimRobot:
    return SimRobot(DrumStand(), seed=0)


def test_gaze_points_the_left_eye_at_the_middle_of_the_played_drums(robot) -> None:
    joints = DrumJoints.of(robot, DRUM_DOFS, robot.read().q)
    tracker = DrumTracker(robot.drum_kit(), robot, robot.kinematics, vision=True)
    assert tracker.sees
    played = {"snare", "tom"}
    gaze = tracker.gaze(joints, played)
    head = BODY_PARTS["head"]
    start = joints.q_start[joints.idx][joints.part_idx["head"]]
    assert gaze[head.index("neck_roll")] == start[head.index("neck_roll")]  # roll kept
    assert all(abs(gaze[head.index(j)] - start[head.index(j)]) > 0.01 for j in GAZE_JOINTS)
    q = joints.q_start.copy()
    q[joints.idx[joints.part_idx["head"]]] = gaze
    cam = robot.camera_info(EYES[0])
    p, R = robot.kinematics.pose(q, cam.frame)
    eye, axis = p + R @ cam.pos, (R @ cam.rot)[:, 2]
    aim = np.mean([tracker.kit[n].pos for n in played], axis=0)
    to_aim = (aim - eye) / np.linalg.norm(aim - eye)
    assert np.degrees(np.arccos(np.clip(to_aim @ axis, -1.0, 1.0))) < 0.5


def test_without_eyes_the_kit_positions_and_start_gaze_stay(robot) -> None:
    joints = DrumJoints.of(robot, DRUM_DOFS, robot.read().q)
    tracker = DrumTracker(robot.drum_kit(), None, robot.kinematics, vision=True)
    assert not tracker.sees
    start = joints.q_start[joints.idx][joints.part_idx["head"]]
    assert np.array_equal(tracker.gaze(joints, {"snare"}), start)
    assert all(np.array_equal(tracker.est[d.name], d.pos) for d in robot.drum_kit())
    off = DrumTracker(robot.drum_kit(), robot, robot.kinematics, vision=False)
    assert not off.sees  # vision off: eyes only aim the head
