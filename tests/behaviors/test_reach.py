"""The reach manager on the simulated iCub: short runs on held-out seeds, measured numbers."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors.reach import REACH_TOL, Reach, start_frame, to_start, to_world
from icub_cpg.robot.icub import JOINT_NAMES
from icub_cpg.runs.reach import reach_once
from icub_cpg.runs.seeds import holdout

SEED = holdout(1)[0]  # 20: no choice of a reach constant looked at it


@pytest.fixture(scope="module")
def seated() -> object:
    return reach_once([0.25, 0.1, 0.35], hand="auto", posture="sitting", duration=3.0, seed=SEED)


def test_seated_reach_gets_within_2_cm_in_3_s(seated) -> None:
    s = seated.summary
    assert s["fell"] is False
    assert s["reached"] is True
    assert s["final_error_m"] <= REACH_TOL
    assert s["time_to_reach_s"] is not None and s["time_to_reach_s"] <= 3.0
    assert s["hand"] == "left"  # the target is on the left
    assert s["support_limbs"] == []


def test_seated_reach_measures_the_simulated_palm(seated) -> None:
    # the final error is the physics' palm against the target, recorded every tick
    dist = np.linalg.norm(seated.palm - seated.target, axis=1)
    assert dist[0] > 0.2  # the hand starts far from the target
    assert seated.summary["final_error_m"] == pytest.approx(dist[-1])


def test_goals_go_through_the_primitives_without_jumps(seated) -> None:
    # the goal jumps to the IK answer at once; the primitives' outputs move there smoothly
    goal_jump = np.abs(seated.goal[0] - seated.q[0]).max()
    output_steps = np.abs(np.diff(seated.output, axis=0)).max()
    assert goal_jump > 0.5
    assert output_steps < 0.1 * goal_jump


def test_moving_target_is_tracked_within_3_cm() -> None:
    run = reach_once([0.25, 0.1, 0.35], hand="left", posture="sitting", moving=(0.0, -0.05),
                     duration=4.0, seed=SEED)  # fmt: skip
    s = run.summary
    assert s["fell"] is False
    assert s["tracking_error_m"] is not None and s["tracking_error_m"] <= 0.03
    assert run.target[-1][1] == pytest.approx(0.1 - 0.05 * 4.0, abs=0.01)  # it did move
    tracking = run.t >= run.t[-1] - 2.0  # while following: 5 cm/s needs ~0.002 rad per tick
    steps = np.abs(np.diff(run.output[tracking], axis=0)).max()
    assert steps < 0.01


def test_unreachable_target_gives_the_closest_point_without_a_fall() -> None:
    run = reach_once([0.9, 0.1, 0.35], hand="left", posture="sitting", duration=2.0, seed=SEED)
    s = run.summary
    assert s["reached"] is False
    assert s["fell"] is False
    closest = np.array(s["closest_point"])
    target = np.array([0.9, 0.1, 0.35])
    assert np.linalg.norm(closest - target) > 0.3  # far short: the arm is ~0.45 m long
    assert np.linalg.norm(run.palm[-1] - closest) < 0.05  # the palm went there


def _all_fours_palm(hand: str = "left") -> np.ndarray:
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot(posture="all_fours", seed=SEED)
    r = robot.read()
    return to_start(start_frame(r.base_pos, r.base_quat), robot.palm_position(hand))


@pytest.mark.xfail(strict=True, reason="on all fours a mark 0.15 m ahead of the palm is out of "
                   "the arm's reach with the body held, and no measured lean of the body brought "
                   "it within reach without the body rolling onto the lifted hand "
                   "(docs/reaching.md, Limits)")  # fmt: skip
def test_all_fours_floor_mark_reach() -> None:
    palm = _all_fours_palm()
    target = [palm[0] + 0.15, palm[1], 0.0]
    run = reach_once(target, hand="left", posture="all_fours", duration=3.0, seed=SEED)
    s = run.summary
    assert s["fell"] is False
    assert s["support_limbs"] == ["right_arm", "left_leg", "right_leg"]
    assert s["reached"] is True and s["time_to_reach_s"] <= 3.0


def test_all_fours_mark_out_of_reach_gives_the_closest_point_without_a_fall() -> None:
    palm = _all_fours_palm()
    target = np.array([palm[0] + 0.12, palm[1], 0.0])
    run = reach_once(target, hand="left", posture="all_fours", duration=3.0, seed=SEED)
    s = run.summary
    assert s["fell"] is False
    assert s["reached"] is False
    assert s["support_limbs"] == ["right_arm", "left_leg", "right_leg"]
    closest = np.array(s["closest_point"])
    # nearer the mark than the resting palm, and the simulated palm ended nearer the mark too
    # (not on the closest point itself: 3.6 cm from it on this seed, docs/reaching.md)
    assert np.linalg.norm(closest - target) < np.linalg.norm(palm - target) - 0.02
    assert np.linalg.norm(run.palm[-1] - target) < np.linalg.norm(palm - target) - 0.02


def test_start_frame_round_trip_and_heading() -> None:
    quat = np.array([np.cos(0.3), 0.0, 0.0, np.sin(0.3)]) @ np.eye(4)  # yaw 0.6 about z
    # an upright root link (x backward) yawed by 0.6 rad: heading 0.6 + pi
    frame = start_frame(np.array([1.0, 2.0, 0.4]), quat)
    assert frame[0] == pytest.approx([1.0, 2.0, 0.0])
    p = np.array([0.3, -0.2, 0.1])
    assert to_start(frame, to_world(frame, p)) == pytest.approx(p)
    fwd = frame[1][:, 0]
    assert np.arctan2(fwd[1], fwd[0]) == pytest.approx(0.6 - np.pi)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"target": [1.0, 2.0]}, "target"), ({"target": [0.1, np.nan, 0.0]}, "target"),
     ({"target": [0.1, 0.0, 0.0], "hand": "both"}, "hand"),
     ({"target": [0.1, 0.0, 0.0], "posture": "standing"}, "posture")],
)  # fmt: skip
def test_bad_arguments_are_refused_naming_the_field(kwargs, field) -> None:
    with pytest.raises(ValueError, match=f"^{field}:"):
        Reach(**kwargs)


def test_arm_joints_name_the_reaching_arm() -> None:
    r = Reach([0.2, 0.0, 0.3], hand="right")
    r.hand = "right"
    assert all(j in JOINT_NAMES and j.startswith("r_") for j in r.arm_joints)
