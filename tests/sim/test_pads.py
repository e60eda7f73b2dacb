"""Tests for icub_cpg.sim.pads (the touch pads: facing the floor, mirror images)."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("icub_models")

from icub_cpg.robot.icub import LIMBS  # noqa: E402
from icub_cpg.sim.model import build_model  # noqa: E402
from icub_cpg.sim.pads import (  # noqa: E402
    ALL_FOURS_ROOT_QUAT,
    GROUND_POINTS,
    PAD_BODY,
    PAD_REFERENCE_POSTURE,
)
from icub_cpg.sim.util import set_qpos  # noqa: E402

MIRROR = np.diag([1.0, -1.0, 1.0])
"""The robot's sagittal plane in the root frame (y is lateral)."""


def test_every_limb_has_its_ground_point() -> None:
    assert list(GROUND_POINTS) == list(LIMBS)
    assert all(frame == PAD_BODY[limb] for limb, (frame, _) in GROUND_POINTS.items())


def _pad_frames(model) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Each pad's centre and rotation in the root frame at the pads' reference posture."""
    d = mujoco.MjData(model)
    set_qpos(model, d, PAD_REFERENCE_POSTURE, ALL_FOURS_ROOT_QUAT)
    mujoco.mj_kinematics(model, d)
    root = model.body("root_link").id
    r0, p0 = d.xmat[root].reshape(3, 3), d.xpos[root]
    out = {}
    for limb in LIMBS:
        g = model.geom(f"pad_{limb}").id
        out[limb] = (r0.T @ (d.geom_xpos[g] - p0), r0.T @ d.geom_xmat[g].reshape(3, 3))
    return out, r0


def test_the_pads_face_the_floor_and_mirror_left_and_right():
    model = build_model("iCubGazeboV2_5", use_cache=False)
    frames, r0 = _pad_frames(model)
    for kind in ("arm", "leg"):
        (pl, rl), (pr, rr) = frames[f"left_{kind}"], frames[f"right_{kind}"]
        assert np.linalg.norm(pl - MIRROR @ pr) < 1e-3  # within 1 mm of the mirror image
        cos = float(rl[:, 2] @ (MIRROR @ rr[:, 2]))  # the normals (pad z)
        assert np.degrees(np.arccos(min(cos, 1.0))) < 1.0
        assert np.allclose(model.geom(f"pad_left_{kind}").size,
                           model.geom(f"pad_right_{kind}").size)  # fmt: skip
        for rot in (rl, rr):  # a right-handed frame, its normal pointing down
            assert np.linalg.det(rot) == pytest.approx(1.0)
            down = float(-(r0 @ rot[:, 2])[2])
            # the palm box's face nearest to down; the shin pads lie along the inclined shin
            assert np.degrees(np.arccos(down)) < (10 if kind == "arm" else 40)


def test_pad_forces_are_the_hand_and_knee_ground_reaction():
    # resting on all fours, each limb's touch (the whole hand or shin, sim.model.TouchReader)
    # is carried by its pad, and it is the hand's or shin's ground reaction
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot(seed=0)
    robot.advance(0.5)  # holding the all-fours posture
    m, d = robot.model, robot.data
    floor = robot.info.floor_geom
    on_pad, on_segment = dict.fromkeys(LIMBS, 0.0), dict.fromkeys(LIMBS, 0.0)
    for i in range(d.ncon):
        c = d.contact[i]
        other = c.geom2 if c.geom1 == floor else c.geom1 if c.geom2 == floor else None
        if other is None:
            continue
        f = np.zeros(6)
        mujoco.mj_contactForce(m, d, i, f)
        body = m.body(m.geom_bodyid[other]).name
        for limb, pad_body in PAD_BODY.items():
            if body == pad_body:
                on_segment[limb] += f[0]
                if m.geom(other).name == f"pad_{limb}":
                    on_pad[limb] += f[0]
    touch = robot.read().touch
    for limb in LIMBS:
        assert touch[limb] == pytest.approx(on_segment[limb], rel=1e-6), limb
        assert on_segment[limb] > 20.0, limb  # every limb carries load on all fours
        assert on_pad[limb] >= 0.9 * on_segment[limb], limb  # through its pad
