"""A crawl of the simulated iCub, from the robot's start on all fours to a fall or the end."""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from icub_cpg.behaviors.crawl import Crawler, CrawlParams
from icub_cpg.behaviors.episode import Episode, Fell, run_episode
from icub_cpg.robot.protocol import Reading
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.video import start_video
from icub_cpg.sim.robot import ModelEdit, SimRobot
from icub_cpg.sim.worlds import World

CRAWL_FALL = Fell(band_m=(0.2, 0.6), max_tilt_deg=70.0)
"""When a crawl counts as fallen: torso or head on the floor, the root link outside 0.2-0.6 m
(it rests at 0.40 m on all fours) or the trunk tilted more than 70 deg."""

DEFAULT_MODEL = "iCubGazeboV2_5"
"""The icub-models robot crawls are run on unless told otherwise."""

ParamChanges = Sequence[tuple[float, Mapping[str, float | bool]]]
"""``(t, {CrawlParams field: value})`` pairs: changes sent to a running crawler at ``t`` s."""


def crawl_once(
    params: CrawlParams,
    duration: float,
    world: World | None = None,
    model: str = DEFAULT_MODEL,
    seed: int = 0,
    push_ns: float = 0.0,
    touch_fault: str | None = None,
    video: Path | None = None,
    progress: str | None = None,
    changes: ParamChanges = (),
    posture: Mapping[str, float] | None = None,
    edit_model: ModelEdit | None = None,
    randomize: int | None = None,
) -> tuple[Episode, Crawler]:
    """Crawl in simulation for ``duration`` s (or until the robot falls, :data:`CRAWL_FALL`);
    returns the episode and the crawler (its oscillator log).

    ``world``: flat floor when None; ``seed``: the start posture's joint noise; ``push_ns``: a
    lateral impulse (N s, world +y) at mid-run; ``touch_fault``: a limb whose pad reads no
    contact; ``video``: an MP4 to record (a warning on stderr when no renderer works);
    ``changes``: see :data:`ParamChanges`, each checked before the run starts (a time outside
    the run or a bad value raises ValueError naming ``changes`` or the field); ``posture``:
    all-fours joint angles (rad, by name) to place the robot in and crawl about, instead of
    ``POSTURES["all_fours"]``; ``edit_model``, ``randomize`` (a seed of randomized physics,
    :mod:`icub_cpg.sim.randomize`): see :class:`~icub_cpg.sim.robot.SimRobot`; the draw is
    then ``Episode.physics``."""
    pending = sorted(changes, key=lambda c: c[0])
    crawler = Crawler(params, posture="all_fours" if posture is None else posture)
    for t_change, kw in pending:  # refused before the run, not in the middle of it
        if not math.isfinite(t_change) or not 0.0 <= t_change <= duration:
            raise ValueError(f"changes: time {t_change!r} is not within the run (0-{duration} s)")
        crawler.with_changes(**kw)
    robot = SimRobot(
        world=world,
        model=model,
        seed=seed,
        posture_joints=posture,
        edit_model=edit_model,
        randomize=randomize,
    )
    if touch_fault:
        robot.fail_touch([touch_fault])
    if push_ns:
        robot.push(np.array([0.0, push_ns, 0.0]), at=duration / 2)
    why_not = start_video(robot, video)
    if why_not:
        print(f"icub-cpg: {why_not}", file=sys.stderr)
    t0 = robot.read().time

    def send_changes(reading: Reading) -> None:
        while pending and reading.time - t0 >= pending[0][0] - 1e-9:
            crawler.set_params(crawler.with_changes(**pending.pop(0)[1]))

    ep = run_episode(SafeRobot(robot), crawler, duration, [CRAWL_FALL],
                     on_tick=send_changes, progress=progress)  # fmt: skip
    ep.physics = robot.physics.as_dict() if robot.physics is not None else None
    written = robot.close()  # (on Ctrl-C, sim.render.finish_videos finishes the video)
    if video is not None and written is not None:
        print(f"wrote {written}", file=sys.stderr)
    return ep, crawler


def summary(ep: Episode) -> dict[str, object]:
    """The JSON summary of a crawl (gait figures from touch and base pose; a figure that
    cannot be measured is None)."""
    from icub_cpg.analysis.gait import summarize

    a = ep.arrays()
    g = summarize(a["t"], a["touch"], a["base_pos"], a["base_quat"])
    out: dict[str, object] = g.as_dict()
    out.update(
        fell=ep.ended_by == CRAWL_FALL.name,
        fell_at_s=ep.ended_at_s,
        fall_reason=ep.end_reason,
        duration_s=ep.duration_s,
        realtime_factor=ep.realtime_factor,
        controller_share=ep.controller_share,
    )
    if ep.physics is not None:
        out["physics"] = ep.physics
    return {
        k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()
    }
