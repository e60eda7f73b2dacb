"""The touch pads of the iCub model: a box on each palm and on the front of each shin.

A pad is a collision box on ``l_hand``/``r_hand`` (``HAND_PAD_SIZE``) and on
``l_lower_leg``/``r_lower_leg`` below the knee (``KNEE_PAD_SIZE``), fixed to the body: it is
placed once, on the side of the hand or shin that points down in ``PAD_REFERENCE_POSTURE``
(the 2010 crawling code's all-fours posture), whatever posture the robot is later put in.
Each pad lies in a right-handed frame (across, along, normal), on the side that points down,
mirror images left and right (on a capsule, the shins: the radial direction nearest to down).
An earlier build put the pad frames in a left-handed frame, 58-75 deg off the floor and
differently on the two shins; that asymmetry made the crawl drift right
(``experiments/symmetric_model.py``; docs/results/lab-log.md).

The model has no MuJoCo ``touch`` sensors: the Robot backend reports as each limb's touch the
ground reaction of the whole hand or shin, pad included (``sim.model.TouchReader``).
"""

from __future__ import annotations

import mujoco
import numpy as np

from icub_cpg.sim.util import mat2quat, quat2mat, set_qpos

__all__ = [
    "ALL_FOURS_ROOT_QUAT",
    "GROUND_POINTS",
    "PAD_BODY",
    "PAD_REFERENCE_POSTURE",
    "PALM_SITE",
    "add_pads",
]

PAD_BODY = {
    "left_arm": "l_hand", "right_arm": "r_hand",
    "left_leg": "l_lower_leg", "right_leg": "r_lower_leg",
}  # fmt: skip
"""The body carrying each limb's pad."""
PALM_SITE = {"left": "l_palm", "right": "r_palm"}
"""The palm of each hand: a site at the centre of the hand pad's outer face (the face that
meets the floor on all fours), on ``l_hand`` / ``r_hand``, mirror images left and right.  A
reach puts this point on its target (``behaviors.reach``)."""
HAND_PAD_SIZE = (0.05, 0.08)  # across palm, along fingers [m]
KNEE_PAD_SIZE = (0.02, 0.17)  # across shin, along shin [m]
PAD_THICKNESS = 0.01
PAD_SINK = 0.002  # a pad's inner face lies this far inside its link's primitive [m]: no gap
PAD_RGBA = (0.2, 0.6, 1.0, 1.0)
GROUND_POINTS: dict[str, tuple[str, tuple[float, float, float]]] = {
    "left_arm": ("l_hand", (0.167, -0.011, 0.012)),
    "right_arm": ("r_hand", (-0.167, -0.012, 0.013)),
    "left_leg": ("l_lower_leg", (0.071, -0.021, 0.019)),
    "right_leg": ("r_lower_leg", (0.071, 0.02, 0.019)),
}
"""Where each limb meets the ground on all fours: a frame and a point (m) in it
(``SimRobot.ground_points``).  Measured by ``experiments/ground_points.py`` (the facing pads
and the defaults searched with probes, 2026-12-17, 20 s, tuning seed 0): the force-weighted
mean of each hand's and shin's floor contacts in its link's frame, averaged over the flat and
an 8 deg slope (the two agree within 2.2 mm); the hands mirror within 1 mm.  The crawler uses
them, with the kinematics and the base orientation, to estimate the incline it crawls on."""

# The posture (rad) in which the pads are placed on the faces that point down.
PAD_REFERENCE_POSTURE: dict[str, float] = {
    **{f"{s}_shoulder_pitch": -1.2 for s in "lr"},
    **{f"{s}_shoulder_roll": 0.35 for s in "lr"},
    **{f"{s}_shoulder_yaw": 0.26 for s in "lr"},
    **{f"{s}_elbow": 0.42 for s in "lr"},
    **{f"{s}_hip_pitch": 1.4 for s in "lr"},
    **{f"{s}_hip_roll": 0.4 for s in "lr"},
    **{f"{s}_knee": -2.0 for s in "lr"},
}
# root_link orientation with the trunk horizontal, belly down, head towards world +x.
ALL_FOURS_ROOT_QUAT = (0.0, np.sqrt(0.5), 0.0, np.sqrt(0.5))


def add_pads(spec: mujoco.MjSpec) -> None:
    """Add the four touch pads ``pad_<limb>`` to ``spec`` (its ``<body>_col`` primitives
    fitted), facing down in ``PAD_REFERENCE_POSTURE`` (see the module docstring), and the
    palm sites :data:`PALM_SITE` on the hand pads."""
    model1 = spec.compile()
    data1 = mujoco.MjData(model1)
    set_qpos(model1, data1, PAD_REFERENCE_POSTURE, ALL_FOURS_ROOT_QUAT)
    mujoco.mj_kinematics(model1, data1)
    for limb, body in PAD_BODY.items():
        b = model1.body(body).id
        rot = data1.xmat[b].reshape(3, 3)
        down = rot.T @ np.array([0.0, 0.0, -1.0])  # world -z in body frame
        cg = model1.geom(f"{body}_col").id
        gmat = quat2mat(model1.geom_quat[cg])
        gpos = model1.geom_pos[cg].copy()
        gsize = model1.geom_size[cg]
        if model1.geom_type[cg] == mujoco.mjtGeom.mjGEOM_CAPSULE:
            half_ext = np.array([gsize[0], gsize[0], gsize[1] + gsize[0]])
        else:
            half_ext = gsize.copy()
        local_down = gmat.T @ down  # in primitive frame
        across, along = HAND_PAD_SIZE if limb.endswith("arm") else KNEE_PAD_SIZE
        capsule = model1.geom_type[cg] == mujoco.mjtGeom.mjGEOM_CAPSULE
        if capsule:
            # a capsule (the shins) has no faces: the pad lies on the side that points down,
            # i.e. world down with its component along the capsule axis (geom z) removed
            radial = np.array([local_down[0], local_down[1], 0.0])
            normal = gmat @ (radial / np.linalg.norm(radial))
            depth, along_ax = float(gsize[0]), 2
        else:
            n_ax = int(np.argmax(np.abs(local_down)))  # the face nearest to facing down
            normal = gmat[:, n_ax] * np.sign(local_down[n_ax])  # outward, body frame
            depth = float(half_ext[n_ax])
            along_ax = max((i for i in range(3) if i != n_ax), key=lambda i: half_ext[i])
        # pad runs along the longest in-plane axis of the primitive (fingers / shin), pushed to
        # the end nearest the body origin (wrist for the palm, knee for the shin)
        along_dir = gmat[:, along_ax]
        if np.dot(along_dir, -gpos) < 0:
            along_dir = -along_dir
        shift = max(half_ext[along_ax] - along / 2, 0.0)
        center = gpos + normal * depth + along_dir * shift
        across_dir = np.cross(along_dir, normal)  # (across, along, normal) right-handed
        pad_rot = np.column_stack([across_dir, along_dir, normal])
        pquat = mat2quat(pad_rot)
        pad_center = center + normal * (PAD_THICKNESS / 2 - PAD_SINK)
        spec.body(body).add_geom(
            name=f"pad_{limb}", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[across / 2, along / 2, PAD_THICKNESS / 2], pos=pad_center, quat=pquat,
            rgba=list(PAD_RGBA), density=0.0, group=2,
        )  # fmt: skip
        if limb.endswith("arm"):  # the palm: the middle of the pad's outer face
            side = "left" if limb.startswith("left") else "right"
            spec.body(body).add_site(
                name=PALM_SITE[side], pos=center + normal * (PAD_THICKNESS - PAD_SINK),
                quat=pquat, size=[0.005, 0.005, 0.005], group=4,
            )  # fmt: skip
