"""Forward (and, through mink, inverse) kinematics of the simulated body in its root frame."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np

from icub_cpg.robot.protocol import StanceSolution
from icub_cpg.sim.pads import PALM_SITE

SUPPORT_FRAMES: Mapping[str, str] = {
    "left_arm": PALM_SITE["left"],
    "right_arm": PALM_SITE["right"],
    "left_leg": "pad_left_leg",
    "right_leg": "pad_right_leg",
}
"""Each limb's point on the ground on all fours: the palms (``sim.pads.PALM_SITE``) and the
centres of the knee pads (``sim.pads``)."""


class SimKinematics:
    """Forward kinematics on a private copy of the model's data (base fixed at the origin)."""

    def __init__(self, model: mujoco.MjModel, qpos_adr: np.ndarray) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.qpos_adr = qpos_adr
        self.free = model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
        self._ik = None
        self._stance = None
        self.last_error = float("nan")  # remaining distance (m) of the last solve()
        self._posed: np.ndarray | None = None  # the q whose kinematics self.data holds
        self._frames: dict[str, tuple[int, int]] = {}  # frame name -> (kind, id)
        self._root = model.body("root_link").id
        # views into self.data, made once (each attribute access builds a new array object)
        self._xpos, self._xmat = self.data.xpos, self.data.xmat.reshape(-1, 3, 3)
        self._pairs: dict[str, list[tuple[int, int]]] = {}
        self._fromto = np.zeros(6)

    def _qpos(self, q: np.ndarray) -> np.ndarray:
        qpos = self.model.qpos0.copy()
        if self.free:
            qpos[0:7] = [0, 0, 0, 1, 0, 0, 0]
        qpos[self.qpos_adr] = q
        return qpos

    def _frame(self, frame: str) -> tuple[np.ndarray, np.ndarray]:
        """World pose (position, rotation) of a body, site or geom in ``self.data``."""
        m, d = self.model, self.data
        found = self._frames.get(frame)
        if found is None:
            for kind, obj in enumerate((mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_SITE,
                                        mujoco.mjtObj.mjOBJ_GEOM)):  # fmt: skip
                i = mujoco.mj_name2id(m, obj, frame)
                if i >= 0:
                    found = self._frames[frame] = (kind, i)
                    break
            else:
                raise ValueError(f"frame: no body, site or geom called {frame!r}")
        kind, i = found
        if kind == 0:
            return self._xpos[i], self._xmat[i]
        if kind == 1:
            return d.site_xpos[i], d.site_xmat[i].reshape(3, 3)
        return d.geom_xpos[i], d.geom_xmat[i].reshape(3, 3)

    ARM_BODIES = ("upper_arm", "elbow_1", "forearm", "wrist_1", "hand")
    """The bodies of an arm :meth:`clearance` measures (after ``l_`` or ``r_``)."""

    def _arm_pairs(self, arm: str) -> list[tuple[int, int]]:
        pairs = self._pairs.get(arm)
        if pairs is None:
            from icub_cpg.sim.placement import robot_geoms

            if arm not in ("left_arm", "right_arm"):
                raise ValueError(f"arm: expected left_arm or right_arm, got {arm!r}")
            m = self.model
            side = arm[0]
            mine = {m.body(f"{side}_{b}").id for b in self.ARM_BODIES}
            shoulder = {m.body(f"{side}_shoulder_{k}").id for k in (1, 2, 3)}
            geoms = robot_geoms(m)
            a = [g for g in geoms if m.geom_bodyid[g] in mine]
            b = [g for g in geoms if m.geom_bodyid[g] not in mine | shoulder]
            excluded = {(int(x) >> 16, int(x) & 0xFFFF) for x in m.exclude_signature}

            def collides(i: int, j: int) -> bool:  # MuJoCo's own filters
                bi, bj = int(m.geom_bodyid[i]), int(m.geom_bodyid[j])
                if (bi, bj) in excluded or (bj, bi) in excluded:
                    return False
                if m.body_parentid[bi] == bj or m.body_parentid[bj] == bi:
                    return False
                return bool(m.geom_contype[i] & m.geom_conaffinity[j]
                            or m.geom_contype[j] & m.geom_conaffinity[i])  # fmt: skip

            pairs = self._pairs[arm] = [(i, j) for i in a for j in b if collides(i, j)]
        return pairs

    def clearance(self, q: np.ndarray, arm: str, within: float = 0.05) -> tuple[float, str, str]:
        """See :class:`~icub_cpg.robot.protocol.Clearance`: ``mujoco.mj_geomDistance`` between
        the arm's colliding geoms and every other colliding geom of the robot but its shoulder
        links', the pairs MuJoCo would let collide (the model's excluded body pairs, parent and
        child, contype/conaffinity), in this private copy of the model (base at the origin)."""
        pairs = self._arm_pairs(arm)
        self.pose(q, "root_link")  # posed at q
        m, d = self.model, self.data
        best, names = float(within), ("", "")
        fromto = self._fromto
        for g1, g2 in pairs:
            dist = mujoco.mj_geomDistance(m, d, g1, g2, best, fromto)
            if dist < best:
                best = float(dist)
                names = (m.body(m.geom_bodyid[g1]).name, m.body(m.geom_bodyid[g2]).name)
        return best, names[0], names[1]

    def point(self, q: np.ndarray, frame: str, offset: np.ndarray | None = None) -> np.ndarray:
        pos, rot = self.pose(q, frame)
        if offset is None:
            return pos
        return pos + rot @ np.asarray(offset, float)

    def pose(self, q: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
        """Position (m) and rotation matrix of ``frame`` (a body, site or geom) in the root
        link's frame, with joint angles ``q``."""
        d, posed = self.data, self._posed
        q = np.asarray(q, dtype=float)
        if posed is None or posed.shape != q.shape or not (posed == q).all():
            # several frames of one posture (the crawler's incline estimate) cost one pass
            d.qpos[:] = self._qpos(q)
            mujoco.mj_kinematics(self.model, d)
            self._posed = q.copy()
        pos, rot = self._frame(frame)
        root = self._root
        Rt = self._xmat[root].T
        return Rt @ (pos - self._xpos[root]), Rt @ rot

    def solve(
        self,
        frame: str,
        target: np.ndarray,
        q0: np.ndarray,
        joints: Sequence[str],
        tol: float = 2e-4,
        normal: np.ndarray | None = None,
    ) -> np.ndarray:
        """Joint angles (all joints, ``q0`` except ``joints``) putting ``frame`` at ``target``
        (root frame, m), by :class:`icub_cpg.sim.ik.PointIK` (mink); the closest reachable point
        within the joint limits when ``target`` is out of reach.  ``normal`` (root frame): the
        direction ``frame``'s z axis should point in (a palm facing a surface)."""
        from icub_cpg.sim.ik import PointIK

        if self._ik is None:
            self._ik = PointIK(self.model)
        d = self.data
        d.qpos[:] = self._qpos(np.asarray(q0, float))
        mujoco.mj_kinematics(self.model, d)
        self._posed = None
        R, p = self._xmat[self._root], self._xpos[self._root]
        world = p + R @ np.asarray(target, dtype=float)
        wn = None if normal is None else R @ np.asarray(normal, dtype=float)
        res = self._ik.solve(frame, world, d.qpos.copy(), joints, tol=tol, normal=wn)
        self.last_error = res.error
        return res.qpos[self.qpos_adr].copy()

    # ------------------------------------------------------------ whole body (StanceKinematics)
    @property
    def support_frames(self) -> Mapping[str, str]:
        return SUPPORT_FRAMES

    def _world_qpos(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray):
        qpos = self._qpos(np.asarray(q, float))
        if not self.free:
            raise ValueError("base_pos: this model has no free-floating base")
        qpos[0:3] = base_pos
        qpos[3:7] = np.asarray(base_quat, float) / np.linalg.norm(base_quat)
        return qpos

    def world_point(
        self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray, frame: str
    ) -> np.ndarray:
        """World position (m) of ``frame`` with joint angles ``q`` and the root at this pose."""
        d = self.data
        d.qpos[:] = self._world_qpos(q, base_pos, base_quat)
        mujoco.mj_kinematics(self.model, d)
        self._posed = None
        return self._frame(frame)[0].copy()

    def com(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> np.ndarray:
        """World position (m) of the robot's centre of mass."""
        d = self.data
        d.qpos[:] = self._world_qpos(q, base_pos, base_quat)
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_comPos(self.model, d)
        self._posed = None
        return d.subtree_com[self._root].copy()

    def solve_stance(
        self,
        q0: np.ndarray,
        base_pos: np.ndarray,
        base_quat: np.ndarray,
        joints: Sequence[str],
        supports: Mapping[str, np.ndarray],
        reach: tuple[str, np.ndarray] | None = None,
        com_xy: np.ndarray | None = None,
        com_polygon: np.ndarray | None = None,
        com_margin: float = 0.0,
        palm_down: str | None = None,
        iters: int = 60,
    ) -> StanceSolution:
        """Whole-body IK on supports by :class:`icub_cpg.sim.ik.StanceIK` (mink)."""
        from icub_cpg.sim.ik import StanceIK

        if self._stance is None:
            self._stance = StanceIK(self.model)
        res = self._stance.solve(
            self._world_qpos(q0, base_pos, base_quat), joints, supports, reach=reach,
            com_xy=com_xy, palm_down=palm_down, com_polygon=com_polygon,
            com_margin=com_margin, iters=iters,
        )  # fmt: skip
        return StanceSolution(
            q=res.qpos[self.qpos_adr].copy(), base_pos=res.qpos[0:3].copy(),
            base_quat=res.qpos[3:7].copy(), error=res.error,
            support_error=res.support_error, com=res.com,
        )  # fmt: skip
