"""``icub-cpg pose`` and ``icub-cpg view``: the simulated iCub, standing still."""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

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

if TYPE_CHECKING:
    from icub_cpg.sim.robot import SimRobot
    from icub_cpg.sim.worlds import World

__all__ = ["output_path", "register", "start_video", "video_path", "world_from_name"]

MAX_SLOPE_DEG = 20.0
"""Steepest floor a command accepts (deg); the same bound as ``sim.worlds.MAX_SLOPE_DEG``."""


def world_from_name(value: str) -> World:
    """``flat``, ``slope:DEG`` or ``drums`` -> a world options object (bad input: UsageError
    naming WORLD)."""
    from icub_cpg.sim.worlds import DrumStand, Flat, Slope

    if value == "flat":
        return Flat()
    if value == "drums":
        return DrumStand()
    if value.startswith("slope:"):
        text = value.split(":", 1)[1]
        try:
            degrees = float(text)
        except ValueError:
            degrees = math.nan
        if not math.isfinite(degrees) or abs(degrees) > MAX_SLOPE_DEG:
            raise UsageError(f"WORLD: slope:DEG expects DEG from -{MAX_SLOPE_DEG:g} to "
                             f"{MAX_SLOPE_DEG:g}, got {text!r}")  # fmt: skip
        return Slope(degrees)
    raise UsageError(f"WORLD: expected flat, slope:DEG or drums, got {value!r}")


def video_path(value: str | None) -> Path | None:
    """Check a ``--video`` file name."""
    return output_path("--video", value, (".mp4",))


def start_video(robot: SimRobot, path: Path | None) -> bool:
    """Start recording if a renderer works (:func:`icub_cpg.runs.video.start_video`);
    otherwise say why on stderr."""
    from icub_cpg.runs.video import start_video as start

    why_not = start(robot, path)
    if why_not:
        print(f"icub-cpg: {why_not}", file=sys.stderr)
    return path is not None and why_not is None


def cmd_pose(args: argparse.Namespace) -> dict[str, Any]:
    from icub_cpg.behaviors.episode import run_episode
    from icub_cpg.behaviors.posture import PostureHold
    from icub_cpg.robot.safety import SafeRobot
    from icub_cpg.sim.robot import SimRobot

    video = video_path(args.video)
    robot = SimRobot(model=args.model, posture=args.name, seed=args.seed)
    recording = start_video(robot, video)
    ep = run_episode(SafeRobot(robot), PostureHold(args.name), args.duration, record=False,
                     progress=None if args.json else f"pose {args.name}")  # fmt: skip
    reading = ep.last
    if recording:
        print(f"wrote {robot.close()}", file=sys.stderr)
    return {
        "posture": args.name,
        "torso_height_m": robot.torso_height(),
        "floor_contacts": robot.floor_contacts(),
        "touch_n": dict(reading.touch),
        "stayed_up": robot.stayed_up(args.name),
        "time_s": reading.time,
    }


def cmd_view(args: argparse.Namespace) -> int:
    world = world_from_name(args.world)
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        print(
            "icub-cpg view: no display here (DISPLAY is not set). Record a video instead, e.g.\n"
            "    icub-cpg pose all_fours --video pose.mp4\n"
            "    icub-cpg crawl --video crawl.mp4",
            file=sys.stderr,
        )
        return 1
    from icub_cpg.sim.viewer import view

    view(world, args.model)
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``pose`` and ``view`` commands."""
    from icub_cpg.robot.icub import POSTURES

    p = sub.add_parser("pose", help="place the robot in a named posture on the floor and hold it")
    p.add_argument("name", metavar="NAME", type=name(tuple(POSTURES)),
                   help=f"posture: {hyphenated(POSTURES)} (underscores work too)")  # fmt: skip
    p.add_argument("--duration", type=number(0, 600, "s", open_lo=True), default=5.0,
                   help="simulated seconds to hold, more than 0 to 600 (default 5)")  # fmt: skip
    p.add_argument("--model", type=model, default=DEFAULT_MODEL, help=model_help())
    add_seed(p)
    p.add_argument("--video", help="write an MP4 of the run (.mp4)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_pose, emits=True)

    v = sub.add_parser("view", help="open the MuJoCo viewer on a world (needs a display)")
    v.add_argument("world", metavar="WORLD", nargs="?", default="flat",
                   help=f"flat (default), slope:DEG (DEG from -{MAX_SLOPE_DEG:g} to "
                        f"{MAX_SLOPE_DEG:g}, uphill > 0) or drums")  # fmt: skip
    v.add_argument("--model", type=model, default=DEFAULT_MODEL, help=model_help())
    v.set_defaults(func=cmd_view, emits=False)
