"""``icub-cpg scenario``: crawl to the toy around the obstacles the robot sees (seed Sec. 6)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from icub_cpg.cli.options import (
    DEFAULT_MODEL,
    add_seed,
    integer,
    model,
    model_help,
    name,
    output_path,
    room_layout,
)


def cmd_scenario(args: argparse.Namespace) -> dict[str, Any]:
    """Run ``icub-cpg scenario``: its JSON result."""
    layout = room_layout(args.layout, args.random_layout)
    video = output_path("--video", args.video, (".mp4",))
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    from icub_cpg.runs.scenario import run_scenario

    run = run_scenario(layout, model=args.model, seed=args.seed, randomize=args.randomize,
                       video=video, progress=None if args.json else "scenario",
                       start=args.start)  # fmt: skip
    if plot is not None:
        from icub_cpg.runs.scenario_plot import scenario_figure

        scenario_figure(run).savefig(plot, dpi=110)
        print(f"wrote {plot}", file=sys.stderr)
    return run.result


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``scenario`` command."""
    p = sub.add_parser("scenario", help="from sitting, crawl to the toy around the obstacles "
                       "it sees, reach it, sit")  # fmt: skip
    p.add_argument("--layout", metavar="FILE", help="a room layout (YAML, docs/scenario.md)")
    p.add_argument("--random-layout", metavar="SEED", type=integer(0, 2**32 - 1),
                   help="a random room from SEED, 0 to 4294967295: the toy 1.5-3 m away, "
                        "1-3 obstacles")  # fmt: skip
    p.add_argument("--start", type=name(("sitting", "all_fours")), default="sitting",
                   help="start posture: sitting (the transition onto all fours first) or "
                        "all-fours (default sitting)")  # fmt: skip
    p.add_argument("--model", type=model, default=DEFAULT_MODEL, help=model_help())
    add_seed(p)
    p.add_argument("--randomize", metavar="SEED", type=integer(0, 2**32 - 1),
                   help="run on randomized physics drawn from SEED (as for crawl; default: "
                        "nominal physics)")  # fmt: skip
    p.add_argument("--video", help="write an MP4 of the run (.mp4)")
    p.add_argument("--plot", help="write the seed's Fig 14 from the run (.png, .pdf or .svg)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_scenario, emits=True)
