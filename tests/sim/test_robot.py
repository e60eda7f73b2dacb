"""The MuJoCo Robot backend: posture holding, determinism, sensor faults, pushes, kinematics."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from icub_cpg.behaviors.loop import run
from icub_cpg.behaviors.posture import PostureHold
from icub_cpg.robot.icub import JOINT_NAMES
from icub_cpg.robot.protocol import Robot
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.sim.pads import GROUND_POINTS
from icub_cpg.sim.robot import POSTURE_BANDS, SimRobot

HANDS_AND_KNEES = ["l_hand", "l_lower_leg", "r_hand", "r_lower_leg"]


def test_is_a_robot() -> None:
    assert isinstance(SimRobot(), Robot)
    assert isinstance(SafeRobot(SimRobot()), Robot)


@pytest.mark.xfail(
    strict=True,
    reason="the all-fours posture searched with probes (2026-12-17) rests with the toes on the "
    "floor's edge: the left foot touches it in 1 of 900 ticks (seed 1); its crawl needs them "
    "there (ankle pitch 0.1 or 0.2 rad lifts them 2-11 mm, and the hold-off drift of the tuning "
    "screen grows from 8 to 39 or 20 deg/min); issue 15",
)
def test_all_fours_holds_ten_seconds_on_hands_and_knees() -> None:
    robot = SimRobot(seed=1)
    heights, contacts = [], []

    def tick(reading) -> None:
        heights.append(robot.torso_height())
        contacts.append(robot.floor_contacts())

    reading = run(SafeRobot(robot), PostureHold("all_fours"), 10.0, on_tick=tick)
    lo, hi = POSTURE_BANDS["all_fours"]
    after_settling = heights[100:]
    assert lo <= min(after_settling) and max(after_settling) <= hi
    assert max(after_settling) - min(after_settling) < 0.005  # steady within 5 mm
    assert all(c == HANDS_AND_KNEES for c in contacts[100:])
    assert all(f > 10.0 for f in reading.touch.values())
    assert sum(reading.touch.values()) == pytest.approx(robot.info.total_mass * 9.81, rel=0.1)
    assert robot.stayed_up("all_fours")


def test_sitting_stays_up() -> None:
    robot = SimRobot(posture="sitting")
    run(SafeRobot(robot), PostureHold("sitting"), 5.0)
    assert robot.stayed_up("sitting")
    assert "root_link" in robot.floor_contacts()


def test_a_posture_given_by_its_joints_is_placed_without_changing_the_named_one() -> None:
    from icub_cpg.robot.icub import POSTURES

    hip = JOINT_NAMES.index("l_hip_pitch")
    named_hip = POSTURES["all_fours"]["l_hip_pitch"]
    other = round(named_hip + 0.12, 3)
    joints = {**POSTURES["all_fours"], "l_hip_pitch": other, "r_hip_pitch": other}
    moved, named = SimRobot(noise=0.0, posture_joints=joints), SimRobot(noise=0.0)
    # the position targets hold the placed posture
    for robot, want in ((moved, other), (named, named_hip)):
        assert robot.data.ctrl[robot.info.actuator_ids][hip] == pytest.approx(want, abs=1e-12)
    assert POSTURES["all_fours"]["l_hip_pitch"] == named_hip


@pytest.mark.xfail(
    strict=True,
    reason="in the all-fours posture searched with probes (2026-12-17) the knees carry about "
    "140 N each and the hip pitch settles 0.055 rad off its target at rest; issue 15",
)
def test_the_placed_posture_settles_near_its_targets_under_load() -> None:
    from icub_cpg.robot.icub import POSTURES

    hip = JOINT_NAMES.index("l_hip_pitch")
    robot = SimRobot(noise=0.0)
    assert robot.read().q[hip] == pytest.approx(POSTURES["all_fours"]["l_hip_pitch"], abs=0.05)


def _trajectory(seed: int) -> np.ndarray:
    robot = SimRobot(seed=seed)
    out = []
    run(SafeRobot(robot), PostureHold("all_fours"), 1.0, on_tick=lambda r: out.append(r.q))
    return np.array(out)


def test_same_seed_same_trajectory() -> None:
    a, b, c = _trajectory(5), _trajectory(5), _trajectory(6)
    assert np.array_equal(a, b)
    assert np.max(np.abs(a - c)) > 1e-3


def test_touch_fault_reads_zero() -> None:
    robot = SimRobot()
    robot.advance(0.5)
    assert robot.read().touch["left_leg"] > 10.0
    robot.fail_touch(["left_leg"])
    assert robot.read().touch["left_leg"] == 0.0
    assert robot.read().touch["right_leg"] > 10.0
    with pytest.raises(ValueError, match=r"^touch_fault:"):
        robot.fail_touch(["tail"])


def test_push_moves_the_base_sideways() -> None:
    robot = SimRobot()
    robot.command(robot.read().q)
    robot.advance(0.5)
    y0 = robot.read().base_pos[1]
    # 60 N s over 0.1 s is 600 N, above the 324 N of static friction under the robot
    robot.push(np.array([0.0, 60.0, 0.0]), at=robot.time + 0.01)
    robot.advance(0.5)
    assert robot.read().base_pos[1] - y0 > 0.01


def test_kinematics_matches_the_simulated_pose() -> None:
    robot = SimRobot(noise=0.0)
    robot.advance(0.2)
    reading = robot.read()
    m, d = robot.model, robot.data
    mujoco.mj_forward(m, d)  # after mj_step, xpos still holds the previous step's positions
    root = m.body("root_link").id
    R = d.xmat[root].reshape(3, 3)
    for body in ("l_hand", "r_lower_leg", "head"):
        world = d.xpos[m.body(body).id]
        assert np.allclose(robot.kinematics.point(reading.q, body), R.T @ (world - d.xpos[root]),
                           atol=1e-9)  # fmt: skip
    q = reading.q.copy()
    q[JOINT_NAMES.index("l_elbow")] += 0.3
    assert not np.allclose(
        robot.kinematics.point(q, "l_hand"), robot.kinematics.point(reading.q, "l_hand")
    )


def test_kinematics_reuses_a_posture_but_follows_every_change() -> None:
    # one pass per posture (SimKinematics keeps the last q): the same answers as a fresh pass
    robot = SimRobot(noise=0.0)
    kin, q = robot.kinematics, robot.read().q
    fresh = SimRobot(noise=0.0).kinematics
    bent = q.copy()
    bent[JOINT_NAMES.index("l_elbow")] += 0.3
    for qi in (q, q, bent, q, bent):  # repeated, changed, changed back
        for frame in ("l_hand", "r_lower_leg"):
            assert np.array_equal(kin.point(qi, frame), fresh.point(qi.copy(), frame))
    moved = q.copy()  # the caller changes its own array in place: still seen
    before = kin.point(moved, "l_hand")
    moved[JOINT_NAMES.index("l_shoulder_pitch")] += 0.2
    assert not np.allclose(kin.point(moved, "l_hand"), before)
    with pytest.raises(ValueError, match="frame"):
        kin.point(q, "no_such_frame")


def test_bad_command_shape_is_refused() -> None:
    with pytest.raises(ValueError, match=r"^targets:"):
        SimRobot().command(np.zeros(5))


@pytest.mark.parametrize("degrees", [0.0, 8.0])
def test_the_ground_points_lie_on_the_floor_on_all_fours(degrees: float) -> None:
    # SimRobot.ground_points (the crawler's incline estimate uses them), once the robot has
    # settled on all fours
    from icub_cpg.sim.worlds import Slope, floor_normal

    robot = SimRobot(world=Slope(degrees), seed=0)
    assert robot.ground_points == GROUND_POINTS
    reading = robot.read()
    m, d = robot.model, robot.data
    rot = d.xmat[m.body("root_link").id].reshape(3, 3)
    normal, floor = floor_normal(m), m.geom_pos[robot.info.floor_geom]
    for limb, (frame, offset) in robot.ground_points.items():
        local = robot.kinematics.point(reading.q, frame, np.array(offset))
        height = float(normal @ (rot @ local + reading.base_pos - floor))
        assert abs(height) < 0.01, (limb, height)


def test_edit_model_changes_this_robots_model_only() -> None:
    def heavier_head(model) -> None:
        model.body_mass[model.body("head").id] *= 2.0

    plain, edited = SimRobot(), SimRobot(edit_model=heavier_head)
    head = plain.model.body("head").id
    assert edited.model.body_mass[head] == pytest.approx(2.0 * plain.model.body_mass[head])
    assert SimRobot().model.body_mass[head] == plain.model.body_mass[head]  # not the cache's


def test_self_contact_peak_is_the_largest_robot_robot_force_since_the_last_call() -> None:
    from icub_cpg.robot.protocol import SelfContact, find

    robot = SimRobot(posture="sitting")
    assert find(robot, SelfContact) is robot
    first = robot.self_contact_peak_n()
    assert 0.0 <= first < 20.0  # seated at rest: the arms barely touch the thighs
    q = robot.read().q.copy()
    for side in "lr":  # press the forearms down onto the thighs
        q[JOINT_NAMES.index(f"{side}_shoulder_pitch")] = 0.15
        q[JOINT_NAMES.index(f"{side}_elbow")] = 1.6
    robot.command(q)
    robot.advance(0.5)
    pressed = robot.self_contact_peak_n()
    assert pressed > first
    assert robot.self_contact_peak_n() <= pressed  # the peak restarts at each call
