"""``icub-cpg pose`` and ``icub-cpg view``: the simulated iCub, standing still."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any


def world_from_name(value: str) -> Any:
    """``flat``, ``slope:DEG`` or ``drums`` -> a world options object."""
    from icub_cpg.sim.worlds import DrumStand, Flat, Slope

    if value == "flat":
        return Flat()
    if value == "drums":
        return DrumStand()
    if value.startswith("slope:"):
        try:
            return Slope(float(value.split(":", 1)[1]))
        except ValueError as exc:
            raise ValueError(f"WORLD: {exc}") from None
    raise ValueError(f"WORLD: expected flat, slope:DEG or drums, got {value!r}")


def output_path(flag: str, value: str | None, suffixes: tuple[str, ...]) -> Path | None:
    """Check an output file name (suffix, existing folder) before a long run starts."""
    if value is None:
        return None
    path = Path(value)
    if path.suffix.lower() not in suffixes:
        raise ValueError(f"{flag}: expected a {' or '.join(suffixes)} file name, got {value!r}")
    if path.parent != Path() and not path.parent.is_dir():
        raise ValueError(f"{flag}: folder {str(path.parent)!r} does not exist")
    return path


def video_path(value: str | None) -> Path | None:
    """Check a ``--video`` file name."""
    return output_path("--video", value, (".mp4",))


def start_video(robot: Any, path: Path | None) -> bool:
    """Start recording if a renderer works; otherwise say why on stderr."""
    if path is None:
        return False
    from icub_cpg.sim.render import renderer_available

    ok, why = renderer_available()
    if not ok:
        print(f"icub-cpg: no video: offscreen rendering unavailable ({why})", file=sys.stderr)
        return False
    robot.record_video(path)
    return True


def cmd_pose(args: argparse.Namespace) -> dict[str, Any]:
    from icub_cpg.behaviors.loop import run
    from icub_cpg.behaviors.posture import PostureHold
    from icub_cpg.robot.icub import POSTURES
    from icub_cpg.robot.safety import SafeRobot
    from icub_cpg.sim.robot import SimRobot

    if args.name not in POSTURES:
        raise ValueError(f"NAME: unknown posture {args.name!r} (known: {', '.join(POSTURES)})")
    if not 0 < args.duration <= 600:
        raise ValueError(f"--duration: expected 0 to 600 s, got {args.duration!r}")
    video = video_path(args.video)
    robot = SimRobot(model=args.model, posture=args.name, seed=args.seed)
    recording = start_video(robot, video)
    reading = run(SafeRobot(robot), PostureHold(args.name), args.duration,
                  progress=None if args.json else f"pose {args.name}")  # fmt: skip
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
    import mujoco.viewer

    from icub_cpg.sim.worlds import build_world, initial_state

    model = build_world(world, args.model)
    mujoco.viewer.launch(model, initial_state(model, world))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``pose`` and ``view`` commands."""
    p = sub.add_parser("pose", help="place the robot in a named posture on the floor and hold it")
    p.add_argument("name", metavar="NAME", help="all_fours or sitting")
    p.add_argument("--duration", type=float, default=5.0, help="seconds to hold (default 5)")
    p.add_argument("--model", default="iCubGazeboV2_5", help="icub-models robot name")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--video", help="write an MP4 of the run")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_pose, emits=True)

    v = sub.add_parser("view", help="open the MuJoCo viewer on a world (needs a display)")
    v.add_argument("world", metavar="WORLD", nargs="?", default="flat",
                   help="flat (default), slope:DEG or drums")  # fmt: skip
    v.add_argument("--model", default="iCubGazeboV2_5")
    v.set_defaults(func=cmd_view, emits=False)
