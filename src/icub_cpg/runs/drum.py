"""The simulated iCub on its drum stand playing a score, measured against the score."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from icub_cpg.analysis.drumming import evaluate
from icub_cpg.behaviors.drum import DrumBehavior
from icub_cpg.behaviors.episode import Episode, run_episode
from icub_cpg.behaviors.loop import CONTROL_DT
from icub_cpg.behaviors.score import Score, ScoreError
from icub_cpg.robot.protocol import Reading, SelfContact, find
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.video import start_video
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand, HitDetector

MOVE_DRUM = "tom"
"""The drum ``moving_drums`` slides."""
MOVE_BY = (0.0, -0.05, 0.0)
"""How far (m, world axes) it slides: 5 cm sideways towards the snare, which leaves the old
aim of the left stick on the tom's rim (``docs/drumming.md``)."""
MOVE_FROM = 0.4
"""When the slide starts, as a share of the run."""
MOVE_TIME = 3.0
"""How long the slide takes (s)."""


@dataclass
class DrumRun:
    """A drum run: its JSON result, the behaviour (its log) and the robot (its hit log)."""

    result: dict[str, Any]
    behavior: DrumBehavior
    robot: SimRobot
    episode: Episode
    warnings: list[str] = field(default_factory=list)


def drum_once(
    score: Score,
    duration: float,
    *,
    feedback: bool = True,
    vision: bool = True,
    moving_drums: bool = False,
    seed: int = 0,
    video: Path | None = None,
    score_file: str | Path | None = None,
    progress: str | None = None,
    check: bool = True,
) -> DrumRun:
    """Play ``score`` for ``duration`` s on the drum stand; ``feedback``: hits freeze the limb
    (Eqs 1-2); ``vision``: drum positions from the eye cameras (else the nominal kit);
    ``moving_drums``: slide :data:`MOVE_DRUM` by :data:`MOVE_BY` mid-run; ``score_file``:
    watched while playing, a valid change heard from the next bar; ``check``: refuse a score
    the arms cannot play without meeting (``ScoreError`` naming the beats and the bodies,
    :meth:`DrumBehavior.conflicts`) before playing."""
    robot = SimRobot(DrumStand(), seed=seed)
    warnings: list[str] = []
    why_not = start_video(robot, video)
    if why_not:
        warnings.append(why_not)
    rims = HitDetector(robot.model, threshold=robot.HIT_THRESHOLD, zone="rim")
    robot.add_step_hook(rims.update)
    behavior = DrumBehavior(score, feedback=feedback, vision=vision, score_file=score_file)
    if check:
        why = behavior.conflicts(robot, robot.read())
        if why:
            robot.close()
            raise ScoreError(f"{score_file or 'the score'}: the robot cannot play this score: "
                             + "; ".join(why))  # fmt: skip
    t_move = MOVE_FROM * duration
    steps = max(1, round(MOVE_TIME / CONTROL_DT))

    contact = find(robot, SelfContact)
    self_peak = [0.0 if contact is None else contact.self_contact_peak_n()]

    def slide(reading: Reading) -> None:
        if contact is not None:
            self_peak[0] = max(self_peak[0], contact.self_contact_peak_n())
        if moving_drums and t_move <= reading.time < t_move + MOVE_TIME:
            robot.move_drum(MOVE_DRUM, *(v / steps for v in MOVE_BY))

    ep = run_episode(SafeRobot(robot), behavior, duration, record=False, on_tick=slide,
                     progress=progress)  # fmt: skip
    robot.close()
    result = evaluate(behavior.scheduled, robot.hit_log, duration)
    warnings += list(behavior.messages)
    if not result["scheduled"]:
        warnings.append("run too short for timing figures: no beat was due within it "
                        "(timing_error_ms and hit_rate are null)")  # fmt: skip
        result["hit_rate"] = None
    if result["missed"] == result["scheduled"]:
        if result["scheduled"]:
            warnings.append("no beat was hit: timing_error_ms is null")
        result["timing_error_ms"] = dict.fromkeys(result["timing_error_ms"])
    result["dofs"] = len(behavior.dofs)
    result["realtime_factor"] = ep.realtime_factor
    result["max_target_step_rad"] = behavior.max_step
    result["vision_frames"] = behavior.vision_frames
    result["rim_hits"] = [{"drum": d, "time_s": t} for d, t, _f in rims.hits if t <= duration]
    result["self_contact_peak_n"] = self_peak[0]
    result["score"] = score.as_dict()
    if moving_drums:
        result["moved_drum"] = {"drum": MOVE_DRUM, "by_m": list(MOVE_BY), "from_s": t_move,
                                "to_s": t_move + MOVE_TIME}  # fmt: skip
    result["warnings"] = warnings
    return DrumRun(result, behavior, robot, ep, warnings)
