"""Room layouts: a bad layout names its field; random layouts keep their promises."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from icub_cpg.runs.layout import (
    TOY_DISTANCE,
    load_layout,
    on_line,
    parse_layout,
    random_layout,
    start_frame,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "layouts"


def good() -> dict:
    return {
        "robot": {"pos": [0.0, 0.0], "heading_deg": 0},
        "target": {"pos": [2.5, 0.3], "marker_id": 0},
        "obstacles": [{"pos": [1.2, 0.1], "size": [0.3, 0.3, 0.4], "marker_id": 1}],
    }


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda d: d.update(colour="red"), "layout.colour"),
        (lambda d: d["robot"].update(speed=1), "robot.speed"),
        (lambda d: d["target"].pop("marker_id"), "target.marker_id"),
        (lambda d: d["obstacles"][0].update(pos=[float("nan"), 0.1]), "obstacles[0].pos[0]"),
        (lambda d: d["obstacles"][0].update(size=[0.3, 0.3]), "obstacles[0].size"),
        (lambda d: d["obstacles"][0].update(size=[0.3, 0.3, 0.05]), "obstacles[0].size[2]"),
        (lambda d: d["obstacles"][0].update(marker_id=0), "obstacles[0].marker_id"),
        (lambda d: d["obstacles"][0].update(marker_id=50), "obstacles[0].marker_id"),
        (lambda d: d["obstacles"][0].update(pos=[2.45, 0.3]), "obstacles[0].pos"),  # overlap
        (lambda d: d["obstacles"][0].update(pos=[0.3, 0.0]), "obstacles[0].pos"),  # on robot
        (lambda d: d["robot"].update(heading_deg=math.inf), "robot.heading_deg"),
        (lambda d: d.update(obstacles="box"), "obstacles"),
    ],
)
def test_a_bad_layout_names_its_field(change, field: str) -> None:
    d = good()
    change(d)
    with pytest.raises(ValueError) as err:
        parse_layout(d)
    assert str(err.value).startswith(f"{field}:"), str(err.value)


def test_the_examples_parse() -> None:
    names = sorted(p.name for p in EXAMPLES.glob("*.yaml"))
    assert {"issue.yaml", "narrow_gap.yaml", "wall_of_three.yaml"} <= set(names)
    for p in EXAMPLES.glob("*.yaml"):
        layout = load_layout(p)
        assert layout.target.marker_id == 0


def test_the_narrow_gap_is_too_narrow_and_the_wall_has_three() -> None:
    gap = load_layout(EXAMPLES / "narrow_gap.yaml")
    a, b = gap.obstacles
    between = abs(a.pos[1] - b.pos[1]) - (a.size[1] + b.size[1]) / 2
    assert between < 0.45  # the robot is ~0.45 m wide on all fours
    wall = load_layout(EXAMPLES / "wall_of_three.yaml")
    assert len(wall.obstacles) == 3 and on_line(wall)


def test_start_frame_turns_the_room_about_the_robot() -> None:
    d = good()
    d["robot"] = {"pos": [1.0, 1.0], "heading_deg": 90}
    d["target"]["pos"] = [1.0, 3.5]
    d["obstacles"][0]["pos"] = [1.3, 2.2]
    lay = start_frame(parse_layout(d))
    assert lay.target.pos == pytest.approx((2.5, 0.0))
    assert lay.obstacles[0].pos == pytest.approx((1.2, -0.3))


def test_random_layouts_on_held_out_seeds() -> None:
    layouts = [random_layout(s) for s in range(1000, 1030)]
    assert random_layout(1000) == layouts[0]  # deterministic
    for lay in layouts:
        assert 1 <= len(lay.obstacles) <= 3
        assert TOY_DISTANCE[0] <= math.hypot(*lay.target.pos) <= TOY_DISTANCE[1]
    assert sum(on_line(lay) for lay in layouts) >= 15
