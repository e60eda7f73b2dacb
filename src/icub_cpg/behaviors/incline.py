"""The crawler's estimate of the ground's incline, and the torso roll's gain on it.

The incline (rad, uphill positive) is the slope of the lines from knee to hand along the
crawling direction, from forward kinematics, the base orientation and which limbs touch the
ground; uphill the torso roll turns the robot the other way, so its steering gain follows the
estimate (:func:`roll_scale`, ``CrawlParams.roll_reversal_deg``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from icub_cpg.robot.protocol import Kinematics

INCLINE_EVERY = 25
"""Control ticks between two samples of the incline (0.25 s at 100 Hz): a sample poses the
kinematics, too costly for every tick."""
INCLINE_TAU_S = 1.0
"""Time constant (s) of the low-pass filter on the samples: the trunk rocks within each cycle."""
INCLINE_DEAD_DEG = 2.0
"""Estimated incline (deg) up to which the ground counts as level, either way: above what the
start posture's seeded joint noise reads on the flat, so level-ground runs ignore the estimate."""
ROLL_SCALE_MIN = -0.5
"""The reversed torso roll's largest share of the steering (``CrawlParams.roll_reversal_deg``)."""
ROLL_SCALE_STEPS = 20.0
"""Steps per unit of the roll scale (0.05 each), so the steering is re-sent only on a change."""

Side = tuple[str, np.ndarray, str, np.ndarray]
"""(hand frame, point in it, knee frame, point in it) of one side (m)."""


@lru_cache(maxsize=4096)
def roll_scale(incline: float, reversal_deg: float) -> float:
    """The torso roll's gain factor at an estimated incline (rad): 1 up to
    ``INCLINE_DEAD_DEG``, then linearly to 0 at ``reversal_deg`` and on to ``ROLL_SCALE_MIN``,
    in steps of ``1 / ROLL_SCALE_STEPS``; 1 everywhere if ``reversal_deg`` is 0 (off)."""
    deg = math.degrees(incline)
    if reversal_deg <= 0.0 or deg <= INCLINE_DEAD_DEG:
        return 1.0
    s = max(ROLL_SCALE_MIN, 1.0 - (deg - INCLINE_DEAD_DEG) / (reversal_deg - INCLINE_DEAD_DEG))
    return round(s * ROLL_SCALE_STEPS) / ROLL_SCALE_STEPS


def incline_sample(
    kin: Kinematics | None,
    sides: Sequence[Side] | None,
    quat: ArrayLike | None,
    q: np.ndarray,
    on: Sequence[bool],
) -> float | None:
    """Incline (rad, uphill positive) of the lines from knee to hand, along the crawling
    direction: averaged over both sides when all four limbs are on the ground (``on``, in
    LIMBS order: left arm, right arm, left leg, right leg), else from the diagonal pair that is
    down (a trot's stance: one hand and the other side's knee); None when neither is, or without
    kinematics (``kin.point(q, frame, point)``) or base orientation (``quat``, w x y z).  Both
    sides are averaged when they can be: a tipping limb is not on its ground point.  A
    diagonal's line also crosses the body, so a slope across the crawling direction leaks into
    its sample, with opposite signs on the two diagonals (the crawler's low-pass filter
    averages them as they alternate)."""
    if kin is None or sides is None or quat is None:
        return None
    la, ra, ll, rl = on
    if la and ra and ll and rl:
        pairs = [(h, oh, k, ok) for h, oh, k, ok in sides]
    elif la and rl:  # left hand, right knee
        pairs = [(sides[0][0], sides[0][1], sides[1][2], sides[1][3])]
    elif ra and ll:  # right hand, left knee
        pairs = [(sides[1][0], sides[1][1], sides[0][2], sides[0][3])]
    else:
        return None
    w, x, y, z = quat.tolist() if isinstance(quat, np.ndarray) else map(float, quat)
    # rotation root -> world, as rows
    r0 = (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y))
    r1 = (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x))
    r2 = (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
    fx, fy = -r0[0], -r1[0]  # the crawling direction: the root's -x, horizontal
    norm = math.hypot(fx, fy) or 1.0
    fx, fy = fx / norm, fy / norm
    samples = []
    for fh, oh, fk, ok in pairs:
        v = kin.point(q, fh, oh) - kin.point(q, fk, ok)
        vx, vy, vz = v.tolist()
        wx = r0[0] * vx + r0[1] * vy + r0[2] * vz
        wy = r1[0] * vx + r1[1] * vy + r1[2] * vz
        wz = r2[0] * vx + r2[1] * vy + r2[2] * vz
        samples.append(math.atan2(wz, wx * fx + wy * fy))
    return sum(samples) / len(samples) if samples else None
