"""``icub-cpg drum``: the iCub on its drum stand plays a score (issue 5, seed "Drumming")."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from icub_cpg.cli.options import UsageError, add_seed, number, output_path

MOVE_DRUM = "tom"
MOVE_BY = (0.0, -0.05, 0.0)
"""``--moving-drums``: the tom slides 5 cm sideways on the floor, towards the snare (world -y;
0.5 cm of floor is left between their shells), over ``MOVE_TIME`` s from 40 % of the run.

A stick aims at a spot ``SPOT`` (0.4) radii off a drum's centre on its own side
(``behaviors.drum``): the left stick 3 cm left of the 7.5 cm tom's centre.  Slid 5 cm towards
the snare, the tom puts that old spot 8 cm from its new centre, past its 6 cm head (inside the
1.5 cm rim, ``worlds.RIM_WIDTH``) and past the shell's edge: a stick aimed at the old spot
strikes the rim.  (A 5 cm slide straight ahead or back leaves the old spot 5.8 cm from the
centre, still on the head, and one away from the snare 2 cm; a spot on the centre would stay on
the head whichever way a drum slid 5 cm.  The snare cannot slide straight towards the tom:
the shells would overlap.)"""
MOVE_TIME = 3.0


def cmd_drum(args: argparse.Namespace) -> dict[str, Any]:
    from icub_cpg.analysis.drumming import evaluate
    from icub_cpg.behaviors.drum import DrumBehavior
    from icub_cpg.behaviors.loop import CONTROL_DT, run
    from icub_cpg.behaviors.score import ScoreError, load_score
    from icub_cpg.cli.sim_commands import start_video, video_path
    from icub_cpg.robot.safety import SafeRobot
    from icub_cpg.sim.robot import SimRobot
    from icub_cpg.sim.worlds import DrumStand, HitDetector

    try:
        score = load_score(args.score)
    except ScoreError as exc:  # names the file, line and field
        raise UsageError(str(exc)) from None
    video = video_path(args.video)
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    robot = SimRobot(DrumStand(), seed=args.seed)
    recording = start_video(robot, video)
    rims = HitDetector(robot.model, threshold=robot.HIT_THRESHOLD, zone="rim")
    robot.add_step_hook(rims.update)
    behavior = DrumBehavior(
        score, feedback=not args.no_feedback, vision=not args.no_vision, score_file=args.score
    )
    t_move = 0.4 * args.duration
    steps = max(1, round(MOVE_TIME / CONTROL_DT))

    def tick(reading: Any) -> None:
        if args.moving_drums and t_move <= reading.time < t_move + MOVE_TIME:
            robot.move_drum(MOVE_DRUM, *(v / steps for v in MOVE_BY))

    wall = time.perf_counter()
    run(SafeRobot(robot), behavior, args.duration, on_tick=tick,
        progress="drum" if args.duration >= 5 else None)  # fmt: skip
    wall = time.perf_counter() - wall
    if recording:
        print(f"wrote {robot.close()}", file=sys.stderr)
    result = evaluate(behavior.scheduled, robot.hit_log, args.duration)
    warnings = list(behavior.messages)
    if not result["scheduled"]:
        warnings.append("run too short for timing figures: no beat was due within it "
                        "(timing_error_ms and hit_rate are null)")  # fmt: skip
        result["hit_rate"] = None
    if result["missed"] == result["scheduled"]:
        if result["scheduled"]:
            warnings.append("no beat was hit: timing_error_ms is null")
        result["timing_error_ms"] = dict.fromkeys(result["timing_error_ms"])
    result["dofs"] = len(behavior.dofs)
    result["realtime_factor"] = args.duration / wall
    result["max_target_step_rad"] = behavior.max_step
    result["vision_frames"] = behavior.vision_frames
    result["rim_hits"] = [{"drum": d, "time_s": t} for d, t, _f in rims.hits if t <= args.duration]
    if args.moving_drums:
        result["moved_drum"] = {"drum": MOVE_DRUM, "by_m": list(MOVE_BY), "from_s": t_move,
                                "to_s": t_move + MOVE_TIME}  # fmt: skip
    result["warnings"] = warnings  # (left out of the JSON when empty)
    if plot is not None:
        from icub_cpg.analysis.drum_plots import fig5

        fig5(behavior, robot.hit_log).savefig(plot, dpi=120)
        print(f"wrote {plot}", file=sys.stderr)
    return result


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``drum`` command."""
    p = sub.add_parser("drum", help="play a drum score on the drum stand (seed: Drumming)")
    p.add_argument("--score", required=True,
                   help="score file (YAML, e.g. examples/scores/basic.yaml; watched while "
                        "playing: edits take effect at the next bar)")  # fmt: skip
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
