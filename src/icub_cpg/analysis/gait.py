"""Gait measurements from what a body senses: touch forces and the base pose.

Nothing here reads the oscillators: a limb is in stance while its touch force says so
(hysteresis ``on_n`` / ``off_n``; contacts or gaps shorter than ``min_s`` are merged away),
and distance and heading come from the base pose.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from icub_cpg.robot.icub import DIAGONALS, base_heading

LIMBS = ("left_arm", "right_arm", "left_leg", "right_leg")


def contacts(force: np.ndarray, on_n: float = 10.0, off_n: float = 5.0) -> np.ndarray:
    """Boolean stance signal per sample from touch forces (hysteresis), same shape."""
    f = np.asarray(force, float)
    out = np.zeros(f.shape, bool)
    state = f[0] > on_n
    for k in range(len(f)):
        state = np.where(state, f[k] > off_n, f[k] > on_n)
        out[k] = state
    return out


def _runs(flag: np.ndarray) -> list[tuple[int, int, bool]]:
    """(start, stop, value) of the constant runs of a boolean signal."""
    edges = np.nonzero(np.diff(flag.astype(int)))[0] + 1
    bounds = [0, *edges.tolist(), len(flag)]
    return [(a, b, bool(flag[a])) for a, b in itertools.pairwise(bounds)]


def clean(flag: np.ndarray, min_samples: int) -> np.ndarray:
    """Merge runs shorter than ``min_samples`` into their neighbours (contact chatter)."""
    f = flag.copy()
    changed = True
    while changed:
        changed = False
        runs = _runs(f)
        for i, (a, b, v) in enumerate(runs):
            if b - a < min_samples and 0 < i < len(runs) - 1:
                f[a:b] = not v
                changed = True
                break
    return f


@dataclass(frozen=True)
class LimbGait:
    """One limb's stance/swing timing from its touch signal."""

    duty_factor: float
    stance_s: float
    swing_s: float
    touchdowns: np.ndarray  # times (s)
    liftoffs: np.ndarray  # times (s)


def limb_gait(t: np.ndarray, stance: np.ndarray) -> LimbGait:
    """Timing of one limb; complete phases only (the partial first and last are dropped)."""
    runs = _runs(stance)[1:-1]
    st = [t[b - 1] - t[a] + (t[1] - t[0]) for a, b, v in runs if v]
    sw = [t[b - 1] - t[a] + (t[1] - t[0]) for a, b, v in runs if not v]
    td = np.array([t[a] for a, _, v in runs if v])
    lo = np.array([t[a] for a, _, v in runs if not v])
    if len(td) >= 2:  # duty factor over whole cycles, touchdown to touchdown
        i0, i1 = np.searchsorted(t, td[0]), np.searchsorted(t, td[-1])
        duty = float(np.mean(stance[i0:i1]))
    else:
        duty = float(np.mean(stance))
    return LimbGait(
        duty_factor=duty,
        stance_s=float(np.mean(st)) if st else math.nan,
        swing_s=float(np.mean(sw)) if sw else math.nan,
        touchdowns=td,
        liftoffs=lo,
    )


def circular_mean(cycles: np.ndarray) -> float:
    """Mean of phases in cycles, in [0, 1)."""
    c = np.asarray(cycles, float)
    if c.size == 0:
        return math.nan
    return float(np.angle(np.mean(np.exp(2j * np.pi * c))) / (2 * np.pi) % 1.0)


def lag_cycles(events: np.ndarray, reference: np.ndarray) -> float:
    """Mean lag of ``events`` behind the preceding ``reference`` events, in cycles [0, 1)."""
    if len(reference) < 2 or len(events) == 0:
        return math.nan
    lags = []
    for e in events:
        k = np.searchsorted(reference, e, side="right") - 1
        if 0 <= k < len(reference) - 1:
            period = reference[k + 1] - reference[k]
            lags.append((e - reference[k]) / period)
    return circular_mean(np.array(lags))


def phase_apart(phase: dict[str, float | None], a: str, b: str) -> float | None:
    """How far apart (cycles, 0-0.5) limbs ``a`` and ``b`` touch down, from
    :attr:`GaitSummary.phase`; None when either phase is unknown."""
    pa, pb = phase.get(a), phase.get(b)
    if pa is None or pb is None or not (math.isfinite(pa) and math.isfinite(pb)):
        return None
    d = (pa - pb) % 1.0
    return min(d, 1.0 - d)


def diagonal_gaps(phase: dict[str, float | None]) -> list[float | None]:
    """:func:`phase_apart` of both diagonal pairs (:data:`DIAGONALS`), in that order."""
    return [phase_apart(phase, a, b) for a, b in DIAGONALS]


def cycle_heading(h: np.ndarray, n: int) -> float:
    """The heading (rad) at the end of an unwrapped heading series ``h`` with its within-cycle
    swing removed: the mean over the last cycle of ``n`` samples, moved forward by half a
    cycle at the rate between the last two cycles' means (exact for a steady turn plus any
    swing of period ``n``).  Falls back to the last sample with fewer than ``2 n`` samples or
    ``n < 2``."""
    h = np.asarray(h, float)
    if n < 2 or len(h) < 2 * n:
        return float(h[-1])
    last, prev = float(np.mean(h[-n:])), float(np.mean(h[-2 * n : -n]))
    return last + 0.5 * (last - prev) * (n - 1) / n


MIN_WINDOW_S = 2.0
"""Shortest stretch (s) after the start-up that speed and the gait figures are measured over:
about one and a half default gait cycles, the least that holds a whole cycle of every limb."""

STRAIGHT_RAD = 0.2
"""A heading change under this (rad, 11.5 deg) is a straight path: no turning radius."""

GAIT_FIGURES = ("duty_factor", "swing_s", "stance_s", "phase", "cycle_s", "hands_lead_s",
                "turning_radius_m")  # fmt: skip
"""The figures that need whole gait cycles (NaN in a run too short to hold them)."""


def _finite_or_none(value: object) -> object:
    if isinstance(value, dict):
        return {k: _finite_or_none(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@dataclass(frozen=True)
class GaitSummary:
    """What ``icub-cpg crawl --json`` reports about a run.

    A figure that could not be measured is NaN (``turning_radius_m``: inf on a straight
    path), and ``warnings`` says why, one sentence each."""

    distance_m: float
    speed_mps: float
    heading_change_deg: float
    duty_factor: dict[str, float]
    swing_s: dict[str, float]
    stance_s: dict[str, float]
    phase: dict[str, float]
    cycle_s: float
    hands_lead_s: float
    turning_radius_m: float
    warnings: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, object]:
        """The fields as JSON values: NaN and infinity become None, ``warnings`` a list."""
        out = {k: _finite_or_none(getattr(self, k)) for k in self.__dataclass_fields__}
        out["warnings"] = list(self.warnings)
        return out


def summarize(
    t: np.ndarray,
    touch: np.ndarray,
    base_pos: np.ndarray,
    base_quat: np.ndarray,
    on_n: float = 10.0,
    off_n: float = 5.0,
    min_s: float = 0.05,
    skip_s: float = 2.0,
) -> GaitSummary:
    """Gait figures of a crawl: ``touch`` (T, 4) N, ``base_pos`` (T, 3), ``base_quat`` (T, 4).

    Distance is measured along the initial heading over the whole run; speed over the run
    after the first ``skip_s`` seconds (start-up); timing from the touch signals after it.
    A run with less than :data:`MIN_WINDOW_S` after the start-up has its speed measured over
    the whole run and no gait figures (:data:`GAIT_FIGURES` are NaN, with a warning).
    The heading change is taken from the heading at rest (the first sample) to the heading
    at the end averaged over whole gait cycles (:func:`cycle_heading`): the root link yaws
    back and forth by +-25 deg within every cycle of the crawl, so a single sample at the
    end says little about where the robot is heading.
    """
    t = np.asarray(t, float)
    dt = t[1] - t[0]
    h = np.unwrap(base_heading(base_quat))
    h0 = h[0]
    d = base_pos[-1, :2] - base_pos[0, :2]
    fwd = np.array([math.cos(h0), math.sin(h0)])
    distance = float(d @ fwd)
    warnings: list[str] = []
    k0 = min(round(skip_s / dt), len(t) - 2)
    if (len(t) - k0) * dt < MIN_WINDOW_S - 1e-9:  # samples after the start-up, as seconds
        warnings.append(
            f"run too short for gait figures ({len(t) * dt:.3g} s; they need "
            f"{skip_s + MIN_WINDOW_S:g} s: {MIN_WINDOW_S:g} s after the {skip_s:g} s start-up): "
            f"{', '.join(GAIT_FIGURES)} are null, and speed_mps is measured over the whole run"
        )
        nan4 = dict.fromkeys(LIMBS, math.nan)
        return GaitSummary(
            distance_m=distance,
            speed_mps=distance / (t[-1] - t[0]),
            heading_change_deg=math.degrees(h[-1] - h0),
            duty_factor=dict(nan4),
            swing_s=dict(nan4),
            stance_s=dict(nan4),
            phase=dict(nan4),
            cycle_s=math.nan,
            hands_lead_s=math.nan,
            turning_radius_m=math.nan,
            warnings=(*warnings, "heading_change_deg: from the last sample (no whole gait cycle)"),
        )
    d_run = (base_pos[-1, :2] - base_pos[k0, :2]) @ fwd
    speed = float(d_run / (t[-1] - t[k0]))

    stance = np.zeros(touch.shape, bool)
    gaits = {}
    for i, limb in enumerate(LIMBS):
        c = clean(contacts(touch[k0:, i], on_n, off_n), max(1, round(min_s / dt)))
        stance[k0:, i] = c
        gaits[limb] = limb_gait(t[k0:], c)
        for what in ("stance", "swing"):
            if not math.isfinite(getattr(gaits[limb], f"{what}_s")):
                warnings.append(f"{what}_s.{limb}: no complete {what} phase after the start-up")
    ref = gaits["left_leg"].touchdowns
    cycle = float(np.median(np.diff(ref))) if len(ref) >= 2 else math.nan
    if len(ref) < 2:
        warnings.append("cycle_s, phase: left_leg (the phase reference) touched down fewer "
                        "than twice after the start-up")  # fmt: skip
    phase = {limb: lag_cycles(g.touchdowns, ref) for limb, g in gaits.items()}
    phase["left_leg"] = 0.0 if len(ref) else math.nan
    if len(ref) >= 2:
        for limb, lag in phase.items():
            if not math.isfinite(lag):
                warnings.append(f"phase.{limb}: no touchdown between two of left_leg's")
    n = round(cycle / dt) if cycle == cycle else 0
    if n < 2 or len(h) < 2 * n:
        warnings.append("heading_change_deg: from the last sample (no whole gait cycle)")
    turn = cycle_heading(h, n) - h0
    if abs(turn) > STRAIGHT_RAD:
        # heading swept and path length between the midpoints of the first and last cycles
        # after the start-up (both windows one cycle long, so their offsets cancel)
        m = max(n, 1)
        a, b = k0 + m // 2, len(t) - 1 - m // 2
        swept = np.mean(h[len(t) - m :]) - np.mean(h[k0 : k0 + m])
        path = float(np.sum(np.linalg.norm(np.diff(base_pos[a : b + 1, :2], axis=0), axis=1)))
        radius = abs(path / swept) if b > a and swept != 0 else math.inf
    else:
        radius = math.inf
    if radius == math.inf:
        warnings.append(f"turning_radius_m: a straight path (heading changed less than "
                        f"{math.degrees(STRAIGHT_RAD):.1f} deg)")  # fmt: skip
    # hands swing first: lift-off of each hand before that of its diagonal knee
    leads = []
    for hand, knee in (("left_arm", "right_leg"), ("right_arm", "left_leg")):
        lo_h, lo_k = gaits[hand].liftoffs, gaits[knee].liftoffs
        for e in lo_k:
            prior = (
                lo_h[(lo_h <= e + 0.5 * cycle) & (lo_h >= e - 0.5 * cycle)]
                if cycle == cycle
                else []
            )
            if len(prior):
                leads.append(float(e - prior[np.argmin(np.abs(prior - e))]))
    if not leads:
        warnings.append("hands_lead_s: no hand lifted off within half a cycle of its diagonal "
                        "knee")  # fmt: skip
    return GaitSummary(
        distance_m=distance,
        speed_mps=speed,
        heading_change_deg=math.degrees(turn),
        duty_factor={k: g.duty_factor for k, g in gaits.items()},
        swing_s={k: g.swing_s for k, g in gaits.items()},
        stance_s={k: g.stance_s for k, g in gaits.items()},
        phase=phase,
        cycle_s=cycle,
        hands_lead_s=float(np.mean(leads)) if leads else math.nan,
        turning_radius_m=radius,
        warnings=tuple(warnings),
    )
