"""The floor of the Flat and Slope worlds, and the objects standing on it.

The slope is the robot model's floor rotated about world y by ``-degrees``, so that the height
grows along +x for ``degrees`` > 0 (uphill in the crawling direction); its normal is
``(-sin a, 0, cos a)``.  An object is a box or cylinder resting on the floor at (x, y), yawed
about the floor normal, with an ArUco marker material (``sim.aruco``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from icub_cpg.sim.aruco import marker_material
from icub_cpg.sim.model import FLOOR_FRICTION

if TYPE_CHECKING:
    from icub_cpg.sim.worlds import Obstacle, Target

__all__ = [
    "PLATE_LIFT",
    "PLATE_THICKNESS",
    "add_object",
    "floor_normal",
    "slope_quat",
    "tilt_floor",
]

PLATE_LIFT = 0.01
"""Height (m) of a marker plate's lower edge above the floor."""
PLATE_THICKNESS = 0.004
"""Thickness (m) of a marker plate, standing out of its face (visual only)."""
PLAIN_RGBA = (0.55, 0.55, 0.6, 1.0)
"""Colour of an object that carries marker plates."""


def slope_quat(degrees: float) -> np.ndarray:
    """Rotation about world y by -degrees: maps +z to the uphill-towards-+x floor normal."""
    a = -math.radians(degrees)
    return np.array([math.cos(a / 2), 0.0, math.sin(a / 2), 0.0])


def floor_normal(model: mujoco.MjModel) -> np.ndarray:
    """Unit normal of the floor plane in world coordinates."""
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, model.geom_quat[model.geom("floor").id])
    return mat.reshape(3, 3)[:, 2].copy()


def _floor_height(degrees: float, x: float) -> float:
    return x * math.tan(math.radians(degrees))


def tilt_floor(spec: mujoco.MjSpec, degrees: float) -> None:
    """Tilt ``spec``'s floor by ``degrees`` (> 0: uphill towards +x)."""
    spec.geom("floor").quat = slope_quat(degrees)


def add_object(
    spec: mujoco.MjSpec, obj: Obstacle | Target, name: str, solid: bool, degrees: float
) -> None:
    """Add ``obj`` as body ``name`` resting on the floor tilted by ``degrees``; ``solid``:
    whether it collides (else visual only)."""
    x, y = obj.pos
    sx, sy, sz = obj.size
    tilt = slope_quat(degrees)
    yawq = np.array([math.cos(obj.yaw / 2), 0, 0, math.sin(obj.yaw / 2)])
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, tilt, yawq)
    normal = np.array([-math.sin(math.radians(degrees)), 0.0, math.cos(math.radians(degrees))])
    base = np.array([x, y, _floor_height(degrees, x)])
    body = spec.worldbody.add_body(name=name, pos=base + normal * sz / 2, quat=quat)
    if obj.shape == "box":
        gtype, size = mujoco.mjtGeom.mjGEOM_BOX, [sx / 2, sy / 2, sz / 2]
    else:
        gtype, size = mujoco.mjtGeom.mjGEOM_CYLINDER, [sx / 2, sz / 2, 0.0]
    plates = obj.marker_side > 0.0
    look = {"rgba": list(PLAIN_RGBA)} if plates else {
        "material": marker_material(spec, obj.marker_id)}  # fmt: skip
    body.add_geom(
        name=f"{name}_geom", type=gtype, size=size, **look,
        contype=1 if solid else 0, conaffinity=1 if solid else 0,
        friction=list(FLOOR_FRICTION),
    )  # fmt: skip
    if plates:  # one square plate on each vertical face, standing PLATE_THICKNESS out of it
        h, t = obj.marker_side / 2, PLATE_THICKNESS / 2
        z = -sz / 2 + PLATE_LIFT + h
        faces = ((sx / 2 + t, 0.0, (t, h, h)), (-sx / 2 - t, 0.0, (t, h, h)),
                 (0.0, sy / 2 + t, (h, t, h)), (0.0, -sy / 2 - t, (h, t, h)))  # fmt: skip
        for k, (px, py, half) in enumerate(faces):
            body.add_geom(
                name=f"{name}_plate{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half),
                pos=[px, py, z], material=marker_material(spec, obj.marker_id),
                contype=0, conaffinity=0,
            )  # fmt: skip
