"""The seam between controllers and bodies: what a behaviour may know and do.

Behaviours talk to a :class:`Robot` and to nothing else: MuJoCo today, a YARP backend for the
real iCub later.  Arrays are in the order of ``Robot.joint_names``; SI units, radians.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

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
    extra: Mapping[str, object] = field(default_factory=dict)


@runtime_checkable
class Kinematics(Protocol):
    """Forward kinematics of the body in its own root frame (the role iKin had on the iCub)."""

    def point(self, q: np.ndarray, frame: str, offset: np.ndarray | None = None) -> np.ndarray:
        """Position (m) of ``offset`` (in ``frame``'s coordinates) with joint angles ``q``,
        expressed in the root link's frame."""
        ...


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
