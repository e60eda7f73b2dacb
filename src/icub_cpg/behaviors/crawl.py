"""Crawling: the seed's closed-loop trot on 22 DoFs (manager + generator of seed Fig. 7).

Generator: one :class:`~icub_cpg.cpg.MotorPrimitives` network over the 22 crawling DoFs.

* Hip and shoulder pitch are rhythmic, coupled by Table 1 (Eq 13), with independent swing and
  stance frequencies (Eq 14: ``omega = pi / duration``).  ``z > 0`` is swing.  Arms use the
  oscillator output directly (shoulder pitch decreasing = hand forward); legs use its negative
  (hip pitch increasing = knee forward), so that swing moves every limb forward.
* Shoulder roll, elbow (arms) and hip roll (legs) are discrete, their goals slaved to the
  limb's pitch oscillator during swing (Eq 15, ``g = g0 + w max(z, 0)``) so hands and knees
  clear the ground; ``w`` is set from the lift wanted at mid-swing.
* Everything else is discrete and holds the all-fours posture; torso roll steers.

Manager:

* Speed through the stance duration and the hip pitch amplitude (step length).  The shoulder
  amplitude follows from the hip amplitude through forward kinematics so that hands and knees
  cover the same distance (the seed's coherence rule).
* Turning (``turn`` rad, positive = left): torso roll and the left/right amplitude ratio, both
  ramped while crawling.  Uphill the torso roll turns the robot the other way (measured), so
  its gain follows the incline the crawler estimates from its kinematics, the base
  orientation and which limbs touch the ground (``roll_reversal_deg``).
* Touch feedback (Eq 16) from the hand and knee pads, every control tick: at the end of
  stance a limb whose other diagonal pair is not on the ground waits (stop); a limb that lost
  contact late in stance swings now (fast); a limb that touches down in the second half of
  swing goes to stance now (fast); a limb not yet down at the end of swing waits (stop).
  A stop lasts at most ``max_stop_s``.  On level ground (estimated incline within
  ``INCLINE_DEAD_DEG`` either way) the swing-end wait is off and a stance-end stop lasts at most
  ``level_max_stop_s``: there the wait cost distance and bought nothing.  A pad that reads
  no load at the start (the robot rests on all fours, so every limb is loaded) or none
  through a whole stance (a sensor fault) is distrusted until it reads contact again; its
  contact is then taken from the phase (stance = on the ground).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace

import numpy as np

from icub_cpg.cpg import TROT, MotorPrimitives, embed
from icub_cpg.cpg.feedback import NONE, STOP, eq16_mode
from icub_cpg.robot.icub import CRAWL_DOFS, JOINT_NAMES, LIMBS, posture_vector
from icub_cpg.robot.protocol import GroundContact, Reading, Robot, find

PITCH = (0, 4, 8, 12)  # pitch oscillators of left_arm, right_arm, left_leg, right_leg
_PS = slice(0, 13, 4)  # the same, as a slice (views instead of copies)
# Eq 15 slaves: shoulder roll and elbow of each arm, hip roll of each leg, and their limbs
_SLAVE_DOF = np.array([1, 3, 5, 7, 9, 13])
_SLAVE_LIMB = np.array([0, 0, 1, 1, 2, 3])
_SLAVE_DOF_L, _SLAVE_LIMB_L = tuple(_SLAVE_DOF.tolist()), _SLAVE_LIMB.tolist()  # plain Python
_STEER_DOFS = tuple(PITCH)
_TORSO_ROLL = CRAWL_DOFS.index("torso_roll")
_TORSO_ROLL_DOFS = (_TORSO_ROLL,)
SIGN = np.ones(len(CRAWL_DOFS))
SIGN[[8, 12]] = -1.0  # hip pitch = -x: swing (x decreasing) moves the knee forward
_OTHER_PAIR = {0: (1, 2), 1: (0, 3), 2: (0, 3), 3: (1, 2)}  # limbs of the other diagonal pair
_TWO_PI = 2.0 * math.pi


TURN_START_S = 3.0  # a commanded turn starts this long after crawling starts ...
TURN_RAMP_S = 2.0  # ... and grows to its full value over this time
SELF_CHECK_S = 0.3  # the pads are checked for load during the first 0.3 s of a crawl
INCLINE_EVERY = 25  # control ticks between two estimates of the incline (0.25 s) ...
INCLINE_TAU_S = 1.0  # ... which are low-pass filtered with this time constant
INCLINE_DEAD_DEG = 2.0  # below this estimated incline (deg) the torso roll keeps its gain:
# on the flat the estimate reads -0.3 to 1.7 deg at the start (100 seeds: the start posture
# carries the seeded joint noise) and 0.3 to 1.5 deg while crawling (seeds 0-19, 20 s)
ROLL_SCALE_MIN = -0.5  # the reversed roll's largest share (see CrawlParams.roll_reversal_deg)
_INCLINE_DEAD = math.radians(INCLINE_DEAD_DEG)  # level ground up to here (level_max_stop_s)
ARM_LEAD_STANCE_S = 0.904  # the stance duration at which the arm lead is CrawlParams.arm_lead


def heading(quat: np.ndarray) -> float:
    """Crawling direction (rad) of a root-link quaternion (w, x, y, z); the scalar form of
    :func:`~icub_cpg.robot.icub.base_heading` (called every control tick)."""
    w, x, y, z = quat.tolist() if isinstance(quat, np.ndarray) else map(float, quat)
    return math.atan2(-(2.0 * (x * y + w * z)), -(1.0 - 2.0 * (y * y + z * z)))


def _check(name: str, value: float, lo: float, hi: float) -> float:
    if not isinstance(value, int | float) or not math.isfinite(value) or not lo <= value <= hi:
        raise ValueError(f"{name}: expected a number in [{lo:g}, {hi:g}], got {value!r}")
    return float(value)


@dataclass(frozen=True)
class CrawlParams:
    """High-level inputs of the crawler (SI units, radians)."""

    stance_s: float = 0.904
    """Stance duration (s); with the step amplitude it sets the speed."""
    swing_s: float = 0.385
    """Swing duration (s); infants keep it nearly constant across speeds."""
    step_amplitude: float = 0.376
    """Hip pitch amplitude (rad): the step length."""
    turn: float = 0.0
    """Turning input (rad), positive turns left: torso roll and left/right amplitude ratio."""
    feedback: bool = True
    """Close the loop on touch (Eq 16)."""
    lift_elbow: float = 0.888
    """Extra elbow flexion at mid-swing (rad), through Eq 15."""
    lift_shoulder_roll: float = 0.222
    """Extra shoulder roll at mid-swing (rad), through Eq 15."""
    lift_hip_roll: float = -0.035
    """Hip roll at mid-swing (rad), through Eq 15.  Negative (adduction): with the knee on the
    ground and loaded, adducting the hip is what unloads and lifts it (measured in the earlier
    posture, hip pitch 0.8: -0.3 rad lifted the knee 19 mm, +0.3 rad pressed it 7 mm into the
    pad).  In the current all-fours posture the knee's arc is level (``robot.icub.POSTURES``)
    and the search kept only a trace of it."""
    coupling: float = 1.044
    """Gain on Table 1 (Eq 13)."""
    arm_lead: float = 0.189
    """Phase bias (cycles) on the arm-leg couplings: the arms' oscillators run this far ahead
    of the legs' (0: Table 1 alone); with ``arm_lead_slope``, stances longer than
    ``ARM_LEAD_STANCE_S`` (0.904 s) get less (:meth:`Crawler.arm_lead_for`)."""
    arm_lead_slope: float = 0.0
    """How much less arm lead (cycles per s) each second of stance beyond
    ``ARM_LEAD_STANCE_S`` gets (0: one lead for every speed, the default).  With one lead
    the diagonal pairs drift apart as the stance grows: 20 s runs, seeds 4-11, in trot
    (both diagonals within 0.1 cycle) at 1.0 and 1.2 s of stance: 3 and 0 of 8
    (``experiments/arm_lead_scan.py``).  The lead that holds the trot falls from 0.18 at
    0.904 s to 0.12-0.16 at 1.0 s, 0.12-0.14 at 1.1 s and 0.10-0.14 at 1.2 s (scanned at
    0.08-0.22 cycle, seeds 0-3): about 0.233 cycle per s.  With 0.233, on seeds 4-11, 6,
    7, 7, 7, 8, 8 of 8 trot at 0.95, 1.0, 1.05, 1.1, 1.15 and 1.2 s, but the hands no
    longer swing first at the longest stances: at 1.2 s, with 0.12 to 0.15 cycle of lead,
    a hand lifted up to 0.013-0.041 s after its diagonal knee on some seed (at 1.1 s with
    0.14, 0.007 s before it at the least), and the hands swinging first is one of the
    infant features the crawl must show.  So it is not the default: in this gait a trot
    at long stances and hands leading are at odds.  It is an option for a trot at slow
    speeds, sent with speed changes while crawling (:meth:`Crawler.set_params`)."""
    turn_ratio_gain: float = -0.176
    """Relative step-length change per rad of turn: left/right ratio ``1 - gain * turn``.
    Negative, so a left turn lengthens the left step: in a candidate gait of the search (gain
    0.65, no roll, ``turn = +0.3``, seeds 0-1, 30 s) a shorter left step turned the robot
    *right* (-4 and -27 deg; with -0.65: +29 and +29).  At this gait's magnitude the effect
    is within the run-to-run spread (``experiments/steering_sign.py``: +0.176 gave -13.6 and
    +7.4 deg, -0.176 gave -29.8 and +1.9); the torso roll does the steering."""
    turn_roll_gain: float = -0.737
    """Torso roll (rad) per rad of turn on level ground.  Negative: measured in this posture, a
    positive torso roll turns the robot right (``experiments/steering_sign.py``, ``turn =
    +0.3``, seeds 0-1, 30 s, no step ratio: gain +0.737 gave -62.5 and -38.6 deg, -0.737 gave
    +27.1 and +35.6).  Uphill the sign reverses (``roll_reversal_deg``)."""
    roll_reversal_deg: float = 3.8
    """Uphill incline (deg) at which the torso roll stops steering; beyond it a roll turns the
    robot the other way.  Measured with the gains above, ``turn = +0.3``, 20 s, seeds 0-3
    (``experiments/slope_steering.py``): the heading changed by +1 to +31 deg at 2 deg, -4 to
    +12 at 4, -21 to -9 at 6 and -78 to -22 at 8 deg (and +30 to +38 on the level, 30 s); a
    line through the means crosses zero at 3.8 deg.  The crawler scales the roll's gain by
    1 up to ``INCLINE_DEAD_DEG`` (2 deg) of estimated incline, then linearly down to 0 at
    this incline and on to ``ROLL_SCALE_MIN`` (-0.5), where it stays (``Crawler.roll_scale``).
    Without it the heading hold steered the wrong way on the 8 deg slope: the robot turned
    86 deg on average and climbed 0.51 m in 20 s (seeds 0-19, ``experiments/feedback_rules.py``).
    With it: 1.31 m, 8 deg (no falls); with -1 instead of -0.5 (and a 1.5 deg dead zone,
    sampled every 0.1 s), 1.32 m but 34 deg and 1 fall of 20 (too much authority: the hold
    overshoots).  On seeds 20-39, not used to choose:
    1.30 m, 8 deg, no falls.  Downhill (-4 and -8 deg) the roll keeps its level sign.  0
    disables the schedule."""
    ramp_s: float = 0.0
    """Time (s) over which the step amplitude grows from 0 when crawling starts.  Without it
    a crawl with a 0.8 s stance fell at 2.1 and 2.2 s (seeds 0, 1); with 3 s both ran 20 s.
    (As the default, 3 s made the 60 s heading, the turns and the touch faults worse.)"""
    heading_gain: float = 0.524
    """With ``turn = 0``: turn input per rad of heading error (heading hold); 0 disables.
    The gait drifts right by itself: without the hold the heading changed by -34 to -100 deg
    in 60 s (seeds 4-7).  A proportional hold alone (limit 0.131) left -8 to -31 deg after
    60 s on seeds 0-7 (2 of 8 within 10 deg); with the integral and the limits below, all
    12 seeds 0-11 ended within 10 deg (-4.2 to +9.3), with the diagonals within 0.1 cycle in
    9 of 12 (``experiments/heading_hold.py``; heading change averaged over the last gait
    cycle, see :func:`~icub_cpg.analysis.gait.summarize`).  Those figures are from
    ``hopf_rate`` 50 and ``max_stop_s`` 0.15; with ``hopf_rate`` 33 and both stops capped
    at 0.08 s the 12 seeds ended within -3.5 to +4.6 deg, never more than 11 deg off during
    the run, the diagonals within 0.05-0.08 cycle; with the current level-ground stops
    (``level_max_stop_s``) within -3.8 to +4.9 deg, never more than 12 deg off, the
    diagonals within 0.05-0.09 cycle."""
    heading_integral_s: float = 15.0
    """Integral time (s) of the heading hold (0: proportional only).  The integral learns the
    input that cancels the gait's steady drift, which a proportional hold meets only with a
    standing error; the integral term alone is held within ``heading_limit``."""
    heading_limit: float = 0.25
    """Largest turn input (rad) the heading loop may use.  It must exceed the input that
    cancels the gait's own drift (about 0.13, from constant-turn runs)."""
    heading_limit_fault: float = 0.131
    """The limit while a touch pad is distrusted (a sensor fault), when the hold also drops
    its integral.  With one limb running open loop, harder steering tipped the robot over:
    the integral hold at 0.25 fell in 3 of 8 ``--touch-fault`` runs (30 s, each limb, seeds
    0-1; measured with ``max_stop_s`` 0.4), the proportional hold at 0.131 in none."""
    heading_restart: bool = False
    """True: each heading correction is a new discrete movement of the torso roll (Eq 3's go
    command restarts, so corrections lag); False: the goal moves without a restart."""
    swing_end_stop: bool = True
    """Eq 16's swing-to-stance stop: a limb not yet down at the end of swing waits; on
    slopes (on level ground: ``level_swing_end_stop``).  Measured with the rule everywhere,
    with ``hopf_rate`` 50: without
    it (10 seeds, 20 s; ``experiments/feedback_rules.py``) the flat distance rose from 1.95
    to 2.06 m and the 8 deg climb from 0.40 to 0.43 m, but 1 of the 10 slope runs fell."""
    fast_force: float = 200.0
    """``F`` of Eq 16's fast transition (``u = -sign(z) F``): how hard a touch event pushes
    the oscillator into the next phase.  With 70 (10 seeds, 20 s;
    ``experiments/feedback_rules.py``) the flat distance rose from 1.95 to 2.16 m, after a
    3 N s push from 1.92 to 2.13 m (open loop: 2.32 and 2.30), the 8 deg climb from 0.40 to
    0.56 m; but the diagonals drifted 0.10-0.23 cycle apart, beyond 0.1 on 11 of the 12
    seeds (60 s, seeds 0-11), and
    ``turn = +0.3`` turned right (-24 and -0.8 deg in 30 s, seeds 0-1)."""
    touchdown_from: float = 0.25
    """Phase (cycles; swing is [0, 0.5)) from which a touchdown ends the swing at once (Eq 16
    fast transition into stance).  The fast transition pushes ``z`` across zero at the
    current ``x``; at mid-swing ``x - y`` is near 0, so it leaves the oscillator near its
    centre.  The knees, barely lifted, "touch down" at 0.25-0.29 in about half their swings,
    which shrinks the leg rhythm to 4-25 % of its amplitude each time (seeds 0-1, 20 s).
    Starting the zone later removes that and speeds the crawl up, but loses the trot: the
    collapses are what keep the legs in step with the arms.  60 s, seeds 0-7
    (``experiments/heading_hold.py``): 0.27, 0.28, 0.3 and 0.32 ran at 0.123-0.138 m/s
    (0.25: 0.103) with the diagonals 0.06-0.31 cycle apart, beyond 0.1 in 5 to 8 of the 8
    seeds (0.25: 2 of 8, 0.104 and 0.214).  With 0.3 (10 seeds, 20 s;
    ``experiments/feedback_rules.py``) the flat distance rose from 1.95 to 2.51 m (open loop
    2.32), the 8 deg climb from 0.40 to 0.85 m, after a 3 N s push from 1.92 to 2.49 m (open
    loop 2.30), no falls."""
    hopf_rate: float = 33.0
    """``a`` of Eqs 9-10 (1/(rad^2 s)): how fast a limb's rhythm returns to its amplitude
    after a perturbation, at the rate ``a m`` (``m`` = amplitude squared, rad^2), and so how
    far the Table 1 couplings and Eq 16's transitions can move it.  With the network's
    default 50, the feedback gait covered less ground than the open loop (10 seeds, 20 s,
    ``experiments/feedback_rules.py``: 1.95 vs 2.32 m on the flat, 1.92 vs 2.30 m after a
    3 N s push) and its diagonals left 0.1 cycle in 3 of 12 60 s runs
    (``experiments/heading_hold.py``); the open loop's extra distance came from leaving the
    trot.  With 33 (and ``max_stop_s`` 0.08 everywhere, the swing-end stop on) feedback
    and open loop both trot and cover about the same (2.06 vs 2.02 m flat, 2.05 vs 2.03 m
    pushed), the diagonals stay within 0.08 cycle on all 12 seeds and the heading within
    4.6 deg; with the level-ground stops the feedback goes further (``level_max_stop_s``).
    Below about 28 the crawl falls (27: 2 of 10 flat runs); 30 and 33 measured alike."""
    max_stop_s: float = 0.08
    """Longest an Eq 16 stop may hold a limb (s) on slopes (on level ground:
    ``level_max_stop_s``).  The figures below are from runs with one cap everywhere and
    the swing-end stop on.  Longer waits stretch the stances they hold, and the
    touch-measured stance follows the command less, so speed tracks the commanded stance
    less.  Speed sweep (``make report``, 20 runs), Pearson r of speed vs touch-measured
    stance: with ``hopf_rate`` 50, 0.4 gave -0.85 and 0.15 gave -0.91; with ``hopf_rate``
    30, 0.15 gave -0.82, 0.08 -0.92 and 0 (no stop at all) -0.97.  The price is the climb:
    with ``hopf_rate`` 50 on the 8 deg slope (10 seeds, 20 s) 0.59 m with 0.4, 0.40 m with
    0.15 (open loop: -0.74 m); almost all of it is the end-of-swing wait (that wait alone at
    0.4 climbed 0.59 m, but one flat run of 10 fell and r was -0.88).  With the level-ground
    stops (no swing-end wait, stance-end stops up to 0.2 s) r is -0.96."""
    level_max_stop_s: float = 0.2
    """``max_stop_s`` on level ground, where the estimated incline is within
    ``INCLINE_DEAD_DEG`` (2 deg) either way, with the swing-end stop off there
    (``level_swing_end_stop``).  On the level the swing-end stop waits for hands that land
    within a few hundredths of a second anyway: it held the arms 1.6-1.8 % of the time
    (about 20 ms per arm and cycle), the stance-end stop 0.1-0.7 % (seeds 0-3, 20 s), and
    it bought nothing there: with both stops capped at 0.08 s feedback and open loop covered
    the same (seeds 0-19, 20 s: +0.05 +- 0.04 m flat, +0.03 +- 0.04 m after a 3 N s push).
    Without the swing-end stop the stance-end stop alone must hold the trot: capped at
    0.08 s the diagonals left 0.1 cycle in 1 of 12 60 s runs (0.13), at 0.12 s in 2 (0.18,
    0.12), at 0.2 s in none (0.05-0.09; ``experiments/heading_hold.py``, seeds 0-11).  With
    0.2 the feedback goes further than the open loop, flat and pushed: +0.093 +- 0.018 m
    and +0.066 +- 0.015 m, ahead on 18 and 17 of 20 (seeds 0-19); on seeds 20-39, not used
    to choose, +0.094 +- 0.039 and +0.060 +- 0.023 m, ahead on 14 and 16.  On slopes both
    stops stay as ``max_stop_s`` and ``swing_end_stop`` set them.  Uphill without the
    swing-end stop 4 of 20 climbs (seeds 20-39) turned 40-75 deg and one fell; with a 0.2 s
    cap, one of 40 fell.  Down an 8 deg slope the level-ground stops fell in 2 of 6 runs
    (seeds 0-5, 20 s), the slope stops in none."""
    level_swing_end_stop: bool = False
    """Eq 16's swing-end stop on level ground (see ``level_max_stop_s``)."""
    contact_on_n: float = 10.0
    """Pad force (N) above which a limb is on the ground."""
    contact_off_n: float = 5.0
    """Pad force (N) below which a limb is off the ground again (hysteresis)."""

    def __post_init__(self) -> None:
        _check("stance_s", self.stance_s, 0.2, 5.0)
        _check("swing_s", self.swing_s, 0.15, 2.0)
        _check("step_amplitude", self.step_amplitude, 0.0, 0.45)
        _check("turn", self.turn, -0.5, 0.5)
        _check("lift_elbow", self.lift_elbow, 0.0, 1.2)
        _check("lift_shoulder_roll", self.lift_shoulder_roll, 0.0, 0.8)
        _check("lift_hip_roll", self.lift_hip_roll, -0.8, 0.8)
        _check("coupling", self.coupling, 0.0, 3.0)
        _check("arm_lead", self.arm_lead, -0.3, 0.3)
        _check("arm_lead_slope", self.arm_lead_slope, 0.0, 2.0)
        _check("turn_ratio_gain", self.turn_ratio_gain, -1.9, 1.9)
        _check("turn_roll_gain", self.turn_roll_gain, -2.0, 2.0)
        _check("max_stop_s", self.max_stop_s, 0.0, 5.0)
        _check("level_max_stop_s", self.level_max_stop_s, 0.0, 5.0)
        _check("touchdown_from", self.touchdown_from, 0.0, 0.5)
        _check("fast_force", self.fast_force, 0.0, 2000.0)
        _check("hopf_rate", self.hopf_rate, 0.1, 5000.0)
        _check("ramp_s", self.ramp_s, 0.0, 30.0)
        _check("heading_gain", self.heading_gain, 0.0, 5.0)
        _check("heading_limit", self.heading_limit, 0.0, 0.5)
        _check("heading_integral_s", self.heading_integral_s, 0.0, 600.0)
        _check("heading_limit_fault", self.heading_limit_fault, 0.0, 0.5)
        _check("contact_on_n", self.contact_on_n, 0.1, 500.0)
        _check("contact_off_n", self.contact_off_n, 0.0, self.contact_on_n)
        _check("roll_reversal_deg", self.roll_reversal_deg, 0.0, 30.0)
        if 0.0 < self.roll_reversal_deg <= INCLINE_DEAD_DEG:
            raise ValueError(f"roll_reversal_deg: expected 0 (off) or more than "
                             f"{INCLINE_DEAD_DEG:g}, got {self.roll_reversal_deg!r}")  # fmt: skip


def changed(p: CrawlParams, **changes: float | bool) -> CrawlParams:
    """``p`` with some fields changed, validated: an unknown name or a bad value raises
    ValueError naming the field."""
    known = {f.name for f in fields(CrawlParams)}
    for name in changes:
        if name not in known:
            raise ValueError(f"{name}: not a crawl parameter (CrawlParams field)")
    return replace(p, **changes)


class Crawler:
    """The crawling manager and its CPG network; a behaviour for :func:`behaviors.loop.run`."""

    def __init__(self, params: CrawlParams | None = None, control_dt: float = 0.01) -> None:
        self.params = params or CrawlParams()
        self.control_dt = control_dt
        self.dof_index = np.array([JOINT_NAMES.index(j) for j in CRAWL_DOFS])
        self.mp: MotorPrimitives | None = None
        # per-limb state (left_arm, right_arm, left_leg, right_leg) as Python lists: the
        # manager's logic runs on 4 scalars per tick, where numpy's per-call cost dominates
        self.contact = [False] * 4
        self._stop_time = [0.0] * 4
        self._no_contact_stance = [0.0] * 4
        self._distrust = [False] * 4
        self._max_force: np.ndarray | None = None
        self._sent_modes = [NONE] * 4
        self._was_stance = [False] * 4
        self._lifted = [False] * 4  # has left the ground during this swing
        self._landed = [False] * 4  # has been on the ground during this stance
        self._amp: Sequence[float] = (0.0,) * 4  # pitch amplitudes now
        self.shoulder_ratio = 0.64
        self.log: dict[str, list] = {"t": [], "x": [], "z": [], "mode": [], "contact": []}
        self._t0: float | None = None
        self._heading0: float | None = None
        self._ramp = 1.0
        self._turn_now = 0.0
        self._kin = None
        self._sides: tuple | None = None
        self._incline = 0.0  # estimated uphill incline of the ground (rad)
        self.roll_scale = 1.0
        """The torso roll's share of the steering now (1 on level ground; see
        ``CrawlParams.roll_reversal_deg``)."""
        self.incline_log: list[tuple[float, float]] = []  # (time s, estimated incline deg)
        self._tick = 0
        self._scale_key: tuple[float, float] | None = None  # (incline, reversal) of _scale
        self._scale = 1.0
        self._steer_key: tuple | None = None  # (params, ramp) of _steer_consts
        self._steer_consts: tuple = ()
        self._turn_cache: dict[tuple[float, float], tuple] = {}  # see _apply
        self._coupling_now: tuple[float, float] | None = None  # (gain, arm lead) in the network

    # ------------------------------------------------------------------ set-up
    def start(self, robot: Robot, reading: Reading) -> None:
        lo, hi = np.asarray(robot.joint_limits).T
        self.posture = posture_vector("all_fours", lo, hi)
        self.shoulder_ratio = self._coherence_ratio(robot)
        n = len(CRAWL_DOFS)
        coupling, phase = self._couplings(self.params)
        mp = MotorPrimitives(n=n, dt=self.control_dt, coupling=coupling, coupling_phase=phase)
        goal0 = SIGN * self.posture[self.dof_index]
        q = SIGN * reading.q[self.dof_index]
        st = mp.state
        st["x"][:] = q
        st["y"][:] = q
        mp.set(goal=goal0)
        self.mp = mp
        self._x, self._y, self._z = st["x"], st["y"], st["z"]  # views of the state
        self._goal0 = goal0
        self._steer_key = self._scale_key = None  # new goal, ratio and estimate
        self._t0 = reading.time
        # self-check: on all fours every limb carries load; a pad that reads none during the
        # first SELF_CHECK_S (before the rhythm has grown) is faulty
        self._max_force = np.zeros(4)
        self.faulty_at_start: list[str] = []
        self._heading0 = heading(reading.base_quat) if reading.base_quat is not None else None
        self._err_int = 0.0  # time integral of the heading error (rad s)
        # the crawl starts on all fours: every limb is on the ground, both sides give a sample
        self._kin = getattr(robot, "kinematics", None)
        ground = find(robot, GroundContact)
        points = ground.ground_points if ground is not None else None
        # (hand frame, point, knee frame, point) of each side, for the incline estimate
        self._sides = None if not points else tuple(
            (points[LIMBS[h]][0], np.array(points[LIMBS[h]][1]),
             points[LIMBS[k]][0], np.array(points[LIMBS[k]][1]))
            for h, k in ((0, 2), (1, 3))
        )  # fmt: skip
        self._tick = 0
        self.incline_log = []
        first = self._incline_sample(reading, [True] * 4)
        self._incline = first if first is not None else 0.0
        self.roll_scale = self._roll_scale_for(self._incline)
        self._ramp = 0.0 if self.params.ramp_s > 0 else 1.0
        self._apply(self.params, 0.0)  # a commanded turn is eased in by _steer
        # start in trot on a small orbit (10 % of the amplitude, so the output barely moves):
        # left arm / right leg entering swing, the other diagonal pair entering stance
        amp = self._amp  # set by _apply
        for limb, i in enumerate(PITCH):
            ph = 2 * math.pi * (0.0, 0.5, 0.5, 0.0)[limb]
            st["x"][i] = st["y"][i] + 0.1 * amp[limb] * math.cos(ph)
            st["z"][i] = 0.1 * amp[limb] * math.sin(ph) + 1e-9

    def _coherence_ratio(self, robot: Robot) -> float:
        """Shoulder/hip amplitude ratio giving hands and knees the same stride (forward
        kinematics at the all-fours posture, finite differences)."""
        kin = getattr(robot, "kinematics", None)
        if kin is None:
            return self.shoulder_ratio
        q = self.posture.copy()
        h = 1e-3

        def stride(joint: str, frame: str) -> float:
            j = JOINT_NAMES.index(joint)
            qa, qb = q.copy(), q.copy()
            qa[j] -= h
            qb[j] += h
            return float(np.linalg.norm(kin.point(qb, frame) - kin.point(qa, frame)) / (2 * h))

        knee = stride("l_hip_pitch", "l_lower_leg")
        hand = stride("l_shoulder_pitch", "l_hand")
        return knee / hand

    @staticmethod
    def arm_lead_for(p: CrawlParams) -> float:
        """The arm lead (cycles) used at ``p.stance_s`` (see ``CrawlParams.arm_lead_slope``)."""
        return p.arm_lead - p.arm_lead_slope * max(0.0, p.stance_s - ARM_LEAD_STANCE_S)

    def _couplings(self, p: CrawlParams) -> tuple[np.ndarray, np.ndarray]:
        """Table 1 with ``p.coupling`` and the arm-leg phase bias, embedded in the network."""
        n = len(CRAWL_DOFS)
        lead_now = self.arm_lead_for(p)
        lead = np.zeros((4, 4))
        lead[:2, 2:] = lead_now  # arm i receiving from leg j: i runs ahead
        lead[2:, :2] = -lead_now
        self._coupling_now = (p.coupling, lead_now)
        return embed(TROT, PITCH, n, gain=p.coupling), embed(lead, PITCH, n)

    def set_params(self, params: CrawlParams) -> None:
        """Change the high-level inputs while crawling (speed, turn, ...); smooth by design
        (amplitudes and goals move through the primitives' own dynamics)."""
        if (params.coupling, self.arm_lead_for(params)) != self._coupling_now:
            assert self.mp is not None, "start() first"
            coupling, phase = self._couplings(params)
            self.mp.set(coupling=coupling, coupling_phase=phase)
        self._apply(params)

    def _apply(
        self, p: CrawlParams, turn: float | None = None, restart: bool = True, steer: bool = False
    ) -> None:
        """Send the parameters for inputs ``p`` and turn input ``turn`` (default ``p.turn``);
        ``restart=False`` moves changed goals (the torso roll) without a new Eq 3 go command.
        ``steer=True``: only the turn changed, so only what it changes is sent (amplitudes,
        Eq 15 gains, torso roll goal)."""
        assert self.mp is not None
        self.params = p
        turn = p.turn if turn is None else turn
        self._turn_now = turn
        # what does not change with the turn (plain Python: on ~60 % of ticks the heading
        # hold re-sends the amplitudes)
        key = (p, self._ramp)
        if key != self._steer_key:
            # Eq 15 weights from the lift wanted at mid-swing: arms lift shoulder roll and
            # elbow with their shoulder pitch, legs the hip roll with their hip pitch
            lift = [p.lift_shoulder_roll, p.lift_elbow] * 2 + [p.lift_hip_roll] * 2
            self._steer_consts = (p.step_amplitude * max(self._ramp, 0.05), lift,
                                  float(self._goal0[_TORSO_ROLL]))  # fmt: skip
            self._steer_key = key
            self._turn_cache = {}
        # the heading hold's turn moves on a 0.01 rad grid: each (turn, roll scale) is
        # computed once
        found = self._turn_cache.get((turn, self.roll_scale))
        if found is None:
            amp_hip, lift, roll0 = self._steer_consts
            ratio = 1.0 - p.turn_ratio_gain * turn  # left / right step-length ratio
            left, right = 2.0 * ratio / (1.0 + ratio), 2.0 / (1.0 + ratio)
            sr = self.shoulder_ratio  # pitch amplitudes
            amps = [sr * left * amp_hip, sr * right * amp_hip, left * amp_hip, right * amp_hip]
            mu4 = tuple(a * a if a > 1e-4 else -1.0 for a in amps)
            gains = tuple(g / max(amps[k], 1e-3) for g, k in zip(lift, _SLAVE_LIMB_L, strict=True))
            roll = roll0 + p.turn_roll_gain * self.roll_scale * turn
            found = (mu4, gains, roll, tuple(math.sqrt(max(m, 0.0)) for m in mu4))
            if len(self._turn_cache) < 4096:
                self._turn_cache[turn, self.roll_scale] = found
        mu4, gains, roll, self._amp = found
        if steer:
            self.mp.set_dofs(_STEER_DOFS, mu=mu4)
            self.mp.set_dofs(_SLAVE_DOF_L, slave_gain=gains)
            self.mp.set_dofs(_TORSO_ROLL_DOFS, goal=[roll], restart=restart)
            return
        n = len(CRAWL_DOFS)
        mu = np.full(n, -1.0)
        mu[_PS] = mu4
        gain = np.zeros(n)
        gain[_SLAVE_DOF] = gains
        goal = self._goal0.copy()
        goal[_TORSO_ROLL] = roll
        slave = np.full(n, -1)
        slave[_SLAVE_DOF] = np.array(PITCH)[_SLAVE_LIMB]
        self.mp.set(
            mu=mu,
            omega_swing=math.pi / p.swing_s,
            omega_stance=math.pi / p.stance_s,
            slave_to=slave,
            slave_gain=gain,
            goal=goal,
            restart=restart,
            F=p.fast_force,
            a=p.hopf_rate,
        )

    def with_changes(self, **changes: float | bool) -> CrawlParams:
        """The current parameters with some changed (validated: an unknown name or a bad
        value raises ValueError naming the field)."""
        return changed(self.params, **changes)

    # ------------------------------------------------------------------ control
    def _contacts(self, reading: Reading) -> np.ndarray:
        p = self.params
        f = [reading.touch.get(limb, 0.0) for limb in LIMBS]
        if self._max_force is not None:
            self._max_force = np.maximum(self._max_force, f)
            if reading.time - (self._t0 or 0.0) >= SELF_CHECK_S:
                self._distrust = (self._max_force < p.contact_on_n).tolist()
                self.faulty_at_start = [lb for lb, bad in zip(LIMBS, self._distrust, strict=True)
                                        if bad]  # fmt: skip
                self._max_force = None
        on, off = p.contact_on_n, p.contact_off_n
        self.contact = [fi > off if c else fi > on for fi, c in zip(f, self.contact, strict=True)]
        return self.contact

    def _steer(self, reading: Reading) -> None:
        """Start-up ramp and heading hold: re-send the parameters when they change (every
        tick; steering at 20 Hz instead made the 60 s heading and the left-leg fault worse)."""
        p = self.params
        t = reading.time - (self._t0 or 0.0)
        ramp = min(1.0, t / p.ramp_s) if p.ramp_s > 0 else 1.0
        if p.turn == 0.0 and p.heading_gain > 0 and self._heading0 is not None:
            err = heading(reading.base_quat) - self._heading0
            err = (err + math.pi) % (2 * math.pi) - math.pi
            fault = any(self._distrust)
            limit = p.heading_limit_fault if fault else p.heading_limit
            u = -p.heading_gain * err
            if p.heading_integral_s > 0 and not fault:
                # the integral term alone is held within the limit (anti-windup)
                k_int = p.heading_gain / p.heading_integral_s
                self._err_int += err * self.control_dt
                self._err_int = min(max(self._err_int, -limit / k_int), limit / k_int)
                u -= k_int * self._err_int
            turn = min(max(u, -limit), limit)
            turn = round(turn, 2)  # re-send only on a 0.01 rad change
        else:  # a commanded turn is eased in once the gait runs (TURN_START_S, TURN_RAMP_S)
            ease = min(1.0, max(0.0, (t - TURN_START_S) / TURN_RAMP_S))
            turn = round(p.turn * ease, 2)
        key = (self._incline, p.roll_reversal_deg)  # the estimate changes every 25 ticks
        if key != self._scale_key:
            self._scale_key, self._scale = key, self._roll_scale_for(self._incline)
        scale = self._scale
        if ramp != self._ramp:
            self._ramp = ramp
            self.roll_scale = scale
            self._apply(p, self._turn_now)
        elif turn != self._turn_now or scale != self.roll_scale:
            # steering: torso roll goal (no restart) and amplitudes
            self.roll_scale = scale
            self._apply(p, turn, restart=p.heading_restart, steer=True)

    @property
    def incline_deg(self) -> float:
        """The estimated uphill incline (deg) of the ground along the crawling direction."""
        return math.degrees(self._incline)

    def _roll_scale_for(self, incline: float) -> float:
        """The torso roll's gain factor at an estimated incline (rad), in steps of 0.05."""
        zero = self.params.roll_reversal_deg
        deg = math.degrees(incline)
        if zero <= 0.0 or deg <= INCLINE_DEAD_DEG:
            return 1.0
        s = max(ROLL_SCALE_MIN, 1.0 - (deg - INCLINE_DEAD_DEG) / (zero - INCLINE_DEAD_DEG))
        return round(s * 20.0) / 20.0

    def _incline_sample(self, reading: Reading, on: list[bool]) -> float | None:
        """Incline (rad, uphill positive) of the lines from knee to hand, along the crawling
        direction, averaged over both sides, when all four limbs are on the ground (``on``, in
        LIMBS order); None otherwise or without kinematics or base orientation.  (From one side
        alone, a 40 N s push read 13 deg on the flat: a tipping limb is not on its ground point.)"""
        kin, quat, sides = self._kin, reading.base_quat, self._sides
        if kin is None or sides is None or quat is None or not all(on):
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
        for fh, oh, fk, ok in sides:
            v = kin.point(reading.q, fh, oh) - kin.point(reading.q, fk, ok)
            vx, vy, vz = v.tolist()
            wx = r0[0] * vx + r0[1] * vy + r0[2] * vz
            wy = r1[0] * vx + r1[1] * vy + r1[2] * vz
            wz = r2[0] * vx + r2[1] * vy + r2[2] * vz
            samples.append(math.atan2(wz, wx * fx + wy * fy))
        return sum(samples) / len(samples) if samples else None

    def update(self, reading: Reading) -> np.ndarray:
        mp = self.mp
        assert mp is not None, "start() first"
        self._steer(reading)
        p, dt = self.params, self.control_dt
        x_rel = (self._x[_PS] - self._y[_PS]).tolist()
        z = self._z[_PS].tolist()
        contact = self._contacts(reading)
        believed = [False] * 4
        # the per-limb lists, bound once (this runs every control tick)
        silent_s, distrust, was_stance = self._no_contact_stance, self._distrust, self._was_stance
        lifted, landed, stop_time = self._lifted, self._landed, self._stop_time
        for i in range(4):
            stance = z[i] < 0.0
            c = contact[i]
            # a pad silent through a whole stance is distrusted until it reads contact again
            silent = silent_s[i] + dt if stance and not c else 0.0
            silent_s[i] = silent
            distrust[i] = (distrust[i] or silent > p.stance_s) and not c
            b = stance if distrust[i] else c
            believed[i] = b
            new_phase = stance != was_stance[i]
            was_stance[i] = stance
            lifted[i] = (lifted[i] and not new_phase) or (not stance and not b)
            landed[i] = (landed[i] and not new_phase) or (stance and b)
        self._tick += 1
        if self._tick % INCLINE_EVERY == 0 and p.roll_reversal_deg > 0.0:
            sample = self._incline_sample(reading, believed)
            if sample is not None:  # low-pass: the trunk rocks within each gait cycle
                k = min(1.0, INCLINE_EVERY * dt / INCLINE_TAU_S)
                self._incline += (sample - self._incline) * k
                self.incline_log.append((reading.time, math.degrees(self._incline)))
        modes = [NONE] * 4
        if p.feedback:
            late_swing = p.touchdown_from
            if abs(self._incline) > _INCLINE_DEAD:  # on a slope, up or down
                swing_end_stop, max_stop = p.swing_end_stop, p.max_stop_s
            else:
                swing_end_stop, max_stop = p.level_swing_end_stop, p.level_max_stop_s
            amp = self._amp
            for i, (ja, jb) in _OTHER_PAIR.items():
                b = believed[i]
                xi, zi = x_rel[i], z[i]
                phase = math.atan2(zi, xi) / _TWO_PI % 1.0
                support = believed[ja] and believed[jb]
                m = eq16_mode(phase, b, support, b and lifted[i], not b and landed[i], 0.05,
                              swing_end_stop, late_swing)  # fmt: skip
                # feedback shapes a rhythm on its limit cycle; it must not stop one starting
                if math.hypot(xi, zi) < 0.7 * amp[i] or distrust[i]:
                    m = NONE  # (and a faulty pad's limb runs open loop)
                held = stop_time[i] + dt if m == STOP else 0.0
                stop_time[i] = held
                modes[i] = NONE if held > max_stop else m
        if modes != self._sent_modes:  # re-send only on a change
            mp.transition_dofs(_STEER_DOFS, modes)  # the other DoFs never leave NONE
            self._sent_modes = modes
        out = mp.step()
        targets = self.posture.copy()
        targets[self.dof_index] = SIGN * out
        lg = self.log
        lg["t"].append(reading.time)
        lg["x"].append(x_rel)
        lg["z"].append(z)
        lg["mode"].append(modes)
        lg["contact"].append(contact)  # a new list every tick (_contacts)
        return targets
