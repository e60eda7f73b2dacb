"""Is the crawl's right drift in the robot's build?  Crawls 60 s with the heading hold off
on the iCub as built and on left-right symmetric versions of it, and prints the heading
change (deg, positive = left) of each seed.  The kinematics already mirror exactly (joint
axes and link frames, checked at the all-fours posture), so the variants change only:

* the limbs' inertial parameters (mass, centre of mass, inertia): the right limbs get the
  mirror image of the left ones', or the other way round;
* the limbs' collision primitives and touch pads (type, size and mirrored pose), the same;
* the trunk (root link, torso, neck, head): centres of mass moved onto the sagittal plane and
  inertias made mirror-symmetric.

Found (builder 7): the drift goes with the collision geometry, and the touch pads alone
carry it.  ``sim.pads`` then made each pad's frame from (across, along, normal) with
across = normal x along, a left-handed matrix, so the quaternion it became did not put
the pad's face down; and on a capsule (the shins) the face was snapped to one of its
arbitrary radial axes.  The two knee pads therefore sat differently on the two shins.  That
build is gone (the pads now face down, mirror images); on it, as built: -49, -16, -6, -25 deg.

    .venv/bin/python experiments/symmetric_model.py [--seeds 0 1 2 3]
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from icub_cpg.runs.sweep import run_many

MIRROR = np.diag([1.0, -1.0, 1.0])  # the sagittal plane of the root frame (y is lateral)


TRUNK = ("root_link", "torso_1", "torso_2", "chest", "neck_1", "neck_2", "head")


def _frames(model: Any) -> tuple[np.ndarray, np.ndarray]:
    """Body rotations and positions in the root frame at the all-fours posture."""
    import mujoco

    from icub_cpg.robot.icub import posture_vector
    from icub_cpg.sim.model import ModelInfo

    info = ModelInfo.from_model(model)
    d = mujoco.MjData(model)
    d.qpos[info.qpos_adr] = posture_vector("all_fours", *np.asarray(info.joint_limits).T)
    mujoco.mj_kinematics(model, d)
    root = model.body("root_link").id
    r0, p0 = d.xmat[root].reshape(3, 3), d.xpos[root]
    rot = np.einsum("ij,bjk->bik", r0.T, d.xmat.reshape(-1, 3, 3))
    pos = (d.xpos - p0) @ r0
    return rot, pos


def _pairs(names: list[str], source: str) -> list[tuple[str, str]]:
    side = {"l": ("l_", "left"), "r": ("r_", "right")}
    (sp, sw), (tp, tw) = side[source], side["r" if source == "l" else "l"]
    out = []
    for n in names:
        t = tp + n[2:] if n.startswith(sp) else n.replace(sw, tw) if sw in n else None
        if t is not None and t in names and t != n:
            out.append((n, t))
    return out


def _inertia(model: Any, rot: np.ndarray, i: int) -> np.ndarray:
    """Body ``i``'s inertia matrix in the root frame."""
    from icub_cpg.sim.util import quat2mat

    q = quat2mat(model.body_iquat[i])
    return rot[i] @ q @ np.diag(model.body_inertia[i]) @ q.T @ rot[i].T


def _set_inertia(model: Any, rot: np.ndarray, i: int, inertia: np.ndarray) -> None:
    """Store a root-frame inertia matrix as body ``i``'s principal axes and moments."""
    from icub_cpg.sim.util import mat2quat

    w, v = np.linalg.eigh(rot[i].T @ inertia @ rot[i])
    if np.linalg.det(v) < 0:
        v[:, 0] = -v[:, 0]
    model.body_iquat[i] = mat2quat(v)
    model.body_inertia[i] = w


def mirror_inertia(model: Any, source: str) -> None:
    """Give each limb body on the other side of ``model`` (a ``mujoco.MjModel``, changed in
    place) the mirror image of ``source``'s ('l' or 'r') inertial parameters."""
    rot, pos = _frames(model)
    names = [model.body(i).name for i in range(model.nbody)]
    for na, nb in _pairs(names, source):
        a, b = model.body(na).id, model.body(nb).id
        com_a = pos[a] + rot[a] @ model.body_ipos[a]
        model.body_mass[b] = model.body_mass[a]
        model.body_ipos[b] = rot[b].T @ (MIRROR @ com_a - pos[b])
        _set_inertia(model, rot, b, MIRROR @ _inertia(model, rot, a) @ MIRROR)


def mirror_geoms(model: Any, source: str, only: str = "") -> None:
    """The same for the limbs' collision primitives and touch pads (type, size, pose); with
    ``only``, just the geoms whose names start with it."""
    from icub_cpg.sim.util import mat2quat, quat2mat

    rot, pos = _frames(model)
    names = [model.geom(i).name for i in range(model.ngeom)]
    names = [n for n in names if n.startswith(only) or n.replace("right", "left").startswith(only)]
    for na, nb in _pairs([n for n in names if n], source):
        a, b = model.geom(na).id, model.geom(nb).id
        ba, bb = model.geom_bodyid[a], model.geom_bodyid[b]
        ga = rot[ba] @ quat2mat(model.geom_quat[a])
        ca = pos[ba] + rot[ba] @ model.geom_pos[a]
        model.geom_type[b] = model.geom_type[a]
        model.geom_size[b] = model.geom_size[a]
        model.geom_rbound[b] = model.geom_rbound[a]
        model.geom_aabb[b] = model.geom_aabb[a]
        model.geom_pos[b] = rot[bb].T @ (MIRROR @ ca - pos[bb])
        # the mirror image flipped along the geom's y axis again: a rotation, the same shape
        model.geom_quat[b] = mat2quat(rot[bb].T @ MIRROR @ ga @ MIRROR)


def symmetric_trunk(model: Any) -> None:
    """Centres of mass of the trunk bodies onto the sagittal plane, inertias symmetric."""
    rot, pos = _frames(model)
    for n in TRUNK:
        i = model.body(n).id
        com = pos[i] + rot[i] @ model.body_ipos[i]
        com[1] = 0.0
        inertia = _inertia(model, rot, i)
        model.body_ipos[i] = rot[i].T @ (com - pos[i])
        _set_inertia(model, rot, i, 0.5 * (inertia + MIRROR @ inertia @ MIRROR))


VARIANTS: dict[str, tuple[str, ...]] = {
    "as built": (),
    "limb inertia: right = mirrored left": ("inertia_l",),
    "limb inertia: left = mirrored right": ("inertia_r",),
    "collision: right = mirrored left": ("geoms_l",),
    "collision: left = mirrored right": ("geoms_r",),
    "touch pads only: right = mirrored left": ("pads_l",),
    "all from the left, symmetric trunk": ("inertia_l", "geoms_l", "trunk"),
}


def symmetrize(model: Any, changes: tuple[str, ...]) -> None:
    """Apply the named changes of a variant to ``model`` in place."""
    import mujoco

    for c in changes:
        if c.startswith("inertia_"):
            mirror_inertia(model, c[-1])
        elif c.startswith("geoms_"):
            mirror_geoms(model, c[-1])
        elif c.startswith("pads_"):
            mirror_geoms(model, c[-1], only="pad_")
        else:
            symmetric_trunk(model)
    if changes:
        mujoco.mj_setConst(model, mujoco.MjData(model))


def _run(job: tuple[str, int]) -> float:
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.runs.crawl import crawl_once, summary

    variant, seed = job
    rec, _ = crawl_once(CrawlParams(heading_gain=0.0), 60.0, seed=seed,
                        edit_model=lambda m: symmetrize(m, VARIANTS[variant]))  # fmt: skip
    s = summary(rec)
    return float("nan") if s["fell"] else s["heading_change_deg"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    args = ap.parse_args()
    variants = list(VARIANTS)
    jobs = [(v, s) for v in variants for s in args.seeds]
    res = iter(run_many(jobs, _run, label="symmetric model"))
    for v in variants:
        heads = " ".join(f"{next(res):+6.1f}" for _ in args.seeds)
        print(f"{v:38s} heading after 60 s (deg; nan: fell): {heads}")


if __name__ == "__main__":
    main()
