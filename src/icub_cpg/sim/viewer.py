"""MuJoCo's interactive viewer on a world (needs a display)."""

from __future__ import annotations

from icub_cpg.sim.worlds import World, build_world, initial_state


def view(world: World, model: str) -> None:
    """Open the viewer on ``world`` with the robot ``model`` placed in it; returns when the
    window is closed."""
    import mujoco.viewer

    m = build_world(world, model)
    mujoco.viewer.launch(m, initial_state(m, world))
