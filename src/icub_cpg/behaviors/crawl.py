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
* Turning (``turn`` in [-1, 1], positive = left): the inner side's rhythm is scaled down about its
  goal, through zero (stepping on the spot) to stepping backwards (turning on the spot), and the
  torso roll moves; both ramped while crawling.  The oscillators keep equal amplitudes, so the
  trot's couplings and Eq 16 act as when going straight.  Uphill the torso roll turns the robot
  the other way, so its gain follows the incline the crawler estimates from its kinematics, the
  base orientation and which limbs touch the ground (:mod:`~icub_cpg.behaviors.incline`,
  ``roll_reversal_deg``).
* Touch feedback (Eq 16) from the hand and knee pads, every control tick: at the end of
  stance a limb whose other diagonal pair is not on the ground waits (stop); a limb that lost
  contact late in stance swings now (fast); a limb that touches down in the second half of
  swing goes to stance now (fast); a limb not yet down at the end of swing waits (stop).
  A stop lasts at most ``max_stop_s``.  On level ground (estimated incline within
  ``INCLINE_DEAD_DEG`` either way) the swing-end wait is off and a stance-end stop lasts at most
  ``level_max_stop_s``.  A pad that reads no load at the start (the robot rests on all fours,
  so every limb is loaded) or none through a whole stance (a sensor fault) is distrusted until
  it reads contact again; its contact is then taken from the phase (stance = on the ground).

The inputs and their defaults are :class:`~icub_cpg.behaviors.crawl_params.CrawlParams`
(re-exported here with :func:`changed`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from icub_cpg.behaviors.crawl_dofs import (
    ARMS,
    LEGS,
    OTHER_PAIR,
    PITCH,
    PITCH_SLICE,
    SIDE_OF,
    SIDES,
    SIGN,
    SLAVE_DOF_ARRAY,
    SLAVE_LIFT,
    SLAVE_LIMB_ARRAY,
    SLAVE_LIMBS,
    START_PHASE,
    STEER_DOFS,
    TORSO_ROLL,
    TORSO_ROLL_DOFS,
)
from icub_cpg.behaviors.crawl_params import ARM_LEAD_STANCE_S, CrawlParams, changed
from icub_cpg.behaviors.incline import (
    INCLINE_DEAD_DEG,
    INCLINE_EVERY,
    INCLINE_TAU_S,
    ROLL_SCALE_MIN,
    incline_sample,
    roll_scale,
)
from icub_cpg.behaviors.loop import mp_primitive
from icub_cpg.cpg import MU_OFF, TROT, MotorPrimitives, embed
from icub_cpg.cpg.feedback import NONE, STOP, eq16_mode
from icub_cpg.robot.icub import (
    CRAWL_DOFS,
    JOINT_NAMES,
    LIMBS,
    PostureLike,
    posture_angles,
    posture_vector,
)
from icub_cpg.robot.protocol import GroundContact, Reading, Robot, find

__all__ = [
    "ARM_LEAD_STANCE_S",
    "INCLINE_DEAD_DEG",
    "PITCH",
    "ROLL_SCALE_MIN",
    "SIGN",
    "CrawlParams",
    "Crawler",
    "changed",
    "heading",
]


TURN_START_S = 3.0
"""A commanded turn starts this long (s) after crawling starts, once the gait runs ..."""
TURN_RAMP_S = 2.0
"""... and grows to its full value over this time (s)."""
TURN_STEP = 2
"""Decimals of the turn input (0.01): the steering is re-sent only on a change that big."""
SELF_CHECK_S = 0.3
"""The pads are checked for load during the first 0.3 s of a crawl, before the rhythm grows."""
_TWO_PI = 2.0 * math.pi
N_LIMBS = len(LIMBS)
NOT_SLAVED = -1
"""``slave_to`` of a DoF that follows no oscillator (Eq 15 off)."""
_INCLINE_DEAD = math.radians(INCLINE_DEAD_DEG)  # level ground up to here (level_max_stop_s)
SHOULDER_RATIO = 0.64
"""Shoulder/hip amplitude ratio used when the robot gives no kinematics; with kinematics the
coherence rule computes it (0.78 for the default posture on iCubGazeboV2_5)."""
RAMP_FLOOR = 0.05
"""Smallest share of the step amplitude during the start-up ramp: the rhythms stay on."""
MIN_AMPLITUDE = 1e-4
"""Pitch amplitude (rad) below which a limb's rhythm is switched off (``mu`` < 0)."""
LIFT_AMPLITUDE_FLOOR = 1e-3
"""Amplitude (rad) the Eq 15 gain (lift / amplitude) divides by at least: no huge gains."""
TURN_CACHE_SIZE = 4096
"""Most (turn, roll scale) entries kept of the steering computation: bounds the memory."""
EQ16_WINDOW = 0.05
"""Width (cycles) of Eq 16's end-of-stance and end-of-swing zones (the 2010 code's 0.95 A)."""
FEEDBACK_ORBIT = 0.7
"""Eq 16 acts on a limb only once its rhythm has this share of its amplitude: feedback shapes a
rhythm on its limit cycle and must not stop one that is starting."""
START_ORBIT = 0.1
"""The rhythms start on an orbit of this share of their amplitude: the output barely moves."""
START_Z = 1e-9
"""Added to each start ``z``, so that no oscillator starts exactly on its x axis."""
SIDE_SLEW_PER_S = 2.0
"""Fastest change of a side's step scale (per s): a full turn's scale reaches 0 from 1 in 0.5 s,
moving a joint target at most 0.02 amplitude per 10 ms tick."""
FD_STEP = 1e-3
"""Step (rad) of the finite differences of the coherence rule."""


def heading(quat: np.ndarray) -> float:
    """Crawling direction (rad) of a root-link quaternion (w, x, y, z); the scalar form of
    :func:`~icub_cpg.robot.icub.base_heading` (called every control tick)."""
    w, x, y, z = quat.tolist() if isinstance(quat, np.ndarray) else map(float, quat)
    return math.atan2(-(2.0 * (x * y + w * z)), -(1.0 - 2.0 * (y * y + z * z)))


Floats = tuple[float, ...]
Steering = tuple[Floats, Floats, float, Floats, tuple[float, float]]
"""What a turn input sets: the four pitch ``mu``, the Eq 15 gains, the torso roll goal (rad),
the four pitch amplitudes (rad) and the (left, right) step scales."""


def side_scales(turn: float, turn_side_gain: float) -> tuple[float, float]:
    """The (left, right) step scales at turn input ``turn`` (in [-1, 1], positive = left): the
    inner side's step is scaled by ``1 - turn_side_gain * |turn|`` (negative: that side steps
    backwards), the outer side's stays 1."""
    inner = 1.0 - turn_side_gain * abs(turn)
    return (inner, 1.0) if turn > 0 else (1.0, inner)


@lru_cache(maxsize=TURN_CACHE_SIZE)
def steering(
    amp_hip: float,
    lift: tuple[float, ...],
    turn_side_gain: float,
    turn_roll_gain: float,
    turn: float,
    roll_share: float,
    shoulder_ratio: float,
    roll0: float,
) -> Steering:
    """The amplitudes, Eq 15 gains, torso roll goal and side step scales at turn input
    ``turn`` (in [-1, 1]), for a hip amplitude ``amp_hip`` (rad), the mid-swing lifts ``lift``
    (rad, in ``SLAVE_LIFT`` order), the ``CrawlParams`` turn gains, the torso roll's gain
    scaled by ``roll_share``, the shoulder/hip amplitude ratio ``shoulder_ratio`` and the torso
    roll's posture goal ``roll0`` (rad).  The oscillators keep one amplitude on both sides (so
    the Table 1 couplings see equal amplitudes and the trot's timing holds); the turn scales
    each side's rhythmic output about its goal (:func:`side_scales`).  Pure, so memoised: the
    heading hold's turn moves on a 0.01 grid and comes back to the same values."""
    sr = shoulder_ratio  # pitch amplitudes
    amps = [sr * amp_hip, sr * amp_hip, amp_hip, amp_hip]
    mu4 = tuple(a * a if a > MIN_AMPLITUDE else MU_OFF for a in amps)
    # Eq 15 weights from the lift wanted at mid-swing: arms lift shoulder roll and elbow with
    # their shoulder pitch, legs the hip roll with their hip pitch
    gains = tuple(g / max(amps[k], LIFT_AMPLITUDE_FLOOR)
                  for g, k in zip(lift, SLAVE_LIMBS, strict=True))  # fmt: skip
    roll = roll0 + turn_roll_gain * roll_share * turn
    amps_out = tuple(math.sqrt(max(m, 0.0)) for m in mu4)
    return mu4, gains, roll, amps_out, side_scales(turn, turn_side_gain)


class Crawler:
    """The crawling manager and its CPG network; a behaviour for :func:`behaviors.loop.run`.

    ``control_dt`` is the control period (s); ``posture`` the posture the discrete DoFs hold
    and the rhythms oscillate about (a name of ``robot.icub.POSTURES`` or joint angles in rad
    by joint name)."""

    def __init__(
        self,
        params: CrawlParams | None = None,
        control_dt: float = 0.01,
        posture: PostureLike = "all_fours",
    ) -> None:
        self.params = params or CrawlParams()
        self.control_dt = control_dt
        self._posture = posture_angles(posture)  # checked here, clipped at start()
        self.dof_index = np.array([JOINT_NAMES.index(j) for j in CRAWL_DOFS])
        self.mp: MotorPrimitives | None = None
        # per-limb state (left_arm, right_arm, left_leg, right_leg) as Python lists: the
        # manager's logic runs on 4 scalars per tick, where numpy's per-call cost dominates
        self.contact = [False] * N_LIMBS
        self._stop_time = [0.0] * N_LIMBS
        self._no_contact_stance = [0.0] * N_LIMBS
        self._distrust = [False] * N_LIMBS
        self._max_force: np.ndarray | None = None
        self._sent_modes = [NONE] * N_LIMBS
        self._was_stance = [False] * N_LIMBS
        self._lifted = [False] * N_LIMBS  # has left the ground during this swing
        self._landed = [False] * N_LIMBS  # has been on the ground during this stance
        self._amp: Sequence[float] = (0.0,) * N_LIMBS  # pitch amplitudes now
        self._side_target = (1.0, 1.0)  # (left, right) step scales the turn asks for
        self.side_scale = [1.0, 1.0]
        """The (left, right) step scales now: they follow the turn's at ``SIDE_SLEW_PER_S``."""
        self.shoulder_ratio = SHOULDER_RATIO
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
        self._roll0 = 0.0  # the torso roll's posture goal (rad)
        self._inputs_of: CrawlParams | None = None  # the inputs self._lift was taken from
        self._lift: tuple[float, ...] = ()
        self._coupling_now: tuple[float, float] | None = None  # (gain, arm lead) in the network

    # ------------------------------------------------------------------ set-up
    def start(self, robot: Robot, reading: Reading) -> None:
        lo, hi = np.asarray(robot.joint_limits).T
        self.posture = posture_vector(self._posture, lo, hi)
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
        self._roll0 = float(goal0[TORSO_ROLL])
        self._t0 = reading.time
        # self-check: on all fours every limb carries load; a pad that reads none during the
        # first SELF_CHECK_S (before the rhythm has grown) is faulty
        self._max_force = np.zeros(N_LIMBS)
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
            for h, k in SIDES
        )  # fmt: skip
        self._tick = 0
        self.incline_log = []
        first = self._incline_sample(reading, [True] * N_LIMBS)
        self._incline = first if first is not None else 0.0
        self.roll_scale = self._roll_scale_for(self._incline)
        self._ramp = 0.0 if self.params.ramp_s > 0 else 1.0
        self._apply(self.params, 0.0)  # a commanded turn is eased in by _steer
        # start in trot on a small orbit (START_ORBIT): the first diagonal pair entering
        # swing, the other entering stance
        amp = self._amp  # set by _apply
        for limb, i in enumerate(PITCH):
            ph = 2 * math.pi * START_PHASE[limb]
            st["x"][i] = st["y"][i] + START_ORBIT * amp[limb] * math.cos(ph)
            st["z"][i] = START_ORBIT * amp[limb] * math.sin(ph) + START_Z

    def _coherence_ratio(self, robot: Robot) -> float:
        """Shoulder/hip amplitude ratio giving hands and knees the same stride (forward
        kinematics at the crawl's posture, finite differences)."""
        kin = getattr(robot, "kinematics", None)
        if kin is None:
            return self.shoulder_ratio
        q = self.posture.copy()
        h = FD_STEP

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
        lead = np.zeros((len(LIMBS), len(LIMBS)))
        lead[np.ix_(ARMS, LEGS)] = lead_now  # arm i receiving from leg j: i runs ahead
        lead[np.ix_(LEGS, ARMS)] = -lead_now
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
        if p is not self._inputs_of:  # what the turn does not change, once per new inputs
            self._inputs_of = p
            self._lift = tuple(getattr(p, name) for name in SLAVE_LIFT)
        mu4, gains, roll, self._amp, self._side_target = steering(
            p.step_amplitude * max(self._ramp, RAMP_FLOOR), self._lift, p.turn_side_gain,
            p.turn_roll_gain, turn, self.roll_scale, self.shoulder_ratio, self._roll0,
        )  # fmt: skip
        if steer:  # the amplitudes and Eq 15 gains do not depend on the turn
            self.mp.set_dofs(TORSO_ROLL_DOFS, goal=[roll], restart=restart)
            return
        n = len(CRAWL_DOFS)
        mu = np.full(n, MU_OFF)
        mu[PITCH_SLICE] = mu4
        gain = np.zeros(n)
        gain[SLAVE_DOF_ARRAY] = gains
        goal = self._goal0.copy()
        goal[TORSO_ROLL] = roll
        slave = np.full(n, NOT_SLAVED)
        slave[SLAVE_DOF_ARRAY] = np.array(PITCH)[SLAVE_LIMB_ARRAY]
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

    def hold_heading(self, heading_rad: float) -> None:
        """Make ``heading_rad`` (rad, the crawling direction in the world, as :func:`heading`)
        the heading hold's reference from now on (default: the heading at the start); the hold
        acts while the turn input is 0.  A planner steering the crawl calls it every tick."""
        if not math.isfinite(heading_rad):
            raise ValueError(f"heading_rad: expected a finite angle, got {heading_rad!r}")
        self._heading0 = float(heading_rad)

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
        """Start-up ramp and heading hold: re-send the parameters when they change (checked
        every control tick)."""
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
            turn = round(turn, TURN_STEP)  # re-send only on a 0.01 change
        else:  # a commanded turn is eased in once the gait runs (TURN_START_S, TURN_RAMP_S)
            ease = min(1.0, max(0.0, (t - TURN_START_S) / TURN_RAMP_S))
            turn = round(p.turn * ease, TURN_STEP)
        scale = roll_scale(self._incline, p.roll_reversal_deg)  # memoised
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
        """The torso roll's gain factor at an estimated incline (rad) (:func:`roll_scale`)."""
        return roll_scale(incline, self.params.roll_reversal_deg)

    def _incline_sample(self, reading: Reading, on: list[bool]) -> float | None:
        """One sample of the incline (rad) (:func:`~icub_cpg.behaviors.incline.incline_sample`)."""
        return incline_sample(self._kin, self._sides, reading.base_quat, reading.q, on)

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed`: the crawl DoF on ``joint`` (None for
        a joint the crawler holds at its posture without a primitive)."""
        hit = np.flatnonzero(self.dof_index == joint)
        if self.mp is None or not hit.size:
            return None
        i = int(hit[0])
        return mp_primitive(self.mp, i, float(SIGN[i]))

    def update(self, reading: Reading) -> np.ndarray:
        mp = self.mp
        assert mp is not None, "start() first"
        self._steer(reading)
        p, dt = self.params, self.control_dt
        x_rel = (self._x[PITCH_SLICE] - self._y[PITCH_SLICE]).tolist()
        z = self._z[PITCH_SLICE].tolist()
        contact = self._contacts(reading)
        believed = [False] * N_LIMBS
        # the per-limb lists, bound once (this runs every control tick)
        silent_s, distrust, was_stance = self._no_contact_stance, self._distrust, self._was_stance
        lifted, landed, stop_time = self._lifted, self._landed, self._stop_time
        for i in range(N_LIMBS):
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
        modes = [NONE] * N_LIMBS
        if p.feedback:
            late_swing = p.touchdown_from
            if abs(self._incline) > _INCLINE_DEAD:  # on a slope, up or down
                swing_end_stop, max_stop = p.swing_end_stop, p.max_stop_s
            else:
                swing_end_stop, max_stop = p.level_swing_end_stop, p.level_max_stop_s
            amp = self._amp
            for i, (ja, jb) in OTHER_PAIR.items():
                b = believed[i]
                xi, zi = x_rel[i], z[i]
                phase = math.atan2(zi, xi) / _TWO_PI % 1.0
                support = believed[ja] and believed[jb]
                m = eq16_mode(phase, b, support, b and lifted[i], not b and landed[i],
                              EQ16_WINDOW, swing_end_stop, late_swing)  # fmt: skip
                # feedback shapes a rhythm on its limit cycle; it must not stop one starting
                if math.hypot(xi, zi) < FEEDBACK_ORBIT * amp[i] or distrust[i]:
                    m = NONE  # (and a faulty pad's limb runs open loop)
                held = stop_time[i] + dt if m == STOP else 0.0
                stop_time[i] = held
                modes[i] = NONE if held > max_stop else m
        if modes != self._sent_modes:  # re-send only on a change
            mp.transition_dofs(STEER_DOFS, modes)  # the other DoFs never leave NONE
            self._sent_modes = modes
        out = mp.step()
        # steering: each side's rhythm scaled about its goal (negative: it steps backwards),
        # the scales slewed so that no joint target jumps
        side, want, step = self.side_scale, self._side_target, SIDE_SLEW_PER_S * dt
        if side[0] != want[0] or side[1] != want[1]:
            for k in (0, 1):
                side[k] += min(max(want[k] - side[k], -step), step)
        if side[0] != 1.0 or side[1] != 1.0:
            y = self._y
            for limb, i in enumerate(PITCH):
                out[i] = y[i] + side[SIDE_OF[limb]] * (out[i] - y[i])
        targets = self.posture.copy()
        targets[self.dof_index] = SIGN * out
        lg = self.log
        lg["t"].append(reading.time)
        lg["x"].append(x_rel)
        lg["z"].append(z)
        lg["mode"].append(modes)
        lg["contact"].append(contact)  # a new list every tick (_contacts)
        return targets
