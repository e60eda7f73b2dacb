"""Tests for icub_cpg.sim.render (headless EGL rendering)."""

from __future__ import annotations

import time

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("icub_models")

from icub_cpg.sim.model import build_model  # noqa: E402
from icub_cpg.sim.render import VideoRecorder, eye_image, renderer_available  # noqa: E402
from icub_cpg.sim.worlds import Flat, initial_state  # noqa: E402

OK, WHY = renderer_available()
pytestmark = pytest.mark.skipif(not OK, reason=f"no offscreen renderer: {WHY}")


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("ICUB_CPG_CACHE", str(tmp_path_factory.mktemp("icub_cache")))
    model = build_model()
    yield model, initial_state(model, Flat())
    mp.undo()


def test_video_one_second(scene, tmp_path):
    import imageio.v3 as iio

    model, data = scene
    path = tmp_path / "clip.mp4"
    rec = VideoRecorder(model, path, fps=30, width=320, height=240)
    steps = round(1.0 / model.opt.timestep)
    for _ in range(steps):
        mujoco.mj_step(model, data)
        rec.maybe_capture(data)
    rec.close()
    assert path.stat().st_size > 1000
    frames = iio.imread(path)
    assert frames.shape == (30, 240, 320, 3)


def test_eye_image(scene):
    model, data = scene
    for side in ("left", "right"):
        img = eye_image(model, data, side, width=320, height=240)
        assert img.shape == (240, 320, 3) and img.dtype == np.uint8
        assert img.std() > 5.0


def test_eye_render_time(scene):
    model, data = scene
    eye_image(model, data)
    t0 = time.perf_counter()
    for _ in range(10):
        eye_image(model, data)
    assert (time.perf_counter() - t0) / 10 < 0.5


def test_eye_renderers_are_reused_and_freed(scene):
    from icub_cpg.sim import render

    model, data = scene
    mine: dict = {}
    eye_image(model, data, renderers=mine)
    assert list(mine) == [(320, 240)]
    first = mine[(320, 240)]
    eye_image(model, data, renderers=mine)
    assert mine[(320, 240)] is first  # the same renderer for the same model and size
    other = build_model()  # another model (from the cache): the old renderer is closed
    eye_image(other, initial_state(other, Flat()), renderers=mine)
    assert first._mjr_context is None and mine[(320, 240)] is not first
    eye_image(model, data)  # the module-level cache keeps one renderer per size
    eye_image(other, initial_state(other, Flat()))
    assert sum(1 for k in render._EYE_RENDERERS if k == (320, 240)) == 1
    assert render._EYE_RENDERERS[(320, 240)].model is other


def test_a_robot_frees_its_eye_renderers_on_close():
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot()
    assert robot.image("left_eye").shape == (240, 320, 3)
    renderer = robot._eye_renderers[(320, 240)]
    robot.close()
    assert renderer._mjr_context is None and not robot._eye_renderers


def test_finish_videos_closes_a_recording_left_open(scene, tmp_path):
    import imageio.v3 as iio

    from icub_cpg.sim.render import finish_videos

    model, data = scene
    path = tmp_path / "left_open.mp4"
    rec = VideoRecorder(model, path, fps=30, width=320, height=240)
    for _ in range(round(0.5 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        rec.maybe_capture(data)
    assert finish_videos() == [(path, 15)]
    assert finish_videos() == []  # nothing left open
    assert iio.imread(path).shape == (15, 240, 320, 3)
    with pytest.raises(RuntimeError, match="closed"):
        rec.maybe_capture(data)
