"""Inverse kinematics of a point of the body with ``mink`` (the role iKin had on the iCub).

:class:`PointIK` moves a chosen subset of joints so that a site, geom or body origin reaches a
target position; every other joint is held exactly (``mink.DofFreezingTask`` as an equality
constraint).  Tasks per solve:

* ``mink.FrameTask`` on the point, position only (cost 1, orientation cost 0);
* ``mink.PostureTask`` towards the start configuration with a small cost (``posture_cost``),
  which picks one solution out of the redundant ones (a 4-DoF arm placing a 3-D stick tip)
  and keeps successive solutions close to each other;
* ``mink.ConfigurationLimit``: joint limits, ``limit_margin`` rad inside each end;
* with a ``normal``: ``mink.AxisAlignTask`` turning the frame's z axis towards it, cost
  ``normal_cost`` (0.3: the point, cost 1 per m, comes first), e.g. a palm facing a surface.

Each iteration solves the differential IK QP (``daqp``) for a velocity and integrates it over
``dt``; the loop stops when the point is within ``tol`` of the target or after ``iters``
iterations.  Cost: ~0.3-1 ms per iteration for a 4-DoF limb on the dev VM; a warm start (the
previous solution for a target that moved by millimetres) converges in 2-5 iterations.
Positions are in the world frame here; :class:`~icub_cpg.sim.kinematics.SimKinematics` converts from
the robot's root frame.

:class:`StanceIK` is the whole-body version for a free-standing robot (the root link's free
joint moves too): chosen points held at world positions (``supports``: equality constraints),
one point sent to a target (``reach``, cost 1), the centre of mass pulled over a point of the
floor (``com_xy``, ``com_cost``, horizontal only), optionally a frame's z axis turned to point
straight down (``palm_down``, ``palm_cost``: a palm laid flat on the floor), and the posture
task as above.  On all fours this moves the body over three limbs and reaches with the fourth.

The drum stand's stick tips (``sim.drumstand``) also have a plain solver, :func:`reach_ik`:
the best of uniform samples of the 7 arm joints within their limits (:func:`reach_samples`,
tips by ``mj_kinematics``; 20000 samples span x -0.65..0.71, z 0.09..1.45 m in the world,
y -0.44..0.80 for the left stick, mirrored for the right), refined by damped least squares
with joint clipping; every other joint stays in ``DRUM_POSTURE``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import mink
import mujoco
import numpy as np

from icub_cpg.sim.drumstand import DRUM_POSTURE
from icub_cpg.sim.util import set_joints

__all__ = [
    "ARM_JOINTS",
    "IKResult",
    "PointIK",
    "StanceIK",
    "StanceResult",
    "frame_of",
    "reach_ik",
    "reach_samples",
]


def _joint_dofs(model: mujoco.MjModel, joints: Sequence[str]) -> list[int]:
    """The dof addresses of ``joints`` (names); an unknown name raises ValueError naming it."""
    dofs = []
    for name in joints:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise ValueError(f"joints: unknown joint {name!r}")
        dofs.append(int(model.jnt_dofadr[jid]))
    return dofs


def _clip_to_limits(
    model: mujoco.MjModel, qpos: np.ndarray, margin: float = 1e-6,
    keep: Sequence[str] = (),
) -> None:  # fmt: skip
    """Clip ``qpos`` (in place) just inside every limited joint's range, and the joints not
    in ``keep`` (names) ``margin`` (rad) inside it (at most to its middle).  A frozen joint
    within ``mink.ConfigurationLimit``'s margin of a limit leaves the QP without a solution:
    the limit asks it to move back, the freeze holds it (the neck at 0.37 rad, 0.01 from its
    limit, while an arm reached)."""
    lo, hi = model.jnt_range.T
    lim = model.jnt_limited.astype(bool)
    adr = model.jnt_qposadr
    m = np.full(model.njnt, float(margin))
    for name in keep:
        m[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)] = 1e-6
    m = np.minimum(m[lim], 0.5 * (hi[lim] - lo[lim]))
    qpos[adr[lim]] = np.clip(qpos[adr[lim]], lo[lim] + m, hi[lim] - m)


def _qpos_adr(model: mujoco.MjModel, joints: Sequence[str]) -> list[int]:
    """The qpos addresses of hinge or slide ``joints`` (names)."""
    return [int(model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)])
            for j in joints]  # fmt: skip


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


NORMAL_TOL_RAD = 0.01
"""A solve with a ``normal`` stops early only once the frame's z axis is this close (rad) to it."""
NORMAL_ITERS = 200
"""Iterations a solve with a ``normal`` may take at least (the two tasks share each step;
the scenario's and ``experiments/palm_facing.py``'s results were made with it, the default 60
was not compared)."""


def _z_axis(data: mujoco.MjData, kind: str, frame: str) -> np.ndarray:
    """World z axis of a site, geom or body ``frame`` in ``data``."""
    xmat = {"site": data.site, "geom": data.geom, "body": data.body}[kind](frame).xmat
    return np.asarray(xmat).reshape(3, 3)[:, 2].copy()


class PointIK:
    """Position IK of one point of the body, moving only some joints (see the module docstring)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        dt: float = 0.1,
        posture_cost: float = 1e-3,
        limit_margin: float = 0.02,
        damping: float = 1e-6,
        normal_cost: float = 0.3,
    ) -> None:
        self.model = model
        self.dt = float(dt)
        self.damping = float(damping)
        self.configuration = mink.Configuration(model)
        self.posture = mink.PostureTask(model, cost=posture_cost)
        self.limits = [mink.ConfigurationLimit(model, min_distance_from_limits=limit_margin)]
        self.limit_margin = float(limit_margin)
        self._tasks: dict[str, mink.FrameTask] = {}
        self._freeze: dict[tuple[int, ...], mink.DofFreezingTask] = {}
        self.normal_cost = float(normal_cost)
        self._axes: dict[str, mink.AxisAlignTask] = {}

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
        return self.point_in(self.configuration, frame)

    def point_in(self, configuration: mink.Configuration, frame: str) -> np.ndarray:
        """World position of ``frame`` in ``configuration``."""
        kind = frame_of(self.model, frame)
        data = configuration.data
        if kind == "site":
            return data.site(frame).xpos.copy()
        if kind == "geom":
            return data.geom(frame).xpos.copy()
        return data.body(frame).xpos.copy()

    def _facing(self, frame: str, normal: np.ndarray) -> mink.AxisAlignTask:
        task = self._axes.get(frame)
        if task is None:
            task = self._axes[frame] = mink.AxisAlignTask(
                frame, frame_of(self.model, frame), axis=(0.0, 0.0, 1.0),
                cost=self.normal_cost, gain=1.0, lm_damping=1.0,
            )  # fmt: skip
        task.set_target(normal)
        return task

    def solve(
        self,
        frame: str,
        target: np.ndarray,
        qpos0: np.ndarray,
        joints: Sequence[str],
        iters: int = 60,
        tol: float = 2e-4,
        normal: np.ndarray | None = None,
    ) -> IKResult:
        """Move ``joints`` from ``qpos0`` so that ``frame`` reaches ``target`` (world, m); with
        ``normal`` (a world direction), ``frame``'s z axis is also turned towards it
        (``mink.AxisAlignTask``, cost :attr:`normal_cost`: the point still comes first), and
        the loop runs its ``iters`` unless the point is within ``tol`` and the axis within
        :data:`NORMAL_TOL_RAD`."""
        target = np.asarray(target, dtype=float)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ValueError(f"target: expected 3 finite coordinates, got {target!r}")
        if normal is not None:
            normal = np.asarray(normal, dtype=float)
            size = float(np.linalg.norm(normal)) if normal.shape == (3,) else 0.0
            if not (math.isfinite(size) and size > 1e-9):
                raise ValueError(f"normal: expected a non-zero 3-vector, got {normal!r}")
            normal = normal / size
        if not joints:
            raise ValueError("joints: expected at least one joint name")
        q0 = np.asarray(qpos0, dtype=float).copy()
        if q0.shape != (self.model.nq,):
            raise ValueError(f"qpos0: expected shape ({self.model.nq},), got {q0.shape}")
        dofs = _joint_dofs(self.model, joints)
        given = q0.copy()
        _clip_to_limits(self.model, q0, self.limit_margin + 1e-6, keep=joints)
        task = self._task(frame)
        task.set_target(mink.SE3.from_translation(target))
        self.configuration.update(q0)
        self.posture.set_target(q0)
        constraints = [self._frozen(dofs)]
        tasks = [task, self.posture]
        if normal is not None:
            tasks.append(self._facing(frame, normal))

        def done() -> bool:
            if err > tol:
                return False
            if normal is None:
                return True
            z = _z_axis(self.configuration.data, frame_of(self.model, frame), frame)
            return float(np.arccos(np.clip(z @ normal, -1.0, 1.0))) <= NORMAL_TOL_RAD

        err = float(np.linalg.norm(self.point(frame) - target))
        it = 0
        if normal is not None:
            iters = max(iters, NORMAL_ITERS)
        while it < iters and not done():
            v = mink.solve_ik(
                self.configuration, tasks, self.dt, "daqp", damping=self.damping,
                limits=self.limits, constraints=constraints,
            )  # fmt: skip
            self.configuration.integrate_inplace(v, self.dt)
            err = float(np.linalg.norm(self.point(frame) - target))
            it += 1
        out = given  # the frozen joints as given (their clip only made the QP feasible)
        moving = _qpos_adr(self.model, joints)
        out[moving] = self.configuration.q[moving]
        return IKResult(qpos=out, error=err, iterations=it)


_JAC = {"site": mujoco.mj_jacSite, "geom": mujoco.mj_jacGeom, "body": mujoco.mj_jacBody}
_POS = {"site": "site_xpos", "geom": "geom_xpos", "body": "xpos"}
_OBJ = {"site": mujoco.mjtObj.mjOBJ_SITE, "geom": mujoco.mjtObj.mjOBJ_GEOM,
        "body": mujoco.mjtObj.mjOBJ_BODY}  # fmt: skip


class PointTask(mink.Task):
    """A point of the body at a world position: error ``p(q) - target`` (m, world axes),
    Jacobian the point's translational one.  Unlike a position-only ``mink.FrameTask``, it
    has 3 rows, so it can also be an equality constraint (a support that must not move)."""

    def __init__(self, model: mujoco.MjModel, frame: str, cost: float = 1.0) -> None:
        super().__init__(cost=np.full(3, float(cost)))
        self.kind = frame_of(model, frame)
        self.id = mujoco.mj_name2id(model, _OBJ[self.kind], frame)
        self.target = np.zeros(3)
        self._jac = np.zeros((3, model.nv))

    def set_target(self, target: np.ndarray) -> None:
        """Where the point must be (world, m)."""
        self.target = np.asarray(target, dtype=float).copy()

    def position(self, configuration: mink.Configuration) -> np.ndarray:
        """The point's world position in ``configuration``."""
        return getattr(configuration.data, _POS[self.kind])[self.id].copy()

    def compute_error(self, configuration: mink.Configuration) -> np.ndarray:
        return self.position(configuration) - self.target

    def compute_jacobian(self, configuration: mink.Configuration) -> np.ndarray:
        _JAC[self.kind](configuration.model, configuration.data, self._jac, None, self.id)
        return self._jac.copy()


class ComPolygonLimit(mink.Limit):
    """The horizontal centre of mass kept ``margin`` (m) inside a convex polygon of the floor
    (the support polygon): ``n_i . (c + J_c dq) <= b_i - margin`` for each edge ``i``, with
    ``n_i`` its outward normal.  Where the centre of mass is already outside, the row asks it
    back at a rate no faster than a dead-beat step (mink's limits are first order too)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.polygon: np.ndarray | None = None
        self.margin = 0.0
        self._jac = np.zeros((3, model.nv))

    def set_polygon(self, points: np.ndarray | None, margin: float = 0.0) -> None:
        """``points``: (k, 2) world x, y of the support points (any order; their convex hull is
        used, k >= 3), or None to switch the limit off."""
        if points is None:
            self.polygon = None
            return
        p = np.asarray(points, dtype=float)[:, :2]
        c = p.mean(axis=0)
        order = np.argsort(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]))
        self.polygon, self.margin = p[order], float(margin)

    def compute_qp_inequalities(
        self, configuration: mink.Configuration, dt: float
    ) -> mink.limits.Constraint:
        if self.polygon is None:
            return mink.limits.Constraint()
        m, d = configuration.model, configuration.data
        mujoco.mj_jacSubtreeCom(m, d, self._jac, 1)
        com = d.subtree_com[1][:2]
        G, h = [], []
        poly = self.polygon
        for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
            edge = b - a
            n = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)  # outward (ccw polygon)
            G.append(n @ self._jac[:2])
            h.append(float(n @ (a - com)) - self.margin)
        return mink.limits.Constraint(G=np.array(G), h=np.array(h))


@dataclass(frozen=True)
class StanceResult:
    """Outcome of a :meth:`StanceIK.solve`: ``qpos`` (the model's full vector, free joint
    included), the reach point's remaining distance (m; 0 without a reach), the worst support
    drift (m), the centre of mass (world, m) and the iterations run."""

    qpos: np.ndarray
    error: float
    support_error: float
    com: np.ndarray
    iterations: int


class StanceIK:
    """Whole-body position IK on supports, free base (see the module docstring).

    ``com_cost``: weight of the horizontal centre-of-mass task relative to the reach point's
    (1 per m); ``palm_cost``: of the palm-down axis task (per unit of axis misalignment), and
    ``palm_gain`` (0-1) its task gain; ``posture_cost``: of the pull towards the start
    configuration (per rad).  The defaults were compared on all fours, tuning seed 0, the left
    palm sent 0.1-0.3 m ahead on the floor with the COM over the other three limbs: a COM
    cost of 10 or 1 held the body back (0.3 m ahead ended 6-11 cm short) where 0.1 with the
    support polygon as a limit ended 8 mm short; a palm cost of 0.1 at gain 1 made steps too
    large for the linearised supports to hold (15 cm support drift), at gain 0.3 none.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        dt: float = 0.1,
        posture_cost: float = 1e-2,
        com_cost: float = 0.1,
        palm_cost: float = 0.1,
        palm_gain: float = 0.3,
        limit_margin: float = 0.02,
        damping: float = 1e-6,
    ) -> None:
        if model.jnt_type[0] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError("model: StanceIK needs a free-floating root (a free joint first)")
        self.model = model
        self.dt = float(dt)
        self.damping = float(damping)
        self.configuration = mink.Configuration(model)
        self.posture = mink.PostureTask(model, cost=posture_cost)
        self.com = mink.ComTask(cost=[com_cost, com_cost, 0.0])
        self.palm_cost = float(palm_cost)
        self.palm_gain = float(palm_gain)
        self.support_polygon = ComPolygonLimit(model)
        self.limits = [mink.ConfigurationLimit(model, min_distance_from_limits=limit_margin),
                       self.support_polygon]  # fmt: skip
        self._point = PointIK(model)  # its frozen-DoF constraints are reused
        self._axis: dict[str, mink.AxisAlignTask] = {}
        self._points: dict[str, PointTask] = {}

    def _task(self, frame: str) -> PointTask:
        task = self._points.get(frame)
        if task is None:
            task = self._points[frame] = PointTask(self.model, frame)
        return task

    def _down(self, frame: str) -> mink.AxisAlignTask:
        task = self._axis.get(frame)
        if task is None:
            kind = frame_of(self.model, frame)
            task = mink.AxisAlignTask(
                frame,
                kind,
                axis=(0.0, 0.0, 1.0),
                cost=self.palm_cost,
                gain=self.palm_gain,
                lm_damping=1.0,
            )
            task.set_target([0.0, 0.0, -1.0])
            self._axis[frame] = task
        return task

    def solve(
        self,
        qpos0: np.ndarray,
        joints: Sequence[str],
        supports: Mapping[str, np.ndarray],
        reach: tuple[str, np.ndarray] | None = None,
        com_xy: np.ndarray | None = None,
        palm_down: str | None = None,
        com_polygon: np.ndarray | None = None,
        com_margin: float = 0.0,
        iters: int = 60,
        tol: float = 2e-4,
        min_progress: float = 1e-5,
    ) -> StanceResult:
        """Move the free base and ``joints`` from ``qpos0`` (full vector): ``supports`` (frame ->
        world point, m) held, ``reach`` (frame, world target) approached, the centre of mass
        pulled over ``com_xy`` (world x, y), ``palm_down``'s z axis turned down; with
        ``com_polygon`` ((k, 2) world x, y, k >= 3) the centre of mass is held ``com_margin``
        (m) inside its convex hull.  Stops when the reach point is within ``tol`` (m) and the
        centre of mass within ``tol`` of ``com_xy``, when an iteration improves neither by
        ``min_progress`` (m; after at least 3), when a step has no QP solution, or after
        ``iters``."""
        q0 = np.asarray(qpos0, dtype=float).copy()
        if q0.shape != (self.model.nq,) or not np.all(np.isfinite(q0)):
            raise ValueError(f"qpos0: expected {self.model.nq} finite values, got {q0.shape}")
        dofs = list(range(6)) + _joint_dofs(self.model, joints)  # the free joint's first
        _clip_to_limits(self.model, q0)
        cfg = self.configuration
        cfg.update(q0)
        self.posture.set_target(q0)
        constraints: list = [self._point._frozen(dofs)]
        held = []
        for frame, point in supports.items():
            task = PointTask(self.model, frame)  # one per support: a frame may also reach
            task.set_target(np.asarray(point, dtype=float))
            held.append(task)
        constraints.extend(held)
        tasks: list = [self.posture]
        reach_task = None
        if reach is not None:
            target = np.asarray(reach[1], dtype=float)
            if target.shape != (3,) or not np.all(np.isfinite(target)):
                raise ValueError(f"reach: expected 3 finite coordinates, got {target!r}")
            reach_task = self._task(reach[0])
            reach_task.set_target(target)
            tasks.append(reach_task)
        if com_xy is not None:
            self.com.set_target(np.array([com_xy[0], com_xy[1], 0.0]))
            tasks.append(self.com)
        if palm_down is not None:
            tasks.append(self._down(palm_down))
        self.support_polygon.set_polygon(com_polygon, com_margin)

        def errors() -> tuple[float, float]:
            e = 0.0
            if reach_task is not None:
                e = float(np.linalg.norm(reach_task.compute_error(cfg)))
            c = 0.0
            if com_xy is not None:
                c = float(np.linalg.norm(cfg.data.subtree_com[1][:2] - np.asarray(com_xy)))
            return e, c

        it = 0
        e, c = errors()
        while it < iters and (e > tol or c > tol):
            try:
                v = mink.solve_ik(cfg, tasks, self.dt, "daqp", damping=self.damping,
                                  limits=self.limits, constraints=constraints)  # fmt: skip
            except mink.NoSolutionFound:
                break
            cfg.integrate_inplace(v, self.dt)
            e1, c1 = errors()
            it += 1
            stalled = e - e1 < min_progress and c - c1 < min_progress
            e, c = e1, c1
            if stalled and it >= 3:
                break
        drift = max((float(np.linalg.norm(t.compute_error(cfg))) for t in held), default=0.0)
        return StanceResult(qpos=cfg.q.copy(), error=e, support_error=drift,
                            com=cfg.data.subtree_com[1].copy(), iterations=it)  # fmt: skip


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
