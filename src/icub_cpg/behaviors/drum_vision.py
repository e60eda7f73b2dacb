"""Where the drums are: the kit's nominal positions, corrected by what the eyes see.

ArUco markers on the drums are triangulated from both eye cameras (``perception.markers``);
the first sighting of a drum replaces its nominal position, later ones move the estimate by
:data:`SIGHTING_GAIN` of their offset.  Pedals are out of view: they keep their kit positions.
The neck is pointed once, at the start, so that the eyes look at the middle of the drums.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from icub_cpg.behaviors.drum_plan import ArmKinematics, DrumJoints
from icub_cpg.robot.icub import PARTS as BODY_PARTS
from icub_cpg.robot.protocol import CameraInfo, DrumInfo, Eyes, InverseKinematics

EYES = ("left_eye", "right_eye")
"""The stereo pair the drums are located with (camera names of :class:`Eyes`)."""
VISION_PERIOD = 2.0
"""Default time (s) between two looks at the drums."""
FIRST_LOOK = 0.8
"""Time (s) from the start to the first look, once the neck has turned towards the drums."""
SIGHTING_GAIN = 0.7
"""Fraction, in (0, 1], of a sighting's offset from the estimate that the estimate moves by
(a low-pass filter on the triangulation's noise)."""
GAZE_JOINTS = ("neck_pitch", "neck_yaw")
"""The neck joints that aim the eyes; the neck roll keeps its start angle."""
GAZE_ITERATIONS = 20
"""Most Gauss-Newton steps of the gaze solve."""
GAZE_FD_STEP = 1e-4
"""Finite-difference step (rad) of the gaze solve's Jacobian."""
GAZE_MARGIN = 0.02
"""The gaze stays this far (rad) inside the neck's joint limits."""
GAZE_TOLERANCE = 1e-5
"""The gaze solve stops once a step is shorter than this (rad)."""


class DrumTracker:
    """Drum positions (root frame, m) from the kit's nominal ones and stereo sightings.

    ``kit``: the drums and pedals (:meth:`Instruments.drum_kit`); ``eyes``: the robot's
    cameras or None; ``vision``: False keeps the nominal positions even with eyes.
    """

    def __init__(
        self, kit: Sequence[DrumInfo], eyes: Eyes | None, kin: ArmKinematics, vision: bool
    ) -> None:
        self.kit: dict[str, DrumInfo] = {d.name: d for d in kit}
        self.est: dict[str, np.ndarray] = {n: d.pos.copy() for n, d in self.kit.items()}
        self.seen: set[str] = set()
        self.kin = kin
        self.eyes = eyes
        self.cams: tuple[CameraInfo, CameraInfo] | None = None
        if eyes is not None:
            try:
                self.cams = (eyes.camera_info(EYES[0]), eyes.camera_info(EYES[1]))
            except ValueError:
                self.cams = None
        self.locators = None
        self.marker_drum: dict[int, str] = {}
        if vision and eyes is not None and self.cams is not None:
            from icub_cpg.perception.markers import MarkerLocator

            drums = [d for d in self.kit.values() if d.kind == "drum"]
            sizes = {d.marker_id: d.marker_size for d in drums}
            self.marker_drum = {d.marker_id: d.name for d in drums}
            self.locators = (MarkerLocator(self.cams[0], sizes), MarkerLocator(self.cams[1], sizes))

    @property
    def sees(self) -> bool:
        """True when the tracker looks at the drums (vision on, with two eye cameras)."""
        return self.locators is not None

    def gaze(self, joints: DrumJoints, played: set[str]) -> np.ndarray:
        """Neck angles (rad, order of ``PARTS["head"]``) that point the left eye's optical axis
        at the middle of the ``played`` drums (of all drums if none is played; pedals never);
        the start angles where there are no drums, eyes or frame poses."""
        head = joints.part_idx["head"]
        drums = [d.pos for d in self.kit.values() if d.kind == "drum" and d.name in played]
        drums = drums or [d.pos for d in self.kit.values() if d.kind == "drum"]
        start = joints.q_start[joints.idx][head].copy()
        if not drums or self.cams is None or not isinstance(self.kin, InverseKinematics):
            return start
        cam = self.cams[0]
        aim = np.mean(drums, axis=0)
        q = joints.q_start.copy()
        hj = joints.idx[head]
        lo, hi = joints.lo[head], joints.hi[head]
        x = q[hj].copy()
        free = [BODY_PARTS["head"].index(j) for j in GAZE_JOINTS]

        def err(v: np.ndarray) -> np.ndarray:
            qq = q.copy()
            qq[hj] = v
            p, R = self.kin.pose(qq, cam.frame)
            cp, cR = p + R @ cam.pos, R @ cam.rot
            d = (aim - cp) / np.linalg.norm(aim - cp)
            return d - cR[:, 2]  # optical axis towards the aim

        for _ in range(GAZE_ITERATIONS):  # Gauss-Newton on the free neck joints
            e = err(x)
            J = np.zeros((3, 3))
            for k in free:
                dx = np.zeros(3)
                dx[k] = GAZE_FD_STEP
                J[:, k] = (err(x + dx) - e) / GAZE_FD_STEP
            step = np.linalg.lstsq(J[:, free], -e, rcond=None)[0]
            x[free] = np.clip(x[free] + step, lo[free] + GAZE_MARGIN, hi[free] - GAZE_MARGIN)
            if np.linalg.norm(step) < GAZE_TOLERANCE:
                break
        return x

    def look(self, q: np.ndarray) -> list[tuple[str, np.ndarray]]:
        """Look at the drums with joint angles ``q`` (rad, every joint): the (drum, position)
        sightings of this look (root frame, m; empty if no marker was found)."""
        from icub_cpg.perception.markers import camera_pose, locate_stereo

        assert self.eyes is not None and self.cams is not None and self.locators is not None
        imgs = (self.eyes.image(EYES[0]), self.eyes.image(EYES[1]))
        hp, hR = self.kin.pose(q, self.cams[0].frame)
        poses = (camera_pose(hp, hR, self.cams[0]), camera_pose(hp, hR, self.cams[1]))
        out = []
        for mid, s in locate_stereo(*self.locators, imgs, poses).items():
            name = self.marker_drum[mid]
            pos = s.position - self.kit[name].marker_offset
            if name not in self.seen:
                self.est[name] = pos.copy()
                self.seen.add(name)
            else:
                self.est[name] = self.est[name] + SIGHTING_GAIN * (pos - self.est[name])
            out.append((name, pos))
        return out
