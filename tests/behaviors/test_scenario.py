"""The scenario's sequencer, and the navigation getting object positions only from its eyes."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from icub_cpg.behaviors.scenario import PHASES, PhaseRecord, Sequencer, navigation_phases
from icub_cpg.robot.protocol import Reading

SRC = Path(__file__).resolve().parents[2] / "src" / "icub_cpg"


class Timed:
    """A phase that is over after ``n`` updates, with ``outcome``."""

    def __init__(self, n: int, outcome: str = "done") -> None:
        self.n, self.result, self.calls = n, outcome, 0

    def start(self, robot, reading) -> None:
        self.started = reading.time

    def update(self, reading) -> np.ndarray:
        self.calls += 1
        return np.zeros(3)

    def outcome(self) -> str | None:
        return self.result if self.calls >= self.n else None


def reading(t: float) -> Reading:
    return Reading(time=t, q=np.zeros(3), dq=np.zeros(3), touch={})


def run(seq: Sequencer, ticks: int) -> None:
    seq.start(object(), reading(0.0))
    for k in range(ticks):
        if seq.finished:
            break
        seq.update(reading(0.01 * (k + 1)))


def test_phases_run_in_order_and_missing_ones_are_not_run() -> None:
    a, b = Timed(3), Timed(2)
    seq = Sequencer([("sit_to_all_fours", None), ("look", a), ("crawl", b), ("reach", None)])
    run(seq, 20)
    assert seq.finished and seq.failure is None
    got = [(r.name, r.status) for r in seq.records]
    assert got == [("sit_to_all_fours", "not_run"), ("look", "done"), ("crawl", "done"),
                   ("reach", "not_run")]  # fmt: skip
    assert seq.records[0].start_s is None and seq.records[3].start_s is None
    assert seq.records[1].start_s == 0.0 and seq.records[2].start_s == 0.03


def test_a_failing_phase_ends_the_run_with_its_reason() -> None:
    after = Timed(1)
    seq = Sequencer([("look", Timed(2, "failed: no eyes")), ("crawl", after)])
    run(seq, 20)
    assert seq.failure == "look: no eyes"
    assert seq.records[0] == PhaseRecord("look", 0.0, "failed", "no eyes")
    assert seq.records[1].status == "not_run" and after.calls == 0


def test_the_scenario_lists_every_phase_and_fakes_none() -> None:
    _, phases = navigation_phases({})
    assert tuple(n for n, _ in phases) == PHASES
    assert all(p is not None for _, p in phases)
    _, phases = navigation_phases({}, start="all_fours")
    assert {n for n, p in phases if p is None} == {"sit_to_all_fours"}
    with pytest.raises(ValueError, match=r"^start:"):
        navigation_phases({}, start="standing")


def test_navigation_code_never_imports_the_simulator() -> None:
    files = [SRC / "behaviors" / "scenario.py", SRC / "behaviors" / "steer.py",
             SRC / "perception" / "room.py"]  # fmt: skip
    for f in files:
        tree = ast.parse(f.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                assert not (node.module or "").startswith(("icub_cpg.sim", "mujoco")), f
            if isinstance(node, ast.Import):
                assert all(not a.name.startswith(("icub_cpg.sim", "mujoco")) for a in node.names)
            if isinstance(node, ast.Attribute):  # no reaching into a backend's world
                assert node.attr not in ("model", "data", "world", "xpos", "body_pos"), (f, node)


def test_the_robot_rises_the_way_that_leaves_room_then_the_way_facing_the_toy() -> None:
    import math

    from icub_cpg.behaviors.scenario import RISE_CLEAR_M, rise_side
    from icub_cpg.behaviors.steer import Peak

    # An obstacle ahead and to the right, where the kept rise ends (turned right): rise left.
    side, clear = rise_side((0.0, 0.0), 0.0, [Peak((0.7, -0.5), 0.15)], (2.0, 0.0))
    assert side == "left" and clear["left"] > clear["right"]
    assert clear["right"] < RISE_CLEAR_M
    # Its mirror image: rise right.
    side, clear = rise_side((0.0, 0.0), 0.0, [Peak((0.7, 0.5), 0.15)], (2.0, 0.0))
    assert side == "right" and clear["right"] > clear["left"]
    # Nothing in the way: the side that ends facing the toy; no toy seen: the kept rise.
    assert rise_side((0.0, 0.0), 0.0, [], (1.0, 1.5))[0] == "left"
    assert rise_side((0.0, 0.0), 0.0, [], (1.0, -1.5))[0] == "right"
    assert rise_side((0.0, 0.0), 0.0, [], None) == ("right", {"right": math.inf, "left": math.inf})
    # The same room seen from a robot turned and moved: the same answer.
    c, s = math.cos(1.0), math.sin(1.0)

    def turned(x: float, y: float) -> tuple[float, float]:
        return (3.0 + c * x - s * y, -1.0 + s * x + c * y)

    side, _ = rise_side((3.0, -1.0), 1.0, [Peak(turned(0.7, -0.5), 0.15)], turned(2.0, 0.0))
    assert side == "left"


def test_a_crawl_that_has_not_seen_the_toy_turns_towards_the_obstacle_it_passed() -> None:
    import math

    from icub_cpg.behaviors.scenario import CrawlToTarget, Navigation
    from icub_cpg.behaviors.steer import Peak

    nav = Navigation({})
    crawl = CrawlToTarget(nav)
    nav.peaks = lambda: [Peak((1.0, 0.5), 0.2), Peak((3.0, -2.0), 0.2)]  # type: ignore[method-assign]
    assert crawl._hidden_side(np.zeros(2), 0.0) == 1  # the nearer one is on the left
    nav.peaks = lambda: [Peak((1.0, -0.5), 0.2)]  # type: ignore[method-assign]
    assert crawl._hidden_side(np.zeros(2), 0.0) == -1
    assert crawl._hidden_side(np.zeros(2), math.pi) == 1  # facing back, it is on the left
    nav.peaks = lambda: []  # type: ignore[method-assign]
    assert crawl._hidden_side(np.zeros(2), 0.0) == 1


def test_the_point_on_the_way_to_the_toy_is_passed_near_it_or_beyond_it() -> None:
    from icub_cpg.behaviors.scenario import REACH_VIA_TOL_M, way_point_passed

    way, touch = np.array([0.20, 0.0, 0.18]), np.array([0.26, 0.0, 0.18])
    assert way_point_passed(way + np.array([0.0, REACH_VIA_TOL_M * 0.9, 0.0]), way, touch)
    assert not way_point_passed(way - np.array([0.05, 0.0, 0.0]), way, touch)  # short of it
    assert not way_point_passed(way + np.array([0.0, 0.0, 0.10]), way, touch)  # high above it
    # Held-out room 1001's stuck reach: 5 cm from the point, 3 cm from the touch point.
    assert way_point_passed(np.array([0.242, -0.027, 0.188]), way, touch)


def test_a_palm_stopped_short_of_the_toy_has_its_point_moved_on_into_the_face() -> None:
    from icub_cpg.behaviors.scenario import (
        PUSH_EVERY_S,
        PUSH_MAX_M,
        PUSH_STEP_M,
        Navigation,
        ReachToy,
    )

    r = ReachToy(Navigation({}))
    palm = np.array([0.3, 0.0, 0.18])
    t = 0.0
    for _ in range(3):  # still: one step each look
        r._guard(t, palm)
        t += PUSH_EVERY_S + 1e-3
    assert r.push == pytest.approx(2 * PUSH_STEP_M)
    for _ in range(10):
        r._guard(t, palm)
        t += PUSH_EVERY_S + 1e-3
    assert r.push == pytest.approx(PUSH_MAX_M)  # never further
    moving = ReachToy(Navigation({}))
    for k in range(5):  # 1 cm per look: still on its way, no push
        moving._guard(k * (PUSH_EVERY_S + 1e-3), palm + np.array([0.01 * k, 0.0, 0.0]))
    assert moving.push == 0.0


def test_with_the_face_out_of_reach_the_palm_faces_the_way_turned_least_off_it() -> None:
    import math
    from types import SimpleNamespace

    from icub_cpg.behaviors.scenario import FACING_BLENDS, REACH_TOL, ReachToy

    def turned(deg: float) -> np.ndarray:
        a = math.radians(deg)
        return np.array([math.cos(a), math.sin(a), 0.0])

    # The face's inward normal is +x; each blend faces some way off it (deg).
    off = {None: 0.0, 0.0: 27.0, 0.5: 20.0, 1.0: 14.0, 0.25: 24.0, 0.75: 17.0}
    assert set(off) == {None, *FACING_BLENDS}

    class Stub(ReachToy):
        def _aim(self, reading, via=None):
            return np.array([0.3, 0.0, 0.18]), turned(off[self.blend])

    def chosen(face_seen: bool, face_miss: float, out_of_reach: tuple = ()) -> float | None:
        target = SimpleNamespace(face_angle=lambda: 0.0 if face_seen else None)
        r = Stub(SimpleNamespace(map=SimpleNamespace(target=lambda: target)))

        def miss(aim, facing):
            a = round(math.degrees(math.atan2(facing[1], facing[0])))
            b = next(k for k, v in off.items() if round(v) == a)
            if b is None:
                return face_miss
            return 2 * REACH_TOL if b in out_of_reach else 0.2 * REACH_TOL

        r.reach = SimpleNamespace(miss=miss, set_target=lambda t: None,
                                  set_facing=lambda f: None)  # fmt: skip
        r._choose_facing(reading(0.0))
        return r.blend

    assert chosen(True, 0.2 * REACH_TOL) is None  # the face itself, in reach
    assert chosen(True, 2 * REACH_TOL) == 1.0  # in reach and 14 deg off, not the first (27)
    assert chosen(True, 2 * REACH_TOL, out_of_reach=(1.0,)) == 0.75  # the next least off
    assert chosen(False, 0.0) == FACING_BLENDS[0]  # no face seen: the first in reach
