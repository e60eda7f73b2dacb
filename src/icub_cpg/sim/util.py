"""Small helpers shared by the sim modules: number checks, rotations, setting joint angles."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import mujoco
import numpy as np

__all__ = ["finite", "mat2quat", "quat2mat", "set_joints", "set_qpos"]


def finite(name: str, value: float, lo: float = -math.inf, hi: float = math.inf) -> float:
    """``value`` as a float in [``lo``, ``hi``]; ``ValueError`` naming ``name`` otherwise."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if not lo <= v <= hi:
        raise ValueError(f"{name} must be in [{lo}, {hi}], got {v}")
    return v


def mat2quat(mat: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a 3x3 rotation matrix."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(mat, dtype=float).ravel())
    return q


def quat2mat(q: Sequence[float] | np.ndarray) -> np.ndarray:
    """3x3 rotation matrix of a quaternion (w, x, y, z)."""
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(q, dtype=float))
    return mat.reshape(3, 3)


def set_joints(model: mujoco.MjModel, data: mujoco.MjData, posture: Mapping[str, float]) -> None:
    """Set the named joints of ``data.qpos`` to ``posture`` (joint -> rad); others unchanged."""
    for name, val in posture.items():
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = val


def set_qpos(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    posture: Mapping[str, float],
    root_quat: Sequence[float] = (1, 0, 0, 0),
    root_pos: Sequence[float] = (0, 0, 0),
) -> None:
    """``qpos0`` with the free root at ``root_pos`` (m) / ``root_quat`` and ``posture`` set."""
    data.qpos[:] = model.qpos0
    data.qpos[0:3] = root_pos
    data.qpos[3:7] = root_quat
    set_joints(model, data, posture)
