"""The keyframe manager without physics: conditions, timeouts, validation, the hand-over."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from icub_cpg.behaviors.transition import (
    PostureTransition,
    load_transitions,
    parse_transitions,
    tilt_deg,
)
from icub_cpg.data import load
from icub_cpg.robot.icub import JOINT_NAMES, LIMBS, urdf_joint_limits
from icub_cpg.robot.protocol import Reading

N = len(JOINT_NAMES)
LIMITS = np.column_stack([urdf_joint_limits().lower, urdf_joint_limits().upper])
UPRIGHT = np.array([1.0, 0.0, 0.0, 0.0])


class FakeRobot:
    """Just enough of a Robot for start(): the limits."""

    joint_limits = LIMITS


def reading(t: float, q: np.ndarray, touch: float = 0.0, quat: np.ndarray = UPRIGHT) -> Reading:
    return Reading(time=t, q=q, dq=np.zeros(N), touch=dict.fromkeys(LIMBS, touch),
                   base_quat=quat)  # fmt: skip


def two_frames(wait: dict, timeout: float = 1.0) -> dict:
    return {"t": {"start": "sitting", "end": "all_fours", "contact_n": 5.0, "keyframes": [
        {"name": "lean", "joints": {"torso_pitch": 0.5}, "rate": 1.0, "wait": wait,
         "timeout_s": timeout},
        {"name": "done", "joints": {"torso_pitch": 0.6}, "rate": 1.0, "wait": {},
         "timeout_s": timeout},
    ]}}  # fmt: skip


def drive(tr: PostureTransition, seconds: float, measured=None, **kw) -> list[np.ndarray]:
    """Run ``tr`` with readings whose joints are the targets it sent (a perfect servo) unless
    ``measured(q)`` says otherwise."""
    q = np.zeros(N)
    out = []
    for k in range(round(seconds / 0.01)):
        r = reading(k * 0.01, q if measured is None else measured(q), **kw)
        if k == 0:
            tr.start(FakeRobot(), r)
        q = tr.update(r)
        out.append(q)
        if tr.finished:
            break
    return out


def test_a_condition_that_never_holds_fails_the_transition_after_its_timeout() -> None:
    t = parse_transitions(two_frames({"loaded": ["left_arm"]}, timeout=1.5), LIMITS)["t"]
    tr = PostureTransition(t)
    drive(tr, 5.0, touch=0.0)  # the pad never carries anything
    assert not tr.succeeded
    assert tr.failure is not None
    assert "'lean' timed out after 1.5 s" in tr.failure and "left_arm pad carries 0 N" in tr.failure
    assert tr.finished_at == pytest.approx(1.51, abs=0.015)
    assert [p.name for p in tr.phases] == ["lean"]


def test_a_stuck_keyframe_tries_its_recovery_once_and_goes_on_if_that_gets_there() -> None:
    """A joint that cannot pass 0.3 rad (held by friction, say) never converges on the goal 0.5;
    the recovery asks for 0.3 and the elbow too, converges, and the transition goes on."""
    doc = two_frames({"converged_rad": 0.01}, timeout=1.0)
    doc["t"]["keyframes"][0]["recover"] = {"torso_pitch": 0.3, "l_elbow": 0.4}
    t = parse_transitions(doc, LIMITS)["t"]
    k = JOINT_NAMES.index("torso_pitch")
    e = JOINT_NAMES.index("l_elbow")
    assert t.keyframes[0].recover[k] == 0.3 and t.keyframes[0].recover[e] == 0.4
    assert t.keyframes[1].goal[e] == t.keyframes[0].goal[e]  # the next goal is not changed

    def stuck(q: np.ndarray) -> np.ndarray:
        q = q.copy()
        q[k] = min(q[k], 0.3)
        return q

    tr = PostureTransition(t)
    drive(tr, 5.0, measured=stuck)
    assert [p.name for p in tr.phases] == ["lean", "lean:recover", "done"]
    assert tr.phases[1].start_s == pytest.approx(1.01, abs=0.015)  # after the 1 s timeout
    assert tr.succeeded and tr.failure is None
    # A recovery that cannot get there either fails, once, saying so.
    doc["t"]["keyframes"][0]["recover"] = {"torso_pitch": 0.4}
    tr = PostureTransition(parse_transitions(doc, LIMITS)["t"])
    drive(tr, 5.0, measured=stuck)
    assert [p.name for p in tr.phases] == ["lean", "lean:recover"]
    assert tr.failure is not None and "(and after its recovery)" in tr.failure
    assert tr.finished_at == pytest.approx(2.02, abs=0.03)


def test_a_recovery_outside_the_limits_is_refused_naming_it() -> None:
    doc = two_frames({}, timeout=1.0)
    doc["t"]["keyframes"][0]["recover"] = {"torso_pitch": 3.0}
    with pytest.raises(ValueError, match=r"keyframes\[0\]\.recover\.torso_pitch"):
        parse_transitions(doc, LIMITS)


def test_the_mirror_image_swaps_left_and_right_and_negates_the_trunk_and_neck_rolls() -> None:
    from icub_cpg.behaviors.transition import mirrored

    t = load_transitions(LIMITS)["sitting_to_all_fours"]
    m = mirrored(t)
    assert m.name == "sitting_to_all_fours_mirrored" and (m.start, m.end) == (t.start, t.end)
    i = {j: k for k, j in enumerate(JOINT_NAMES)}
    for a, b in zip(t.keyframes, m.keyframes, strict=True):
        assert b.goal[i["r_knee"]] == a.goal[i["l_knee"]]
        assert b.goal[i["l_hip_yaw"]] == a.goal[i["r_hip_yaw"]]
        assert b.goal[i["torso_roll"]] == -a.goal[i["torso_roll"]]
        assert b.goal[i["torso_pitch"]] == a.goal[i["torso_pitch"]]
        assert bool(b.moved[i["l_hip_roll"]]) == bool(a.moved[i["r_hip_roll"]])
    fold = m.keyframes[0]
    assert fold.name == "fold_left"  # the names stay; the left knee folds in the original
    assert fold.goal[i["r_knee"]] == pytest.approx(-2.1)
    spread = m.keyframes[1]  # its recovery bends the other knee
    assert spread.recover is not None and spread.recover[i["l_knee"]] == pytest.approx(-1.0)
    last = m.keyframes[-1]
    assert set(last.wait.loaded) == {"left_arm", "right_arm"}
    back = mirrored(m)
    for a, b in zip(t.keyframes, back.keyframes, strict=True):
        assert np.array_equal(a.goal, b.goal) and np.array_equal(a.moved, b.moved)


def test_the_same_transition_goes_on_when_the_condition_is_measured() -> None:
    t = parse_transitions(two_frames({"loaded": ["left_arm"], "converged_rad": 0.01}), LIMITS)
    tr = PostureTransition(t["t"])
    drive(tr, 5.0, touch=20.0)
    assert tr.succeeded and tr.failure is None
    lean, done = tr.phases
    assert done.start_s > lean.start_s + 0.5  # it waited for the trajectory to arrive


def test_a_joint_that_does_not_get_there_is_named_in_the_reason() -> None:
    t = parse_transitions(two_frames({"converged_rad": 0.05}), LIMITS)["t"]
    tr = PostureTransition(t)
    k = JOINT_NAMES.index("torso_pitch")

    def blocked(q: np.ndarray) -> np.ndarray:
        out = q.copy()
        out[k] = min(q[k], 0.2)  # something stops the trunk at 0.2 rad
        return out

    drive(tr, 3.0, measured=blocked)
    assert tr.failure is not None and "torso_pitch 0.300 rad from its goal" in tr.failure


def test_tilt_condition_reads_the_base_orientation() -> None:
    assert tilt_deg(UPRIGHT) == pytest.approx(0.0)
    half = np.array([np.cos(np.pi / 8), 0.0, np.sin(np.pi / 8), 0.0])  # 45 deg about y
    assert tilt_deg(half) == pytest.approx(45.0)
    t = parse_transitions(two_frames({"tilt_deg": [0, 30]}), LIMITS)["t"]
    tr = PostureTransition(t)
    drive(tr, 3.0, quat=half)
    assert tr.failure is not None and "trunk tilted 45 deg (needs 0-30)" in tr.failure


def test_targets_start_at_the_first_reading_and_follow_the_primitives() -> None:
    t = parse_transitions(two_frames({"converged_rad": 0.01}), LIMITS)["t"]
    tr = PostureTransition(t)
    q0 = np.clip(np.full(N, 0.1), LIMITS[:, 0], LIMITS[:, 1])
    tr.start(FakeRobot(), reading(0.0, q0))
    first = tr.update(reading(0.0, q0))
    assert np.abs(first - q0).max() < 1e-3  # no jump from where the body is
    steps = [first]
    for k in range(1, 300):
        steps.append(tr.update(reading(k * 0.01, steps[-1])))
    steps = np.array(steps)
    speed = np.diff(steps, axis=0) / 0.01
    assert np.abs(speed).max() < 5.0  # below the joints' speed limits (rad/s)
    assert np.abs(np.diff(speed, axis=0)).max() / 0.01 < 100.0  # no jump in speed either


@pytest.mark.parametrize("model", ["iCubGazeboV2_5", "iCubGazeboV2_7"])
def test_the_package_transitions_load_within_each_models_limits(model: str) -> None:
    lim = urdf_joint_limits(model)
    found = load_transitions(np.column_stack([lim.lower, lim.upper]))
    assert {(t.start, t.end) for t in found.values()} == {("sitting", "all_fours"),
                                                         ("all_fours", "sitting")}  # fmt: skip
    for t in found.values():
        for k in t.keyframes:
            assert np.all(k.goal >= lim.lower) and np.all(k.goal <= lim.upper)


def _bad(change) -> dict:
    values = copy.deepcopy(load("transitions")["values"])
    change(values)
    return values


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda v: v["sitting_to_all_fours"].update(speed=1), r"sitting_to_all_fours\.speed"),
        (lambda v: v["sitting_to_all_fours"].update(start="standing"), r"\.start: unknown"),
        (
            lambda v: v["sitting_to_all_fours"]["keyframes"][0].update(rate=0.0),
            r"keyframes\[0\]\.rate",
        ),
        (
            lambda v: v["sitting_to_all_fours"]["keyframes"][0].update(timeout_s=float("nan")),
            r"keyframes\[0\]\.timeout_s",
        ),
        (
            lambda v: v["sitting_to_all_fours"]["keyframes"][0]["joints"].update(knee=1.0),
            r"keyframes\[0\]\.joints\.knee: 1 rad is outside",
        ),
        (
            lambda v: v["sitting_to_all_fours"]["keyframes"][0]["joints"].update(tail=1.0),
            r"keyframes\[0\]\.joints: unknown joint 'tail'",
        ),
        (
            lambda v: v["sitting_to_all_fours"]["keyframes"][0]["wait"].update(balance=1),
            r"keyframes\[0\]\.wait\.balance: unknown condition",
        ),
        (
            lambda v: v["sitting_to_all_fours"]["keyframes"][0]["wait"].update(loaded=["tail"]),
            r"keyframes\[0\]\.wait\.loaded",
        ),
        (
            lambda v: v["sitting_to_all_fours"]["keyframes"][0]["wait"].update(tilt_deg=[40, 10]),
            r"keyframes\[0\]\.wait\.tilt_deg",
        ),
        (lambda v: v["all_fours_to_sitting"].update(keyframes=[]), r"\.keyframes: expected"),
    ],
)
def test_a_bad_key_or_value_is_refused_naming_the_field(change, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        parse_transitions(_bad(change), LIMITS)
