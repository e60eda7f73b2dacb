"""Tests for icub_cpg.sim.pads (the touch pads, built legacy or facing)."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("icub_models")

from icub_cpg.robot.icub import LIMBS  # noqa: E402
from icub_cpg.sim.model import build_model, model_key  # noqa: E402
from icub_cpg.sim.pads import (  # noqa: E402
    ALL_FOURS_ROOT_QUAT,
    GROUND_POINTS,
    PAD_BODY,
    PAD_MODES,
    PAD_REFERENCE_POSTURE,
    check_pads,
)
from icub_cpg.sim.util import set_qpos  # noqa: E402


def test_every_pad_build_has_its_ground_points() -> None:
    assert set(GROUND_POINTS) == set(PAD_MODES)
    for points in GROUND_POINTS.values():
        assert list(points) == list(LIMBS)
        assert all(frame == PAD_BODY[limb] for limb, (frame, _) in points.items())


def test_check_pads_passes_the_builds() -> None:
    assert [check_pads(p) for p in PAD_MODES] == list(PAD_MODES)


def _pad_tilt_deg(model) -> dict[str, float]:
    """Angle (deg) between each pad's outward normal and world down at the pads' reference
    posture."""
    d = mujoco.MjData(model)
    set_qpos(model, d, PAD_REFERENCE_POSTURE, ALL_FOURS_ROOT_QUAT)
    mujoco.mj_kinematics(model, d)
    out = {}
    for limb in LIMBS:
        normal = d.geom_xmat[model.geom(f"pad_{limb}").id].reshape(3, 3)[:, 2]
        out[limb] = float(np.degrees(np.arccos(-normal[2])))
    return out


def test_facing_pads_face_the_floor_alike_on_both_sides():
    tilt = _pad_tilt_deg(build_model("iCubGazeboV2_5", pads="facing", use_cache=False))
    # the palm box's face nearest to facing down; the shin pads lie along the inclined shin
    assert tilt["left_arm"] < 10 and tilt["right_arm"] < 10
    assert tilt["left_leg"] < 40 and tilt["right_leg"] < 40
    assert abs(tilt["left_arm"] - tilt["right_arm"]) < 1.0
    assert abs(tilt["left_leg"] - tilt["right_leg"]) < 1.0
    # the legacy pads (the default) are the ones the crawl was tuned on: far from facing down
    legacy = _pad_tilt_deg(build_model("iCubGazeboV2_5", use_cache=False))
    assert min(legacy.values()) > 50


def test_the_pad_build_is_part_of_the_cache_key():
    assert model_key("iCubGazeboV2_5") == model_key("iCubGazeboV2_5", "legacy")
    assert model_key("iCubGazeboV2_5", "facing") != model_key("iCubGazeboV2_5", "legacy")


@pytest.mark.parametrize("pads", ["sideways", "", None, "Facing"])
def test_bad_pad_build_names_the_option(pads):
    with pytest.raises(ValueError, match=r"^pads:"):
        model_key("iCubGazeboV2_5", pads)
    with pytest.raises(ValueError, match=r"^pads:"):
        build_model("iCubGazeboV2_5", pads=pads)
