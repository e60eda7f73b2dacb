"""A seeded random search over the crawl defaults and the all-fours posture, on Dask.

The searched values and their ranges are :data:`SPACE`.  Round 0 evaluates the starting point
(the current defaults, :func:`base_point`) and ``candidates - 1`` Gaussian perturbations of it;
every later round evaluates ``candidates`` perturbations of the best candidate so far
(:func:`round_points`).  Each candidate crawls every run of a :class:`Screen` (randomized
physics draws x start seeds, and optional probes on nominal physics: heading hold off, an
8 deg slope, two stance durations; all on tuning seeds) and is scored by :func:`objective`.  Every
candidate becomes one JSON line of the output file, appended after its round; the best
candidate can be written into the package's data files with a provenance entry
(:func:`write_defaults`).  The same settings and ``seed`` give the same candidates and scores.
"""

from __future__ import annotations

import datetime
import json
import os
import subprocess
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from icub_cpg.analysis.gait import diagonal_gaps
from icub_cpg.analysis.records import strict_json
from icub_cpg.runs.seeds import HOLDOUT_SEEDS, PHYSICS_SEEDS, TUNING_PHYSICS_SEEDS, TUNING_SEEDS
from icub_cpg.runs.sweep import CrawlJob, crawl_job, local_cluster, run_many

SPACE: dict[str, dict[str, tuple[float, float]]] = {
    # CrawlParams fields (SI units, radians, cycles), each range inside the field's own.
    # Not searched yet: heading_limit and turn_* (the screen has no turns).  A new field is
    # one more line.
    "params": {
        "stance_s": (0.45, 1.1),
        "swing_s": (0.3, 0.6),
        "step_amplitude": (0.2, 0.45),
        "lift_elbow": (0.3, 1.2),
        "lift_shoulder_roll": (0.0, 0.5),
        "lift_hip_roll": (-0.5, 0.0),
        "coupling": (0.6, 2.0),
        "arm_lead": (-0.3, 0.3),
        "heading_gain": (0.3, 2.0),
        "touchdown_from": (0.25, 0.4),
        "hopf_rate": (25.0, 60.0),
        "max_stop_s": (0.0, 0.3),
        "level_max_stop_s": (0.0, 0.3),
    },
    # all_fours joint angles (rad), both sides alike: shoulder_pitch sets l_shoulder_pitch and
    # r_shoulder_pitch (:func:`posture_joints`); torso_pitch has no side.  Each range lies
    # inside the joint's URDF limits less the safety margin (0.02 rad, robot.safety): the
    # elbow's 15 deg stop plus the margin is 0.282 rad.
    "posture": {
        "torso_pitch": (0.0, 0.3),
        "shoulder_pitch": (-1.0, -0.75),
        "shoulder_roll": (0.2, 0.55),
        "elbow": (0.282, 0.6),
        "hip_pitch": (0.95, 1.25),
        "hip_roll": (0.15, 0.5),
        "knee": (-2.14, -1.8),
        "ankle_pitch": (-0.59, 0.59),
    },
}
"""What the search changes, by group (``params``: ``CrawlParams`` fields; ``posture``: joint
angles of ``POSTURES["all_fours"]`` shared by both sides): name -> (low, high)."""

Point = dict[str, dict[str, float]]
"""A point of :data:`SPACE`: ``{"params": {name: value}, "posture": {name: value}}``."""

DECIMALS = 3
"""Perturbed values are rounded to this many decimals (they go into the data files)."""


def _sides(key: str) -> tuple[str, ...]:
    """The joints a shared posture value sets: ``l_KEY`` and ``r_KEY``, or ``KEY`` itself."""
    from icub_cpg.robot.icub import JOINT_NAMES

    if f"l_{key}" in JOINT_NAMES and f"r_{key}" in JOINT_NAMES:
        return (f"l_{key}", f"r_{key}")
    if key in JOINT_NAMES:
        return (key,)
    raise ValueError(f"posture: {key!r} is neither a joint nor a joint of both sides")


def posture_joints(shared: Mapping[str, float]) -> dict[str, float]:
    """The full all-fours joint mapping (rad, by joint name): ``POSTURES["all_fours"]`` with
    each shared value set on both sides (``elbow`` -> ``l_elbow``, ``r_elbow``)."""
    from icub_cpg.robot.icub import POSTURES

    out = dict(POSTURES["all_fours"])
    for key, value in shared.items():
        for joint in _sides(key):
            out[joint] = float(value)
    return out


def base_point() -> Point:
    """The starting point: the current ``CrawlParams`` defaults and all-fours posture (a
    posture whose two sides differ in a searched joint raises ValueError naming it)."""
    from icub_cpg.behaviors.crawl_params import CrawlParams
    from icub_cpg.robot.icub import POSTURES

    defaults = CrawlParams()
    pose = POSTURES["all_fours"]
    posture = {}
    for key in SPACE["posture"]:
        values = {float(pose.get(j, 0.0)) for j in _sides(key)}
        if len(values) != 1:
            raise ValueError(f"postures.yaml: all_fours: {' and '.join(_sides(key))} differ; "
                             "the search sets both sides to one value")  # fmt: skip
        posture[key] = values.pop()
    return {"params": {k: float(getattr(defaults, k)) for k in SPACE["params"]},
            "posture": posture}  # fmt: skip


def perturb(centre: Point, rng: np.random.Generator, scale: float) -> Point:
    """``centre`` moved by a Gaussian step of ``scale`` x range on every value of
    :data:`SPACE` (in its order), clipped into the range and rounded to :data:`DECIMALS`."""
    out: Point = {}
    for group, ranges in SPACE.items():
        out[group] = {}
        for name, (lo, hi) in ranges.items():
            value = centre[group][name] + rng.normal(0.0, scale * (hi - lo))
            out[group][name] = round(min(max(value, lo), hi), DECIMALS) + 0.0  # no -0.0
    return out


def round_points(round_: int, centre: Point, n: int, seed: int, scale: float) -> list[Point]:
    """The ``n`` candidates of round ``round_`` (0 first): round 0 is ``centre`` itself then
    ``n - 1`` perturbations of it; a later round is ``n`` perturbations of ``centre`` (the best
    so far).  The steps are drawn from ``seed`` and the round alone, so the same arguments give
    the same points."""
    rng = np.random.default_rng([seed, round_])
    first = [{g: dict(v) for g, v in centre.items()}] if round_ == 0 else []
    return first + [perturb(centre, rng, scale) for _ in range(n - len(first))]


def _check_seeds(
    name: str, seeds: Sequence[int], tuning: Sequence[int], held: Sequence[int], where: str
) -> tuple[int, ...]:
    if not seeds:
        raise ValueError(f"{name}: expected at least one seed")
    for s in seeds:
        if isinstance(s, bool) or not isinstance(s, int | np.integer):
            raise ValueError(f"{name}: expected integer seeds, got {s!r}")
        if s in held:
            raise ValueError(f"{name}: seed {s} is held out (runs.seeds.{where}); a search "
                             "may only look at tuning seeds")  # fmt: skip
        if s not in tuning:
            raise ValueError(f"{name}: seed {s} is not a tuning seed "
                             f"({tuning[0]}-{tuning[-1]})")  # fmt: skip
    return tuple(int(s) for s in seeds)


PROBE_DURATION_S = 20.0
"""Length (s) of the slope and stance probes."""
PROBE_SLOPE_DEG = 8.0
"""The slope probe's incline (deg, uphill): the crawl issue's slope."""
PROBE_STANCES = (0.8, 1.2)
"""The stance probe's stance durations (s): the ends of the report's speed sweep ..."""
PROBE_RAMP_S = 3.0
"""... whose crawls grow their step over this long (s), as the sweep's do."""


@dataclass(frozen=True)
class Screen:
    """The runs every candidate is evaluated on: each draw of randomized physics in
    ``physics_seeds`` (from ``TUNING_PHYSICS_SEEDS``) with each start seed in ``seeds`` (from
    ``TUNING_SEEDS``), ``duration`` s (more than 0, at most 3600) on the flat floor, with the
    candidate's heading hold.  Probes on nominal physics, each start seed from
    ``TUNING_SEEDS`` (none by default): ``drift_seeds``, ``duration`` s on the flat floor with
    the heading hold off (``heading_gain`` 0); ``slope_seeds``, :data:`PROBE_DURATION_S` s up
    the :data:`PROBE_SLOPE_DEG` slope; ``stance_probe``, one crawl (start seed
    ``TUNING_SEEDS[0]``) at each of :data:`PROBE_STANCES`.  A held-out seed is refused
    (ValueError naming the field)."""

    physics_seeds: tuple[int, ...] = TUNING_PHYSICS_SEEDS[:4]
    seeds: tuple[int, ...] = TUNING_SEEDS[:1]
    duration: float = 30.0
    drift_seeds: tuple[int, ...] = ()
    slope_seeds: tuple[int, ...] = ()
    stance_probe: bool = False
    open_loop_probe: bool = False

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "physics_seeds", _check_seeds("physics_seeds", self.physics_seeds,
                                                 TUNING_PHYSICS_SEEDS, PHYSICS_SEEDS,
                                                 "PHYSICS_SEEDS"))  # fmt: skip
        set_(self, "seeds", _check_seeds("seeds", self.seeds, TUNING_SEEDS, HOLDOUT_SEEDS,
                                         "HOLDOUT_SEEDS"))  # fmt: skip
        for name in ("drift_seeds", "slope_seeds"):
            value = getattr(self, name)
            set_(self, name, _check_seeds(name, value, TUNING_SEEDS, HOLDOUT_SEEDS,
                                          "HOLDOUT_SEEDS") if value else ())  # fmt: skip
        d = self.duration
        if isinstance(d, bool) or not isinstance(d, int | float) or not 0 < d <= 3600:
            raise ValueError(f"duration: expected more than 0 to 3600 s, got {d!r}")
        for name in ("stance_probe", "open_loop_probe"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name}: expected True or False, got {getattr(self, name)!r}")
        if self.open_loop_probe and not self.drift_seeds:
            raise ValueError("open_loop_probe: compares with the drift probe; it needs "
                             "drift_seeds")  # fmt: skip

    @classmethod
    def first(
        cls, physics_seeds: int, seeds: int, duration: float, drift_seeds: int = 0,
        slope_seeds: int = 0, stance_probe: bool = False, open_loop_probe: bool = False,
    ) -> Screen:  # fmt: skip
        """The first ``physics_seeds`` tuning draws, each with the first ``seeds`` tuning
        start seeds, and the probes on the first ``drift_seeds`` and ``slope_seeds`` tuning
        start seeds (what ``icub-cpg search --physics-seeds K --seeds K --drift-seeds K
        --slope-seeds K [--stance-probe] [--open-loop-probe]`` uses)."""
        for name, k, pool, lo in (("physics_seeds", physics_seeds, TUNING_PHYSICS_SEEDS, 1),
                                  ("seeds", seeds, TUNING_SEEDS, 1),
                                  ("drift_seeds", drift_seeds, TUNING_SEEDS, 0),
                                  ("slope_seeds", slope_seeds, TUNING_SEEDS, 0)):  # fmt: skip
            if not lo <= k <= len(pool):
                raise ValueError(f"{name}: expected {lo} to {len(pool)}, got {k!r}")
        return cls(TUNING_PHYSICS_SEEDS[:physics_seeds], TUNING_SEEDS[:seeds], duration,
                   TUNING_SEEDS[:drift_seeds], TUNING_SEEDS[:slope_seeds],
                   stance_probe, open_loop_probe)  # fmt: skip

    def __len__(self) -> int:
        return len(self.kinds())

    def kinds(self) -> list[str]:
        """What each run of :meth:`jobs` is, in its order: ``random``, ``drift``, ``slope``,
        ``stance``, ``openloop``."""
        stance = len(PROBE_STANCES) if self.stance_probe else 0
        open_loop = len(self.drift_seeds) if self.open_loop_probe else 0
        return (["random"] * (len(self.physics_seeds) * len(self.seeds))
                + ["drift"] * len(self.drift_seeds) + ["slope"] * len(self.slope_seeds)
                + ["stance"] * stance + ["openloop"] * open_loop)  # fmt: skip

    def jobs(self, point: Point) -> list[CrawlJob]:
        """The crawls of one candidate: draw by draw, start seed by start seed, then the
        probes (:meth:`kinds`)."""
        posture = posture_joints(point["posture"])
        params = dict(point["params"])
        out = [CrawlJob(dict(params), seed=s, duration=float(self.duration), randomize=r,
                        posture=posture)
               for r in self.physics_seeds for s in self.seeds]  # fmt: skip
        out += [CrawlJob({**params, "heading_gain": 0.0}, seed=s, duration=float(self.duration),
                         posture=posture) for s in self.drift_seeds]  # fmt: skip
        out += [CrawlJob(dict(params), seed=s, duration=PROBE_DURATION_S,
                         slope_deg=PROBE_SLOPE_DEG, posture=posture)
                for s in self.slope_seeds]  # fmt: skip
        if self.stance_probe:
            out += [CrawlJob({**params, "stance_s": st, "ramp_s": PROBE_RAMP_S},
                             seed=TUNING_SEEDS[0], duration=PROBE_DURATION_S, posture=posture)
                    for st in PROBE_STANCES]  # fmt: skip
        if self.open_loop_probe:  # the drift probe's crawls without Eq 16
            out += [CrawlJob({**params, "heading_gain": 0.0, "feedback": False}, seed=s,
                             duration=float(self.duration), posture=posture)
                    for s in self.drift_seeds]  # fmt: skip
        return out

    def cli_args(self) -> list[str] | None:
        """This screen as ``icub-cpg search`` options, or None when they cannot say it."""
        first = Screen.first(len(self.physics_seeds), len(self.seeds), self.duration,
                             len(self.drift_seeds), len(self.slope_seeds),
                             self.stance_probe, self.open_loop_probe)  # fmt: skip
        if self != first:
            return None
        args = ["--physics-seeds", str(len(self.physics_seeds)), "--seeds", str(len(self.seeds)),
                "--duration", f"{self.duration:g}"]  # fmt: skip
        if self.drift_seeds:
            args += ["--drift-seeds", str(len(self.drift_seeds))]
        if self.slope_seeds:
            args += ["--slope-seeds", str(len(self.slope_seeds))]
        if self.stance_probe:
            args.append("--stance-probe")
        if self.open_loop_probe:
            args.append("--open-loop-probe")
        return args

    def describe(self) -> str:
        """The screen in words (for a provenance entry)."""
        n = len(self.physics_seeds) * len(self.seeds)
        text = (f"start seeds {_span(self.seeds)} (runs.seeds.TUNING_SEEDS) on randomized "
                f"physics draws {_span(self.physics_seeds)} (runs.seeds.TUNING_PHYSICS_SEEDS): "
                f"{n} run(s) of {self.duration:g} s per candidate on the flat floor")  # fmt: skip
        probes = []
        if self.drift_seeds:
            probes.append(f"heading hold off, start seeds {_span(self.drift_seeds)}, "
                          f"{self.duration:g} s")  # fmt: skip
        if self.slope_seeds:
            probes.append(f"{PROBE_SLOPE_DEG:g} deg uphill, start seeds "
                          f"{_span(self.slope_seeds)}, {PROBE_DURATION_S:g} s")  # fmt: skip
        if self.stance_probe:
            probes.append(f"stance {' and '.join(f'{s:g}' for s in PROBE_STANCES)} s, start "
                          f"seed {TUNING_SEEDS[0]}, {PROBE_DURATION_S:g} s")  # fmt: skip
        if self.open_loop_probe:
            probes.append("the heading-hold-off crawls again without touch feedback")
        if probes:
            text += "; probes on nominal physics: " + "; ".join(probes)
        return text


def _span(seeds: Sequence[int]) -> str:
    s = list(seeds)
    if len(s) > 2 and s == list(range(s[0], s[-1] + 1)):
        return f"{s[0]}-{s[-1]}"
    return ", ".join(map(str, s))


# The objective's terms and weights (see objective()).
SPEED_TARGET_MPS = 0.1
"""A surviving run's speed score is its speed over this (m/s) ..."""
SPEED_SCORE_CAP = 1.2
"""... capped at this."""
HEADING_SCALE_DEG = 30.0
"""A run loses 1 per this many degrees of heading change (either way) ..."""
HEADING_CAP = 2.0
"""... and at most this much: one draw that spins does not outweigh every other run."""
DIAGONAL_TOLERANCE = 0.1
"""Diagonal pairs this far apart (cycles) or less cost nothing ..."""
DIAGONAL_WEIGHT = 4.0
"""... beyond it a run loses this much per cycle of its worse diagonal pair (2 until
2026-12-17: that search settled on diagonals 0.2 cycle apart, paying 0.2 a run)."""
UNKNOWN_GAP = 0.5
"""A diagonal gap that could not be measured (None) counts as this many cycles."""
FALL_WEIGHT = 1.0
"""A candidate loses this times the share of its runs that fell."""
SLOW_FLOOR_MPS = 0.08
"""The slowest surviving run should reach this speed (m/s) ..."""
SLOW_WEIGHT = 0.5
"""... a candidate loses this times the shortfall as a share of the floor."""


def _gaps(run: Mapping[str, Any]) -> list[float | None]:
    if "diagonals" in run:
        return list(run["diagonals"])
    return diagonal_gaps(run.get("phase") or {})


def run_score(run: Mapping[str, Any]) -> float:
    """One run's score (see :func:`objective`)."""
    if run["fell"]:
        return 0.0
    speed = run.get("speed_mps")
    speed = 0.0 if speed is None else float(speed)
    heading = run.get("heading_change_deg")
    heading = HEADING_SCALE_DEG if heading is None else abs(float(heading))
    worst = max(UNKNOWN_GAP if g is None else float(g) for g in _gaps(run))
    return (min(speed / SPEED_TARGET_MPS, SPEED_SCORE_CAP)
            - min(heading / HEADING_SCALE_DEG, HEADING_CAP)
            - DIAGONAL_WEIGHT * max(0.0, worst - DIAGONAL_TOLERANCE))  # fmt: skip


DRIFT_TARGET_DEG_PER_MIN = 10.0
"""With the heading hold off, a candidate should drift at most this much (deg/min) ..."""
DRIFT_WEIGHT = 0.5
"""... it loses this times the excess as a share of it, at most this much."""
SLOPE_WEIGHT = 0.5
"""A candidate loses this times (1 - the slope runs' mean run score), if positive."""
STANCE_RATIO = 0.8
"""The stance probe's speed at the longest stance over that at the shortest should be at most
this (a stance-timed trot at 1.2 s against 0.8 s, swing 0.36 s: about 0.74) ..."""
STANCE_WEIGHT = 0.5
"""... a candidate loses this times the excess over (1 - STANCE_RATIO), at most this much; a
probe that fell or did not move costs it all."""
HANDS_WEIGHT = 0.25
"""A candidate loses this times the share of its surviving randomized runs whose hands did not
lift before their diagonal knees (``hands_lead_s`` None or <= 0).  Runs without the key (files
from before the probes) are not charged."""


MEASURED_STANCE_RATIO = 1.25
"""The stance probe's touch-measured stance (mean over the limbs) at the longest stance over
that at the shortest should be at least this (commanded: 1.5; the legs' stance, 0.65 -> 0.82 s,
made 1.26 with the defaults of 2026-12-17) ..."""
MEASURED_STANCE_WEIGHT = 0.5
"""... a candidate loses this times the shortfall as a share of (MEASURED_STANCE_RATIO - 1),
at most this much (a measured stance no longer at the longer command costs it all; so does a
probe that fell or has no measured stance)."""
OPEN_LOOP_SHORTFALL = 0.2
"""With the open-loop probe, the feedback crawls (the drift probe) should go at least as far
as the same crawls without touch feedback; a candidate whose feedback crawls fall this share
short (or more) ..."""
OPEN_LOOP_WEIGHT = 0.5
"""... loses this much, and proportionally less for a smaller shortfall.  A fallen crawl counts
as no distance."""


def _distance(run: Mapping[str, Any]) -> float:
    d = run.get("distance_m")
    return 0.0 if run["fell"] or d is None else max(0.0, float(d))


def _share_over(value: float, target: float) -> float:
    return min(1.0, max(0.0, value - target) / target)


def objective(runs: Sequence[Mapping[str, Any]]) -> tuple[float, dict[str, Any]]:
    """A candidate's score over its runs, higher is better, and its terms.

    Each run has a ``kind`` (:meth:`Screen.kinds`; missing: ``random``).  A run (a crawl
    summary: ``fell``, ``speed_mps`` m/s, ``heading_change_deg`` deg, and ``diagonals`` cycles
    or the ``phase`` they come from, ``analysis.gait.diagonal_gaps``) scores 0 if it fell, else

        min(speed / SPEED_TARGET_MPS, SPEED_SCORE_CAP)
        - min(|heading| / HEADING_SCALE_DEG, HEADING_CAP)
        - DIAGONAL_WEIGHT * max(0, worst diagonal gap - DIAGONAL_TOLERANCE)

    (0.1 m/s, 1.2, 30 deg, at most 2, 4 per cycle beyond 0.1 cycle; a gap not measured counts as
    UNKNOWN_GAP = 0.5, a speed not measured as 0, a heading not measured as 30 deg).  The
    candidate's objective is, over its ``random`` runs,

        mean run score - FALL_WEIGHT * fall fraction (of all its runs, probes too)
        - SLOW_WEIGHT * max(0, SLOW_FLOOR_MPS - slowest surviving speed) / SLOW_FLOOR_MPS
        - HANDS_WEIGHT * share of surviving runs whose hands do not lead

    (weights 1.0, 0.5 and 0.25, floor 0.08 m/s; with no surviving run the slowest speed counts
    as 0), less the probes' costs when it has them:

    * ``drift`` (heading hold off): DRIFT_WEIGHT x min(1, excess of the mean |heading change|
      per minute of the surviving runs over DRIFT_TARGET_DEG_PER_MIN, as a share of it);
    * ``slope``: SLOPE_WEIGHT x max(0, 1 - the slope runs' mean run score);
    * ``stance`` (the shortest stance first): STANCE_WEIGHT x min(1, max(0, speed ratio
      longest/shortest - STANCE_RATIO) / (1 - STANCE_RATIO)), all of it if either fell; and
      MEASURED_STANCE_WEIGHT x min(1, max(0, MEASURED_STANCE_RATIO - ratio of the
      touch-measured mean stance (``stance_mean_s``) longest/shortest) /
      (MEASURED_STANCE_RATIO - 1)), all of it if either fell or has none;
    * ``openloop`` (the ``drift`` crawls without feedback): OPEN_LOOP_WEIGHT x min(1, max(0,
      1 - drift distance / open-loop distance) / OPEN_LOOP_SHORTFALL), fallen crawls as 0 m.

    The terms: ``run_score`` (the mean), ``fall_fraction``, ``fall_cost``, ``slowest_mps``
    (None when every run fell), ``slow_cost``, ``hands_cost``, ``drift_deg_per_min`` and
    ``stance_ratio`` (None without the probe or a survivor), ``drift_cost``, ``slope_cost``,
    ``stance_cost``, ``measured_stance_ratio`` and ``open_loop_ratio`` (None without their
    probe or a measure), ``measured_stance_cost``, ``open_loop_cost``; the objective is
    ``run_score`` less every cost.  No ``random`` runs: ValueError naming ``runs``."""
    by: dict[str, list[Mapping[str, Any]]] = {}
    for r in runs:
        by.setdefault(str(r.get("kind", "random")), []).append(r)
    random = by.get("random", [])
    if not random:
        raise ValueError("runs: expected at least one run (of kind random)")
    scores = [run_score(r) for r in random]
    mean = sum(scores) / len(scores)
    falls = sum(bool(r["fell"]) for r in runs) / len(runs)
    alive = [r for r in random if not r["fell"]]
    speeds = [0.0 if r.get("speed_mps") is None else float(r["speed_mps"]) for r in alive]
    slowest = min(speeds) if speeds else None
    slow = SLOW_WEIGHT * max(0.0, SLOW_FLOOR_MPS - (slowest or 0.0)) / SLOW_FLOOR_MPS
    charged = [r for r in alive if "hands_lead_s" in r]
    late = sum(r["hands_lead_s"] is None or r["hands_lead_s"] <= 0 for r in charged)
    hands = HANDS_WEIGHT * late / len(charged) if charged else 0.0
    drift_rate, drift = None, 0.0
    drifting = [r for r in by.get("drift", []) if not r["fell"]]
    if drifting:
        rates = [DRIFT_TARGET_DEG_PER_MIN * 3 if r.get("heading_change_deg") is None
                 else abs(float(r["heading_change_deg"])) * 60.0 / float(r["duration_s"])
                 for r in drifting]  # fmt: skip
        drift_rate = sum(rates) / len(rates)
        drift = DRIFT_WEIGHT * _share_over(drift_rate, DRIFT_TARGET_DEG_PER_MIN)
    slope_runs = by.get("slope", [])
    slope = 0.0
    if slope_runs:
        slope_mean = sum(run_score(r) for r in slope_runs) / len(slope_runs)
        slope = SLOPE_WEIGHT * max(0.0, 1.0 - slope_mean)
    ratio, stance = None, 0.0
    probe = by.get("stance", [])
    if probe:
        short, long_ = probe[0], probe[-1]
        v0, v1 = (None if r["fell"] or r.get("speed_mps") is None else float(r["speed_mps"])
                  for r in (short, long_))  # fmt: skip
        if v0 is None or v1 is None or v0 <= 0.0:
            stance = STANCE_WEIGHT
        else:
            ratio = v1 / v0
            stance = STANCE_WEIGHT * min(1.0, max(0.0, ratio - STANCE_RATIO) / (1 - STANCE_RATIO))
    measured, measured_cost = None, 0.0
    if probe:
        m0, m1 = (None if r["fell"] or r.get("stance_mean_s") is None
                  else float(r["stance_mean_s"]) for r in (probe[0], probe[-1]))  # fmt: skip
        if m0 is None or m1 is None or m0 <= 0.0:
            measured_cost = MEASURED_STANCE_WEIGHT
        else:
            measured = m1 / m0
            measured_cost = MEASURED_STANCE_WEIGHT * min(
                1.0, max(0.0, MEASURED_STANCE_RATIO - measured) / (MEASURED_STANCE_RATIO - 1.0)
            )
    open_loop, open_loop_cost = None, 0.0
    ol_runs = by.get("openloop", [])
    if ol_runs:
        d_ol = sum(_distance(r) for r in ol_runs)
        d_fb = sum(_distance(r) for r in by.get("drift", []))
        if d_ol > 0.0:
            open_loop = d_fb / d_ol
            open_loop_cost = OPEN_LOOP_WEIGHT * min(
                1.0, max(0.0, 1.0 - open_loop) / OPEN_LOOP_SHORTFALL
            )
    fall_cost = FALL_WEIGHT * falls
    terms = {"run_score": mean, "fall_fraction": falls, "fall_cost": fall_cost,
             "slowest_mps": slowest, "slow_cost": slow, "hands_cost": hands,
             "drift_deg_per_min": drift_rate, "drift_cost": drift, "slope_cost": slope,
             "stance_ratio": ratio, "stance_cost": stance, "measured_stance_ratio": measured,
             "measured_stance_cost": measured_cost, "open_loop_ratio": open_loop,
             "open_loop_cost": open_loop_cost}  # fmt: skip
    costs = fall_cost + slow + hands + drift + slope + stance + measured_cost + open_loop_cost
    return mean - costs, terms


RUN_KEYS = (
    "seed",
    "randomize",
    "fell",
    "speed_mps",
    "heading_change_deg",
    "distance_m",
    "duration_s",
    "hands_lead_s",
)
"""The summary keys each run keeps in the output file (with its ``diagonals`` and
``stance_mean_s``, the mean of its limbs' touch-measured stance durations, s)."""


def search_job(job: CrawlJob) -> dict[str, Any]:
    """:func:`~icub_cpg.runs.sweep.crawl_job`, with a start the simulator refuses (ValueError,
    e.g. a posture that cannot put hands and knees on the floor) counted as a fall, its
    ``error`` kept."""
    try:
        return crawl_job(job)
    except ValueError as exc:
        return {"seed": job.seed, "randomize": job.randomize, "fell": True, "speed_mps": None,
                "heading_change_deg": None, "distance_m": None, "phase": {},
                "error": str(exc)}  # fmt: skip


def run_record(result: Mapping[str, Any], kind: str = "random") -> dict[str, Any]:
    """The part of a crawl result the output file keeps: its ``kind`` (:meth:`Screen.kinds`),
    :data:`RUN_KEYS` and ``diagonals`` (and ``error`` when the run could not start)."""
    out: dict[str, Any] = {"kind": kind, **{k: result.get(k) for k in RUN_KEYS}}
    out["diagonals"] = diagonal_gaps(result.get("phase") or {})
    stances = [float(v) for v in (result.get("stance_s") or {}).values() if v is not None]
    out["stance_mean_s"] = sum(stances) / len(stances) if stances else None
    if "error" in result:
        out["error"] = result["error"]
    return out


@dataclass(frozen=True)
class SearchResult:
    """What a search found: its ``best`` and ``base`` (starting point) candidates as their
    output lines, how many candidates and runs it evaluated, the data files it wrote."""

    best: dict[str, Any]
    base: dict[str, Any]
    evaluations: int
    runs: int
    written: tuple[Path, ...] = ()
    warnings: tuple[str, ...] = ()


def data_directory() -> Path:
    """The package's data directory (where ``crawl_params.yaml`` and ``postures.yaml`` live)."""
    return Path(str(resources.files("icub_cpg.data")))


def command_line(
    out: Path | str, screen: Screen, candidates: int, rounds: int, scale: float, seed: int,
    workers: int, scheduler: str | None, write: bool,
) -> str:  # fmt: skip
    """The ``icub-cpg search`` command that reruns a search, every option spelled out."""
    import shlex

    args = ["--candidates", str(candidates), "--rounds", str(rounds), "--scale", f"{scale:g}",
            "--seed", str(seed)]  # fmt: skip
    screen_args = screen.cli_args()
    if screen_args is None:
        return (f"runs.search.search(out={str(out)!r}, screen={screen!r}, "
                f"candidates={candidates}, rounds={rounds}, scale={scale!r}, seed={seed}, "
                f"write={write})")  # fmt: skip
    args += [*screen_args, "--out", str(out), "--workers", str(workers)]
    if scheduler:
        args += ["--scheduler", scheduler]
    if write:
        args.append("--write")
    return "icub-cpg search " + shlex.join(args)


def search(
    out: Path | str,
    screen: Screen | None = None,
    candidates: int = 16,
    rounds: int = 3,
    scale: float = 0.05,
    seed: int = 0,
    workers: int = 2,
    scheduler: str | None = None,
    write: bool = False,
    data_dir: Path | None = None,
    command: str | None = None,
    log: Callable[[str], None] | None = None,
) -> SearchResult:
    """Search ``rounds`` rounds of ``candidates`` candidates (see the module docstring) on
    ``screen`` (default :class:`Screen`); every candidate is appended to the JSON-lines file
    ``out`` as its round ends, so an interrupted search keeps its finished rounds.

    ``scale``: the step's standard deviation as a share of each range, in (0, 1]; ``seed``:
    the steps' random seed (0 or more); ``workers``: processes of the local Dask cluster
    (started once for the whole search, on 127.0.0.1) unless ``scheduler`` (``tcp://HOST:PORT``)
    names a running one.  ``write``: put the best candidate into the data files of
    ``data_dir`` (default: the package's, :func:`data_directory`) with a provenance entry whose
    command is ``command`` (default :func:`command_line`); nothing is written when the starting
    point stays best (a warning says so).  ``log``: called with a line after each round.
    A bad argument raises ValueError naming it."""
    screen = Screen() if screen is None else screen
    for name, value, lo in (("candidates", candidates, 1), ("rounds", rounds, 1),
                            ("seed", seed, 0), ("workers", workers, 1)):  # fmt: skip
        if isinstance(value, bool) or not isinstance(value, int) or value < lo:
            raise ValueError(f"{name}: expected an integer of at least {lo}, got {value!r}")
    if isinstance(scale, bool) or not isinstance(scale, int | float) or not 0 < scale <= 1:
        raise ValueError(f"scale: expected more than 0 to 1, got {scale!r}")
    if not Path(out).absolute().parent.is_dir():
        raise ValueError(f"out: folder {str(Path(out).parent)!r} does not exist")
    data_dir = data_directory() if data_dir is None else Path(data_dir)
    if write:
        for name in ("crawl_params.yaml", "postures.yaml"):
            if not os.access(data_dir / name, os.W_OK):
                raise ValueError(f"data_dir: {data_dir / name} is not a writable file")
    if command is None:
        command = command_line(out, screen, candidates, rounds, scale, seed, workers,
                               scheduler, write)  # fmt: skip
    base = base_point()
    lines: list[dict[str, Any]] = []
    best: dict[str, Any] | None = None
    cluster = local_cluster(workers) if scheduler is None else None
    address = scheduler if cluster is None else cluster.scheduler_address
    try:
        for k in range(rounds):
            centre = base if best is None else {g: best[g] for g in SPACE}
            points = round_points(k, centre, candidates, seed, scale)
            jobs = [job for p in points for job in screen.jobs(p)]
            results = run_many(jobs, search_job, workers=workers, scheduler=address,
                               label=f"search round {k + 1}/{rounds}")  # fmt: skip
            done = []
            n, kinds = len(screen), screen.kinds()
            for i, p in enumerate(points):
                runs = [
                    run_record(r, kind)
                    for r, kind in zip(results[i * n : (i + 1) * n], kinds, strict=True)
                ]
                value, terms = objective(runs)
                done.append({"round": k, "index": i, "params": p["params"],
                             "posture": p["posture"], "objective": value, "terms": terms,
                             "search_seed": seed, "runs": runs})  # fmt: skip
            with open(out, "a", encoding="utf-8") as f:
                f.writelines(strict_json(line) + "\n" for line in done)
            lines += done
            for line in done:
                if best is None or line["objective"] > best["objective"]:
                    best = line
            assert best is not None
            if log is not None:
                top = max(d["objective"] for d in done)
                log(f"round {k + 1}/{rounds} done: best so far {best['objective']:+.3f} "
                    f"(round={best['round']}, index={best['index']}), this round's best "
                    f"{top:+.3f}, the starting point {lines[0]['objective']:+.3f}")  # fmt: skip
    finally:
        if cluster is not None:
            cluster.close()
    assert best is not None
    written: tuple[Path, ...] = ()
    warnings: tuple[str, ...] = ()
    if write and best is lines[0]:
        warnings = ("the starting point (the current defaults) stayed best: nothing written",)
    elif write:
        written = write_defaults(
            best, command=command, seeds=screen.describe(),
            objective=objective_text(best, lines[0], len(lines), rounds), data_dir=data_dir,
        )  # fmt: skip
    return SearchResult(best, lines[0], len(lines), len(lines) * len(screen), written, warnings)


def objective_text(best: Mapping[str, Any], base: Mapping[str, Any], n: int, rounds: int) -> str:
    """A provenance entry's objective: the best candidate's value and terms, in a sentence."""
    t = best["terms"]
    runs = len(best["runs"])
    slowest = "none survived" if t["slowest_mps"] is None else f"{t['slowest_mps']:.3f} m/s"
    return (f"runs.search.objective (higher is better) {best['objective']:+.3f}: mean run "
            f"score {t['run_score']:.3f}, {round(t['fall_fraction'] * runs)} of {runs} runs "
            f"fell (cost {t['fall_cost']:.3f}), slowest surviving speed {slowest} (cost "
            f"{t['slow_cost']:.3f}), hands late (cost {t.get('hands_cost', 0.0):.3f})"
            f"{_probe_text(t)}.  Best of {n} candidates in {rounds} round(s) (round="
            f"{best['round']}, index={best['index']} in the output file); the starting point "
            f"(the previous values) scored {base['objective']:+.3f} on the same runs.")  # fmt: skip


def _probe_text(t: Mapping[str, Any]) -> str:
    parts = []
    if t.get("drift_deg_per_min") is not None:
        parts.append(f"drift with the hold off {t['drift_deg_per_min']:.1f} deg/min (cost "
                     f"{t['drift_cost']:.3f})")  # fmt: skip
    if t.get("slope_cost"):
        parts.append(f"slope cost {t['slope_cost']:.3f}")
    if t.get("stance_ratio") is not None or t.get("stance_cost"):
        ratio = "none" if t.get("stance_ratio") is None else f"{t['stance_ratio']:.2f}"
        parts.append(f"stance probe speed ratio {ratio} (cost {t['stance_cost']:.3f})")
    if t.get("measured_stance_ratio") is not None or t.get("measured_stance_cost"):
        m = t.get("measured_stance_ratio")
        parts.append(f"measured stance ratio {'none' if m is None else f'{m:.2f}'} (cost "
                     f"{t['measured_stance_cost']:.3f})")  # fmt: skip
    if t.get("open_loop_ratio") is not None or t.get("open_loop_cost"):
        o = t.get("open_loop_ratio")
        parts.append(f"feedback/open-loop distance {'none' if o is None else f'{o:.2f}'} "
                     f"(cost {t['open_loop_cost']:.3f})")  # fmt: skip
    return "".join(", " + p for p in parts)


def checkout_commit(where: Path | None = None) -> str:
    """``HASH 'subject'`` of the git checkout holding ``where`` (default: this package's
    source), noting uncommitted changes; ``not in a git checkout`` when there is none."""
    cwd = Path(__file__).parent if where is None else where

    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True,
                              check=True, timeout=30).stdout.strip()  # fmt: skip

    try:
        sha = git("rev-parse", "--short", "HEAD")
        subject = git("log", "-1", "--format=%s")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return "not in a git checkout"
    note = ", with uncommitted changes" if dirty else ""
    return f"{sha} '{subject}' (the checkout searched{note})"


def write_defaults(
    point: Mapping[str, Any],
    *,
    command: str,
    seeds: str,
    objective: str,
    data_dir: Path | None = None,
    date: str | None = None,
    commit: str | None = None,
) -> tuple[Path, Path]:
    """Write ``point`` (its ``params`` and shared ``posture``) into ``crawl_params.yaml`` and
    the ``all_fours`` posture of ``postures.yaml`` in ``data_dir`` (default: the package's),
    each with a new provenance entry covering exactly the values written (``command``,
    ``seeds``, ``objective``; ``date`` default today, ISO; ``commit`` default
    :func:`checkout_commit`); older entries lose those names and are dropped when left empty.
    The rest of each file (comments included) is kept; both files are checked (layout,
    ``CrawlParams``, joint names) before either is replaced.  Returns the two paths."""
    from icub_cpg.behaviors.crawl_params import CrawlParams, check_values
    from icub_cpg.data import parse
    from icub_cpg.data.edit import with_values
    from icub_cpg.robot.icub import JOINT_NAMES

    data_dir = data_directory() if data_dir is None else Path(data_dir)
    fields = {"command": command, "seeds": seeds,
              "date": date or datetime.date.today().isoformat(),
              "objective": objective, "commit": commit or checkout_commit()}  # fmt: skip
    params = {k: float(v) for k, v in point["params"].items()}
    joints = {j: float(v) for k, v in point["posture"].items() for j in _sides(k)}
    paths = (data_dir / "crawl_params.yaml", data_dir / "postures.yaml")
    old = [p.read_text(encoding="utf-8") for p in paths]
    old_pose = parse("postures", old[1])["provenance"]
    kept_from = next((e["commit"] for e in old_pose if "all_fours" in e["values"]), None)
    others = sorted(set(posture_joints({})) - set(joints))
    pose_objective = (f"{objective}  Searched: {', '.join(SPACE['posture'])} (both sides "
                      f"alike); {', '.join(others)} kept their values"
                      + (f", whose provenance is in the entry this one replaced (commit "
                         f"{kept_from})." if kept_from else "."))  # fmt: skip
    new = [with_values(old[0], "crawl_params", params, None, fields),
           with_values(old[1], "postures", joints, "all_fours",
                       {**fields, "objective": pose_objective})]  # fmt: skip
    values = parse("crawl_params", new[0])["values"]
    check_values(values)
    CrawlParams(**values)
    pose = parse("postures", new[1])["values"]["all_fours"]
    unknown = [j for j in pose if j not in JOINT_NAMES]
    if unknown:
        raise ValueError(f"postures.yaml: all_fours: unknown joint names {unknown}")
    for path, text in zip(paths, new, strict=True):
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    return paths


def read_lines(path: Path | str) -> list[dict[str, Any]]:
    """The candidates of a search's output file, in the order written."""
    return [json.loads(line) for line in Path(path).read_text(encoding="utf-8").splitlines()
            if line.strip()]  # fmt: skip


__all__ = ["SPACE", "Screen", "SearchResult", "base_point", "objective", "posture_joints",
           "round_points", "search", "write_defaults"]  # fmt: skip
