"""The seam between controllers and bodies: what a behaviour may know and do.

Behaviours talk to a :class:`Robot` and to nothing else: MuJoCo today, a YARP backend for the
real iCub later.  Arrays are in the order of ``Robot.joint_names``; SI units, radians.

Optional capabilities (a backend offers them or not) are runtime-checkable protocols; a
behaviour asks for one with :func:`find`, which looks on the robot and, through wrappers such
as ``SafeRobot``, on the wrapped ``robot.robot``:

* :class:`Eyes`: ``image(camera)`` -> RGB array and ``camera_info(camera)`` -> :class:`CameraInfo`
  (pinhole intrinsics and where the camera sits on the body).
* :class:`Instruments`: ``drum_kit()`` -> the :class:`DrumInfo` of each drum and pedal (what the
  user tells the robot about the kit: names, nominal positions, marker ids and sizes).
* :class:`Hearing`: ``heard()`` -> the :class:`Hit` (drum, time, part) of every drum and pedal
  heard since the previous call, in time order.
* :class:`GroundContact`: ``ground_points``, where each hand and knee meets the ground on all
  fours (the crawler's incline estimate needs it; without it the crawler steers as on level
  ground).
* :class:`SelfContact`: ``self_contact_peak_n()`` -> the largest contact force between two
  parts of the body since the previous call (a transition's self-collision check).
* :class:`Kinematics` may also offer ``pose(q, frame)`` and ``solve(frame, target, q0, joints)``
  (inverse kinematics); see :class:`InverseKinematics`.
* :class:`StanceKinematics` (on the kinematics): whole-body inverse kinematics of a body
  standing free on its supports (the base moves too), in the world frame of
  ``Reading.base_pos``: hold some points, reach with another, keep the centre of mass over
  the supports.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol, TypeVar, runtime_checkable

import numpy as np


@dataclass(frozen=True)
class Reading:
    """One sensor read-out.

    ``touch`` maps limb names (``left_arm``, ...) to the normal force on that limb's pad in
    newtons.  ``base_pos`` (m) and ``base_quat`` (w, x, y, z) are the root link's pose in the
    world where the backend knows it, else None.
    """

    time: float
    q: np.ndarray
    dq: np.ndarray
    touch: Mapping[str, float]
    base_pos: np.ndarray | None = None
    base_quat: np.ndarray | None = None


@runtime_checkable
class Kinematics(Protocol):
    """Forward kinematics of the body in its own root frame (the role iKin had on the iCub)."""

    def point(self, q: np.ndarray, frame: str, offset: np.ndarray | None = None) -> np.ndarray:
        """Position (m) of ``offset`` (in ``frame``'s coordinates) with joint angles ``q``,
        expressed in the root link's frame."""
        ...


@runtime_checkable
class InverseKinematics(Protocol):
    """Optional extras of a :class:`Kinematics`: frame poses and inverse kinematics."""

    def pose(self, q: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
        """Position (m) and 3x3 rotation of ``frame`` in the root link's frame."""
        ...

    def solve(
        self,
        frame: str,
        target: np.ndarray,
        q0: np.ndarray,
        joints: Sequence[str],
        normal: np.ndarray | None = None,
    ) -> np.ndarray:
        """Joint angles (every joint; those not in ``joints`` keep their ``q0`` value) that put
        ``frame``'s origin at ``target`` (root frame, m), or as close as the limits allow; with
        ``normal`` (a root-frame direction), ``frame``'s z axis is also turned towards it as far
        as the point allows (a palm facing the surface it touches)."""
        ...


@dataclass(frozen=True)
class StanceSolution:
    """A whole-body configuration: joint angles ``q`` (every joint), the root link's pose
    (``base_pos`` m, ``base_quat`` w x y z, world), the reach point's remaining distance
    ``error`` (m, 0 without one), the worst support drift ``support_error`` (m) and the centre
    of mass ``com`` (world, m)."""

    q: np.ndarray
    base_pos: np.ndarray
    base_quat: np.ndarray
    error: float
    support_error: float
    com: np.ndarray


@runtime_checkable
class Clearance(Protocol):
    """Optional extra of a :class:`Kinematics`: how near an arm comes to the rest of the body."""

    def clearance(self, q: np.ndarray, arm: str, within: float = 0.05) -> tuple[float, str, str]:
        """With joint angles ``q``: the smallest distance (m; negative when they overlap)
        between the arm ``arm`` (``left_arm`` or ``right_arm``: upper arm, forearm, hand and
        what it holds) and any other body of the robot but the shoulder it hangs from, and
        the two bodies' names; a distance above ``within`` (m) is given as ``within`` (with
        empty names)."""
        ...


@runtime_checkable
class StanceKinematics(Protocol):
    """Optional extras of a :class:`Kinematics`: whole-body IK on supports, free base.

    Positions are in the world frame in which the backend reports ``Reading.base_pos``
    (z up, the floor at z = 0)."""

    @property
    def support_frames(self) -> Mapping[str, str]:
        """Limb name (``left_arm``, ...) -> the frame whose origin is that limb's point on
        the ground (the hands' is the palm)."""
        ...

    def world_point(
        self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray, frame: str
    ) -> np.ndarray:
        """World position (m) of ``frame``'s origin with joint angles ``q`` and this base."""
        ...

    def com(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> np.ndarray:
        """World position (m) of the centre of mass."""
        ...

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
        """Move the base and ``joints`` from ``q0`` and this base: each ``supports`` frame
        held at its world point, ``reach`` = (frame, world target) approached (the closest
        point the limits allow), the centre of mass pulled over ``com_xy`` and kept
        ``com_margin`` (m) inside ``com_polygon`` ((k, 2) world x, y), ``palm_down``'s z axis
        turned towards the floor."""
        ...


class Hit(NamedTuple):
    """A drum or pedal hit: a contact force onset above the backend's threshold.

    ``time`` is the backend's clock (s) at the onset; ``part`` is the body part whose contact
    produced it when the backend can tell (``left_arm``, ..., ``right_leg``), else None.
    """

    drum: str
    time: float
    part: str | None = None


@dataclass(frozen=True)
class CameraInfo:
    """A pinhole camera on the body.

    ``width`` x ``height`` pixels, vertical field of view ``fovy`` (rad), square pixels, the
    principal point at the image centre.  The camera sits on link ``frame`` at ``pos`` (m, in
    that link's coordinates) with ``rot`` (3x3, columns = the camera's axes in the link's
    coordinates, OpenCV convention: x right, y down, z along the optical axis).
    """

    width: int
    height: int
    fovy: float
    frame: str
    pos: np.ndarray
    rot: np.ndarray

    @property
    def matrix(self) -> np.ndarray:
        """The 3x3 intrinsic matrix K."""
        f = 0.5 * self.height / np.tan(0.5 * self.fovy)
        return np.array([[f, 0.0, 0.5 * self.width], [0.0, f, 0.5 * self.height], [0, 0, 1.0]])


@dataclass(frozen=True)
class DrumInfo:
    """One drum or pedal of the kit, as the robot is told about it.

    ``pos``: nominal centre of the head (drums) or of the pedal's top (pedals), root frame (m).
    ``marker_id``: its ArUco marker (DICT_4X4_50), a square of side ``marker_size`` (m) whose
    centre is ``marker_offset`` (m, root frame axes) from ``pos``; ``radius`` (m) of the head
    (drums) or half the pedal's width.
    """

    name: str
    kind: str
    pos: np.ndarray
    radius: float
    marker_id: int
    marker_size: float
    marker_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))


@runtime_checkable
class Eyes(Protocol):
    """Optional: cameras a behaviour can look through."""

    def image(self, camera: str) -> np.ndarray:
        """An RGB image (height, width, 3), uint8, of ``camera`` now."""
        ...

    def camera_info(self, camera: str) -> CameraInfo:
        """Intrinsics and mounting of ``camera``."""
        ...


@runtime_checkable
class Instruments(Protocol):
    """Optional: the drum kit in front of the robot."""

    def drum_kit(self) -> tuple[DrumInfo, ...]:
        """Every drum and pedal, nominal positions in the root frame."""
        ...


@runtime_checkable
class Hearing(Protocol):
    """Optional: the drums and pedals the body hears being hit."""

    def heard(self) -> list[Hit]:
        """The hits since the previous call (all of them on the first), in time order."""
        ...


@runtime_checkable
class GroundContact(Protocol):
    """Optional: where each hand and knee meets the ground on all fours."""

    @property
    def ground_points(self) -> Mapping[str, tuple[str, tuple[float, float, float]]]:
        """Limb name -> (frame, point in that frame's coordinates, m) of its ground contact."""
        ...


@runtime_checkable
class SelfContact(Protocol):
    """Optional: how hard the body's parts press on each other."""

    def self_contact_peak_n(self) -> float:
        """The largest normal force (N) of a contact between two bodies of the robot over
        every physics step since the previous call (0.0 when none touched)."""
        ...


C = TypeVar("C")


def find(robot: object, kind: type[C]) -> C | None:
    """The first of ``robot`` and the robots it wraps (``robot.robot``, ...) that offers the
    capability ``kind`` (a runtime-checkable protocol such as :class:`Eyes`); else None."""
    seen = 0
    while robot is not None and seen < 8:
        if isinstance(robot, kind):
            return robot
        robot = getattr(robot, "robot", None)
        seen += 1
    return None


@runtime_checkable
class Robot(Protocol):
    """A body that can be read, commanded and (in simulation) advanced in time."""

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Official iCub names of the commandable joints, in array order."""
        ...

    @property
    def joint_limits(self) -> np.ndarray:
        """Shape (n, 2): lower and upper position limits (rad)."""
        ...

    @property
    def velocity_limits(self) -> np.ndarray:
        """Shape (n,): maximum joint speeds (rad/s)."""
        ...

    def read(self) -> Reading:
        """The current sensor values."""
        ...

    def command(self, targets: np.ndarray) -> None:
        """Position targets (rad) for every joint, shape (n,), held until the next command."""
        ...

    def advance(self, dt: float) -> None:
        """Let ``dt`` seconds pass (simulation steps them; a real robot waits)."""
        ...

    @property
    def kinematics(self) -> Kinematics:
        """Forward kinematics of this body."""
        ...
