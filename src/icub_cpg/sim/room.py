"""Simulation-only views of a room world (``Flat`` with objects): what the scenario's runner
measures and changes, never what a behaviour sees.

* :func:`object_positions`: each object's true (x, y) in the world (the map-error metric).
* :class:`ContactCounter`: a per-step hook counting robot-object contact events (a contact
  that starts after none with that object for ``gap_s``).
* :func:`move_object`: move a static object mid-run (the map-follows test).
* :func:`body_point`: a robot body's world position (palms, shoulders: the reach metric).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from icub_cpg.sim.robot import SimRobot

__all__ = ["ContactCounter", "body_point", "move_object", "object_positions"]


def object_positions(robot: SimRobot, names: Sequence[str]) -> dict[str, np.ndarray]:
    """True (x, y) (m, world frame) of the bodies ``names`` now."""
    m, d = robot.model, robot.data
    return {n: d.xpos[m.body(n).id][:2].copy() for n in names}


def move_object(robot: SimRobot, name: str, x: float, y: float) -> None:
    """Move the static body ``name`` so that its centre stands at (x, y) (m, world)."""
    m, d = robot.model, robot.data
    b = m.body(name).id
    if m.body_jntnum[b] != 0 or m.body_parentid[b] != 0:
        raise ValueError(f"name: {name!r} is not a static object of the world")
    m.body_pos[b, 0], m.body_pos[b, 1] = float(x), float(y)
    mujoco.mj_kinematics(m, d)


def body_point(robot: SimRobot, body: str, offset: Sequence[float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    """World position (m) of ``offset`` (in ``body``'s coordinates) now."""
    m, d = robot.model, robot.data
    b = m.body(body).id
    return d.xpos[b] + d.xmat[b].reshape(3, 3) @ np.asarray(offset, float)


class ContactCounter:
    """Counts contact events between the robot and each of the bodies ``names``.

    An event starts when a robot geom touches one of the body's geoms after ``gap_s`` s with
    no such contact; ``events`` lists (time s, body name)."""

    def __init__(self, robot: SimRobot, names: Sequence[str], gap_s: float = 0.5) -> None:
        m = robot.model
        self._robot = robot
        self.gap_s = gap_s
        ids = {m.body(n).id: n for n in names}
        self._geom_obj = {g: ids[int(m.geom_bodyid[g])] for g in range(m.ngeom)
                          if int(m.geom_bodyid[g]) in ids}  # fmt: skip
        root = m.body("root_link").id
        self._robot_geom = np.zeros(m.ngeom, bool)
        for g in range(m.ngeom):
            b = int(m.geom_bodyid[g])
            while b not in (0, root):
                b = int(m.body_parentid[b])
            self._robot_geom[g] = b == root
        self._last: dict[str, float] = {}
        self.events: list[tuple[float, str]] = []
        robot.add_step_hook(self)

    def __call__(self, d: mujoco.MjData) -> None:
        if d.ncon == 0 or not self._geom_obj:
            return
        for g0, g1 in d.contact.geom[: d.ncon].tolist():
            obj = self._geom_obj.get(g0) if self._robot_geom[g1] else None
            if obj is None and self._robot_geom[g0]:
                obj = self._geom_obj.get(g1)
            if obj is None:
                continue
            t = float(d.time)
            if t - self._last.get(obj, -np.inf) > self.gap_s:
                self.events.append((t, obj))
            self._last[obj] = t
