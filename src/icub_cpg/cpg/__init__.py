"""The seed's motor primitives: pure numerics (numpy + numba), nothing about robots.

>>> import numpy as np
>>> from icub_cpg.cpg import MotorPrimitives, TROT
>>> mp = MotorPrimitives(n=4, dt=1e-3, coupling=TROT)
>>> mp.set(mu=0.04, goal=0.0, omega=2 * np.pi)
>>> mp.run(1.0).shape
(1000, 4)
"""

from icub_cpg.cpg.coupling import LIMBS, TROT, embed
from icub_cpg.cpg.feedback import FAST, NONE, STOP, eq16_mode, eq16_modes, phase_of, zone
from icub_cpg.cpg.primitives import DEFAULTS, MU_OFF, PARAMETERS, MotorPrimitives

__all__ = [
    "DEFAULTS",
    "FAST",
    "LIMBS",
    "MU_OFF",
    "NONE",
    "PARAMETERS",
    "STOP",
    "TROT",
    "MotorPrimitives",
    "embed",
    "eq16_mode",
    "eq16_modes",
    "phase_of",
    "zone",
]
