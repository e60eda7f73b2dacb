"""``icub-cpg drum``: the iCub on its drum stand plays a score (issue 5, seed "Drumming")."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from icub_cpg.cli.options import UsageError, add_seed, integer, number, output_path


def cmd_drum(args: argparse.Namespace) -> dict[str, Any]:
    """Run ``icub-cpg drum``: its JSON result."""
    from icub_cpg.behaviors.score import ScoreError, load_score, random_score
    from icub_cpg.cli.sim_commands import video_path
    from icub_cpg.runs.drum import drum_once

    source = args.score
    if args.score is None:
        score = random_score(args.random_score)
        source = f"--random-score {args.random_score}"
    else:
        try:
            score = load_score(args.score)
        except ScoreError as exc:  # names the file, line and field
            raise UsageError(str(exc)) from None
    video = video_path(args.video)
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    try:
        run = drum_once(score, args.duration, feedback=not args.no_feedback,
                        vision=not args.no_vision, moving_drums=args.moving_drums,
                        seed=args.seed, video=video, score_file=args.score,
                        progress="drum" if args.duration >= 5 else None)  # fmt: skip
    except ScoreError as exc:  # a score the arms cannot play: refused before playing
        raise UsageError(str(exc).replace("the score:", f"{source}:", 1)) from None
    if video is not None and not any(w.startswith("no video") for w in run.warnings):
        print(f"wrote {video}", file=sys.stderr)
    if plot is not None:
        from icub_cpg.analysis.drum_plots import fig5

        fig5(run.behavior, run.robot.hit_log).savefig(plot, dpi=120)
        print(f"wrote {plot}", file=sys.stderr)
    return run.result


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``drum`` command."""
    p = sub.add_parser("drum", help="play a drum score on the drum stand (seed: Drumming)")
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--score",
                       help="score file (YAML, e.g. examples/scores/basic.yaml; watched while "
                            "playing: edits take effect at the next bar)")  # fmt: skip
    which.add_argument("--random-score", metavar="SEED", type=integer(0, 2**32 - 1),
                       help="play a random valid score drawn from SEED, 0 to 4294967295 "
                            "(tempo 1-2 beats/s, 4-8 beats, any drum each part reaches, "
                            "rests; behaviors.score.random_score); the JSON's score says "
                            "what it was")  # fmt: skip
    p.add_argument("--duration", type=number(0, 600, "s", open_lo=True), default=30.0,
                   help="simulated seconds to play, more than 0 to 600 (default 30)")  # fmt: skip
    p.add_argument("--moving-drums", action="store_true", help="slide the tom 5 cm mid-run")
    p.add_argument("--no-feedback", action="store_true", help="no contact feedback (Eqs 1-2)")
    p.add_argument("--no-vision", action="store_true", help="nominal drum positions, no eyes")
    p.add_argument("--video", help="write an MP4 of the run (.mp4)")
    p.add_argument("--plot", help="write the seed's Fig. 5 from this run (.png, .pdf or .svg)")
    add_seed(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_drum, emits=True)
