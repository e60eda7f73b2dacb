"""Collision geometry of the iCub model: one fitted primitive per link, and self-contact rules.

The URDF collision meshes are replaced by one primitive per link fitted to the link's mesh
vertices (principal-axis bounding box of the 1st-99th percentile of the vertices; a capsule
when the box is ``ELONGATED`` times longer than wide, a box otherwise).  Primitives are in
geom group 3, massless (the URDF inertials hold the mass).  Reason: convex-hull mesh collision
of the 39 link meshes is slow and the hulls overlap heavily (119 self contacts at the zero
posture).

Self-contacts: MuJoCo already filters parent/child bodies.  In addition, contacts are excluded
between bodies at most ``EXCLUDE_TREE_DISTANCE`` joints apart in the kinematic tree (fixed
links merged) and between any bodies that overlap at the zero posture.  Distant limbs (e.g.
hands vs thighs/shins, left vs right leg) still collide.  All links keep floor contact.
"""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

from icub_cpg.robot.icub import JOINT_NAMES
from icub_cpg.sim.util import mat2quat, quat2mat, set_qpos

__all__ = ["EXCLUDE_TREE_DISTANCE", "add_self_exclusions", "fit_primitive", "replace_meshes"]

EXCLUDE_TREE_DISTANCE = 2
TRIM_PERCENTILE = 1.0  # vertices outside this percentile at either end are ignored (cables, screws)
ELONGATED = 1.6  # a box this many times longer than its second extent becomes a capsule
CAPSULE_RADIAL_PERCENTILE = 90.0  # a capsule's radius covers this share of the vertices
MIN_HALF_LENGTH = 1e-3  # shortest capsule half-length [m]
PRIMITIVE_RGBA = (0.8, 0.3, 0.3, 0.3)  # translucent red, seen only with group 3 shown
DROP_HEIGHT = 2.0  # root height [m] at which the zero-posture overlaps are found: no floor


def _mesh_verts_body(model: mujoco.MjModel, geom: int) -> np.ndarray:
    mid = model.geom_dataid[geom]
    a, n = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
    v = model.mesh_vert[a : a + n].astype(float)
    return v @ quat2mat(model.geom_quat[geom]).T + model.geom_pos[geom]


def fit_primitive(verts: np.ndarray) -> tuple[int, list[float], np.ndarray, np.ndarray]:
    """Principal-axis bounding box of ``verts`` (n, 3); capsule if elongated, else box.

    Returns (``mjtGeom`` type, size, pos, quat) in the body frame.
    """
    mean = verts.mean(axis=0)
    _, vecs = np.linalg.eigh(np.cov((verts - mean).T))
    axes = vecs[:, ::-1].copy()  # columns: principal axes, largest variance first
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1
    proj = (verts - mean) @ axes
    # trim isolated protrusions (cables, screws): 1st-99th percentile of the vertex cloud
    lo = np.percentile(proj, TRIM_PERCENTILE, axis=0)
    hi = np.percentile(proj, 100.0 - TRIM_PERCENTILE, axis=0)
    half = (hi - lo) / 2
    # re-sort by extent so axis 0 is the longest
    order = np.argsort(-half)
    axes, lo, hi, half = axes[:, order], lo[order], hi[order], half[order]
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1
    center = mean + axes @ ((lo + hi) / 2)
    if half[0] > ELONGATED * half[1]:
        radial = np.linalg.norm(proj[:, order[1:]] - ((lo + hi) / 2)[1:], axis=1)
        radius = min(float(np.percentile(radial, CAPSULE_RADIAL_PERCENTILE)), half[1])
        halflen = max(half[0] - radius, MIN_HALF_LENGTH)
        # capsule axis is the geom z axis
        mat = np.column_stack([axes[:, 1], axes[:, 2], axes[:, 0]])
        return mujoco.mjtGeom.mjGEOM_CAPSULE, [radius, halflen, 0.0], center, mat2quat(mat)
    return mujoco.mjtGeom.mjGEOM_BOX, list(half), center, mat2quat(axes)


def replace_meshes(spec: mujoco.MjSpec, model0: mujoco.MjModel) -> dict[str, tuple]:
    """Replace each collision mesh of ``spec`` (compiled as ``model0``) by a fitted primitive
    ``<body>_col``; name the URDF's foot-sole boxes ``<body>_sole``.  Returns body -> (type,
    size) of the primitives."""
    collision_meshes = []
    for gid, g in enumerate(list(spec.geoms)):
        if g.type == mujoco.mjtGeom.mjGEOM_MESH and g.contype != 0:
            collision_meshes.append((gid, g))
    fitted = {}
    for gid, g in collision_meshes:
        body = model0.body(model0.geom_bodyid[gid]).name
        gtype, size, pos, quat = fit_primitive(_mesh_verts_body(model0, gid))
        spec.delete(g)
        prim = spec.body(body).add_geom(
            name=f"{body}_col", type=gtype, size=size, pos=pos, quat=quat, group=3,
            rgba=list(PRIMITIVE_RGBA), density=0.0,
        )  # fmt: skip
        prim.mass = 0.0
        fitted[body] = (gtype, size)
    for g in spec.geoms:
        if g.type == mujoco.mjtGeom.mjGEOM_BOX and g.contype != 0 and not g.name:
            g.name = f"{g.parent.name}_sole"
            g.group = 3
    return fitted


def _body_chain(model: mujoco.MjModel) -> dict[int, list[int]]:
    """Path from each weld group to the world: list of weld ids (jointed bodies)."""
    paths = {}
    for b in range(model.nbody):
        path, w = [], model.body_weldid[b]
        while w != 0:
            path.append(w)
            w = model.body_weldid[model.body_parentid[w]]
        paths[b] = path
    return paths


def _tree_distance(paths, b1: int, b2: int) -> int:
    p1, p2 = paths[b1], paths[b2]
    s2 = set(p2)
    for i, w in enumerate(p1):
        if w in s2:
            return i + p2.index(w)
    return len(p1) + len(p2)


def add_self_exclusions(
    spec: mujoco.MjSpec, limits: Mapping[str, tuple[float, float, float]]
) -> tuple[int, list[tuple[str, str]]]:
    """Exclude the self-contacts of near and overlapping bodies (see the module docstring).

    ``limits``: joint -> (lower, upper [rad], effort).  Returns (number excluded by tree
    distance only, the overlapping body pairs)."""
    model2 = spec.compile()
    paths = _body_chain(model2)
    excl: set[tuple[str, str]] = set()
    col_bodies = sorted(
        {int(model2.geom_bodyid[g]) for g in range(model2.ngeom) if model2.geom_contype[g]} - {0}
    )
    for i, b1 in enumerate(col_bodies):
        for b2 in col_bodies[i + 1 :]:
            if model2.body_weldid[b1] == model2.body_weldid[b2]:
                continue
            if _tree_distance(paths, b1, b2) <= EXCLUDE_TREE_DISTANCE:
                excl.add((model2.body(b1).name, model2.body(b2).name))
    data2 = mujoco.MjData(model2)
    overlap = set()
    # zero posture, both raw (qpos = 0) and clipped to the joint limits (elbow >= 0.26 rad)
    clipped = {jn: float(np.clip(0.0, *limits[jn][:2])) for jn in JOINT_NAMES}
    for posture in ({}, clipped):
        set_qpos(model2, data2, posture, root_pos=(0, 0, DROP_HEIGHT))
        mujoco.mj_forward(model2, data2)
        for c in data2.contact[: data2.ncon]:
            b1, b2 = model2.geom_bodyid[c.geom1], model2.geom_bodyid[c.geom2]
            if b1 and b2:
                overlap.add(tuple(sorted((model2.body(b1).name, model2.body(b2).name))))
    excl |= overlap
    for b1, b2 in sorted(excl):
        spec.add_exclude(bodyname1=b1, bodyname2=b2)
    return len(excl - overlap), sorted(overlap)
