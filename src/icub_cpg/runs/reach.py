"""A reach of the simulated iCub: seated or on all fours, a fixed or moving target, measured.

:func:`reach_once` runs :class:`~icub_cpg.behaviors.reach.Reach` on a ``SimRobot`` (behind the
safety layer) in a flat world with the target drawn as a mark, records the simulated palm
(``SimRobot.palm_position``: the physics, not the IK's answer) every tick and returns the
summary (:func:`summarize`) with the per-tick records for plots.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from icub_cpg.behaviors.episode import Episode, run_episode
from icub_cpg.behaviors.reach import REACH_TOL, Reach, to_start, to_world
from icub_cpg.robot.protocol import Reading, Robot
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.crawl import CRAWL_FALL
from icub_cpg.runs.video import start_video
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import Flat

__all__ = ["REACH_DURATION_S", "TRACKING_WINDOW_S", "ReachRun", "StayedUp", "reach_once"]

REACH_DURATION_S = 4.0
"""Default length of a reach run (s): the targets ask for the palm on the mark within 3 s."""
TRACKING_WINDOW_S = 2.0
"""A moving target's tracking error is the median palm distance over this last stretch (s)."""


@dataclass(frozen=True)
class StayedUp:
    """The seated robot fell out of its posture (all fours uses the crawl's
    ``runs.crawl.CRAWL_FALL``): ``SimRobot.stayed_up`` (the root link in the
    posture's height band, no torso or head on the floor; seated: also within 45 deg of
    upright) no longer holds."""

    posture: str
    name: str = "fell"

    def checker(self, robot: Robot) -> Callable[[Reading], str | None]:
        body = robot
        while not isinstance(body, SimRobot):
            body = body.robot  # type: ignore[attr-defined]
        posture = self.posture

        def check(reading: Reading) -> str | None:
            if body.stayed_up(posture):
                return None
            where = posture.replace("_", " ")
            return f"left the {where} posture (root link {body.torso_height():.2f} m high)"

        return check


@dataclass
class ReachRun:
    """One reach: the summary (JSON keys of ``icub-cpg reach``) and per-tick records: time
    ``t`` (s), the palm ``palm`` and the target ``target`` (start frame, m), the joint
    targets of ``joints`` after the safety layer (``command``, rad), their goals (``goal``),
    the primitives' outputs before the safety layer (``output``), the measured angles
    (``q``)."""

    summary: dict[str, object]
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    palm: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    target: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    joints: tuple[str, ...] = ()
    command: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    goal: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    output: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    episode: Episode | None = None


def reach_once(
    target: Sequence[float],
    hand: str = "auto",
    posture: str = "sitting",
    moving: Sequence[float] | None = None,
    duration: float = REACH_DURATION_S,
    model: str = "iCubGazeboV2_5",
    seed: int = 0,
    video: Path | None = None,
    progress: str | None = None,
) -> ReachRun:
    """Reach ``target`` (m, start frame; see :mod:`icub_cpg.behaviors.reach`) with ``hand``
    from ``posture`` for ``duration`` s or until a fall.  ``moving``: the target's floor
    velocity (vx, vy) in m/s (start frame), from its start position at t = 0."""
    reach = Reach(target, hand=hand, posture=posture)
    robot = SimRobot(world=Flat(mark=True), model=model, seed=seed, posture=posture)
    why_not = start_video(robot, video)
    if why_not:
        print(f"icub-cpg: {why_not}", file=sys.stderr)
    first = robot.read()
    from icub_cpg.behaviors.reach import start_frame

    frame = start_frame(first.base_pos, first.base_quat)
    target0 = np.asarray(target, dtype=float)
    vel = np.zeros(3) if moving is None else np.array([moving[0], moving[1], 0.0])
    robot.set_mark(to_world(frame, target0))
    t0 = first.time
    palms: list[np.ndarray] = []
    targets: list[np.ndarray] = []

    def tick(reading: Reading) -> None:
        now = target0 + vel * (reading.time - t0)
        if moving is not None:
            reach.set_target(now)
            robot.set_mark(to_world(frame, now))
        targets.append(now)
        palms.append(to_start(frame, robot.palm_position(reach.hand or "left")))

    safe = SafeRobot(robot)
    fall = StayedUp(posture) if posture == "sitting" else CRAWL_FALL
    ep = run_episode(safe, reach, duration, [fall], on_tick=tick, progress=progress)
    written = robot.close()
    if video is not None and written is not None:
        print(f"wrote {written}", file=sys.stderr)
    run = _records(ep, reach, np.array(palms), np.array(targets))
    run.summary = summarize(run, reach, ep, moving is not None)
    return run


def _records(ep: Episode, reach: Reach, palm: np.ndarray, target: np.ndarray) -> ReachRun:
    from icub_cpg.robot.icub import JOINT_NAMES

    a = ep.arrays()
    joints = reach.arm_joints
    idx = [JOINT_NAMES.index(j) for j in joints]
    goals = np.array([g for _, _, g, _ in reach.log])
    outputs = np.array([x for _, _, _, x in reach.log])
    n = len(a["t"])
    return ReachRun(
        summary={}, t=a["t"] - (a["t"][0] - 0.01 if n else 0.0), palm=palm, target=target,
        joints=joints, command=a["target"][:, idx] if n else np.zeros((0, len(idx))),
        goal=goals[:n, idx] if n else np.zeros((0, len(idx))),
        output=outputs[:n, idx] if n else np.zeros((0, len(idx))),
        q=a["q"][:, idx] if n else np.zeros((0, len(idx))), episode=ep,
    )  # fmt: skip


def summarize(run: ReachRun, reach: Reach, ep: Episode, moving: bool) -> dict[str, object]:
    """The JSON summary of a reach (keys of ``icub-cpg reach``; a value that cannot be
    measured is None, and ``warnings`` says why)."""
    dist = np.linalg.norm(run.palm - run.target, axis=1) if len(run.t) else np.zeros(0)
    warnings = list(reach.warnings)
    final = float(dist[-1]) if len(dist) else math.nan
    within = np.nonzero(dist <= REACH_TOL)[0]
    time_to_reach = float(run.t[within[0]]) if len(within) else None
    tracking = None
    if moving:
        last = run.t >= run.t[-1] - TRACKING_WINDOW_S + 1e-9 if len(run.t) else np.zeros(0, bool)
        tracking = float(np.median(dist[last])) if last.any() else None
    fell = ep.ended_by == "fell"
    if fell:
        warnings.append(f"fell at {ep.ended_at_s:.2f} s: {ep.end_reason}")
    out: dict[str, object] = {
        "reached": bool(final <= REACH_TOL) and not fell,
        "final_error_m": final if math.isfinite(final) else None,
        "time_to_reach_s": time_to_reach,
        "fell": fell,
        "support_limbs": list(reach.support_limbs),
        "tracking_error_m": tracking,
        "hand": reach.hand,
    }
    if not reach.reachable and reach.closest_point is not None:
        out["closest_point"] = [float(v) for v in reach.closest_point]
        warnings.append(
            "the target is out of reach; the palm went to the closest point the joint limits "
            "and the balance allow"
        )
    if time_to_reach is None:
        warnings.append(f"time_to_reach_s: the palm never came within {REACH_TOL} m")
    if warnings:
        out["warnings"] = warnings
    return out
