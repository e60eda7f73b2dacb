"""Phase-dependent touch feedback, seed Eq 16 and the zones of its Fig. 11.

The oscillator turns counter-clockwise in the ``(x - y, z)`` plane.  ``z > 0`` is swing, from
``x - y = +A`` to ``-A``; ``z < 0`` is stance, from ``-A`` back to ``+A``.  The feedback acts in
two zones near the ends of the phases (Fig. 11):

* end of stance (``z < 0``, the last ``zone`` cycles before swing begins):
  - the other limbs cannot carry the body -> **stop** (delay the swing);
  - this limb has lost contact -> **fast** transition into swing.
* end of swing (``z > 0``, the last ``zone`` cycles before stance begins), and for early
  touch the late swing from phase ``late_swing`` (default 0.25: the whole second half):
  - contact already made -> **fast** transition into stance;
  - no contact yet at the end of swing -> **stop** (keep reaching for the ground).

The returned modes go to :meth:`icub_cpg.cpg.MotorPrimitives.transition`, which computes
``u`` of Eq 16 inside the integrator (fast: ``-sign(z) F``; stop: ``-omega (x - y) - sum k z``).
"""

from __future__ import annotations

import numpy as np

from icub_cpg.cpg.kernel import MODE_FAST, MODE_NONE, MODE_STOP

NONE, FAST, STOP = MODE_NONE, MODE_FAST, MODE_STOP

MID, END_OF_SWING, END_OF_STANCE, LATE_SWING = 0, 1, 2, 3


def phase_of(x_rel: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Oscillator phase in cycles, [0, 1): swing is [0, 0.5), stance [0.5, 1)."""
    return np.arctan2(z, x_rel) / (2.0 * np.pi) % 1.0


def zone(
    x_rel: np.ndarray, z: np.ndarray, width: float = 0.05, late_swing: float = 0.25
) -> np.ndarray:
    """Which feedback zone of Fig. 11 each oscillator is in (MID, END_OF_SWING, ...).

    ``width`` is the zone size in cycles (the 2010 code's ``|x| > 0.95 A`` is 0.05 cycle).
    LATE_SWING runs from phase ``late_swing`` (cycles; 0.25 = mid-swing) to END_OF_SWING.
    """
    if not 0.0 < width < 0.25:
        raise ValueError(f"width: expected a value in (0, 0.25) cycles, got {width!r}")
    if not 0.0 <= late_swing <= 0.5:
        raise ValueError(f"late_swing: expected a phase in [0, 0.5] cycles, got {late_swing!r}")
    ph = phase_of(np.asarray(x_rel, float), np.asarray(z, float))
    out = np.full(ph.shape, MID, dtype=int)
    out[(ph >= late_swing) & (ph < 0.5)] = LATE_SWING
    out[(ph >= 0.5 - width) & (ph < 0.5)] = END_OF_SWING
    out[ph >= 1.0 - width] = END_OF_STANCE
    return out


def eq16_modes(
    x_rel: np.ndarray,
    z: np.ndarray,
    contact: np.ndarray,
    support: np.ndarray,
    width: float = 0.05,
    stop_at_swing_end: bool = True,
    touchdown: np.ndarray | None = None,
    lost: np.ndarray | None = None,
    late_swing: float = 0.25,
) -> np.ndarray:
    """The transition each limb needs now (NONE, FAST or STOP), seed Eq 16.

    ``contact[i]``: limb i touches the ground.  ``support[i]``: the other limbs can carry the
    body if limb i lifts.  ``stop_at_swing_end`` waits at the end of swing for ground contact.
    ``touchdown[i]`` (default: ``contact``): the limb has come down during this swing, which
    ends the swing early.  ``lost[i]`` (default: ``~contact``): the limb has left the ground
    during this stance, which starts the swing early.  ``late_swing``: the phase (cycles) from
    which a touchdown ends the swing (:func:`zone`).
    """
    zn = zone(x_rel, z, width, late_swing)
    contact = np.asarray(contact, bool)
    support = np.asarray(support, bool)
    touchdown = contact if touchdown is None else np.asarray(touchdown, bool)
    lost = ~contact if lost is None else np.asarray(lost, bool)
    out = np.full(zn.shape, NONE, dtype=int)
    stance_end = zn == END_OF_STANCE
    out[stance_end & ~support] = STOP
    out[stance_end & support & lost] = FAST
    touch_zone = (zn == END_OF_SWING) | (zn == LATE_SWING)
    out[touch_zone & touchdown] = FAST
    if stop_at_swing_end:
        out[(zn == END_OF_SWING) & ~contact] = STOP
    return out


def eq16_mode(
    phase: float,
    contact: bool,
    support: bool,
    touchdown: bool,
    lost: bool,
    width: float = 0.05,
    stop_at_swing_end: bool = True,
    late_swing: float = 0.25,
) -> int:
    """:func:`eq16_modes` for one limb at oscillator ``phase`` (cycles, :func:`phase_of`), in
    plain Python: a manager calling it for 4 limbs every control tick spends a few
    microseconds instead of the ~20 that the array version's overhead costs."""
    if phase >= 1.0 - width:  # end of stance
        if not support:
            return STOP
        return FAST if lost else NONE
    if min(late_swing, 0.5 - width) <= phase < 0.5:  # late swing, END_OF_SWING at its end
        if stop_at_swing_end and phase >= 0.5 - width and not contact:
            return STOP
        return FAST if touchdown else NONE
    return NONE
