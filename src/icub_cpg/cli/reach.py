"""``icub-cpg reach``: the palm to a target, seated or on all fours (issue 16, seed
"Reaching")."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import Any

from icub_cpg.cli.options import (
    DEFAULT_MODEL,
    UsageError,
    add_seed,
    model,
    model_help,
    name,
    number,
    output_path,
)

MAX_COORD_M = 5.0
"""Largest target coordinate or floor speed the command accepts (m, m/s): catches unit
mistakes (a target in cm)."""


def vector(n: int, what: str) -> Callable[[str], tuple[float, ...]]:
    """An argparse type: ``n`` comma-separated finite numbers, each within +-MAX_COORD_M."""
    shape = ",".join("XYZ"[:n]) if what == "m" else "VX,VY"

    def parse(text: str) -> tuple[float, ...]:
        parts = text.split(",")
        if len(parts) != n:
            raise argparse.ArgumentTypeError(f"expected {shape} ({n} numbers), got {text!r}")
        try:
            values = tuple(float(p) for p in parts)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {shape} as numbers, got {text!r}") from None
        if not all(math.isfinite(v) and abs(v) <= MAX_COORD_M for v in values):
            raise argparse.ArgumentTypeError(
                f"expected finite values within +-{MAX_COORD_M:g} {what}, got {text!r}"
            )
        return values

    parse.__name__ = "vector"
    return parse


def cmd_reach(args: argparse.Namespace) -> dict[str, Any]:
    """Run ``icub-cpg reach``: its JSON result."""
    from icub_cpg.cli.sim_commands import video_path
    from icub_cpg.runs.reach import reach_once

    if args.target is None:
        if args.moving is not None:
            raise UsageError("--moving: needs --target X,Y,Z (where the moving target starts)")
        raise UsageError("--target: required (X,Y,Z in m, robot start frame)")
    video = video_path(args.video)
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    run = reach_once(args.target, hand=args.hand, posture=args.posture, moving=args.moving,
                     duration=args.duration, model=args.model, seed=args.seed, video=video,
                     progress="reach" if args.duration >= 10 else None)  # fmt: skip
    if plot is not None:
        from icub_cpg.analysis.reach_plots import reach_figure

        reach_figure(run).savefig(plot, dpi=120)
        print(f"wrote {plot}", file=sys.stderr)
    return run.summary


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``reach`` command."""
    p = sub.add_parser("reach", help="put a palm on a target, seated or on all fours")
    p.add_argument("--target", type=vector(3, "m"),
                   help="X,Y,Z (m) in the robot's start frame: x forward, y left, z up, "
                        "origin on the floor under the root link; Z = 0: a floor mark")  # fmt: skip
    p.add_argument(
        "--hand",
        type=name(("left", "right", "auto")),
        default="auto",
        help="left, right or auto (the one that gets nearer; default auto)",
    )
    p.add_argument(
        "--posture",
        type=name(("sitting", "all_fours")),
        default="sitting",
        help="sitting (default) or all-fours (underscores work too)",
    )
    p.add_argument(
        "--moving",
        type=vector(2, "m/s"),
        help="VX,VY: the target moves on the floor at this velocity (m/s)",
    )
    p.add_argument("--duration", type=number(0, 120, "s", open_lo=True), default=4.0,
                   help="simulated seconds, more than 0 to 120 (default 4)")  # fmt: skip
    p.add_argument("--model", type=model, default=DEFAULT_MODEL, help=model_help())
    add_seed(p)
    p.add_argument("--video", help="write an MP4 of the run (.mp4)")
    p.add_argument("--plot", help="write goals, trajectories and the palm's distance "
                                  "(.png, .pdf or .svg)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_reach, emits=True)
