"""The parameters of :class:`~icub_cpg.cpg.primitives.MotorPrimitives`: defaults, where each
sits in the integrator's parameter rows, their bounds, and the finite-number check."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from icub_cpg.cpg import kernel as K

MU_OFF = -1.0
"""A value of ``mu`` that switches a rhythm off; ``x`` then joins ``y`` at rate ``a |mu|``."""

DEFAULTS: dict[str, float] = {
    "mu": MU_OFF,
    "goal": 0.0,
    "omega_swing": 2.0 * math.pi * 0.5,
    "omega_stance": 2.0 * math.pi * 0.5,
    "a": 50.0,
    "b": 5.0,
    "p": 4.0,
    "d": 0.5,
    "f": 100.0,
    "F": 200.0,
    "slave_to": -1.0,
    "slave_gain": 0.0,
    "clock_coupling": 0.0,
    "clock_phase": 0.0,
    "alpha_x": 1000.0,
    "alpha_y": 1000.0,
    "freeze_min_steps": 10.0,
    "freeze_max_steps": 1e9,
}

ROW = {
    "mu": K.MU,
    "goal": K.G0,
    "omega_swing": K.OSW,
    "omega_stance": K.OST,
    "a": K.A_,
    "b": K.B_,
    "p": K.P_,
    "d": K.D_,
    "f": K.FSW,
    "F": K.FFB,
    "slave_to": K.SLAVE,
    "slave_gain": K.SW,
    "clock_coupling": K.KC,
    "alpha_x": K.AX,
    "alpha_y": K.AY,
    "freeze_min_steps": K.FMIN,
    "freeze_max_steps": K.FMAX,
}

# name -> (lower bound, lower bound inclusive?)
BOUNDS: dict[str, tuple[float, bool]] = {
    "omega": (0.0, True),
    "omega_swing": (0.0, True),
    "omega_stance": (0.0, True),
    "a": (0.0, False),
    "b": (0.0, False),
    "p": (0.0, False),
    "d": (0.0, False),
    "f": (0.0, True),
    "F": (0.0, True),
    "alpha_x": (0.0, True),
    "alpha_y": (0.0, True),
    "freeze_min_steps": (1.0, True),
    "freeze_max_steps": (1.0, True),
    "clock_omega": (0.0, True),
    "clock_a": (0.0, False),
}

DERIVED_FROM = frozenset({"mu", "b", "p", "d"})
"""Parameters whose derived kernel rows (``_derive``) must be recomputed when they change."""

PARAMETERS = (*ROW, "omega", "clock_phase", "clock_omega", "clock_a", "coupling", "coupling_phase")
"""Every name :meth:`MotorPrimitives.set` accepts."""
PARAMETER_SET = frozenset(PARAMETERS)

STATE_NAMES = ("x", "z", "y", "v", "h")
STATE_ROW = {"x": K.X, "z": K.Z, "y": K.Y, "v": K.V, "h": K.H}
"""Which row of the integrator state holds each state variable."""

SEED = 0.1
"""Relative size of the z seed that starts a rhythm switched on from rest."""

MAX_SUBSTEP = 1e-3
"""Longest internal integration step (s); a longer ``dt`` is split into equal substeps."""


def finite_array(name: str, value: ArrayLike) -> np.ndarray:
    """``value`` as a float array; ValueError naming ``name`` if it is not numbers or not
    finite."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name}: expected a number or an array of numbers, got {value!r}"
        ) from None
    if not np.isfinite(arr).all():
        raise ValueError(f"{name}: values must be finite (got NaN or infinity)")
    return arr


def check_bounds(name: str, arr: np.ndarray) -> None:
    """ValueError naming ``name`` if ``arr`` breaks the parameter's lower bound (:data:`BOUNDS`)."""
    if name not in BOUNDS:
        return
    lo, inclusive = BOUNDS[name]
    bad = arr < lo if inclusive else arr <= lo
    if np.any(bad):
        rel = ">=" if inclusive else ">"
        raise ValueError(f"{name}: must be {rel} {lo:g}, got {np.min(arr):g}")
