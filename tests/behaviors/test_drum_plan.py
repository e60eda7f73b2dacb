"""Stroke planning: a stroke passes through the head at the stick's spot; timing is learned."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors.drum_plan import (
    ARM_DEPTH,
    ARM_TOP,
    ELBOW_OUT_JOINT,
    FRAMES,
    IK_TOLERANCE,
    LAG_RANGE,
    PEDAL_DEPTH,
    PEDAL_TOP,
    SERVO_LAG,
    SPOT,
    ContactTiming,
    DrumJoints,
    StrokePlanner,
)
from icub_cpg.robot.icub import DRUM_DOFS
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand


@pytest.fixture(scope="module")
def planner() -> StrokePlanner:
    robot = SimRobot(DrumStand(), seed=0)
    joints = DrumJoints.of(robot, DRUM_DOFS, robot.read().q)
    return StrokePlanner(robot.kinematics, joints, {d.name: d for d in robot.drum_kit()})


def _tip(planner: StrokePlanner, part: str, q_part: np.ndarray) -> np.ndarray:
    jn = planner.joints
    q = jn.q_start.copy()
    q[jn.idx[jn.part_idx[part]]] = q_part
    return planner.kin.point(q, FRAMES[part])


@pytest.mark.parametrize(
    ("part", "drum"), [("right_arm", "snare"), ("left_arm", "tom"), ("right_leg", "bass")]
)
def test_stroke_goes_from_above_the_head_to_below_it(planner, part: str, drum: str) -> None:
    info = planner.kit[drum]
    s = planner.stroke(part, drum, info.pos)
    pedal = info.kind == "pedal"
    top, depth = (PEDAL_TOP, PEDAL_DEPTH) if pedal else (ARM_TOP, ARM_DEPTH)
    spot = info.pos.copy()
    if not pedal:  # off the centre towards the stick's own side
        side = np.sign(planner.kin.point(planner.joints.q_start, FRAMES[part])[1])
        spot[1] += side * SPOT * info.radius
    up = np.array([0.0, 0.0, top])
    assert np.linalg.norm(_tip(planner, part, s.top) - (spot + up)) < IK_TOLERANCE
    down = np.array([0.0, 0.0, depth])
    assert np.linalg.norm(_tip(planner, part, s.goal + s.delta) - (spot - down)) < IK_TOLERANCE
    assert s.error < IK_TOLERANCE
    assert 0.0 < s.contact < 0.5  # the tip meets the head before the lowest point
    assert np.array_equal(s.target, info.pos)


def test_stroke_is_replanned_only_when_the_drum_moved(planner) -> None:
    pos = planner.kit["snare"].pos
    s = planner.stroke("right_arm", "snare", pos)
    assert planner.stroke("right_arm", "snare", pos + np.array([0.001, 0.0, 0.0])) is s
    new = pos + np.array([0.0, 0.01, 0.0])
    moved = planner.stroke("right_arm", "snare", new)
    assert moved is not s and np.allclose(moved.target, new)
    assert not np.allclose(moved.goal, s.goal)


def test_elbow_out_joint_is_the_shoulder_roll() -> None:
    assert ELBOW_OUT_JOINT == {"left_arm": "l_shoulder_roll", "right_arm": "r_shoulder_roll"}


def test_contact_timing_learns_each_kind_of_stroke() -> None:
    key = ("right_arm", "rest", "snare")
    timing = ContactTiming(gain=0.3)
    assert timing.lag("right_arm", key) == SERVO_LAG  # not heard yet: the limb's lag
    timing.observe("right_arm", key, 0.02)  # 20 ms late: the first hit sets the lag (gain 1)
    assert timing.lag("right_arm", key) == pytest.approx(SERVO_LAG - 0.02)
    assert timing.limb["right_arm"] == pytest.approx(SERVO_LAG - 0.3 * 0.02)
    timing.observe("right_arm", key, -0.01)  # the second by half (1/n > gain)
    assert timing.lag("right_arm", key) == pytest.approx(SERVO_LAG - 0.02 + 0.5 * 0.01)
    before = (dict(timing.stroke), dict(timing.limb))
    timing.observe("right_arm", key, 0.5)  # far outside the window: not this beat's hit
    timing.observe(None, key, 0.01)  # nobody's
    assert (timing.stroke, timing.limb) == before
    assert timing.lag("left_arm", ("left_arm", "rest", "tom")) == SERVO_LAG
    for _ in range(50):
        timing.learn("right_arm", key, -0.07)
    assert timing.lag("right_arm", key) == LAG_RANGE[1] == timing.limb["right_arm"]


def test_no_learning_with_gain_zero() -> None:
    timing = ContactTiming(gain=0.0)
    timing.observe("left_leg", ("left_leg", "rest", "hihat"), 0.05)
    assert timing.stroke == {} and timing.limb["left_leg"] == SERVO_LAG


def _nominal(planner: StrokePlanner) -> dict[str, np.ndarray]:
    return {n: d.pos for n, d in planner.kit.items()}


def test_no_stroke_lets_its_arm_meet_the_body(planner) -> None:
    from icub_cpg.behaviors.drum_plan import STROKE_CLEAR_M, stroke_poses

    for part, drums in (("left_arm", ("snare", "tom", "crash")),
                        ("right_arm", ("snare", "tom", "ride"))):  # fmt: skip
        for drum in drums:
            s = planner.stroke(part, drum, planner.kit[drum].pos)
            assert s.clearance >= STROKE_CLEAR_M, (part, drum)
            jn = planner.joints
            for pose in stroke_poses(s):
                q = jn.q_start.copy()
                q[jn.idx[jn.part_idx[part]]] = pose
                gap, a, b = planner.kin.clearance(q, part, 1.0)  # measured again, uncapped
                assert STROKE_CLEAR_M <= gap < 1.0 and a and b


def test_sticks_crossing_at_once_are_refused_naming_beat_and_bodies(planner) -> None:
    from icub_cpg.behaviors.drum_plan import score_conflicts
    from icub_cpg.behaviors.score import load_score, parse_score, random_score

    root = __import__("pathlib").Path(__file__).resolve().parents[2] / "examples" / "scores"
    for f in ("basic.yaml", "issue.yaml"):
        assert score_conflicts(load_score(root / f), planner, _nominal(planner)) == []
    # the snare is on the right, the tom on the left: left stick on the snare and right
    # stick on the tom on the same beat cross the arms
    cross = parse_score({"tempo": 1.0, "left_arm": ["snare", "rest"],
                         "right_arm": ["tom", "rest"]})  # fmt: skip
    why = score_conflicts(cross, planner, _nominal(planner))
    assert why and why[0].startswith("beat 1 (left_arm snare, right_arm tom): l_hand and r_hand")
    r0 = random_score(0)
    assert score_conflicts(r0, planner.for_score(r0), _nominal(planner))[0].startswith("beat 1 ")


def test_an_arm_waits_out_of_the_way_of_the_other(planner) -> None:
    # random score 12, beat 4: the left stick rests before the snare while the right plays
    # the tom; waiting over the snare would cross the right arm
    from icub_cpg.behaviors.drum_plan import CLEAR_M, arm_poses, score_conflicts, wait_pose
    from icub_cpg.behaviors.score import random_score

    score, pos = random_score(12), _nominal(planner)
    planner = planner.for_score(score)
    assert (score.beat("left_arm", 3), score.beat("right_arm", 3)) == ("rest", "tom")
    over_snare = planner.stroke("left_arm", "snare", pos["snare"]).top
    wait = wait_pose(score, planner, pos, "left_arm", 3)
    assert not np.allclose(wait, over_snare)
    poses = arm_poses(score, planner, pos, 3)
    jn = planner.joints
    q = jn.q_start.copy()
    q[jn.idx[jn.part_idx["left_arm"]]] = poses["left_arm"][0]
    for right in poses["right_arm"]:
        q[jn.idx[jn.part_idx["right_arm"]]] = right
        assert planner.kin.clearance(q, "left_arm", 1.0)[0] >= CLEAR_M
    assert score_conflicts(score, planner, pos) == []


def test_an_arm_plays_every_drum_of_its_score_from_one_hover_height(planner) -> None:
    # the left stick plays the tom and the crash, 15 cm higher: both strokes start 12 cm over
    # the crash, so the move from the tom passes over the crash's edge, not under it
    from icub_cpg.behaviors.score import parse_score

    score = parse_score({"tempo": 1.0, "left_arm": ["tom", "crash"],
                         "right_arm": ["snare", "rest"]})  # fmt: skip
    p = planner.for_score(score)
    kit = planner.kit
    hover = kit["crash"].pos[2] + ARM_TOP
    assert kit["crash"].pos[2] - kit["tom"].pos[2] > 0.1
    for drum in ("tom", "crash"):
        s = p.stroke("left_arm", drum, kit[drum].pos)
        assert _tip(p, "left_arm", s.top)[2] == pytest.approx(hover, abs=IK_TOLERANCE)
        bottom = kit[drum].pos[2] - ARM_DEPTH
        assert _tip(p, "left_arm", s.goal + s.delta)[2] == pytest.approx(bottom, abs=IK_TOLERANCE)
        assert s.rise == pytest.approx(hover - kit[drum].pos[2])
    s = p.stroke("right_arm", "snare", kit["snare"].pos)  # plays the snare only
    assert s.rise == ARM_TOP
    assert _tip(p, "right_arm", s.top)[2] == pytest.approx(kit["snare"].pos[2] + ARM_TOP,
                                                          abs=IK_TOLERANCE)  # fmt: skip
    # strokes of the other score are not reused where the height changed
    tom_plain = planner.stroke("left_arm", "tom", kit["tom"].pos)
    assert tom_plain.rise == ARM_TOP
    assert p.stroke("left_arm", "tom", kit["tom"].pos) is not tom_plain


def test_a_stroke_from_a_higher_hover_keeps_the_arms_pose(planner) -> None:
    # the right arm's snare stroke from the ride's hover plane (27 cm over the snare): its
    # first answer touches the chest; a little more abduction clears it, where random seeds
    # had rolled the shoulder out by 1.1 rad
    from icub_cpg.behaviors.drum_plan import MEET_M

    kit = planner.kit
    high = StrokePlanner(planner.kin, planner.joints, kit,
                         hover={"right_arm": kit["ride"].pos[2] + ARM_TOP})  # fmt: skip
    s = high.stroke("right_arm", "snare", kit["snare"].pos)
    nominal = planner.stroke("right_arm", "snare", kit["snare"].pos)
    assert s.error < IK_TOLERANCE and s.clearance >= MEET_M
    assert s.rise > ARM_TOP + 0.1
    assert np.max(np.abs(s.goal - nominal.goal)) < 0.3
