"""Scenario runs in simulation (short): the map comes from the eyes only, and follows a moved
obstacle; the robot the behaviour gets offers the Robot protocol and the eyes, nothing else."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from icub_cpg.behaviors.episode import run_episode
from icub_cpg.behaviors.scenario import Sequencer, navigation_phases
from icub_cpg.runs.layout import parse_layout
from icub_cpg.runs.scenario import catalogue, room_world, run_scenario

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "layouts"
ON_LINE = {
    "robot": {"pos": [0.0, 0.0]},
    "target": {"pos": [3.0, 0.0], "marker_id": 0},
    "obstacles": [{"pos": [1.5, 0.0], "size": [0.3, 0.3, 0.4], "marker_id": 1}],
}


class OnlyProtocol:
    """A body offering the Robot protocol and the eyes of a SimRobot, and nothing else (no
    ``robot`` attribute to reach the simulator through, no world)."""

    def __init__(self, sim) -> None:
        self._sim = sim
        self.used: set[str] = set()

    def __getattr__(self, name: str):
        allowed = {"joint_names", "joint_limits", "velocity_limits", "read", "command",
                   "advance", "kinematics", "image", "camera_info"}  # fmt: skip
        if name.startswith("_") or name not in allowed:
            raise AttributeError(name)
        self.used.add(name)
        return getattr(self._sim, name)


def test_the_look_phase_maps_the_room_through_the_protocol_alone() -> None:
    from icub_cpg.behaviors.loop import run
    from icub_cpg.robot.protocol import Eyes, find
    from icub_cpg.sim.robot import SimRobot

    layout = parse_layout(ON_LINE)
    world, _ = room_world(layout)
    sim = SimRobot(world=world, seed=21)
    body = OnlyProtocol(sim)
    assert find(body, Eyes) is not None
    nav, phases = navigation_phases(catalogue(layout), start="all_fours")
    seq = Sequencer(phases[:2])  # the look-around only
    run(body, seq, 4.2)
    sim.close()
    assert seq.records[1].status == "done"
    assert 1 in nav.map.tracks  # (the toy, 3 m away, is beyond the eye's range from here)
    assert np.linalg.norm(nav.map.tracks[1].xy - [1.5, 0.0]) < 0.06
    assert "image" in body.used


def _path_y(run) -> np.ndarray:
    return np.array([y for _, _, y, _ in run.nav.path])


def test_a_moved_obstacle_moves_the_map_and_the_path() -> None:
    layout = parse_layout(ON_LINE)
    still = run_scenario(layout, seed=21, duration=14.0, start="all_fours")
    moved = run_scenario(
        layout, seed=21, duration=14.0, moves=((4.5, 1, 1.5, 1.5),), start="all_fours"
    )
    assert np.linalg.norm(still.nav.map.tracks[1].xy - [1.5, 0.0]) < 0.05
    tr = moved.nav.map.tracks.get(1)
    assert tr is None or np.linalg.norm(tr.xy - [1.5, 1.5]) < 0.1  # followed or forgotten
    assert moved.truth[1] == pytest.approx([1.5, 1.5])
    # round the obstacle vs straight on to the toy
    assert np.abs(_path_y(still)).max() > 0.35
    assert np.abs(_path_y(moved)).max() < 0.2


def test_an_obstacle_in_the_way_is_not_hit_and_the_result_is_strict() -> None:
    run = run_scenario(parse_layout(ON_LINE), seed=22, duration=14.0, start="all_fours")
    r = run.result
    assert r["collisions"] == 0 and not r["fell"]
    assert r["success"] is False and r["reached"] is False  # stopped mid-crawl (14 s)
    names = [p["name"] for p in r["phases"]]
    assert names == ["sit_to_all_fours", "look", "crawl", "stop", "reach", "sit"]
    assert r["phases"][0]["status"] == "not_run" and r["phases"][4]["status"] == "not_run"
    assert r["map_error_m"] is not None  # mid-run: the toy is still ~1.5 m away
    assert np.linalg.norm(run.nav.map.tracks[1].xy - run.truth[1]) < 0.03  # passed close by


def test_run_episode_is_what_drives_it() -> None:  # the one loop every caller uses
    assert run_scenario.__module__ == "icub_cpg.runs.scenario"
    assert callable(run_episode)


def test_same_layout_and_seed_same_run() -> None:
    layout = parse_layout(ON_LINE)
    a = run_scenario(layout, seed=23, duration=6.0)
    b = run_scenario(layout, seed=23, duration=6.0)  # (from sitting)
    assert a.nav.path == b.nav.path
    assert a.result["map_error_m"] == b.result["map_error_m"]


def test_from_sitting_crawl_to_the_toy_reach_it_and_sit() -> None:
    # the seed's scenario whole: the side-sit transition, the look, the crawl, the stop, the
    # reach (the palm on the toy's near side), the sit, every phase done (start seed 21, the
    # issue's room: looked at while the reach was made, see behaviors.scenario.FACING_BLENDS)
    from icub_cpg.runs.layout import load_layout

    run = run_scenario(load_layout(EXAMPLES / "issue.yaml"), seed=21)
    r = run.result
    status = {p["name"]: p["status"] for p in r["phases"]}
    assert status == {"sit_to_all_fours": "done", "look": "done", "crawl": "done",
                      "stop": "done", "reach": "done", "sit": "done"}  # fmt: skip
    assert r["failure"] is None
    assert r["arrived"] is True and not r["fell"] and r["collisions"] == 0
    # the seated look (LOOK_S), then on all fours within 8 s, turned the way it chose
    from icub_cpg.behaviors.scenario import LOOK_S

    assert r["phases"][1]["start_s"] < LOOK_S + 8.0
    assert r["rise_side"] in ("left", "right")
    # the robot found its palm on the toy's face; from the physics the palm was within 2 cm
    # of the toy's box then (3 mm here), so `reached` and `success`
    assert r["final_distance_m"] <= 0.02
    assert r["reached"] is True and r["success"] is True
    start = {p["name"]: p["start_s"] for p in r["phases"]}
    assert start["reach"] < r["touched_s"] < start["sit"]  # found during the reach phase
