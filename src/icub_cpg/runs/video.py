"""Recording a simulated run to video, when this machine can render offscreen."""

from __future__ import annotations

from pathlib import Path

from icub_cpg.sim.robot import SimRobot


def start_video(robot: SimRobot, path: Path | None) -> str | None:
    """Start recording ``robot`` to ``path`` if a renderer works; returns None, or why there
    is no video (offscreen rendering unavailable)."""
    if path is None:
        return None
    from icub_cpg.sim.render import renderer_available

    ok, why = renderer_available()
    if not ok:
        return f"no video: offscreen rendering unavailable ({why})"
    robot.record_video(path)
    return None
