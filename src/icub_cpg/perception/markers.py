"""ArUco markers seen by an eye camera -> marker centres in the robot's root frame.

The role ARToolKit had in the 2008 drumming demo.  Per image:

1. ``cv2.aruco.ArucoDetector`` (dictionary ``DICT_4X4_50``, sub-pixel corner refinement) finds
   the markers' four corners.
2. For a marker of known side ``s`` (m), ``cv2.solvePnP`` with ``SOLVEPNP_IPPE_SQUARE`` gives its
   centre in the camera frame (OpenCV axes: x right, y down, z forward), using the pinhole
   intrinsics of :class:`~icub_cpg.robot.protocol.CameraInfo` (no lens distortion).
3. The camera's pose in the root frame (head link pose from the robot's kinematics at the
   joint angles of the image, times the camera's mounting) maps it to the root frame.

Accuracy measured on the simulated drum stand (320x240 left eye, markers 0.11 m at ~0.6 m):
a few millimetres, mostly along the viewing ray (``tests/perception/test_markers.py``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import cv2
import numpy as np

from icub_cpg.robot.protocol import CameraInfo

__all__ = ["MarkerLocator", "Sighting", "camera_pose", "locate_stereo", "projection"]

DICTIONARY = cv2.aruco.DICT_4X4_50


@dataclass(frozen=True)
class Sighting:
    """One marker seen in one image: centre in the root frame (m), corners (px), range (m)."""

    marker_id: int
    position: np.ndarray
    corners: np.ndarray
    distance: float


def camera_pose(
    head_pos: np.ndarray, head_rot: np.ndarray, camera: CameraInfo
) -> tuple[np.ndarray, np.ndarray]:
    """Camera position and rotation (OpenCV axes) in the root frame, from its link's pose."""
    R = np.asarray(head_rot, dtype=float)
    return np.asarray(head_pos, float) + R @ camera.pos, R @ camera.rot


class MarkerLocator:
    """Find ArUco markers of known sizes in images of one camera (see the module docstring)."""

    def __init__(self, camera: CameraInfo, sizes: Mapping[int, float]) -> None:
        bad = {k: v for k, v in sizes.items() if not (np.isfinite(v) and v > 0)}
        if bad:
            raise ValueError(f"sizes: marker sides must be positive, got {bad}")
        self.camera = camera
        self.sizes = {int(k): float(v) for k, v in sizes.items()}
        self.K = camera.matrix
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        self.detector = cv2.aruco.ArucoDetector(
            cv2.aruco.getPredefinedDictionary(DICTIONARY), params
        )

    def detect(self, image: np.ndarray) -> list[tuple[int, np.ndarray]]:
        """(marker id, its 4 corners (px, shape (4, 2))) for every known marker in ``image``
        (a marker may appear more than once, e.g. on the top and the side of a drum)."""
        img = np.asarray(image)
        if img.ndim != 3 or img.shape[2] != 3:
            raise ValueError(f"image: expected an RGB array (h, w, 3), got shape {img.shape}")
        gray = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY)
        corners, ids, _ = self.detector.detectMarkers(gray)
        if ids is None:
            return []
        found = zip(corners, ids.ravel(), strict=True)
        return [(int(i), c.reshape(4, 2).astype(float)) for c, i in found if int(i) in self.sizes]

    def marker_pose(self, corners: np.ndarray, side: float) -> tuple[np.ndarray, np.ndarray]:
        """Marker centre (m) and unit normal in the camera frame from its corners and side."""
        h = side / 2.0
        obj = np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])
        ok, rvec, tvec = cv2.solvePnP(
            obj, corners.reshape(4, 1, 2), self.K, None, flags=cv2.SOLVEPNP_IPPE_SQUARE
        )
        if not ok:
            raise ValueError("solvePnP failed")
        R, _ = cv2.Rodrigues(rvec)
        return tvec.ravel(), R[:, 2]

    def locate(
        self,
        image: np.ndarray,
        cam_pos: np.ndarray,
        cam_rot: np.ndarray,
        up: np.ndarray | None = None,
        min_up: float = 0.8,
    ) -> dict[int, Sighting]:
        """Marker id -> :class:`Sighting` in the root frame, given the camera's pose there.

        With ``up`` (a unit vector in the root frame), only markers whose face normal is within
        ``acos(min_up)`` of it count (the heads of drums, not their sides); of several sightings
        of one id the largest in the image is kept.
        """
        out: dict[int, Sighting] = {}
        area: dict[int, float] = {}
        R = np.asarray(cam_rot, float)
        for mid, c in self.detect(image):
            try:
                t, n = self.marker_pose(c, self.sizes[mid])
            except (ValueError, cv2.error):
                continue
            if up is not None and abs(float(R @ n @ np.asarray(up, float))) < min_up:
                continue
            a = 0.5 * abs(float(np.cross(c[2] - c[0], c[3] - c[1])))
            if a <= area.get(mid, 0.0):
                continue
            area[mid] = a
            pos = np.asarray(cam_pos, float) + R @ t
            out[mid] = Sighting(mid, pos, c, float(np.linalg.norm(t)))
        return out


def projection(camera: CameraInfo, cam_pos: np.ndarray, cam_rot: np.ndarray) -> np.ndarray:
    """3x4 projection matrix of a camera posed at (cam_pos, cam_rot) in the root frame."""
    R = np.asarray(cam_rot, float)
    return camera.matrix @ np.hstack([R.T, (-R.T @ np.asarray(cam_pos, float))[:, None]])


def locate_stereo(
    left: MarkerLocator,
    right: MarkerLocator,
    images: tuple[np.ndarray, np.ndarray],
    poses: tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
    up: np.ndarray | None = None,
    min_up: float = 0.8,
) -> dict[int, Sighting]:
    """Marker centres in the root frame triangulated from both eyes (``cv2.triangulatePoints``).

    The 4 corners are triangulated and averaged; a pair counts if its triangulated square has
    the known side (within 25 %) and, with ``up``, a normal within ``acos(min_up)`` of it.  On
    the drum stand this is 2-5 mm accurate where one eye's PnP is 10-15 mm off along the ray
    (the corners' sub-pixel bias scales the apparent size; it cancels in the disparity).
    """
    Pl = projection(left.camera, *poses[0])
    Pr = projection(right.camera, *poses[1])
    dl, dr = left.detect(images[0]), right.detect(images[1])
    out: dict[int, Sighting] = {}
    for mid, cl in dl:
        side = left.sizes[mid]
        for mid2, cr in dr:
            if mid2 != mid:
                continue
            X = cv2.triangulatePoints(Pl, Pr, cl.T, cr.T)
            X = (X[:3] / X[3]).T
            n = np.cross(X[2] - X[0], X[3] - X[1])
            if not np.all(np.isfinite(n)) or np.linalg.norm(n) == 0:
                continue
            n = n / np.linalg.norm(n)
            s = float(np.mean([np.linalg.norm(X[j] - X[(j + 1) % 4]) for j in range(4)]))
            if abs(s - side) > 0.25 * side:
                continue
            if up is not None and abs(float(n @ np.asarray(up, float))) < min_up:
                continue
            c = X.mean(axis=0)
            dist = float(np.linalg.norm(c - poses[0][0]))
            if mid not in out or dist < out[mid].distance:
                out[mid] = Sighting(mid, c, cl, dist)
    return out
