"""Go to a named posture and hold it, through the discrete motor primitives (Eqs 3-5)."""

from __future__ import annotations

import numpy as np

from icub_cpg.behaviors.loop import mp_primitive
from icub_cpg.cpg import MotorPrimitives
from icub_cpg.robot.icub import posture_vector
from icub_cpg.robot.protocol import Reading, Robot


class PostureHold:
    """Every joint is a discrete primitive whose goal is the posture (no rhythm)."""

    def __init__(self, posture: str, control_dt: float = 0.01) -> None:
        self.posture = posture
        self.control_dt = control_dt
        self.mp: MotorPrimitives | None = None

    def start(self, robot: Robot, reading: Reading) -> None:
        lo, hi = np.asarray(robot.joint_limits).T
        goal = posture_vector(self.posture, lo, hi)
        self.mp = MotorPrimitives(n=len(goal), dt=self.control_dt)
        st = self.mp.state
        st["x"][:] = reading.q
        st["y"][:] = reading.q
        self.mp.set(goal=goal)

    def update(self, reading: Reading) -> np.ndarray:
        assert self.mp is not None, "start() first"
        return self.mp.step()

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed` (every joint is a DoF)."""
        return None if self.mp is None else mp_primitive(self.mp, joint)
