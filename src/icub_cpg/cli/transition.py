"""``icub-cpg transition FROM TO``: sitting <-> all fours in simulation, measured."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from icub_cpg.cli.options import (
    DEFAULT_MODEL,
    MAX_SEED,
    UsageError,
    add_seed,
    integer,
    model,
    model_help,
    name,
    output_path,
)

__all__ = ["register"]

POSTURE_NAMES = ("sitting", "all_fours")
"""The postures a transition goes between."""


def cmd_transition(args: argparse.Namespace) -> dict[str, Any]:
    from icub_cpg.runs.transition import summary, transition_once

    if args.start == args.end:
        raise UsageError(f"TO: expected the other posture than FROM ({args.start}), got "
                         f"{args.end.replace('_', '-')}")  # fmt: skip
    video = output_path("--video", args.video, (".mp4",))
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    run = transition_once(args.start, args.end, model=args.model, seed=args.seed,
                          randomize=args.randomize, video=video, mirror=args.mirror)  # fmt: skip
    result = summary(run)
    if plot is not None:
        import numpy as np

        from icub_cpg.analysis.transition_plots import transition_figure

        tr = run.transitions[0]
        a = run.episode.arrays()
        n = min(len(tr.log.t), len(a["q"]))
        title = (f"{args.start} -> {args.end} ({args.model}, seed {args.seed}): "
                 f"{'success' if result['success'] else 'failed'}")  # fmt: skip
        fig = transition_figure(np.array(tr.log.t[:n]), np.array(tr.log.goal[:n]),
                                np.array(tr.log.target[:n]), a["q"][:n],
                                [(p.name, p.start_s) for p in tr.phases], title)  # fmt: skip
        fig.savefig(plot, dpi=110)
        print(f"wrote {plot}", file=sys.stderr)
    return result


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``transition`` command."""
    p = sub.add_parser("transition", help="go from sitting to all fours or back (keyframes on "
                       "the discrete primitives), measured")  # fmt: skip
    shown = "sitting or all-fours (underscores work too)"
    p.add_argument("start", metavar="FROM", type=name(POSTURE_NAMES), help=f"start: {shown}")
    p.add_argument("end", metavar="TO", type=name(POSTURE_NAMES), help=f"end: {shown}")
    p.add_argument("--model", type=model, default=DEFAULT_MODEL, help=model_help())
    add_seed(p)
    p.add_argument("--randomize", metavar="SEED", type=integer(0, MAX_SEED),
                   help=f"run on randomized physics drawn from SEED, 0 to {MAX_SEED}")  # fmt: skip
    p.add_argument("--mirror", action="store_true", help="the transition's mirror image, left "
                   "for right (sitting -> all fours: onto the left thigh)")  # fmt: skip
    p.add_argument("--video", help="write an MP4 of the run (.mp4)")
    p.add_argument("--plot", help="write joint goals and trajectories with the keyframe times "
                   "(.png, .pdf or .svg)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_transition, emits=True)
