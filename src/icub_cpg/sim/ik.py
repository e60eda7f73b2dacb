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
Positions are in the world frame here; :class:`~icub_cpg.sim.kinematics.SimKinematics` converts from
the robot's root frame.

The drum stand's stick tips (``sim.drumstand``) also have a plain solver, :func:`reach_ik`:
the best of uniform samples of the 7 arm joints within their limits (:func:`reach_samples`,
tips by ``mj_kinematics``; 20000 samples span x -0.65..0.71, z 0.09..1.45 m in the world,
y -0.44..0.80 for the left stick, mirrored for the right), refined by damped least squares
with joint clipping; every other joint stays in ``DRUM_POSTURE``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import mink
import mujoco
import numpy as np

from icub_cpg.sim.drumstand import DRUM_POSTURE
from icub_cpg.sim.util import set_joints

__all__ = ["ARM_JOINTS", "IKResult", "PointIK", "frame_of", "reach_ik", "reach_samples"]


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


# ----------------------------------------------------------------------------- stick tips
ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
              "wrist_prosup", "wrist_pitch", "wrist_yaw")  # fmt: skip
REACH_TOL = 1e-4  # reach_ik stops this close to the target [m]
DLS_DAMPING = 1e-4  # damping of the least-squares step [m^2]: bounded steps near singularities


def reach_samples(
    model: mujoco.MjModel,
    side: str,
    n: int = 4000,
    seed: int = 0,
    joints: Iterable[str] = ARM_JOINTS,
) -> tuple[np.ndarray, np.ndarray]:
    """Sample arm joint angles uniformly within limits; returns (angles (n, k), tips (n, 3)).

    ``side``: ``left`` or ``right`` stick of a DrumStand model; other joints stay in
    ``DRUM_POSTURE``; tips in the world frame [m].
    """
    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    rng = np.random.default_rng(seed)
    names = [f"{side[0]}_{j}" for j in joints]
    jid = [model.joint(j).id for j in names]
    lim = model.jnt_range[jid]
    q = rng.uniform(lim[:, 0], lim[:, 1], size=(n, len(jid)))
    data = mujoco.MjData(model)
    set_joints(model, data, DRUM_POSTURE)
    adr = model.jnt_qposadr[jid]
    site = model.site(f"stick_tip_{side}").id
    tips = np.empty((n, 3))
    for i in range(n):
        data.qpos[adr] = q[i]
        mujoco.mj_kinematics(model, data)
        tips[i] = data.site_xpos[site]
    return q, tips


def reach_ik(
    model: mujoco.MjModel,
    side: str,
    target: Sequence[float] | np.ndarray,
    iters: int = 200,
    n_seed: int = 2000,
    seed: int = 0,
) -> tuple[dict[str, float], float]:
    """Arm joint angles (within limits) putting the ``side`` stick tip at ``target`` (world, m).

    Best of ``n_seed`` uniform samples refined by at most ``iters`` damped least-squares steps
    with joint clipping.  Returns ({joint: angle [rad]}, remaining distance [m]).
    """
    target = np.asarray(target, dtype=float)
    q, tips = reach_samples(model, side, n=n_seed, seed=seed)
    names = [f"{side[0]}_{j}" for j in ARM_JOINTS]
    jid = [model.joint(j).id for j in names]
    lim = model.jnt_range[jid]
    adr, dof = model.jnt_qposadr[jid], model.jnt_dofadr[jid]
    site = model.site(f"stick_tip_{side}").id
    data = mujoco.MjData(model)
    set_joints(model, data, DRUM_POSTURE)
    x = q[int(np.argmin(np.linalg.norm(tips - target, axis=1)))].copy()
    jac = np.zeros((3, model.nv))
    for _ in range(iters):
        data.qpos[adr] = x
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        err = target - data.site_xpos[site]
        if np.linalg.norm(err) < REACH_TOL:
            break
        mujoco.mj_jacSite(model, data, jac, None, site)
        j = jac[:, dof]
        step = j.T @ np.linalg.solve(j @ j.T + DLS_DAMPING * np.eye(3), err)
        x = np.clip(x + step, lim[:, 0], lim[:, 1])
    data.qpos[adr] = x
    mujoco.mj_kinematics(model, data)
    dist = float(np.linalg.norm(target - data.site_xpos[site]))
    return dict(zip(names, x.tolist(), strict=True)), dist
