"""Inverse kinematics of a point of the body with ``mink`` (the role iKin had on the iCub).

:class:`PointIK` moves a chosen subset of joints so that a site, geom or body origin reaches a
target position; every other joint is held exactly (``mink.DofFreezingTask`` as an equality
constraint).  Tasks per solve:

* ``mink.FrameTask`` on the point, position only (cost 1, orientation cost 0);
* ``mink.PostureTask`` towards the start configuration with a small cost (``posture_cost``),
  which picks one solution out of the redundant ones (a 4-DoF arm placing a 3-D stick tip)
  and keeps successive solutions close to each other;
* ``mink.ConfigurationLimit``: joint limits, ``limit_margin`` rad inside each end.

Each iteration solves the differential IK QP (``daqp``) for a velocity and integrates it over
``dt``; the loop stops when the point is within ``tol`` of the target or after ``iters``
iterations.  Cost: ~0.3-1 ms per iteration for a 4-DoF limb on the dev VM; a warm start (the
previous solution for a target that moved by millimetres) converges in 2-5 iterations.
Positions are in the world frame here; :class:`~icub_cpg.sim.robot.SimKinematics` converts from
the robot's root frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mink
import mujoco
import numpy as np

__all__ = ["IKResult", "PointIK", "frame_of"]


@dataclass(frozen=True)
class IKResult:
    """Outcome of one solve: ``qpos`` (the model's full vector), remaining error (m), iterations."""

    qpos: np.ndarray
    error: float
    iterations: int


def frame_of(model: mujoco.MjModel, name: str) -> str:
    """The kind of MuJoCo object called ``name``: ``site``, ``geom`` or ``body`` (in that order)."""
    for kind, obj in (
        ("site", mujoco.mjtObj.mjOBJ_SITE),
        ("geom", mujoco.mjtObj.mjOBJ_GEOM),
        ("body", mujoco.mjtObj.mjOBJ_BODY),
    ):
        if mujoco.mj_name2id(model, obj, name) >= 0:
            return kind
    raise ValueError(f"frame: no site, geom or body called {name!r}")


class PointIK:
    """Position IK of one point of the body, moving only some joints (see the module docstring)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        dt: float = 0.1,
        posture_cost: float = 1e-3,
        limit_margin: float = 0.02,
        damping: float = 1e-6,
    ) -> None:
        self.model = model
        self.dt = float(dt)
        self.damping = float(damping)
        self.configuration = mink.Configuration(model)
        self.posture = mink.PostureTask(model, cost=posture_cost)
        self.limits = [mink.ConfigurationLimit(model, min_distance_from_limits=limit_margin)]
        self._tasks: dict[str, mink.FrameTask] = {}
        self._freeze: dict[tuple[int, ...], mink.DofFreezingTask] = {}

    def _task(self, frame: str) -> mink.FrameTask:
        task = self._tasks.get(frame)
        if task is None:
            kind = frame_of(self.model, frame)
            task = mink.FrameTask(frame, kind, position_cost=1.0, orientation_cost=0.0)
            self._tasks[frame] = task
        return task

    def _frozen(self, moving_dofs: Sequence[int]) -> mink.DofFreezingTask:
        keep = tuple(sorted(set(range(self.model.nv)) - set(int(d) for d in moving_dofs)))
        task = self._freeze.get(keep)
        if task is None:
            task = mink.DofFreezingTask(self.model, dof_indices=list(keep))
            self._freeze[keep] = task
        return task

    def point(self, frame: str) -> np.ndarray:
        """World position of ``frame`` in the current configuration."""
        kind = frame_of(self.model, frame)
        data = self.configuration.data
        if kind == "site":
            return data.site(frame).xpos.copy()
        if kind == "geom":
            return data.geom(frame).xpos.copy()
        return data.body(frame).xpos.copy()

    def solve(
        self,
        frame: str,
        target: np.ndarray,
        qpos0: np.ndarray,
        joints: Sequence[str],
        iters: int = 60,
        tol: float = 2e-4,
    ) -> IKResult:
        """Move ``joints`` from ``qpos0`` so that ``frame`` reaches ``target`` (world, m)."""
        target = np.asarray(target, dtype=float)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ValueError(f"target: expected 3 finite coordinates, got {target!r}")
        if not joints:
            raise ValueError("joints: expected at least one joint name")
        q0 = np.asarray(qpos0, dtype=float).copy()
        if q0.shape != (self.model.nq,):
            raise ValueError(f"qpos0: expected shape ({self.model.nq},), got {q0.shape}")
        dofs = []
        for name in joints:
            jid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid < 0:
                raise ValueError(f"joints: unknown joint {name!r}")
            dofs.append(int(self.model.jnt_dofadr[jid]))
        lo, hi = self.model.jnt_range.T
        lim = self.model.jnt_limited.astype(bool)
        adr = self.model.jnt_qposadr
        q0[adr[lim]] = np.clip(q0[adr[lim]], lo[lim] + 1e-6, hi[lim] - 1e-6)
        task = self._task(frame)
        task.set_target(mink.SE3.from_translation(target))
        self.configuration.update(q0)
        self.posture.set_target(q0)
        constraints = [self._frozen(dofs)]
        tasks = [task, self.posture]
        err = float(np.linalg.norm(self.point(frame) - target))
        it = 0
        while it < iters and err > tol:
            v = mink.solve_ik(
                self.configuration, tasks, self.dt, "daqp", damping=self.damping,
                limits=self.limits, constraints=constraints,
            )  # fmt: skip
            self.configuration.integrate_inplace(v, self.dt)
            err = float(np.linalg.norm(self.point(frame) - target))
            it += 1
        return IKResult(qpos=self.configuration.q.copy(), error=err, iterations=it)
