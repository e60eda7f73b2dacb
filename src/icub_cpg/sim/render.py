"""Headless offscreen rendering: MP4 recording and eye-camera images.

Backend: ``MUJOCO_GL=egl`` (Mesa llvmpipe software rendering, no GPU or X server needed).
``osmesa`` does not work with the installed PyOpenGL/Mesa; ``glfw`` needs a display.  Debian
packages needed for EGL: ``libegl1`` and ``libegl-mesa0`` (EGL), ``libgl1`` and
``libgl1-mesa-dri`` (GL + llvmpipe driver), ``libgles2`` (pulled in by libegl-mesa0).
MuJoCo reads ``MUJOCO_GL`` when ``mujoco`` is first imported; if it is unset and there is no
``DISPLAY`` this module switches the Renderer's GL context class to EGL itself (see
``_ensure_backend``), so ``import mujoco`` before this module is fine.

Rendering uses shadows and reflections off (llvmpipe on 2 cores: ~17 ms per 320x240 eye frame,
~65-75 ms per 320x240 ``track`` frame with the full robot meshes; shadows on costs 2-4x).
"""

from __future__ import annotations

import os
import signal
import threading
import weakref
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import mujoco
import numpy as np

__all__ = [
    "VideoRecorder",
    "eye_image",
    "finish_videos",
    "make_renderer",
    "renderer_available",
]

_BACKEND_ERROR: str | None = None


def _ensure_backend() -> None:
    """Use EGL for offscreen rendering unless MUJOCO_GL/DISPLAY say otherwise."""
    global _BACKEND_ERROR
    if os.environ.get("MUJOCO_GL") or os.environ.get("DISPLAY"):
        return
    try:
        from mujoco.rendering.classic import gl_context

        if getattr(gl_context.GLContext, "__module__", "").startswith("mujoco.egl"):
            return
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
        from mujoco.egl import GLContext

        gl_context.GLContext = GLContext
        os.environ["MUJOCO_GL"] = "egl"
    except Exception as exc:  # pragma: no cover - depends on the machine
        _BACKEND_ERROR = f"EGL backend unavailable: {exc!r}"


def _scene_flags(renderer: mujoco.Renderer) -> None:
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False


def scene_option() -> mujoco.MjvOption:
    """What a picture shows: visual meshes and pads, no sensor sites or collision geoms."""
    opt = mujoco.MjvOption()
    opt.sitegroup[:] = 0
    opt.geomgroup[3] = 0
    return opt


_OPTION = scene_option()


def eye_scene_option() -> mujoco.MjvOption:
    """What the eye cameras render: the robot's fitted collision primitives stand in for its
    visual meshes (they still hide what the arms hide from the eyes), everything else as in
    :func:`scene_option`.  The 39 full meshes made a 320x240 eye image cost ~40 ms."""
    opt = scene_option()
    opt.geomgroup[1] = 0
    opt.geomgroup[3] = 1
    return opt


_EYE_OPTION = eye_scene_option()


def make_renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    """``mujoco.Renderer`` with shadows and reflections off (offscreen buffer grown if needed)."""
    _ensure_backend()
    if width > model.vis.global_.offwidth:
        model.vis.global_.offwidth = width
    if height > model.vis.global_.offheight:
        model.vis.global_.offheight = height
    r = mujoco.Renderer(model, height=height, width=width)
    _scene_flags(r)
    return r


_AVAILABLE: tuple[bool, str] | None = None


def renderer_available() -> tuple[bool, str]:
    """(True, backend) if offscreen rendering works here, else (False, reason)."""
    global _AVAILABLE
    if _AVAILABLE is not None:
        return _AVAILABLE
    _ensure_backend()
    if _BACKEND_ERROR:
        _AVAILABLE = (False, _BACKEND_ERROR)
        return _AVAILABLE
    try:
        spec = mujoco.MjSpec()
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.1, 0, 0])
        m = spec.compile()
        with mujoco.Renderer(m, 16, 16) as r:
            d = mujoco.MjData(m)
            mujoco.mj_forward(m, d)
            r.update_scene(d)
            img = r.render()
        if img.shape != (16, 16, 3):
            _AVAILABLE = (False, f"unexpected image shape {img.shape}")
        else:
            _AVAILABLE = (True, os.environ.get("MUJOCO_GL", "default"))
    except Exception as exc:
        _AVAILABLE = (False, f"offscreen rendering failed (MUJOCO_GL="
                      f"{os.environ.get('MUJOCO_GL')!r}): {exc!r}")  # fmt: skip
    return _AVAILABLE


_OPEN_RECORDERS: weakref.WeakSet[VideoRecorder] = weakref.WeakSet()
"""Recorders whose file is still being written (see :func:`finish_videos`)."""


@contextmanager
def _deferred_interrupt() -> Iterator[None]:
    """Hold back Ctrl-C (SIGINT) until the block is done, so that it never lands inside the
    encoder's write (imageio-ffmpeg kills the encoder, and loses the file, if it does)."""
    if (
        threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        yield
        return
    caught: list[int] = []
    signal.signal(signal.SIGINT, lambda signum, _frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    if caught:
        raise KeyboardInterrupt


class VideoRecorder:
    """Record an MP4 from ``camera``: call ``maybe_capture(data)`` after every physics step.

    Frames go to the encoder (H.264 via imageio-ffmpeg) as they are rendered, so memory stays
    constant however long the run; ``close()`` finishes the file.  ``fps``: frames per
    simulated second, 1-240; ``width``, ``height``: pixels (multiples of 8 keep the size)."""

    def __init__(self, model: mujoco.MjModel, path: str | Path, fps: int = 30, width: int = 640,
                 height: int = 480, camera: str | int = "track") -> None:  # fmt: skip
        if not (isinstance(fps, int) and 1 <= fps <= 240):
            raise ValueError(f"fps must be an int in [1, 240], got {fps!r}")
        self.model = model
        self.path = Path(path)
        self.fps = fps
        self.camera = camera
        self.frames = 0
        """Frames written so far."""
        self._renderer = make_renderer(model, width, height)
        self._start: float | None = None
        self._closed = False
        import imageio_ffmpeg

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._writer = imageio_ffmpeg.write_frames(
            str(self.path), (width, height), fps=fps, codec="libx264", macro_block_size=8,
            ffmpeg_log_level="error")  # fmt: skip
        self._writer.send(None)  # start the encoder
        _OPEN_RECORDERS.add(self)

    def maybe_capture(self, data: mujoco.MjData) -> bool:
        """Grab a frame if sim time reached the next 1/fps instant; True if one was taken."""
        if self._closed:
            raise RuntimeError("recorder is closed")
        if self._start is None:  # frame k is due at start + k / fps: D seconds give D * fps
            self._start = data.time
        if data.time + 1e-9 < self._start + self.frames / self.fps:
            return False
        self._renderer.update_scene(data, self.camera, scene_option=_OPTION)
        frame = self._renderer.render()
        with _deferred_interrupt():
            self._writer.send(np.ascontiguousarray(frame))
            self.frames += 1
        return True

    def close(self) -> Path:
        """Finish the MP4 and free the renderer; returns its path."""
        if self._closed:
            return self.path
        self._closed = True
        _OPEN_RECORDERS.discard(self)
        with _deferred_interrupt():
            self._renderer.close()
            self._writer.close()  # waits for the encoder to write the file's end
        return self.path

    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def finish_videos() -> list[tuple[Path, int]]:
    """Finish every video still being written (e.g. on Ctrl-C): ``(path, frames)`` each."""
    done = []
    for rec in list(_OPEN_RECORDERS):
        done.append((rec.close(), rec.frames))
    return done


_EYE_RENDERERS: dict[tuple[int, int], mujoco.Renderer] = {}
"""Renderers of :func:`eye_image` calls without their own cache: one per image size, for the
model last rendered (a renderer made for another model is closed when it is replaced)."""


def eye_image(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    side: str = "left",
    width: int = 320,
    height: int = 240,
    renderers: dict[tuple[int, int], mujoco.Renderer] | None = None,
) -> np.ndarray:
    """RGB image (height, width, 3) uint8 from the ``left_eye``/``right_eye`` camera.

    ``renderers``: where to keep the renderer between calls, keyed by (width, height) (a
    :class:`~icub_cpg.sim.robot.SimRobot` keeps its own and closes them in ``close()``);
    default: a module-level cache.  A cached renderer made for another model is closed and
    replaced."""  # fmt: skip
    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    cache = _EYE_RENDERERS if renderers is None else renderers
    key = (width, height)
    r = cache.get(key)
    if r is not None and r.model is not model:
        r.close()
        r = None
    if r is None:
        r = make_renderer(model, width, height)
        cache[key] = r
    r.update_scene(data, f"{side}_eye", scene_option=_EYE_OPTION)
    return r.render().copy()
