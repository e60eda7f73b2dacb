"""The iCub joint map against the official URDF."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from icub_cpg.robot.icub import (
    CRAWL_DOFS,
    DRUM_DOFS,
    JOINT_NAMES,
    PARTS,
    POSTURES,
    indices,
    posture_angles,
    posture_vector,
    urdf_joint_limits,
)


def test_dof_sets_have_the_seeds_sizes() -> None:
    assert len(JOINT_NAMES) == 32 and len(set(JOINT_NAMES)) == 32
    assert len(CRAWL_DOFS) == 22
    assert len(DRUM_DOFS) == 19
    assert set(DRUM_DOFS) <= set(CRAWL_DOFS)
    assert not set(PARTS["torso"]) & set(DRUM_DOFS)


@pytest.mark.parametrize("model", ["iCubGazeboV2_5", "iCubGazeboV2_7"])
def test_urdf_limits(model: str) -> None:
    lim = urdf_joint_limits(model)
    i = JOINT_NAMES.index
    assert lim.lower[i("l_elbow")] == pytest.approx(np.deg2rad(15.0))
    assert lim.upper[i("r_hip_pitch")] == pytest.approx(np.deg2rad(134.0), abs=1e-3)
    assert lim.velocity[i("l_knee")] == pytest.approx(7.64)
    assert lim.velocity[i("l_elbow")] == 5.0  # URDF placeholder 50000 capped
    assert np.all(lim.lower < lim.upper)


def test_unknown_model_is_named() -> None:
    with pytest.raises(ValueError, match=r"^model:"):
        urdf_joint_limits("iCubNowhere")


@pytest.mark.parametrize("name", sorted(POSTURES))
def test_postures_are_inside_the_limits(name: str) -> None:
    lim = urdf_joint_limits()
    q = posture_vector(name, lim.lower, lim.upper)
    for joint, value in POSTURES[name].items():
        assert lim.lower[JOINT_NAMES.index(joint)] <= value <= lim.upper[JOINT_NAMES.index(joint)]
    assert np.all((q >= lim.lower) & (q <= lim.upper))


def test_indices_refuse_unknown_names() -> None:
    assert indices(["torso_pitch", "l_knee"]).tolist() == [0, 23]
    with pytest.raises(ValueError, match=r"^joints:"):
        indices(["l_tail"])


def test_postures_are_read_only() -> None:
    with pytest.raises(TypeError):
        POSTURES["all_fours"]["l_knee"] = 0.0  # type: ignore[index]
    with pytest.raises(TypeError):
        POSTURES["crouch"] = {}  # type: ignore[index]


def test_a_posture_is_a_name_or_a_joint_mapping() -> None:
    lim = urdf_joint_limits()
    mine = {**POSTURES["sitting"], "l_knee": -0.5}
    q = posture_vector(mine, lim.lower, lim.upper)
    assert q[JOINT_NAMES.index("l_knee")] == -0.5
    named = posture_vector("sitting", lim.lower, lim.upper)
    assert np.flatnonzero(q != named).tolist() == [JOINT_NAMES.index("l_knee")]
    assert posture_angles("sitting") is POSTURES["sitting"]
    assert dict(posture_angles(mine)) == mine


@pytest.mark.parametrize(
    ("posture", "match"),
    [
        ("crouch", r"^posture: unknown posture 'crouch' \(known: all_fours, sitting\)"),
        ({"l_tail": 0.1}, r"^posture: unknown joint names \['l_tail'\]"),
        ({"l_knee": float("nan")}, r"^posture: l_knee: expected a finite angle"),
        ({"l_knee": "bent"}, r"^posture: l_knee: expected a finite angle"),
    ],
)
def test_a_bad_posture_is_refused_naming_it(posture: object, match: str) -> None:
    lim = urdf_joint_limits()
    with pytest.raises(ValueError, match=match):
        posture_vector(posture, lim.lower, lim.upper)  # type: ignore[arg-type]


def test_the_postures_come_from_the_data_file() -> None:
    from icub_cpg.data import load

    values = load("postures")["values"]
    assert {k: dict(v) for k, v in POSTURES.items()} == values


@settings(max_examples=60, deadline=None)
@given(
    st.dictionaries(
        st.one_of(st.sampled_from(JOINT_NAMES), st.text(max_size=12)),
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=3)),
        max_size=5,
    )
)
def test_a_joint_mapping_is_taken_whole_or_refused_naming_posture(joints: dict) -> None:
    ok = all(j in JOINT_NAMES for j in joints) and all(
        isinstance(v, float) and np.isfinite(v) for v in joints.values()
    )
    if ok:
        assert dict(posture_angles(joints)) == joints
        return
    with pytest.raises(ValueError, match=r"^posture: "):
        posture_angles(joints)
