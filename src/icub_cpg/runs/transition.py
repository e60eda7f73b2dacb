"""A posture transition of the simulated iCub, measured: sitting <-> all fours, and the
sitting -> all fours -> crawl -> sitting relay."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from icub_cpg.behaviors.crawl import Crawler, CrawlParams
from icub_cpg.behaviors.episode import Episode, Fell, run_episode
from icub_cpg.behaviors.relay import STOP_TIMEOUT_S, CrawlStop, Relay, Stage
from icub_cpg.behaviors.transition import PostureTransition, mirrored, transition_between
from icub_cpg.robot.protocol import Reading, SelfContact, find
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.video import start_video
from icub_cpg.sim.robot import POSTURE_BANDS, SimRobot

__all__ = [
    "ALLOWED_ON_FLOOR",
    "TRANSITION_FALL",
    "TransitionRun",
    "relay_once",
    "summary",
    "transition_once",
]

_HANDS = ("l_hand", "r_hand", "l_wrist_1", "r_wrist_1", "l_forearm", "r_forearm")
_SHINS = ("l_lower_leg", "r_lower_leg")
_FEET = ("l_foot", "r_foot", "l_ankle_1", "r_ankle_1", "l_ankle_2", "r_ankle_2")
_SEAT = ("root_link", "l_hip_1", "r_hip_1", "l_hip_2", "r_hip_2", "l_hip_3", "r_hip_3",
         "l_upper_leg", "r_upper_leg")  # fmt: skip
ALLOWED_ON_FLOOR: dict[str, frozenset[str]] = {
    "all_fours": frozenset(_HANDS + _SHINS + _FEET),
    "sitting": frozenset(_HANDS + _SHINS + _FEET + _SEAT),
}
"""The bodies that may touch the floor at the end of a transition into each posture: hands
and forearms, knees and shins, feet; sitting also the buttocks (root link, hips) and thighs."""

TRANSITION_FALL = Fell(band_m=(0.08, 0.6), max_tilt_deg=90.0, allow=("root_link",))
"""When a transition counts as a fall: a torso body other than the root link (the seat) or
the head on the floor, the root link outside 0.08-0.6 m, or the trunk past horizontal."""

TIME_LIMIT_S = 20.0
"""Longest a transition run lasts (s) whatever its keyframes' timeouts; far above them."""


@dataclass
class TransitionRun:
    """What a transition run measured (see :func:`summary` for the JSON)."""

    episode: Episode
    transitions: list[PostureTransition]
    end: str
    torso_height_m: float
    floor_contacts: list[str]
    self_collision_peak_n: float
    max_joint_speed_radps: float
    physics: dict[str, object] | None = None
    handovers: list[tuple[str, float]] = field(default_factory=list)
    snapshots: list[tuple[str, float, np.ndarray]] = field(default_factory=list)


class _Meter:
    """Per-tick measurements of a run: the self-contact peak and the fastest joint."""

    def __init__(self, robot: object) -> None:
        self.contact = find(robot, SelfContact)
        self.self_peak = 0.0 if self.contact is None else self.contact.self_contact_peak_n()
        self.max_speed = 0.0

    def __call__(self, reading: Reading) -> None:
        if self.contact is not None:
            self.self_peak = max(self.self_peak, self.contact.self_contact_peak_n())
        self.max_speed = max(self.max_speed, float(np.abs(reading.dq).max()))


class _Over:
    """Ends the episode once ``finished()`` holds (a :class:`Termination`)."""

    name = "done"

    def __init__(self, finished: Callable[[], bool]) -> None:
        self.finished = finished

    def checker(self, robot: object) -> Callable[[Reading], str | None]:
        return lambda reading: "finished" if self.finished() else None


def _robot(start: str, model: str, seed: int, randomize: int | None) -> SimRobot:
    return SimRobot(posture=start, model=model, seed=seed, randomize=randomize)


def _snapshots(robot: SimRobot, names: Callable[[], list[tuple[str, float]]],
               width: int, height: int) -> tuple[Callable[[Reading], None], list]:  # fmt: skip
    """An on_tick that renders the robot when a new phase starts."""
    shots: list[tuple[str, float, np.ndarray]] = []
    seen = [0]

    def tick(reading: Reading) -> None:
        phases = names()
        while seen[0] < len(phases):
            name, _ = phases[seen[0]]
            shots.append((name, reading.time, robot.snapshot(width, height)))
            seen[0] += 1

    return tick, shots


def _finish(robot: SimRobot, ep: Episode, transitions: list[PostureTransition], end: str,
            meter: _Meter, video: Path | None) -> TransitionRun:  # fmt: skip
    run = TransitionRun(
        episode=ep, transitions=transitions, end=end, torso_height_m=robot.torso_height(),
        floor_contacts=robot.floor_contacts(), self_collision_peak_n=meter.self_peak,
        max_joint_speed_radps=meter.max_speed,
        physics=robot.physics.as_dict() if robot.physics is not None else None,
    )  # fmt: skip
    written = robot.close()
    if video is not None and written is not None:
        print(f"wrote {written}", file=sys.stderr)
    return run


def transition_once(
    start: str,
    end: str,
    model: str = "iCubGazeboV2_5",
    seed: int = 0,
    randomize: int | None = None,
    video: Path | None = None,
    snapshots: tuple[int, int] | None = None,
    mirror: bool = False,
) -> TransitionRun:
    """Place the robot in posture ``start`` and run the package's transition to ``end``
    (``sitting``/``all_fours``) until it succeeds, fails, or the robot falls
    (:data:`TRANSITION_FALL`); ``seed``: start-posture noise; ``randomize``: a seed of
    randomized physics; ``video``: an MP4 to record; ``snapshots``: (width, height) of an image
    rendered at the start of each keyframe and at the end (``TransitionRun.snapshots``);
    ``mirror``: its mirror image, left for right (``behaviors.transition.mirrored``)."""
    robot = _robot(start, model, seed, randomize)
    why_not = start_video(robot, video)
    if why_not:
        print(f"icub-cpg: {why_not}", file=sys.stderr)
    safe = SafeRobot(robot)
    plan = transition_between(start, end, safe.joint_limits)
    tr = PostureTransition(mirrored(plan) if mirror else plan)
    meter = _Meter(safe)
    ticks: list[Callable[[Reading], None]] = [meter]
    shots: list = []
    if snapshots is not None:
        tick, shots = _snapshots(robot, lambda: [(p.name, p.start_s) for p in tr.phases],
                                 *snapshots)  # fmt: skip
        ticks.append(tick)
    ep = run_episode(safe, tr, TIME_LIMIT_S, [TRANSITION_FALL, _Over(lambda: tr.finished)],
                     on_tick=lambda r: [f(r) for f in ticks] and None)  # fmt: skip
    if snapshots is not None:
        shots.append(("end", ep.last.time if ep.last else 0.0, robot.snapshot(*snapshots)))
    run = _finish(robot, ep, [tr], end, meter, video)
    run.snapshots = shots
    return run


def relay_once(
    crawl_s: float = 10.0,
    start: str = "sitting",
    model: str = "iCubGazeboV2_5",
    seed: int = 0,
    randomize: int | None = None,
    params: CrawlParams | None = None,
    video: Path | None = None,
) -> tuple[TransitionRun, Relay]:
    """Sitting -> all fours -> crawl ``crawl_s`` s -> stop -> sitting, in one run: each stage
    starts from the targets the previous one sent.  The run ends when the last transition is
    over, or at a fall (:data:`TRANSITION_FALL`).  ``start="all_fours"``: the robot starts on
    all fours and the first transition is left out."""
    if start not in ("sitting", "all_fours"):
        raise ValueError(f"start: expected 'sitting' or 'all_fours', got {start!r}")
    robot = _robot(start, model, seed, randomize)
    why_not = start_video(robot, video)
    if why_not:
        print(f"icub-cpg: {why_not}", file=sys.stderr)
    safe = SafeRobot(robot)
    limits = safe.joint_limits
    up = PostureTransition(transition_between("sitting", "all_fours", limits))
    down = PostureTransition(transition_between("all_fours", "sitting", limits))
    crawler = Crawler(params)
    stop = CrawlStop(crawler)
    stages = [
        Stage("sitting_to_all_fours", up, lambda r, t: up.succeeded),
        Stage("crawl", crawler, lambda r, t: t >= crawl_s - 1e-9),
        Stage("stop", stop, lambda r, t: stop.still or t >= STOP_TIMEOUT_S),
        Stage("all_fours_to_sitting", down, lambda r, t: down.finished),
    ]
    transitions = [up, down] if start == "sitting" else [down]
    relay = Relay(stages if start == "sitting" else stages[1:])

    def over() -> bool:  # the first transition failing ends the run too
        return relay.finished or up.failure is not None

    meter = _Meter(safe)
    duration = crawl_s + STOP_TIMEOUT_S + 2 * TIME_LIMIT_S
    ep = run_episode(safe, relay, duration, [TRANSITION_FALL, _Over(over)], on_tick=meter)
    run = _finish(robot, ep, transitions, "sitting", meter, video)
    run.handovers = list(relay.handovers)
    return run, relay


def final_posture(run: TransitionRun) -> str | None:
    """The posture the robot ends in, by its root height band and the bodies on the floor
    (None: neither)."""
    on_floor = set(run.floor_contacts)
    for posture in (run.end, *(p for p in POSTURE_BANDS if p != run.end)):
        lo, hi = POSTURE_BANDS[posture]
        if lo <= run.torso_height_m <= hi and on_floor <= ALLOWED_ON_FLOOR[posture]:
            return posture
    return None


def summary(run: TransitionRun) -> dict[str, Any]:
    """The JSON summary of a transition run (``icub-cpg transition --json``)."""
    ep = run.episode
    fell = ep.ended_by == TRANSITION_FALL.name
    last = run.transitions[-1]
    done = all(t.succeeded for t in run.transitions)
    final = final_posture(run)
    reasons = [t.failure for t in run.transitions if t.failure]
    if fell:
        reasons.insert(0, f"fell: {ep.end_reason}")
    elif not done and not reasons:
        reasons.append("the transition did not finish")
    if done and not fell and final != run.end:
        reasons.append(f"ended outside {run.end}: torso at {run.torso_height_m:.3f} m, on the "
                       f"floor {', '.join(run.floor_contacts)}")  # fmt: skip
    t0 = run.transitions[0].phases[0].start_s if run.transitions[0].phases else 0.0
    end_t = last.finished_at if last.finished_at is not None else ep.duration_s
    out: dict[str, Any] = {
        "success": done and not fell and final == run.end,
        "fell": fell,
        "duration_s": end_t - t0 if len(run.transitions) == 1 else ep.duration_s,
        "final_posture": final,
        "torso_height_m": run.torso_height_m,
        "floor_contacts": run.floor_contacts,
        "self_collision_peak_n": run.self_collision_peak_n,
        "max_joint_speed_radps": run.max_joint_speed_radps,
        "phases": [
            {"name": p.name, "start_s": p.start_s} for t in run.transitions for p in t.phases
        ],
        "failure": "; ".join(reasons) if reasons else None,
    }
    if run.handovers:
        out["handovers"] = [{"name": n, "start_s": s} for n, s in run.handovers]
    if run.physics is not None:
        out["physics"] = run.physics
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in out.items()}  # fmt: skip
