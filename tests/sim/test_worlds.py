"""Tests for icub_cpg.sim.worlds (slope, objects, drum stand, cache)."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("icub_models")
pytest.importorskip("cv2")

from icub_cpg.sim.ik import reach_ik  # noqa: E402
from icub_cpg.sim.model import TouchReader  # noqa: E402
from icub_cpg.sim.worlds import (  # noqa: E402
    DEFAULT_DRUMS,
    Drum,
    DrumStand,
    Flat,
    HitDetector,
    Obstacle,
    Slope,
    Target,
    build_world,
    drum_forces,
    floor_normal,
    initial_state,
    move_drum,
)


@pytest.fixture(scope="module")
def drums():
    w = DrumStand()
    return w, build_world(w)


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: Slope(float("nan")), "degrees"),
        (lambda: Slope(25.0), "degrees"),
        (lambda: Obstacle(pos=(math.inf, 0.0)), "pos"),
        (lambda: Obstacle(size=(0.1, -1.0, 0.1)), "size"),
        (lambda: Target(marker_id=50), "marker_id"),
        (lambda: Obstacle(shape="sphere"), "shape"),
        (lambda: DrumStand(root_height=float("nan")), "root_height"),
        (lambda: Drum("x", radius=0.0), "radius"),
        (lambda: Drum("x", kind="pedal"), "foot"),
    ],
)
def test_validation(make, field):
    with pytest.raises(ValueError, match=field):
        make()


@pytest.mark.parametrize("degrees", [-15.0, 0.0, 7.5, 20.0])
def test_slope_floor_tilt(degrees):
    model = build_world(Slope(degrees))
    n = floor_normal(model)
    g = model.opt.gravity / np.linalg.norm(model.opt.gravity)
    tilt = math.degrees(math.acos(np.clip(-n @ g, -1, 1)))
    assert tilt == pytest.approx(abs(degrees), abs=0.01)
    # uphill towards +x: the plane rises along +x for positive degrees
    assert np.sign(-n[0]) == np.sign(degrees)


@pytest.mark.parametrize("degrees", [0.0, 10.0])
def test_all_fours_on_slope_rests(degrees):
    world = Slope(degrees)
    model = build_world(world)
    data = initial_state(model, world, settle=1.0)
    touch = TouchReader(model)(data)
    assert min(touch) > 5.0, touch
    n = floor_normal(model)
    assert 0.25 < float(data.qpos[0:3] @ n) < 0.5  # torso height above the plane


pytestmark = pytest.mark.usefixtures("fresh_cache")


def test_objects_at_positions():
    objs = (
        Obstacle(pos=(1.0, 0.3), size=(0.2, 0.3, 0.1), marker_id=1),
        Target(shape="cylinder", pos=(2.0, -0.5), size=(0.2, 0.2, 0.4), marker_id=2),
        Obstacle(pos=(-1.0, 0.0), marker_id=3, name="wall"),
    )
    model = build_world(Flat(objects=objs))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for name, o in zip(("obstacle_0", "target_1", "wall"), objs, strict=True):
        b = model.body(name).id
        np.testing.assert_allclose(data.xpos[b][:2], o.pos, atol=1e-9)
        assert data.xpos[b][2] == pytest.approx(o.size[2] / 2)
        g = model.geom(f"{name}_geom").id
        assert model.geom_matid[g] >= 0
        assert model.mat_texid[model.geom_matid[g], mujoco.mjtTextureRole.mjTEXROLE_RGB] >= 0
    assert model.geom_contype[model.geom("target_1_geom").id] == 0


def test_objects_on_slope():
    o = Obstacle(pos=(1.0, 0.0), size=(0.2, 0.2, 0.2))
    model = build_world(Slope(10.0, objects=(o,)))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    n = floor_normal(model)
    c = data.xpos[model.body("obstacle_0").id]
    assert float(c @ n) == pytest.approx(0.1, abs=1e-9)  # resting on the plane


def test_warm_build_fast():
    for w in (Flat(), DrumStand()):
        build_world(w)
        t0 = time.perf_counter()
        build_world(w)
        assert time.perf_counter() - t0 < 1.0


def test_drumstand_base_fixed(drums):
    w, model = drums
    data = initial_state(model, w)
    rid = model.body("root_link").id
    p0 = data.xpos[rid].copy()
    for _ in range(int(2.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    assert np.linalg.norm(data.xpos[rid] - p0) < 1e-3
    assert np.all(np.isfinite(data.qpos))
    assert all(v == 0.0 for v in drum_forces(model, data).values())


def test_drum_names_and_sensors(drums):
    _, model = drums
    for d in DEFAULT_DRUMS:
        assert model.body(d.name).mocapid[0] >= 0
        assert model.sensor(f"drum_{d.name}").type[0] == mujoco.mjtSensor.mjSENS_TOUCH
    assert not any(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("drum", ["snare", "tom"])
def test_press_stick_on_drum(drums, side, drum):
    w, model = drums
    data = initial_state(model, w)
    head = data.xpos[model.body(drum).id]
    q, err = reach_ik(model, side, head - np.array([0.0, 0.0, 0.01]))
    assert err < 0.01
    for j, v in q.items():
        data.ctrl[model.actuator(j).id] = v
    det = HitDetector(model, threshold=1.0)
    peak = dict.fromkeys(drum_forces(model, data), 0.0)
    for _ in range(int(1.5 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        det.update(data)
        for k, v in drum_forces(model, data).items():
            peak[k] = max(peak[k], v)
    assert peak[drum] > 0.0
    assert all(v == 0.0 for k, v in peak.items() if k != drum), peak
    assert det.hits and det.hits[0][0] == drum and det.hits[0][1] > 0.0


def test_move_drum(drums):
    w, model = drums
    data = initial_state(model, w)
    b = model.body("snare").id
    p0 = data.xpos[b].copy()
    move_drum(model, data, "snare", 0.05, -0.02)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.xpos[b] - p0, [0.05, -0.02, 0.0], atol=1e-12)
    with pytest.raises(ValueError):
        move_drum(model, data, "snare", float("nan"), 0.0)
