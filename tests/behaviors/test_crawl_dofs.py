"""The crawl's joint sets name the joints the seed says they do; postures go by name."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.behaviors import crawl_dofs as d
from icub_cpg.behaviors.crawl import Crawler, CrawlParams
from icub_cpg.robot.icub import (
    CRAWL_DOFS,
    JOINT_NAMES,
    LIMBS,
    POSTURES,
    posture_vector,
    urdf_joint_limits,
)
from icub_cpg.robot.protocol import Reading


def names(dofs: object) -> list[str]:
    return [CRAWL_DOFS[i] for i in dofs]  # type: ignore[attr-defined]


def test_the_pitch_oscillators_are_shoulder_and_hip_pitch_in_limb_order() -> None:
    assert names(d.PITCH) == ["l_shoulder_pitch", "r_shoulder_pitch", "l_hip_pitch", "r_hip_pitch"]
    assert names(range(len(CRAWL_DOFS))[d.PITCH_SLICE]) == names(d.PITCH)


def test_the_eq15_slaves_lift_with_their_own_limbs_pitch() -> None:
    assert names(d.SLAVE_DOFS) == ["l_shoulder_roll", "l_elbow", "r_shoulder_roll", "r_elbow",
                                   "l_hip_roll", "r_hip_roll"]  # fmt: skip
    for dof, limb in zip(d.SLAVE_DOFS, d.SLAVE_LIMBS, strict=True):
        assert CRAWL_DOFS[dof][0] == LIMBS[limb][0]  # same side
    assert d.SLAVE_LIFT[:2] == ("lift_shoulder_roll", "lift_elbow")
    assert d.SLAVE_LIFT[4:] == ("lift_hip_roll", "lift_hip_roll")


def test_only_hip_pitch_is_negated() -> None:
    assert names(i for i, s in enumerate(d.SIGN) if s < 0) == ["l_hip_pitch", "r_hip_pitch"]
    assert CRAWL_DOFS[d.TORSO_ROLL] == "torso_roll"


def test_each_limb_waits_for_the_other_diagonal_pair() -> None:
    other = {LIMBS[k]: {LIMBS[j] for j in v} for k, v in d.OTHER_PAIR.items()}
    assert other == {
        "left_arm": {"right_arm", "left_leg"},
        "right_arm": {"left_arm", "right_leg"},
        "left_leg": {"left_arm", "right_leg"},
        "right_leg": {"right_arm", "left_leg"},
    }
    assert d.START_PHASE == (0.0, 0.5, 0.5, 0.0)  # diagonal pairs half a cycle apart
    assert [(LIMBS[h], LIMBS[k]) for h, k in d.SIDES] == [("left_arm", "left_leg"),
                                                         ("right_arm", "right_leg")]  # fmt: skip
    assert [LIMBS[k] for k in d.ARMS] == ["left_arm", "right_arm"]
    assert [LIMBS[k] for k in d.LEGS] == ["left_leg", "right_leg"]


class Body:
    """A robot with joint limits only (no kinematics, no ground points)."""

    def __init__(self) -> None:
        lim = urdf_joint_limits()
        self.joint_limits = np.stack([lim.lower, lim.upper], axis=1)


def test_the_crawler_holds_the_posture_it_is_given_by_joint_name() -> None:
    robot = Body()
    posture = {**POSTURES["all_fours"], "l_hip_pitch": 1.0, "torso_pitch": 0.2}
    crawler = Crawler(CrawlParams(), posture=posture)
    q = posture_vector(posture, *robot.joint_limits.T)
    crawler.start(robot, Reading(0.0, q, np.zeros_like(q), dict.fromkeys(LIMBS, 50.0)))
    assert crawler.posture[JOINT_NAMES.index("l_hip_pitch")] == 1.0
    goal = crawler.mp.get("goal")
    # the network runs hip pitch negated (SIGN); torso pitch holds the posture as it is
    assert goal[CRAWL_DOFS.index("l_hip_pitch")] == -1.0
    assert goal[CRAWL_DOFS.index("torso_pitch")] == pytest.approx(0.2)
    assert POSTURES["all_fours"]["l_hip_pitch"] != 1.0  # the named posture is untouched


def test_a_posture_with_an_unknown_joint_is_refused() -> None:
    with pytest.raises(ValueError, match=r"^posture: unknown joint names \['l_tail'\]"):
        Crawler(posture={"l_tail": 1.0})
