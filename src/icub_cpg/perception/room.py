"""The room as the eyes see it: ArUco plates -> object positions -> a tracked map.

The role of the seed's ARToolKit multi-object tracking module.  The robot is told a catalogue
of the objects it may meet (:class:`ObjectInfo`: marker id, toy or obstacle, the marker's side
and the object's half-width), never where they are.  Per image (one eye):

1. :class:`~icub_cpg.perception.markers.MarkerLocator` finds the plates and their pose
   (``SOLVEPNP_IPPE_SQUARE``) in the camera frame; the camera's pose in the root frame comes
   from the head's forward kinematics at the image's joint angles.
2. The root frame is mapped to the map frame by the robot's own pose estimate (``base_pos``,
   ``base_quat`` of the reading, :func:`root_to_map`).
3. The object's centre is the plate's centre pushed back along the plate's horizontal normal by
   the object's half-width (plates stand on the vertical faces).

:class:`ObjectMap` filters the sightings of each object (inverse-variance weighted mean with a
fading memory), jumps to a new place when sightings agree on one far from the estimate (a moved
object), and forgets an object that should have been seen (in the field of view, near, not
hidden) but was missed :data:`FORGET_MISSES` times in a row.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from icub_cpg.robot.protocol import CameraInfo

__all__ = [
    "ObjectInfo",
    "ObjectMap",
    "RoomSighter",
    "Track",
    "quat_matrix",
    "root_to_map",
]

MARKER_INNER = 0.75
"""Black square side / plate side of the markers (``sim.aruco.MARKER_INNER``)."""
RANGE_NOISE = (0.005, 0.015)
"""Standard deviation model of one sighting (m): ``a + b d^2`` at range ``d`` (m); measured
0.3-2.5 m on the sim's 320x240 left eye (``tests/perception/test_room.py``)."""
MEMORY_S = 6.0
"""Time constant (s) of the filter's fading memory: older sightings weigh less."""
JUMP_M = 0.25
"""A sighting this far (m) from its object's estimate is an outlier ..."""
JUMP_AGREE = 2
"""... unless this many in a row agree (within ``JUMP_M``) on a new place: the object moved."""
FORGET_MISSES = 10
"""An object missed in this many images in a row where it should have been seen is dropped."""
SEE_RANGE = (0.8, 1.8)
"""Ranges (m) within which a plate in view is reliably detected (the forgetting rule): nearer,
the hands hide it or it leaves the image's bottom; farther, detection is no longer sure."""
VIEW_MARGIN = 0.15
"""Share of the image's width and height kept as a margin by the forgetting rule."""


@dataclass(frozen=True)
class ObjectInfo:
    """What the robot is told about an object it may meet (not where it is).

    ``kind``: ``target`` (the toy) or ``obstacle``; ``marker_side``: its plates' side (m);
    ``half_width``: half the object's footprint side (m); ``height``: its height (m; None:
    not told)."""

    marker_id: int
    kind: str
    marker_side: float
    half_width: float
    height: float | None = None


def quat_matrix(q: np.ndarray) -> np.ndarray:
    """3x3 rotation of a unit quaternion (w, x, y, z)."""
    w, x, y, z = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip


def root_to_map(base_pos: np.ndarray, base_quat: np.ndarray, p: np.ndarray) -> np.ndarray:
    """A point (m) of the root frame in the map frame, the root's pose being (pos, quat)."""
    return np.asarray(base_pos, float) + quat_matrix(base_quat) @ np.asarray(p, float)


@dataclass(frozen=True)
class Seen:
    """One object seen in one image: its centre (x, y) in the map frame (m), the range (m),
    and the outward normal (unit x, y, map frame) of the plate it was seen by (None: not
    known)."""

    marker_id: int
    xy: np.ndarray
    distance: float
    normal: np.ndarray | None = None


class RoomSighter:
    """Object centres from one camera's images (see the module docstring)."""

    def __init__(self, camera: CameraInfo, catalogue: Mapping[int, ObjectInfo]) -> None:
        from icub_cpg.perception.markers import MarkerLocator

        self.camera = camera
        self.catalogue = dict(catalogue)
        sizes = {i: MARKER_INNER * o.marker_side for i, o in self.catalogue.items()}
        self.locator = MarkerLocator(camera, sizes)

    def sightings(self, image: np.ndarray, cam_pos: np.ndarray, cam_rot: np.ndarray) -> list[Seen]:
        """The objects in ``image`` taken by the camera at (cam_pos, cam_rot) (map frame, OpenCV
        axes); of several plates of one object, the nearest."""
        import cv2

        R = np.asarray(cam_rot, float)
        best: dict[int, Seen] = {}
        for mid, corners in self.locator.detect(image):
            try:
                t, n = self.locator.marker_pose(corners, self.locator.sizes[mid])
            except (ValueError, cv2.error):
                continue
            c = np.asarray(cam_pos, float) + R @ t
            nw = R @ n
            nh = nw[:2]
            if np.linalg.norm(nh) < 0.5:  # not a vertical plate: a bad pose
                continue
            nh = nh / np.linalg.norm(nh)
            to_cam = np.asarray(cam_pos, float)[:2] - c[:2]
            if nh @ to_cam < 0:  # the outward normal faces the camera
                nh = -nh
            info = self.catalogue[mid]
            xy = c[:2] - nh * (info.half_width + 0.004)  # plates stand 4 mm out
            d = float(np.linalg.norm(t))
            if mid not in best or d < best[mid].distance:
                best[mid] = Seen(mid, xy, d, nh.copy())
        return list(best.values())

    def should_see(
        self, xy: np.ndarray, height: float, cam_pos: np.ndarray, cam_rot: np.ndarray
    ) -> bool:
        """Whether a plate centred at (xy, height) would be in the image, inside the margin and
        within :data:`SEE_RANGE` of the camera (occlusion is the caller's concern)."""
        p = np.array([xy[0], xy[1], height]) - np.asarray(cam_pos, float)
        c = np.asarray(cam_rot, float).T @ p
        d = float(np.linalg.norm(p))
        if c[2] <= 0 or not SEE_RANGE[0] <= d <= SEE_RANGE[1]:
            return False
        K = self.camera.matrix
        u, v = K[0, 0] * c[0] / c[2] + K[0, 2], K[1, 1] * c[1] / c[2] + K[1, 2]
        w, h = self.camera.width, self.camera.height
        mw, mh = VIEW_MARGIN * w, VIEW_MARGIN * h
        return mw <= u <= w - mw and mh <= v <= h - mh


@dataclass
class Track:
    """One object of the map: estimate (x, y) (m), its weight, when and how it was seen."""

    marker_id: int
    kind: str
    xy: np.ndarray
    weight: float
    last_seen: float
    seen: int = 1
    misses: int = 0
    pending: list[np.ndarray] = field(default_factory=list)
    faces: np.ndarray = field(default_factory=lambda: np.zeros(2))
    """Weighted sum of (cos 4a, sin 4a) over the plate normals ``a`` seen: a box's faces are
    90 deg apart, so 4a is the same angle for all of them (:meth:`face_angle`)."""

    def face_angle(self) -> float | None:
        """The angle (rad, in [-pi/4, pi/4)) of the object's faces' normals in the map frame,
        modulo 90 deg (the box's yaw), from the plates seen; None before any was seen."""
        if float(np.linalg.norm(self.faces)) < 1e-12:
            return None
        return math.atan2(self.faces[1], self.faces[0]) / 4.0


def _face_vote(s: Seen, w: float) -> np.ndarray:
    """``w`` (cos 4a, sin 4a) for a sighting whose plate normal has angle ``a`` (0 without)."""
    if s.normal is None:
        return np.zeros(2)
    a = math.atan2(float(s.normal[1]), float(s.normal[0]))
    return w * np.array([math.cos(4.0 * a), math.sin(4.0 * a)])


class ObjectMap:
    """The tracked map of the room (map frame), from :class:`Seen` sightings."""

    def __init__(self, catalogue: Mapping[int, ObjectInfo]) -> None:
        self.catalogue = dict(catalogue)
        self.tracks: dict[int, Track] = {}
        self.forgotten: list[tuple[float, int]] = []
        """(time s, marker id) of each object dropped by the forgetting rule."""
        self._t = 0.0

    def _fade(self, t: float) -> None:
        k = math.exp(-max(0.0, t - self._t) / MEMORY_S)
        for tr in self.tracks.values():
            tr.weight *= k
        self._t = max(self._t, t)

    def update(self, t: float, seen: list[Seen], expected: set[int] = frozenset()) -> None:
        """Fold in the sightings of one image taken at ``t`` (s); ``expected``: ids that
        should have been in it (a miss counts against them)."""
        self._fade(t)
        got = {s.marker_id for s in seen}
        for s in seen:
            sd = RANGE_NOISE[0] + RANGE_NOISE[1] * s.distance**2
            w = 1.0 / sd**2
            tr = self.tracks.get(s.marker_id)
            if tr is None:
                kind = self.catalogue[s.marker_id].kind
                tr = self.tracks[s.marker_id] = Track(s.marker_id, kind, s.xy.copy(), w, t)
                tr.faces = _face_vote(s, w)
                continue
            tr.misses = 0
            if np.linalg.norm(s.xy - tr.xy) > JUMP_M:  # an outlier or a moved object
                tr.pending = [p for p in tr.pending if np.linalg.norm(p - s.xy) < JUMP_M]
                tr.pending.append(s.xy.copy())
                if len(tr.pending) >= JUMP_AGREE:
                    tr.xy = np.mean(tr.pending, axis=0)
                    tr.weight, tr.pending = w, []
                    tr.faces = _face_vote(s, w)  # a moved object may have turned
                    tr.last_seen = t
                continue
            tr.pending = []
            tr.xy = (tr.weight * tr.xy + w * s.xy) / (tr.weight + w)
            tr.faces = tr.faces + _face_vote(s, w)
            tr.weight += w
            tr.last_seen = t
            tr.seen += 1
        for mid in expected - got:
            tr = self.tracks.get(mid)
            if tr is None:
                continue
            tr.misses += 1
            if tr.misses >= FORGET_MISSES:
                del self.tracks[mid]
                self.forgotten.append((t, mid))

    def target(self) -> Track | None:
        """The toy's track, if the map holds one."""
        for tr in self.tracks.values():
            if tr.kind == "target":
                return tr
        return None

    def obstacles(self) -> list[Track]:
        """The obstacles' tracks."""
        return [tr for tr in self.tracks.values() if tr.kind == "obstacle"]
