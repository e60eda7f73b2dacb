"""Tests for icub_cpg.sim.drums (hit detection, drum forces, moving drums, marker sizes)."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("icub_models")
pytest.importorskip("cv2")

from icub_cpg.sim.aruco import MARKER_INNER  # noqa: E402
from icub_cpg.sim.drums import (  # noqa: E402
    MARKER_RATIO,
    PEDAL_SIZE,
    HitDetector,
    drum_forces,
    drum_names,
    marker_size,
)
from icub_cpg.sim.worlds import DEFAULT_DRUMS, DrumStand, build_world  # noqa: E402


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return build_world(DrumStand())


def _press(model, data, sensor: str, force: float, t: float) -> None:
    data.sensordata[model.sensor_adr[model.sensor(sensor).id]] = force
    data.time = t


def test_every_drum_and_pedal_is_named_once(model) -> None:
    assert sorted(drum_names(model)) == sorted(d.name for d in DEFAULT_DRUMS)


def test_a_held_stick_is_one_hit_and_a_new_stroke_after_leaving_is_another(model) -> None:
    data = mujoco.MjData(model)
    det = HitDetector(model, threshold=1.0)
    # (time s, force N on the snare head) -> new hits expected: a press that wobbles, contact
    # lost for a step (a held stick's flicker), then left for REARM_S and struck again
    steps = [(0.00, 0.0, 0), (0.01, 1.5, 1), (0.02, 3.0, 0), (0.03, 0.5, 0), (0.04, 1.2, 0),
             (0.05, 0.05, 0), (0.052, 1.1, 0), (0.06, 0.0, 0), (0.07, 0.05, 0), (0.08, 0.0, 0),
             (0.09, 1.1, 1)]  # fmt: skip
    assert det.REARM_S == pytest.approx(0.02)
    for t, force, expected in steps:
        _press(model, data, "drum_snare", force, t)
        new = det.update(data)
        assert len(new) == expected, (t, force, new)
        if new:
            assert new[0] == ("snare", t, force)
    assert drum_forces(model, data)["snare"] == pytest.approx(1.1)
    assert [h[1] for h in det.hits] == [0.01, 0.09]


def test_the_rim_zone_counts_the_pad_force_outside_the_head(model) -> None:
    data = mujoco.MjData(model)
    rim = HitDetector(model, threshold=1.0, zone="rim")
    head = HitDetector(model, threshold=1.0)
    assert "snare" in rim.names and "bass" not in rim.names  # pedals have no rim
    _press(model, data, "pad_snare", 2.0, 0.01)  # on the pad, not on the head: the rim
    assert [h[0] for h in rim.update(data)] == ["snare"]
    assert head.update(data) == []


@pytest.mark.parametrize("bad", [{"threshold": float("nan")}, {"zone": "shell"}])
def test_bad_detector_options_are_refused(model, bad) -> None:
    with pytest.raises(ValueError, match=next(iter(bad))):
        HitDetector(model, **bad)


def test_marker_sizes() -> None:
    drum = next(d for d in DEFAULT_DRUMS if d.kind == "drum")
    pedal = next(d for d in DEFAULT_DRUMS if d.kind == "pedal")
    assert marker_size(drum) == pytest.approx(MARKER_RATIO * drum.radius)
    assert marker_size(pedal) == pytest.approx(MARKER_INNER * PEDAL_SIZE[1])  # its top's width


def test_move_drum_refuses_a_fixed_body_and_a_bad_shift(model) -> None:
    from icub_cpg.sim.drums import move_drum

    data = mujoco.MjData(model)
    with pytest.raises(ValueError, match="movable"):
        move_drum(model, data, "root_link", 0.01, 0.0)
    with pytest.raises(ValueError, match="dz"):
        move_drum(model, data, "snare", 0.0, 0.0, dz=np.inf)


def test_two_sticks_striking_one_head_are_two_hits_each_of_its_limb() -> None:
    # both sticks play the snare (each on its own side of the head, drum_plan.SPOT): the left
    # lands and stays on the head, the right lands 0.3 s later while the head is still held
    from icub_cpg.behaviors.drum_plan import DrumJoints, StrokePlanner
    from icub_cpg.robot.icub import DRUM_DOFS
    from icub_cpg.sim.robot import SimRobot
    from icub_cpg.sim.worlds import DrumStand

    robot = SimRobot(DrumStand(), seed=0)
    reading = robot.read()
    jn = DrumJoints.of(robot, DRUM_DOFS, reading.q)
    planner = StrokePlanner(robot.kinematics, jn, {d.name: d for d in robot.drum_kit()})
    strokes = {arm: planner.stroke(arm, "snare", planner.kit["snare"].pos)
               for arm in ("left_arm", "right_arm")}  # fmt: skip
    q = np.asarray(reading.q, float).copy()

    def pose(arm: str, which: np.ndarray) -> None:
        q[jn.idx[jn.part_idx[arm]]] = which

    for arm, s in strokes.items():
        pose(arm, s.top)
    robot.command(q)
    robot.advance(1.0)
    robot.heard()
    pose("left_arm", strokes["left_arm"].goal + strokes["left_arm"].delta)
    robot.command(q)
    robot.advance(0.3)
    pose("right_arm", strokes["right_arm"].goal + strokes["right_arm"].delta)
    robot.command(q)
    robot.advance(0.3)
    hits = [h for h in robot.heard() if h.drum == "snare"]
    assert [h.part for h in hits] == ["left_arm", "right_arm"]
    assert 0.25 < hits[1].time - hits[0].time < 0.4
