"""Placing the robot at the start of a run: on all fours on a flat or sloped floor, or sitting.

All fours: ``ALL_FOURS_POSTURE``; the trunk is pitched so that the hand pads and the knee pads
lie in one plane (all four touch at once), rotated onto the slope, and the robot is set
``CLEARANCE`` above the floor along its normal.  Sitting (flat floor only): upright, facing
+x, seated ``CLEARANCE`` above the floor.  The placement is only geometric; ``initial_state``
(``sim.worlds``) then lets the robot come to rest.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import mujoco
import numpy as np

from icub_cpg.sim.floor import floor_normal, slope_quat
from icub_cpg.sim.model import ALL_FOURS_POSTURE
from icub_cpg.sim.pads import ALL_FOURS_ROOT_QUAT
from icub_cpg.sim.util import set_joints

__all__ = ["CLEARANCE", "lowest_point", "place_all_fours", "place_sitting", "robot_geoms"]

CLEARANCE = 0.002  # gap between the placed robot and the floor [m]: no contact at the start
PITCH_GRID = np.linspace(-1.2, 1.2, 25)  # trunk pitches [rad] searched for hands-knees level
PITCH_BISECTIONS = 40  # halvings of the bracketing pitch interval (2.4 / 25 / 2^40 rad)
UPRIGHT_FACING_X = (0.0, 0.0, 0.0, 1.0)  # root x backward -> facing world +x, upright
_UP = np.array([0.0, 0.0, 1.0])
_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])


def _geom_points(model, data, g) -> tuple[np.ndarray, float]:
    """Points whose lowest projection approximates the geom's extent (minus radius)."""
    t, size = model.geom_type[g], model.geom_size[g]
    pos, mat = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3)
    if t == mujoco.mjtGeom.mjGEOM_BOX:
        return (_CORNERS * size) @ mat.T + pos, 0.0
    if t == mujoco.mjtGeom.mjGEOM_CAPSULE:
        ax = mat[:, 2] * size[1]
        return np.stack([pos - ax, pos + ax]), size[0]
    return pos[None], size[0]


def lowest_point(model: mujoco.MjModel, data: mujoco.MjData, normal: np.ndarray,
                 geoms: list[int]) -> float:  # fmt: skip
    """Lowest extent (m) of ``geoms`` along ``normal`` (boxes, capsules, spheres)."""
    out = math.inf
    for g in geoms:
        points, radius = _geom_points(model, data, g)
        out = min(out, float((points @ normal).min()) - radius)
    return out


def robot_geoms(model: mujoco.MjModel) -> list[int]:
    """The robot's colliding geoms."""
    return [g for g in range(model.ngeom)
            if model.geom_contype[g] and model.body_rootid[model.geom_bodyid[g]] ==
            model.body("root_link").id]  # fmt: skip


def place_sitting(
    model: mujoco.MjModel, data: mujoco.MjData, joints: Mapping[str, float] | None = None
) -> None:
    """Set ``data.qpos`` to the sitting posture (or ``joints``, rad by name), upright, on the
    flat floor."""
    from icub_cpg.robot.icub import POSTURES

    data.qpos[:] = model.qpos0
    set_joints(model, data, POSTURES["sitting"] if joints is None else joints)
    data.qpos[3:7] = UPRIGHT_FACING_X
    data.qpos[0:3] = 0.0
    mujoco.mj_kinematics(model, data)
    dist = lowest_point(model, data, _UP, robot_geoms(model))
    data.qpos[2] = -dist + CLEARANCE


def place_all_fours(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    degrees: float,
    joints: Mapping[str, float] | None = None,
) -> None:
    """Set ``data.qpos`` to all fours (or ``joints``, rad by name), hands and knees level, on
    the floor tilted by ``degrees``; ``ValueError`` if no trunk pitch levels them."""
    data.qpos[:] = model.qpos0
    set_joints(model, data, ALL_FOURS_POSTURE if joints is None else joints)

    def segment_geoms(bodies):  # every colliding geom of the hands (or shins), pads included
        ids = {model.body(b).id for b in bodies}
        return [
            g for g in range(model.ngeom) if model.geom_bodyid[g] in ids and model.geom_contype[g]
        ]

    hands = segment_geoms(("l_hand", "r_hand"))
    knees = segment_geoms(("l_lower_leg", "r_lower_leg"))
    q0 = np.asarray(ALL_FOURS_ROOT_QUAT, dtype=float)

    def orient(pitch):
        qp = np.array([math.cos(pitch / 2), 0, math.sin(pitch / 2), 0])
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, qp, q0)
        return q

    def diff(pitch):  # hands minus knees lowest height with the trunk pitched by `pitch`
        data.qpos[3:7] = orient(pitch)
        data.qpos[0:3] = 0.0
        mujoco.mj_kinematics(model, data)
        return lowest_point(model, data, _UP, hands) - lowest_point(model, data, _UP, knees)

    # bracket the trunk pitch that puts hands and knees at one height, then bisect
    grid = PITCH_GRID
    vals = [diff(p) for p in grid]
    brackets = [k for k in range(len(grid) - 1) if vals[k] * vals[k + 1] <= 0]
    if not brackets:
        raise ValueError("posture: no trunk pitch puts both hands and knees on the floor")
    k = min(brackets, key=lambda k: abs(grid[k]))
    lo, hi = float(grid[k]), float(grid[k + 1])
    for _ in range(PITCH_BISECTIONS):
        mid = (lo + hi) / 2
        if diff(lo) * diff(mid) <= 0:
            hi = mid
        else:
            lo = mid
    pitch = (lo + hi) / 2
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, slope_quat(degrees), orient(pitch))
    data.qpos[3:7] = q
    data.qpos[0:3] = 0.0
    mujoco.mj_kinematics(model, data)
    normal = floor_normal(model)
    dist = lowest_point(model, data, normal, robot_geoms(model))
    data.qpos[0:3] = normal * (-dist + CLEARANCE)
