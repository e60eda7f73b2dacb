"""Ctrl-C stops a command with one line and exit status 130, and keeps the video it recorded."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("mujoco")

from icub_cpg.sim.render import renderer_available

OK, WHY = renderer_available()


def _with_ctrl_c() -> None:
    """The child's Ctrl-C as at a terminal: a test run started in the background (``cmd &``)
    ignores SIGINT, and a child inherits that (Python then installs no handler for it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.skipif(not OK, reason=f"no offscreen renderer: {WHY}")
def test_ctrl_c_during_a_crawl_keeps_a_playable_video(tmp_path: Path) -> None:
    import imageio.v3 as iio

    video = tmp_path / "crawl.mp4"
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    cmd = [sys.executable, "-m", "icub_cpg.cli.main", "crawl", "--duration", "600", "--video",
           str(video), "--json"]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, preexec_fn=_with_ctrl_c)  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while not video.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)  # the encoder opens the file with the first frame
        time.sleep(2.0)  # a few more frames
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("icub-cpg crawl: interrupted; kept"), lines
    frames = iio.imread(video)
    assert frames.shape[0] > 0 and frames.shape[1:] == (480, 640, 3)


@pytest.mark.parametrize("world", ["drums", "flat"])
def test_ctrl_c_stops_the_gui_server_cleanly(world: str) -> None:
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    cmd = [sys.executable, "-m", "icub_cpg.cli.main", "gui", "--world", world, "--port", "0"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, preexec_fn=_with_ctrl_c)  # fmt: skip
    try:
        assert proc.stderr is not None
        first = proc.stderr.readline()  # the page's address, once it is served
        assert first.startswith("icub-cpg gui: http://127.0.0.1:"), first
        time.sleep(2.0)  # running
        proc.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        _, err = proc.communicate(timeout=60)
        took = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert took < 15.0, took  # the session's thread and the server stop
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert lines == ["icub-cpg gui: interrupted"], lines
