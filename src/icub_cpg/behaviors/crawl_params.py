"""The crawler's high-level inputs (:class:`CrawlParams`) and their validated changes.

The defaults are data: ``icub_cpg/data/crawl_params.yaml`` holds them with their provenance
(loaded once, at import); the measurements behind them are in ``docs/results/crawl-log.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

from icub_cpg.behaviors.incline import INCLINE_DEAD_DEG
from icub_cpg.data import load


def _check(name: str, value: float, lo: float, hi: float) -> float:
    if not isinstance(value, int | float) or not math.isfinite(value) or not lo <= value <= hi:
        raise ValueError(f"{name}: expected a number in [{lo:g}, {hi:g}], got {value!r}")
    return float(value)


_D: dict[str, Any] = load("crawl_params")["values"]
"""The defaults as the data file gives them (checked against the fields below at import)."""


def _default(name: str) -> Any:
    if name not in _D:
        raise ValueError(f"crawl_params.yaml: no value for {name}")
    return _D[name]


@dataclass(frozen=True)
class CrawlParams:
    """High-level inputs of the crawler (SI units, radians; phases in cycles).

    Swing is ``z > 0`` of a limb's pitch oscillator, stance ``z < 0`` (seed Eq 14).  Every
    number is checked against the range its docstring gives (ValueError naming the field).
    """

    stance_s: float = _default("stance_s")
    """Stance duration (s), in [0.2, 5]; with the step amplitude it sets the speed."""
    swing_s: float = _default("swing_s")
    """Swing duration (s), in [0.15, 2]; infants keep it nearly constant across speeds."""
    step_amplitude: float = _default("step_amplitude")
    """Hip pitch amplitude (rad), in [0, 0.45]: the step length."""
    turn: float = _default("turn")
    """Turning input, in [-1, 1], positive turns left: 0 straight, 1 the hardest turn (the
    inner side steps ``1 - turn_side_gain`` of its step, i.e. backwards for a gain above 1),
    with the torso roll (``turn_roll_gain``)."""
    feedback: bool = _default("feedback")
    """Close the loop on touch (Eq 16)."""
    lift_elbow: float = _default("lift_elbow")
    """Extra elbow flexion at mid-swing (rad), in [0, 1.2], through Eq 15."""
    lift_shoulder_roll: float = _default("lift_shoulder_roll")
    """Extra shoulder roll at mid-swing (rad), in [0, 0.8], through Eq 15."""
    lift_hip_roll: float = _default("lift_hip_roll")
    """Hip roll at mid-swing (rad), in [-0.8, 0.8], through Eq 15.  Negative is adduction,
    which unloads and lifts a loaded knee."""
    coupling: float = _default("coupling")
    """Gain on Table 1 (Eq 13), in [0, 3]."""
    arm_lead: float = _default("arm_lead")
    """Phase bias (cycles), in [-0.3, 0.3], on the arm-leg couplings: the arms' oscillators
    run this far ahead of the legs' (0: Table 1 alone) at stances up to ``ARM_LEAD_STANCE_S``
    (:meth:`Crawler.arm_lead_for`)."""
    arm_lead_slope: float = _default("arm_lead_slope")
    """Arm lead taken off (cycles per s of stance), in [0, 2], for each second of stance
    beyond ``ARM_LEAD_STANCE_S`` (0: one lead for every speed).  Non-zero holds the trot at
    long stances, but the hands then no longer swing first there."""
    turn_side_gain: float = _default("turn_side_gain")
    """Share of the inner side's step taken off per unit of turn, in [0, 2]: at turn input
    ``u`` the inner side's rhythmic output is scaled by ``1 - gain * |u|`` about its goal
    (below 0 it steps backwards), the outer side's stays whole."""
    turn_roll_gain: float = _default("turn_roll_gain")
    """Torso roll (rad) per unit of turn on level ground, in [-1, 1].  Uphill it is scaled
    (``roll_reversal_deg``)."""
    roll_reversal_deg: float = _default("roll_reversal_deg")
    """Uphill incline (deg) at which the torso roll stops steering: 0 (the schedule off) or
    in (``INCLINE_DEAD_DEG``, 30].  The crawler scales the roll's gain by 1 up to
    ``INCLINE_DEAD_DEG`` of estimated incline, then linearly down to 0 at this incline and on
    to ``ROLL_SCALE_MIN``, where it stays (``Crawler.roll_scale``).  Downhill the roll keeps
    its level-ground sign."""
    ramp_s: float = _default("ramp_s")
    """Time (s), in [0, 30], over which the step amplitude grows from 0 when crawling starts
    (0: full amplitude at once)."""
    heading_gain: float = _default("heading_gain")
    """With ``turn = 0``: turn input per rad of heading error (heading hold), in [0, 10];
    0 disables the hold."""
    heading_integral_s: float = _default("heading_integral_s")
    """Integral time (s) of the heading hold, in [0, 600] (0: proportional only).  The
    integral learns the input that cancels the gait's steady drift; the integral term alone
    is held within ``heading_limit`` (anti-windup)."""
    heading_limit: float = _default("heading_limit")
    """Largest turn input the heading hold may use, in [0, 1]; it must exceed the input that
    cancels the gait's own drift."""
    heading_limit_fault: float = _default("heading_limit_fault")
    """The heading hold's limit, in [0, 1], while a touch pad is distrusted (a sensor fault);
    the hold then also drops its integral."""
    heading_restart: bool = _default("heading_restart")
    """True: each heading correction is a new discrete movement of the torso roll (Eq 3's go
    command restarts, so corrections lag); False: the goal moves without a restart."""
    swing_end_stop: bool = _default("swing_end_stop")
    """Eq 16's swing-to-stance stop on slopes: a limb not yet down at the end of swing waits
    (on level ground: ``level_swing_end_stop``)."""
    fast_force: float = _default("fast_force")
    """``F`` of Eq 16's fast transition (``u = -sign(z) F``), in [0, 2000]: how hard a touch
    event pushes the oscillator into the next phase."""
    touchdown_from: float = _default("touchdown_from")
    """Phase (cycles), in [0, 0.5] (swing is [0, 0.5)), from which a touchdown ends the
    swing at once (Eq 16 fast transition into stance)."""
    hopf_rate: float = _default("hopf_rate")
    """``a`` of Eqs 9-10 (1/(rad^2 s)), in [0.1, 5000]: a limb's rhythm returns to its
    amplitude after a perturbation at the rate ``a m`` (``m`` = amplitude squared, rad^2),
    so it sets how far the Table 1 couplings and Eq 16's transitions can move it."""
    max_stop_s: float = _default("max_stop_s")
    """Longest an Eq 16 stop may hold a limb on slopes (s), in [0, 5] (on level ground:
    ``level_max_stop_s``)."""
    level_max_stop_s: float = _default("level_max_stop_s")
    """``max_stop_s`` on level ground (s), in [0, 5]: where the estimated incline is within
    ``INCLINE_DEAD_DEG`` either way."""
    level_swing_end_stop: bool = _default("level_swing_end_stop")
    """Eq 16's swing-end stop on level ground (see ``swing_end_stop``)."""
    contact_on_n: float = _default("contact_on_n")
    """Pad force (N), in [0.1, 500] and at least ``contact_off_n``, above which a limb is on
    the ground."""
    contact_off_n: float = _default("contact_off_n")
    """Pad force (N), in [0, ``contact_on_n``], below which a limb is off the ground again
    (hysteresis)."""

    def __post_init__(self) -> None:
        _check("stance_s", self.stance_s, 0.2, 5.0)
        _check("swing_s", self.swing_s, 0.15, 2.0)
        _check("step_amplitude", self.step_amplitude, 0.0, 0.45)
        _check("turn", self.turn, -1.0, 1.0)
        _check("lift_elbow", self.lift_elbow, 0.0, 1.2)
        _check("lift_shoulder_roll", self.lift_shoulder_roll, 0.0, 0.8)
        _check("lift_hip_roll", self.lift_hip_roll, -0.8, 0.8)
        _check("coupling", self.coupling, 0.0, 3.0)
        _check("arm_lead", self.arm_lead, -0.3, 0.3)
        _check("arm_lead_slope", self.arm_lead_slope, 0.0, 2.0)
        _check("turn_side_gain", self.turn_side_gain, 0.0, 2.0)
        _check("turn_roll_gain", self.turn_roll_gain, -1.0, 1.0)
        _check("max_stop_s", self.max_stop_s, 0.0, 5.0)
        _check("level_max_stop_s", self.level_max_stop_s, 0.0, 5.0)
        _check("touchdown_from", self.touchdown_from, 0.0, 0.5)
        _check("fast_force", self.fast_force, 0.0, 2000.0)
        _check("hopf_rate", self.hopf_rate, 0.1, 5000.0)
        _check("ramp_s", self.ramp_s, 0.0, 30.0)
        _check("heading_gain", self.heading_gain, 0.0, 10.0)
        _check("heading_limit", self.heading_limit, 0.0, 1.0)
        _check("heading_integral_s", self.heading_integral_s, 0.0, 600.0)
        _check("heading_limit_fault", self.heading_limit_fault, 0.0, 1.0)
        _check("contact_on_n", self.contact_on_n, 0.1, 500.0)
        _check("contact_off_n", self.contact_off_n, 0.0, self.contact_on_n)
        _check("roll_reversal_deg", self.roll_reversal_deg, 0.0, 30.0)
        if 0.0 < self.roll_reversal_deg <= INCLINE_DEAD_DEG:
            raise ValueError(f"roll_reversal_deg: expected 0 (off) or more than "
                             f"{INCLINE_DEAD_DEG:g}, got {self.roll_reversal_deg!r}")  # fmt: skip


def check_values(values: dict[str, Any]) -> None:
    """``values`` (the ``values`` of a ``crawl_params.yaml``) name every field once, with a
    value of the field's type (ValueError naming the field otherwise)."""
    names = [f.name for f in fields(CrawlParams)]
    if sorted(values) != sorted(names):
        raise ValueError(f"crawl_params.yaml: expected the fields {names}, got {list(values)}")
    for f in fields(CrawlParams):
        want = bool if f.type in ("bool", bool) else float
        if type(values[f.name]) is not want:
            raise ValueError(f"crawl_params.yaml: {f.name}: expected a {want.__name__}")


def _check_file() -> None:
    """The data file names every field once, with a value of the field's type."""
    check_values(_D)


_check_file()

ARM_LEAD_STANCE_S = CrawlParams().stance_s
"""The stance duration (s) up to which the arm lead is ``CrawlParams.arm_lead``: the default
stance, at which the lead was tuned (``arm_lead_slope`` takes lead off beyond it)."""


def changed(p: CrawlParams, **changes: float | bool) -> CrawlParams:
    """``p`` with some fields changed, validated: an unknown name or a bad value raises
    ValueError naming the field."""
    known = {f.name for f in fields(CrawlParams)}
    for name in changes:
        if name not in known:
            raise ValueError(f"{name}: not a crawl parameter (CrawlParams field)")
    return replace(p, **changes)
