"""Steering by a force field (seed Fig 14): the map as a surface, the heading from its slope.

The surface over the floor (x, y in m), from the map's toy ``t`` and obstacles ``c_i``:

    U(p) = A_t |p - t|  +  sum_i A_i exp(-|p - c_i|^2 / (2 s_i^2))

* The toy is a **negative peak**: a cone, its depth growing ``A_t`` per metre (a pull of
  constant strength, however far the toy is).
* Each obstacle is a **positive peak**: a Gaussian of width ``s_i = r_i + ROBOT_RADIUS``, its
  footprint's circumscribed radius ``r_i = sqrt(2) half_width`` inflated by the robot's
  half-width :data:`ROBOT_RADIUS` (the robot is a point on this surface), and height
  ``A_i = PEAK_GAIN A_t s_i``: at ``|p - c_i| = s_i`` its push (``PEAK_GAIN e^-1/2 A_t``) beats the
  toy's pull by :data:`PEAK_GAIN` e^-1/2 = 1.8 times.  Two obstacles closer than
  ``2 ROBOT_RADIUS`` make one hill (no valley through a gap the robot does not fit).

The wanted direction is ``-grad U`` plus a **circulation** term, which the pure field lacks:
the local minima in front of an obstacle straight ahead, of a pair with a too-narrow gap, of a
wall of three, where the pull and the pushes cancel.  Each obstacle ``i`` that stands between
the robot and the toy (weight ``w_i = max(0, cos)`` of the angle between the two directions)
adds ``CIRCULATION w_i`` times its push turned by 90 deg, the same way round for every
obstacle, so that the robot slides along a wall's face to its end instead of stopping.  The
way round (:meth:`FieldPlanner.side`) is chosen once an obstacle blocks the way: round the end
of the blocking cluster (obstacles whose inflated peaks overlap) that needs the smaller turn
from the toy's bearing; it is kept until nothing blocks (hysteresis).

The heading controller turns the direction into the crawler's turn input:
``turn = clip(HEADING_GAIN * wrap(psi_wanted - psi), -1, 1)`` (positive = left).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "CIRCULATION",
    "HEADING_GAIN",
    "PEAK_GAIN",
    "ROBOT_RADIUS",
    "Field",
    "FieldPlanner",
    "Peak",
    "clearance",
    "planar_run",
    "turn_input",
]

ROBOT_RADIUS = 0.3
"""Half-width (m) the field gives the robot: the iCub on all fours is ~0.45 m wide at the
elbows and knees (0.3 leaves 7 cm either side)."""
TARGET_PULL = 1.0
"""``A_t``: the toy cone's slope (field units per m)."""
PEAK_GAIN = 3.0
"""An obstacle's peak height per (A_t s_i) (see the module docstring)."""
CIRCULATION = 1.0
"""Weight of the circulation term (per unit of an obstacle's push)."""
TRAP_RAD = math.radians(90.0)
"""Where the field's direction (circulation included) points more than this (rad) away from
the toy's bearing, the robot is in a trap of the surface, a valley whose way on is up a slope:
the mouth of a gap between two obstacles whose pushes add up to more than the toy's pull
(tuning room 76: a 1.2 m gap, wide enough to pass, circled for 110 s).  There the wanted
heading is the tangent of the blocking cluster on the way round (:meth:`FieldPlanner.turns`,
:data:`BLOCK_MARGIN` wide of the inflated peaks), or the toy's bearing when nothing blocks the
straight way."""
HEADING_GAIN = 2.0
"""Turn input per rad of heading error (full turn from 29 deg off)."""
CIRCULATION_REACH = 1.5
"""Width of the circulation's envelope, in units of the obstacle's ``s_i``: it turns the robot
well before the push does."""
BLOCK_MARGIN = 0.1
"""An obstacle blocks when its inflated radius plus this (m) reaches the straight way."""


@dataclass(frozen=True)
class Peak:
    """An obstacle on the map: centre (x, y) (m) and the half-width of its footprint (m)."""

    xy: tuple[float, float]
    half_width: float

    @property
    def width(self) -> float:
        """``s_i``: the inflated radius (m), the Gaussian's width."""
        return math.sqrt(2.0) * self.half_width + ROBOT_RADIUS


@dataclass(frozen=True)
class Field:
    """The surface of the module docstring for a toy at ``target`` and ``peaks``."""

    target: tuple[float, float]
    peaks: tuple[Peak, ...] = ()

    def value(self, p: np.ndarray) -> np.ndarray:
        """``U`` at points ``p`` (..., 2)."""
        p = np.asarray(p, float)
        u = TARGET_PULL * np.linalg.norm(p - np.asarray(self.target), axis=-1)
        for pk in self.peaks:
            s = pk.width
            r2 = np.sum((p - np.asarray(pk.xy)) ** 2, axis=-1)
            u = u + PEAK_GAIN * TARGET_PULL * s * np.exp(-r2 / (2 * s * s))
        return u

    def pull(self, p: np.ndarray) -> np.ndarray:
        """The toy's part of ``-grad U`` at a point ``p`` (2,)."""
        d = np.asarray(self.target) - np.asarray(p, float)
        n = float(np.linalg.norm(d))
        return TARGET_PULL * d / n if n > 1e-9 else np.zeros(2)

    def pushes(self, p: np.ndarray) -> list[np.ndarray]:
        """Each obstacle's part of ``-grad U`` at a point ``p`` (2,)."""
        out = []
        for pk in self.peaks:
            s = pk.width
            d = np.asarray(p, float) - np.asarray(pk.xy)
            r2 = float(d @ d)
            out.append(PEAK_GAIN * TARGET_PULL / s * np.exp(-r2 / (2 * s * s)) * d)
        return out

    def gradient(self, p: np.ndarray) -> np.ndarray:
        """``grad U`` at a point ``p`` (2,)."""
        return -(self.pull(p) + sum(self.pushes(p), np.zeros(2)))

    def direction(self, p: np.ndarray, side: int) -> np.ndarray:
        """The wanted direction of travel at ``p``: ``-grad U`` plus the circulation term turning
        ``side`` (+1: round the obstacles by their left, keeping them on the robot's right;
        -1: by their right; 0: none)."""
        p = np.asarray(p, float)
        pull = self.pull(p)
        v = pull.copy()
        to_t = pull / (np.linalg.norm(pull) or 1.0)
        for pk, push in zip(self.peaks, self.pushes(p), strict=True):
            v += push
            if side:
                to_c = np.asarray(pk.xy) - p
                w = max(0.0, float(to_c @ to_t) / (np.linalg.norm(to_c) or 1.0))
                # the outward push turned by -90 deg: (x, y) -> (y, -x); for an obstacle
                # straight ahead (push backwards) that is towards the robot's left
                r = float(np.linalg.norm(to_c)) or 1.0
                reach = CIRCULATION_REACH * pk.width
                swirl = TARGET_PULL * math.exp(-(r * r) / (2 * reach * reach)) / r
                v += side * CIRCULATION * w * swirl * np.array([-to_c[1], to_c[0]])
        return v


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def turn_input(heading: float, wanted: float) -> float:
    """The crawler's turn input (in [-1, 1], positive = left) from the heading error (rad)."""
    return max(-1.0, min(1.0, HEADING_GAIN * _wrap(wanted - heading)))


class FieldPlanner:
    """The field of the current map, the way round (hysteresis) and the wanted heading."""

    def __init__(self) -> None:
        self.side_now = 0
        """The circulation's way round now (+1, -1; 0 while nothing blocks)."""

    @staticmethod
    def blocking(p: np.ndarray, target: np.ndarray, peaks: Sequence[Peak]) -> list[int]:
        """Indices of the peaks whose inflated radius (+ :data:`BLOCK_MARGIN`) reaches the
        straight segment from ``p`` to ``target``, with every peak overlapping one of them."""
        p, t = np.asarray(p, float), np.asarray(target, float)
        seg = t - p
        L2 = float(seg @ seg) or 1e-9
        hit = []
        for i, pk in enumerate(peaks):
            c = np.asarray(pk.xy)
            u = float(np.clip((c - p) @ seg / L2, 0.0, 1.0))
            if u <= 0.0:  # behind the robot
                continue
            if np.linalg.norm(p + u * seg - c) < pk.width + BLOCK_MARGIN:
                hit.append(i)
        cluster = set(hit)
        grew = True
        while grew:  # add the peaks overlapping the cluster (one hill with it)
            grew = False
            for i, pk in enumerate(peaks):
                if i in cluster:
                    continue
                for j in list(cluster):
                    q = peaks[j]
                    gap = np.linalg.norm(np.subtract(pk.xy, q.xy))
                    if gap < pk.width + q.width:
                        cluster.add(i)
                        grew = True
                        break
        return sorted(cluster)

    @staticmethod
    def turns(
        p: np.ndarray, target: np.ndarray, peaks: Sequence[Peak], cluster: list[int],
        margin: float = 0.0,
    ) -> tuple[float, float]:  # fmt: skip
        """How far (rad, >= 0) left and right of the toy's bearing from ``p`` the robot must
        head to pass the cluster's inflated peaks, ``margin`` (m) wider (their tangents)."""
        p = np.asarray(p, float)
        bt = math.atan2(target[1] - p[1], target[0] - p[0])
        left = right = 0.0
        for i in cluster:
            c = np.asarray(peaks[i].xy) - p
            d = float(np.linalg.norm(c))
            b = _wrap(math.atan2(c[1], c[0]) - bt)
            half = math.asin(min(1.0, (peaks[i].width + margin) / d)) if d > 0 else math.pi / 2
            left = max(left, b + half)  # how far left the robot must turn to clear it
            right = max(right, -(b - half))
        return left, right

    @staticmethod
    def side(p: np.ndarray, target: np.ndarray, peaks: Sequence[Peak], cluster: list[int]) -> int:
        """+1 (round the cluster's left end, as seen from ``p``) or -1 (its right end),
        whichever needs the smaller turn away from the toy's bearing."""
        left, right = FieldPlanner.turns(p, target, peaks, cluster)
        return 1 if left <= right else -1

    def heading(self, p: np.ndarray, target: np.ndarray, peaks: Sequence[Peak]) -> float:
        """The wanted heading (rad) at ``p`` (updates the way round)."""
        cluster = self.blocking(p, target, peaks)
        if not cluster:
            self.side_now = 0
        elif self.side_now == 0:
            self.side_now = self.side(p, target, peaks, cluster)
        field = Field((float(target[0]), float(target[1])), tuple(peaks))
        v = field.direction(p, self.side_now)
        wanted = math.atan2(v[1], v[0])
        p = np.asarray(p, float)
        bt = math.atan2(target[1] - p[1], target[0] - p[0])
        if abs(_wrap(wanted - bt)) <= TRAP_RAD:
            return wanted
        # a trap: the surface rises between the robot and the toy (see TRAP_RAD)
        if not cluster:
            return bt
        left, right = self.turns(p, target, peaks, cluster, BLOCK_MARGIN)
        return _wrap(bt + left) if self.side_now > 0 else _wrap(bt - right)


PLANAR_SPEED = 0.19
"""Forward speed (m/s) of :func:`planar_run`'s robot: the crawl's."""
PLANAR_TURN_RATE = math.radians(25.0)
"""Its turn rate (rad/s) at full turn input: the crawl's 24-26 deg/s."""


def planar_run(
    start: tuple[float, float],
    heading: float,
    target: tuple[float, float],
    peaks: Sequence[Peak],
    stop_at: float = 0.45,
    duration: float = 120.0,
    dt: float = 0.05,
) -> np.ndarray:
    """A fast planar stand-in of the crawl steered by a :class:`FieldPlanner` on a known map: a
    unicycle at :data:`PLANAR_SPEED` whose turn rate is the turn input times
    :data:`PLANAR_TURN_RATE`, from ``start`` until within ``stop_at`` (m) of ``target`` or
    ``duration`` s; returns the path (n, 3): x, y (m), heading (rad)."""
    planner = FieldPlanner()
    x, y, psi = float(start[0]), float(start[1]), float(heading)
    path = [(x, y, psi)]
    for _ in range(round(duration / dt)):
        p = np.array([x, y])
        if np.linalg.norm(p - np.asarray(target)) < stop_at:
            break
        u = turn_input(psi, planner.heading(p, np.asarray(target, float), peaks))
        psi += u * PLANAR_TURN_RATE * dt
        x += PLANAR_SPEED * math.cos(psi) * dt
        y += PLANAR_SPEED * math.sin(psi) * dt
        path.append((x, y, psi))
    return np.array(path)


def clearance(path: np.ndarray, peaks: Sequence[Peak]) -> float:
    """Least distance (m) of ``path``'s points from any obstacle footprint (a square of
    ``2 half_width`` side), minus nothing: < :data:`ROBOT_RADIUS` means the robot touched it."""
    best = math.inf
    for pk in peaks:
        d = np.abs(path[:, :2] - np.asarray(pk.xy)) - pk.half_width
        out = np.linalg.norm(np.maximum(d, 0.0), axis=1) + np.minimum(d.max(axis=1), 0.0)
        best = min(best, float(out.min()))
    return best
