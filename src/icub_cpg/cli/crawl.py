"""``icub-cpg crawl``: the closed-loop trot of the simulated iCub, measured."""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from icub_cpg.cli.options import (
    DEFAULT_MODEL,
    UsageError,
    add_seed,
    hyphenated,
    model,
    model_help,
    name,
    number,
    output_path,
)
from icub_cpg.cli.sim_commands import MAX_SLOPE_DEG

FELL_BAND_M = (0.2, 0.6)
"""Root-link height band (m above the floor) of a robot still on all fours while crawling
(it rests at 0.40 m); leaving it, the torso or head touching the floor, or the trunk turning
more than 70 deg from level, counts as a fall."""


@dataclass
class CrawlRun:
    """Everything a crawl run recorded, per control tick."""

    t: list[float] = field(default_factory=list)
    touch: list[list[float]] = field(default_factory=list)  # N, LIMBS order
    base_pos: list[np.ndarray] = field(default_factory=list)
    base_quat: list[np.ndarray] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    target: list[np.ndarray] = field(default_factory=list)
    fell_at_s: float | None = None
    fall_reason: str = ""
    realtime_factor: float = math.nan
    controller_share: float = math.nan

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            k: np.array(getattr(self, k))
            for k in ("t", "touch", "base_pos", "base_quat", "q", "target")
        }


def crawl_once(
    params: Any,
    duration: float,
    world: Any = None,
    model: str = "iCubGazeboV2_5",
    seed: int = 0,
    push_ns: float = 0.0,
    touch_fault: str | None = None,
    video: Path | None = None,
    progress: str | None = None,
    changes: Sequence[tuple[float, dict[str, Any]]] = (),
) -> tuple[CrawlRun, Any]:
    """Run the crawler once in simulation; returns the record and the behaviour.

    ``changes``: ``(t, {field: value})`` pairs, ``CrawlParams`` changes sent to the running
    crawler ``t`` s after the start (``Crawler.set_params``), e.g. a new stance duration."""
    from icub_cpg.behaviors.crawl import Crawler
    from icub_cpg.behaviors.loop import run
    from icub_cpg.cli.sim_commands import start_video
    from icub_cpg.robot.safety import SafeRobot
    from icub_cpg.sim.robot import SimRobot

    robot = SimRobot(world=world, model=model, seed=seed)
    if touch_fault:
        robot.fail_touch([touch_fault])
    if push_ns:
        robot.push(np.array([0.0, push_ns, 0.0]), at=duration / 2)
    recording = start_video(robot, video)
    safe = SafeRobot(robot)
    crawler = Crawler(params)
    pending = sorted(changes, key=lambda c: c[0])
    for t_change, kw in pending:  # refused before the run, not in the middle of it
        if not math.isfinite(t_change) or not 0.0 <= t_change <= duration:
            raise ValueError(f"changes: time {t_change!r} is not within the run (0-{duration} s)")
        crawler.with_changes(**kw)
    rec = CrawlRun()
    lo, hi = FELL_BAND_M
    t0 = robot.read().time

    def tick(reading: Any) -> bool:
        while pending and reading.time - t0 >= pending[0][0] - 1e-9:
            crawler.set_params(crawler.with_changes(**pending.pop(0)[1]))
        rec.t.append(reading.time)
        touch = reading.touch
        rec.touch.append([touch["left_arm"], touch["right_arm"], touch["left_leg"],
                          touch["right_leg"]])  # fmt: skip
        rec.base_pos.append(reading.base_pos)
        rec.base_quat.append(reading.base_quat)
        rec.q.append(reading.q)
        rec.target.append(safe.last_command)
        reason = ""
        if robot.torso_or_head_on_floor():
            reason = "torso or head on the floor"
        elif not lo <= robot.torso_height() <= hi:
            reason = f"torso height {robot.torso_height():.2f} m outside [{lo}, {hi}]"
        elif robot.upright_cosine() < math.cos(math.radians(70)):
            reason = "trunk tilted more than 70 deg"
        if reason:
            rec.fell_at_s, rec.fall_reason = reading.time, reason
            return True
        return False

    timing: dict[str, float] = {}
    wall0 = time.perf_counter()
    run(safe, crawler, duration, progress=progress, on_tick=tick, timing=timing)
    wall = time.perf_counter() - wall0
    if recording:
        print(f"wrote {robot.close()}", file=sys.stderr)
    rec.realtime_factor = (rec.t[-1] if rec.t else 0.0) / wall
    rec.controller_share = timing["behavior_s"] / timing["total_s"]
    return rec, crawler


def summary(rec: CrawlRun) -> dict[str, Any]:
    """The JSON summary of a run (gait figures from touch and base pose)."""
    from icub_cpg.analysis.gait import summarize

    a = rec.arrays()
    g = summarize(a["t"], a["touch"], a["base_pos"], a["base_quat"])
    out: dict[str, Any] = g.as_dict()
    out.update(
        fell=rec.fell_at_s is not None,
        fell_at_s=rec.fell_at_s,
        fall_reason=rec.fall_reason or None,
        duration_s=a["t"][-1] if len(a["t"]) else 0.0,
        realtime_factor=rec.realtime_factor,
        controller_share=rec.controller_share,
    )
    return {
        k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()
    }


CRAWL_FLAGS = {"stance_s": "--stance-duration", "swing_s": "--swing-duration",
               "step_amplitude": "--step-amplitude", "turn": "--turn"}  # fmt: skip
"""``CrawlParams`` fields set by their own ``crawl`` option: field -> option."""


def params_from_args(args: argparse.Namespace) -> Any:
    """The ``CrawlParams`` the options ask for (a bad value: UsageError naming its option)."""
    from icub_cpg.behaviors.crawl import CrawlParams

    kw: dict[str, Any] = {"feedback": not args.no_feedback}
    for key, flag in CRAWL_FLAGS.items():
        v = getattr(args, flag.removeprefix("--").replace("-", "_"))
        if v is not None:
            kw[key] = v
    try:
        return CrawlParams(**kw)
    except ValueError as exc:  # CrawlParams names the field first: "stance_s: expected ..."
        name, _, why = str(exc).partition(":")
        if name not in CRAWL_FLAGS:
            raise  # not one of the options: a bug
        raise UsageError(f"{CRAWL_FLAGS[name]}:{why}") from None


CHANGE_NAMES = {"stance": "stance_s", "swing": "swing_s", "step": "step_amplitude",
                "turn": "turn"}  # fmt: skip
"""Short names ``--change`` accepts (any ``CrawlParams`` field name works too)."""


def parse_changes(
    specs: Sequence[str], duration: float, params: Any
) -> list[tuple[float, dict[str, Any]]]:
    """``--change T:NAME=VALUE[,NAME=VALUE...]`` -> ``(t, {field: value})``, checked against
    the parameters they would produce (bad input raises UsageError naming ``--change``)."""
    from icub_cpg.behaviors.crawl import changed

    out: list[tuple[float, dict[str, Any]]] = []
    current = params
    for spec in specs:
        when, sep, rest = spec.partition(":")
        try:
            t = float(when)
        except ValueError:
            t = math.nan
        if not sep or not rest or not math.isfinite(t) or not 0.0 < t < duration:
            raise UsageError(f"--change: expected T:NAME=VALUE with 0 < T < {duration:g} s "
                             f"(e.g. 10:stance=0.8), got {spec!r}")  # fmt: skip
        kw: dict[str, Any] = {}
        for item in rest.split(","):
            name, eq, value = item.partition("=")
            name = CHANGE_NAMES.get(name.strip(), name.strip())
            try:
                if not eq:
                    raise ValueError
                if isinstance(getattr(params, name, None), bool):
                    word = value.strip().lower()
                    if word not in ("true", "false", "1", "0", "yes", "no"):
                        raise ValueError
                    kw[name] = word in ("true", "1", "yes")
                else:
                    kw[name] = float(value)
            except ValueError:
                msg = f"--change: expected NAME=VALUE, got {item!r} in {spec!r}"
                raise UsageError(msg) from None
        try:
            current = changed(current, **kw)
        except ValueError as exc:  # the field's own check, naming the field
            raise UsageError(f"--change {spec!r}: {exc}") from None
        out.append((t, kw))
    return out


def cmd_crawl(args: argparse.Namespace) -> dict[str, Any]:
    """Run ``icub-cpg crawl``: its JSON result."""
    from icub_cpg.sim.worlds import Flat, Slope

    params = params_from_args(args)
    changes = parse_changes(args.change or [], args.duration, params)
    video = output_path("--video", args.video, (".mp4",))
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    log = output_path("--log", args.log, (".npz", ".csv"))
    world = Slope(args.slope) if args.slope else Flat()
    rec, crawler = crawl_once(params, args.duration, world=world, model=args.model, seed=args.seed,
                              push_ns=args.push, touch_fault=args.touch_fault, video=video,
                              progress=None if args.json else "crawl",
                              changes=changes)  # fmt: skip
    result = summary(rec)
    if log is not None:
        write_log(log, rec, crawler)
        print(f"wrote {log}", file=sys.stderr)
    if plot is not None:
        from icub_cpg.analysis.gait_plots import crawl_figure

        crawl_figure(rec.arrays(), crawler.log, result).savefig(plot, dpi=110)
        print(f"wrote {plot}", file=sys.stderr)
    return result


def write_log(path: Path, rec: CrawlRun, crawler: Any) -> None:
    """Trajectories to .npz (all arrays) or .csv (time, base, touch, joint targets and angles)."""
    from icub_cpg.robot.icub import JOINT_NAMES

    a = rec.arrays()
    osc = {f"osc_{k}": np.array(v) for k, v in crawler.log.items() if k != "t"}
    if path.suffix.lower() == ".npz":
        np.savez_compressed(path, joint_names=np.array(JOINT_NAMES), **a, **osc)
        return
    cols = ["t", "x", "y", "z", "qw", "qx", "qy", "qz", "touch_left_arm", "touch_right_arm",
            "touch_left_leg", "touch_right_leg"]  # fmt: skip
    cols += [f"q_{j}" for j in JOINT_NAMES] + [f"target_{j}" for j in JOINT_NAMES]
    data = np.column_stack([a["t"], a["base_pos"], a["base_quat"], a["touch"], a["q"], a["target"]])
    np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="", fmt="%.6g")


MAX_PUSH_NS = 100.0
"""Largest ``--push`` impulse (N s) either way."""


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``crawl`` command."""
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import LIMBS

    d = CrawlParams()
    p = sub.add_parser("crawl", help="crawl on all fours with the closed-loop trot (seed Sec. 4)")
    p.add_argument("--duration", type=number(0, 3600, "s", open_lo=True), default=20.0,
                   help="simulated seconds, more than 0 to 3600 (default 20)")  # fmt: skip
    p.add_argument("--stance-duration", type=float,
                   help=f"stance duration in s, 0.2 to 5 (default {d.stance_s:g})")  # fmt: skip
    p.add_argument("--swing-duration", type=float,
                   help=f"swing duration in s, 0.15 to 2 (default {d.swing_s:g})")  # fmt: skip
    p.add_argument("--step-amplitude", type=float,
                   help=f"hip pitch amplitude in rad, 0 to 0.45 "
                        f"(default {d.step_amplitude:g})")  # fmt: skip
    p.add_argument("--turn", type=float,
                   help=f"turning input in rad, -0.5 to 0.5, positive turns left "
                        f"(default {d.turn:g})")  # fmt: skip
    p.add_argument("--slope", type=number(-MAX_SLOPE_DEG, MAX_SLOPE_DEG, "deg"), default=0.0,
                   help=f"floor slope in deg, -{MAX_SLOPE_DEG:g} to {MAX_SLOPE_DEG:g}, "
                        "uphill > 0 (default 0)")  # fmt: skip
    p.add_argument("--no-feedback", action="store_true", help="open loop: no touch feedback")
    p.add_argument("--model", type=model, default=DEFAULT_MODEL, help=model_help())
    add_seed(p)
    p.add_argument("--push", type=number(-MAX_PUSH_NS, MAX_PUSH_NS, "N s"), default=0.0,
                   help=f"sideways impulse on the chest at mid-run, N s, -{MAX_PUSH_NS:g} to "
                        f"{MAX_PUSH_NS:g}: positive pushes the robot to its left (world +y), "
                        "negative to its right (default 0: none)")  # fmt: skip
    p.add_argument("--touch-fault", metavar="LIMB", type=name(LIMBS),
                   help=f"this limb's touch sensor reads no contact: {hyphenated(LIMBS)} "
                        "(default: none)")  # fmt: skip
    p.add_argument("--change", action="append", metavar="T:NAME=VALUE",
                   help="change a parameter while crawling, T s after the start (repeatable; "
                        "NAME: stance, swing, step, turn or a CrawlParams field), "
                        "e.g. 10:stance=0.8")  # fmt: skip
    p.add_argument("--video", help="write an MP4 of the run (.mp4)")
    p.add_argument("--plot", help="write the gait figure (.png, .pdf or .svg)")
    p.add_argument("--log", help="write the trajectories (.npz or .csv)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_crawl, emits=True)


def _sweep_job(job: tuple[dict[str, Any], int, float, float, str | None, float]) -> dict[str, Any]:
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.sim.worlds import Flat, Slope

    kw, seed, duration, slope, fault, push = job
    world = Slope(slope) if slope else Flat()
    rec, _ = crawl_once(CrawlParams(**kw), duration, world=world, seed=seed, touch_fault=fault,
                        push_ns=push)  # fmt: skip
    return {"params": kw, "seed": seed, "slope": slope, "touch_fault": fault, "push_ns": push,
            **summary(rec)}  # fmt: skip


def run_many(
    jobs: list[tuple[Any, ...]],
    workers: int = 2,
    label: str = "runs",
    fn: Callable[[Any], dict[str, Any]] | None = None,
) -> list[dict[str, Any]]:
    """Run crawl jobs ``(params, seed, duration, slope_deg, touch_fault, push_ns)`` in parallel
    processes, with a progress bar on stderr; results in job order.  ``fn`` (a module-level
    function, so that the processes can import it) runs other jobs instead."""
    from multiprocessing import get_context

    from tqdm import tqdm

    out: list[dict[str, Any]] = []
    with get_context("spawn").Pool(workers) as pool:
        work = pool.imap(fn or _sweep_job, jobs)
        for r in tqdm(work, total=len(jobs), desc=label, file=sys.stderr):
            out.append(r)
    return out


INFANT_STANCES = (0.8, 0.904, 1.0, 1.1, 1.2)
"""Stance durations (s) of the speed sweep behind the infant-features figure."""
SWEEP_SEEDS = (0, 1, 2, 3)
"""Seeds of each stance setting in the sweep (20 runs in all)."""
SWEEP_RAMP_S = 3.0
"""The sweep's crawls grow their step over 3 s (``CrawlParams.ramp_s``): started at full
amplitude, the 0.8 s stance fell at ~2 s with an earlier gait.  (The current one does not:
0 falls in 12 runs without the ramp, seeds 0-11.)"""


def speed_sweep(
    seeds: tuple[int, ...] = SWEEP_SEEDS, duration: float = 20.0
) -> list[dict[str, Any]]:
    """Crawls at several stance durations with the swing duration held (infant features)."""
    jobs = [
        ({"stance_s": s, "ramp_s": SWEEP_RAMP_S}, seed, duration, 0.0, None, 0.0)
        for s in INFANT_STANCES
        for seed in seeds
    ]
    return run_many(jobs, label="speed sweep")


SLOPE_FIGURE_RUNS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("feedback, incline-aware steering (default)", {}),
    ("feedback, level-ground steering", {"roll_reversal_deg": 0.0}),
    ("open loop", {"feedback": False}),
)
"""The variants of the slope-steering figure (label, ``CrawlParams`` changes)."""


def _slope_job(job: tuple[dict[str, Any], int, float, float]) -> dict[str, Any]:
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import base_heading
    from icub_cpg.sim.worlds import Slope

    kw, seed, duration, degrees = job
    rec, crawler = crawl_once(CrawlParams(**kw), duration, world=Slope(degrees), seed=seed)
    a = rec.arrays()
    heading = np.unwrap(base_heading(a["base_quat"]))
    return {"params": kw, "seed": seed, "t": a["t"], "xy": a["base_pos"][:, :2],
            "heading_deg": np.degrees(heading - heading[0]), "fell_at_s": rec.fell_at_s,
            "incline": np.array(crawler.incline_log).reshape(-1, 2)}  # fmt: skip


def slope_steering_figure(
    seeds: tuple[int, ...] = (0, 1, 2, 3), duration: float = 20.0, degrees: float = 8.0
) -> Any:
    """Crawl up the slope with each of :data:`SLOPE_FIGURE_RUNS` and draw paths, headings
    and the crawler's incline estimate."""
    from icub_cpg.analysis.gait_plots import slope_figure

    jobs = [(kw, s, duration, degrees) for _, kw in SLOPE_FIGURE_RUNS for s in seeds]
    res = run_many(jobs, label="slope runs", fn=_slope_job)
    n = len(seeds)
    groups = [(label, res[i * n : (i + 1) * n]) for i, (label, _) in enumerate(SLOPE_FIGURE_RUNS)]
    return slope_figure(groups, degrees)


def infant_features_figure() -> Any:
    """Run the speed sweep and draw speed vs stance duration and swing duration vs speed."""
    from icub_cpg.analysis.gait_plots import infant_figure

    return infant_figure(speed_sweep())
