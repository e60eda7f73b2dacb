"""One run of the scenario in simulation: the room built from a layout, the phases of
:mod:`icub_cpg.behaviors.scenario`, and what the physics says happened.

The behaviour is given the robot (through the safety layer) and the object catalogue only
(marker ids, kinds, marker and footprint sizes: :func:`catalogue`); the true object positions
are read here, after the run, for the metrics, and by nothing the behaviour can reach.

The world is the layout in the robot's start frame (:func:`~icub_cpg.runs.layout.start_frame`):
the robot's root starts near (0, 0) facing +x, which is also the frame of the reading's
``base_pos`` and so of the robot's map.  Results (paths, maps) are in that frame.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from icub_cpg.behaviors.crawl import CrawlParams
from icub_cpg.behaviors.episode import Episode, run_episode
from icub_cpg.behaviors.reach import REACH_TOL
from icub_cpg.behaviors.scenario import (
    PHASES,
    Navigation,
    ReachToy,
    Sequencer,
    navigation_phases,
)
from icub_cpg.perception.room import ObjectInfo
from icub_cpg.robot.protocol import Reading, Robot
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs.crawl import CRAWL_FALL, DEFAULT_MODEL
from icub_cpg.runs.layout import MARKER_SIDE, Layout, start_frame
from icub_cpg.runs.transition import TRANSITION_FALL
from icub_cpg.runs.video import start_video
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.room import ContactCounter, body_point, move_object, object_positions
from icub_cpg.sim.worlds import Flat, Obstacle, Target

__all__ = ["REACH_M", "ScenarioRun", "catalogue", "room_world", "run_scenario"]

REACH_M = 0.25
"""``arrived``: when the crawl has stopped, the toy's footprint within this horizontal distance
(m) of a shoulder, ahead of the shoulders (the iCub's arm, shoulder to palm, is ~0.3 m)."""
MAX_S = 130.0
"""Longest run (s of simulated time): the crawl phase's own timeout is 110 s."""
HANDS = ("left", "right")
SHOULDER_BODIES = ("l_shoulder_1", "r_shoulder_1")


def room_world(layout: Layout) -> tuple[Flat, list[str]]:
    """The flat-floor world of ``layout`` (in the robot's start frame) and its object body
    names (the toy first)."""
    lay = start_frame(layout)
    objs: list[Obstacle | Target] = [Target(size=lay.target.size, pos=lay.target.pos,
                                            marker_id=lay.target.marker_id, name="toy",
                                            marker_side=MARKER_SIDE, solid=True)]  # fmt: skip
    for i, o in enumerate(lay.obstacles):
        objs.append(Obstacle(size=o.size, pos=o.pos, marker_id=o.marker_id, name=f"obstacle{i}",
                             marker_side=MARKER_SIDE))  # fmt: skip
    return Flat(objects=tuple(objs)), [o.name for o in objs]


def catalogue(layout: Layout) -> dict[int, ObjectInfo]:
    """What the robot is told of the room's objects: marker id, kind, plate side, half-width
    (the mean of the footprint's half sides), height, never their positions."""
    out = {}
    for kind, o in (("target", layout.target), *(("obstacle", o) for o in layout.obstacles)):
        out[o.marker_id] = ObjectInfo(o.marker_id, kind, MARKER_SIDE, sum(o.size[:2]) / 4,
                                      o.size[2])  # fmt: skip
    return out


@dataclass
class ScenarioRun:
    """A finished run: the JSON ``result`` and what the figure and tests need."""

    result: dict[str, object]
    episode: Episode
    nav: Navigation
    sequencer: Sequencer
    layout: Layout
    truth: dict[int, np.ndarray] = field(default_factory=dict)
    """True (x, y) of each object at the end, by marker id (start frame)."""
    touch_image: np.ndarray | None = None
    """With ``touch_snapshot``: an RGB image of the robot when it found its palm on the toy."""


def _box_distance(p: np.ndarray, centre: np.ndarray, half: np.ndarray) -> float:
    d = np.abs(np.asarray(p, float) - centre) - half
    return float(np.linalg.norm(np.maximum(d, 0.0)))


def run_scenario(
    layout: Layout,
    model: str = DEFAULT_MODEL,
    seed: int = 0,
    randomize: int | None = None,
    video: Path | None = None,
    progress: str | None = None,
    params: CrawlParams | None = None,
    moves: tuple[tuple[float, int, float, float], ...] = (),
    duration: float = MAX_S,
    start: str = "sitting",
    touch_snapshot: tuple[int, int] | None = None,
) -> ScenarioRun:
    """Run the scenario in ``layout``; ``moves``: (t s, marker id, x, y) obstacles moved to
    (x, y) (start frame) at t (the map-follows test); ``start``: ``sitting`` (the seed's
    scenario: the transition onto all fours first) or ``all_fours`` (placed on all fours, that
    phase not run); ``touch_snapshot`` (width, height): keep an image of the robot when it
    finds its palm on the toy (:attr:`ScenarioRun.touch_image`).  A fall is judged by
    ``runs.transition.TRANSITION_FALL`` while the robot
    gets onto all fours (it sits on its root link), by ``runs.crawl.CRAWL_FALL`` after."""
    world, names = room_world(layout)
    lay = start_frame(layout)
    nav, phases = navigation_phases(catalogue(layout), params, start=start)
    robot = SimRobot(world=world, model=model, seed=seed, randomize=randomize, posture=start)
    by_id = {b.marker_id: n for b, n in zip(lay.objects, names, strict=True)}
    counter = ContactCounter(robot, names[1:])
    toy_counter = ContactCounter(robot, names[:1])
    why_not = start_video(robot, video)
    if why_not:
        print(f"icub-cpg: {why_not}", file=sys.stderr)
    seq = Sequencer(phases)
    pending = sorted(moves)

    class Finished:
        name = "finished"

        def checker(self, robot: Robot):
            return lambda reading: "phases over" if seq.finished else None

    stopped: dict[str, np.ndarray] = {}  # the shoulders when the crawl has stopped (metrics)
    toy_half = np.array(lay.target.size) / 2
    touch = {"palm_to_toy": math.inf}  # the nearer palm to the toy when the touch is felt
    image: list[np.ndarray] = []
    reach_phase = dict(phases)["reach"]
    rise = dict(phases)["sit_to_all_fours"]
    assert isinstance(reach_phase, ReachToy)

    def palm_to_toy() -> float:
        c = object_positions(robot, names[:1])[names[0]]
        centre = np.array([c[0], c[1], toy_half[2]])
        return min(_box_distance(robot.palm_position(h), centre, toy_half) for h in HANDS)

    def on_tick(reading: Reading) -> None:
        while pending and reading.time >= pending[0][0]:
            _, mid, x, y = pending.pop(0)
            move_object(robot, by_id[mid], x, y)
        if not stopped and (seq.current == "reach" or seq.finished):
            stopped.update({b: body_point(robot, b)[:2] for b in SHOULDER_BODIES})
        if seq.current == "reach" and reach_phase.touched_at is None:
            touch["palm_to_toy"] = palm_to_toy()  # until the robot says it touched the toy
        elif touch_snapshot is not None and reach_phase.touched_at is not None and not image:
            image.append(robot.snapshot(*touch_snapshot))

    class PhaseFall:
        name = CRAWL_FALL.name

        def checker(self, robot: Robot):
            rising, crawling = TRANSITION_FALL.checker(robot), CRAWL_FALL.checker(robot)

            def check(reading: Reading) -> str | None:
                seated = seq.current == "sit" or (seq.finished and seq.records[-1].status == "done")
                rule = rising if seq.current == "sit_to_all_fours" or seated else crawling
                return rule(reading)

            return check

    ep = run_episode(SafeRobot(robot), seq, duration, [PhaseFall(), Finished()],
                     on_tick=on_tick, progress=progress)  # fmt: skip
    fell = ep.ended_by == CRAWL_FALL.name
    if fell:
        seq.end(f"fell ({ep.end_reason})")
    elif not seq.finished:
        seq.end(f"out of time ({duration:g} s)")
    truth_xy = object_positions(robot, names)
    truth = {mid: truth_xy[n] for mid, n in by_id.items()}
    # the metrics, from the physics
    toy = lay.target
    toy_c = truth[toy.marker_id]
    final = touch["palm_to_toy"]
    if not math.isfinite(final):  # the reach never started: the palms now
        final = palm_to_toy()
    psi = nav.pose(ep.last)[2] if ep.last is not None else 0.0
    fwd = np.array([math.cos(psi), math.sin(psi)])
    reach = []
    for b in SHOULDER_BODIES:
        s = stopped.get(b, body_point(robot, b)[:2])
        ahead = float((toy_c - s) @ fwd) > 0
        reach.append(ahead and _box_distance(s, toy_c, toy_half[:2]) <= REACH_M)
    crawl_rec = seq.records[PHASES.index("crawl")]
    stop_rec = seq.records[PHASES.index("stop")]
    arrived = (not fell and crawl_rec.status == "done" and stop_rec.status == "done"
               and any(reach))  # fmt: skip
    errors = [float(np.linalg.norm(tr.xy - truth[mid])) for mid, tr in nav.map.tracks.items()]
    mapped = sorted(nav.map.tracks)
    reach_rec = seq.records[PHASES.index("reach")]
    sit_rec = seq.records[PHASES.index("sit")]
    seated = sit_rec.status == "done"
    reached = reach_rec.status == "done" and final <= REACH_TOL  # the physics agrees
    warnings = []
    if not errors:
        warnings.append("map_error_m: no object was mapped")
    not_run = [r.name for r in seq.records if r.status == "not_run"]
    if not_run:
        warnings.append(f"phases not run: {', '.join(not_run)}")
    result: dict[str, object] = {
        "success": bool(reached and seated and not fell),
        "reached": reached,
        "arrived": bool(arrived),
        "final_distance_m": final,
        "collisions": len(counter.events),
        "collision_events": [{"time_s": t, "object": n} for t, n in counter.events],
        "toy_contacts": len(toy_counter.events),
        "fell": fell,
        "phases": [r.as_dict() for r in seq.records],
        "failure": seq.failure,
        "time_s": ep.last.time if ep.last is not None else 0.0,
        "map_error_m": float(np.median(errors)) if errors else None,
        "map_error_max_m": max(errors) if errors else None,
        "mapped": mapped,
        "unmapped": sorted(set(truth) - set(mapped)),
        "images": nav.images,
        "realtime_factor": ep.realtime_factor,
        "touched_s": reach_phase.touched_at,
        "rise_side": getattr(rise, "side", None),
        "rise_clearance_m": {
            k: (v if math.isfinite(v) else None) for k, v in getattr(rise, "clearance", {}).items()
        },
    }
    if robot.physics is not None:
        result["physics"] = robot.physics.as_dict()
    if warnings:
        result["warnings"] = warnings
    written = robot.close()
    if video is not None and written is not None:
        print(f"wrote {written}", file=sys.stderr)
    return ScenarioRun(result, ep, nav, seq, layout, truth, image[0] if image else None)
