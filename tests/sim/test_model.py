"""Tests for the iCub MuJoCo model builder (icub_cpg.sim.model)."""

from __future__ import annotations

import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
icub_models = pytest.importorskip("icub_models")

try:
    import icub_cpg.sim.model  # noqa: F401
except ImportError:  # package not installed: use the src layout directly
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "src"))

from icub_cpg.sim.model import (  # noqa: E402
    ALL_FOURS_POSTURE,
    JOINT_NAMES,
    LIMBS,
    ModelInfo,
    TouchReader,
    build_model,
)
from icub_cpg.sim.worlds import Flat, initial_state  # noqa: E402

ROBOTS = ["iCubGazeboV2_5", "iCubGazeboV2_7"]


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return request.param, build_model(request.param)


pytestmark = pytest.mark.usefixtures("fresh_cache")


def _urdf_joints(name):
    root = ET.parse(icub_models.get_model_file(name)).getroot()
    out = {}
    for j in root.findall("joint"):
        if j.get("type") == "revolute":
            lim = j.find("limit")
            out[j.get("name")] = tuple(float(lim.get(k)) for k in ("lower", "upper", "effort"))
    return out


def _robot_self_contacts(model, data):
    pairs = []
    for c in data.contact[: data.ncon]:
        b1, b2 = model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]
        if b1 != 0 and b2 != 0:
            pairs.append((model.body(b1).name, model.body(b2).name))
    return pairs


def test_joints_and_free_base(robot):
    name, model = robot
    types = [model.jnt_type[i] for i in range(model.njnt)]
    assert types.count(mujoco.mjtJoint.mjJNT_HINGE) == 32
    assert types.count(mujoco.mjtJoint.mjJNT_FREE) == 1
    assert model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert model.body(model.jnt_bodyid[0]).name == "root_link"
    hinge_names = {model.joint(i).name for i in range(model.njnt) if types[i] == 3}
    assert hinge_names == set(JOINT_NAMES) == set(_urdf_joints(name))
    assert model.nu == 32
    assert {model.actuator(i).name for i in range(model.nu)} == set(JOINT_NAMES)
    assert model.body_subtreemass[0] == pytest.approx(33.06, abs=0.05)


def test_ctrlrange_equals_urdf_limits(robot):
    name, model = robot
    for jn, (lo, hi, _) in _urdf_joints(name).items():
        a = model.actuator(jn)
        assert model.actuator_trnid[a.id, 0] == model.joint(jn).id
        np.testing.assert_allclose(a.ctrlrange, [lo, hi], rtol=0, atol=1e-9)
        np.testing.assert_allclose(model.joint(jn).range, [lo, hi], rtol=0, atol=1e-9)


def test_force_limits(robot):
    name, model = robot
    urdf = _urdf_joints(name)
    for jn in JOINT_NAMES:
        lim = model.actuator(jn).forcerange
        assert lim[0] == -lim[1]
        if jn[2:].startswith(("hip", "knee", "ankle")):
            assert 37.0 <= lim[1] <= 55.5
            assert lim[1] == urdf[jn][2]
        else:
            assert urdf[jn][2] >= 1000  # URDF placeholder
            assert lim[1] == 40.0


def test_model_info(robot):
    _, model = robot
    info = ModelInfo.from_model(model)
    assert info.joint_names == JOINT_NAMES
    assert info.joint_limits.shape == (32, 2)
    assert info.force_limits.shape == (32,)
    assert model.geom(info.floor_geom).name == "floor"
    assert info.torso_geoms and info.head_geoms
    assert info.total_mass == pytest.approx(33.06, abs=0.05)
    for cam in ("left_eye", "right_eye", "track"):
        assert model.camera(cam).id >= 0


def test_no_self_contacts_in_zero_posture(robot):
    _, model = robot
    data = mujoco.MjData(model)
    data.qpos[2] = 2.0  # in the air
    mujoco.mj_forward(model, data)
    assert _robot_self_contacts(model, data) == []
    # zero posture clipped to the joint limits (elbow lower limit is 0.26 rad)
    for i in range(1, model.njnt):
        lo, hi = model.jnt_range[i]
        data.qpos[model.jnt_qposadr[i]] = np.clip(0.0, lo, hi)
    mujoco.mj_forward(model, data)
    assert _robot_self_contacts(model, data) == []


def test_distant_limbs_can_collide(robot):
    _, model = robot

    # geometric filter must still allow hand-vs-shin and leg-vs-leg contacts
    def can_collide(b1, b2):
        id1, id2 = model.body(b1).id, model.body(b2).id
        excluded = {
            tuple(sorted((model.pair_signature[i] >> 16, model.pair_signature[i] & 0xFFFF)))
            for i in range(model.npair)
        }
        for i in range(model.nexclude):
            sig = model.exclude_signature[i]
            excluded.add(tuple(sorted((sig >> 16, sig & 0xFFFF))))
        return tuple(sorted((id1, id2))) not in excluded

    assert can_collide("l_hand", "r_lower_leg")
    assert can_collide("l_hand", "l_lower_leg")
    assert can_collide("l_lower_leg", "r_lower_leg")
    assert can_collide("l_hand", "r_hand")


def test_floor_contact_for_all_links(robot):
    _, model = robot
    floor = model.geom("floor").id
    bodies = {model.geom_bodyid[g] for g in range(model.ngeom) if model.geom_contype[g]} - {0}
    assert len(bodies) >= 37
    for g in range(model.ngeom):
        if model.geom_bodyid[g] and model.geom_contype[g]:
            assert (model.geom_contype[g] & model.geom_conaffinity[floor]) or (
                model.geom_conaffinity[g] & model.geom_contype[floor]
            )


def test_all_fours_touch_sensors(settled):
    model, data = settled
    info = ModelInfo.from_model(model)
    forces = dict(zip(LIMBS, TouchReader(model)(data), strict=True))
    weight = info.total_mass * 9.81
    for limb in LIMBS:
        assert forces[limb] > 5.0, forces
    assert sum(forces.values()) == pytest.approx(weight, rel=0.15)
    assert _robot_self_contacts(model, data) == []
    for jn, q in ALL_FOURS_POSTURE.items():
        assert abs(data.qpos[model.jnt_qposadr[model.joint(jn).id]] - q) < 0.2


_LIFT_JOINT = {
    "left_arm": "l_shoulder_pitch",
    "right_arm": "r_shoulder_pitch",
    "left_leg": "l_hip_pitch",
    "right_leg": "r_hip_pitch",
}


@pytest.fixture(scope="module")
def settled(robot):
    _, model = robot
    return model, initial_state(model, Flat(), settle=1.0)


@pytest.mark.parametrize("limb", LIMBS)
def test_touch_pad_pressed_and_lifted(settled, limb):
    """On all fours every limb is pressed; lifting one limb makes only its touch read 0 N."""
    model, data0 = settled
    touch = TouchReader(model)
    k = LIMBS.index(limb)
    assert np.all(touch(data0) > 0.0)
    qadr = model.jnt_qposadr[model.joint(_LIFT_JOINT[limb]).id]
    for delta in (-0.3, 0.3):
        data = mujoco.MjData(model)
        data.qpos[:] = data0.qpos
        data.ctrl[:] = data0.ctrl
        data.qpos[qadr] += delta
        mujoco.mj_forward(model, data)
        if touch(data)[k] == 0.0:
            break
    forces = touch(data)
    assert forces[k] == 0.0
    assert np.all(np.delete(forces, k) > 0.0)
    # whole robot lifted off the floor: every limb reads 0
    data.qpos[2] += 0.2
    mujoco.mj_forward(model, data)
    assert np.all(touch(data) == 0.0)


def test_warm_cache_is_fast():
    build_model("iCubGazeboV2_5")
    t0 = time.perf_counter()
    build_model("iCubGazeboV2_5")
    assert time.perf_counter() - t0 < 1.0
