"""Randomized physics: draws inside their ranges, applied to the model, acting while running."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.sim.randomize import RANGES, apply_physics, draw_physics, noisy_touch
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import Flat, build_world


@pytest.fixture(scope="module")
def model():
    return build_world(Flat())


def test_draws_are_in_range_repeatable_and_differ_between_seeds(model) -> None:
    draws = [draw_physics(s, model) for s in range(40)]
    assert draw_physics(7, model) == draws[7]
    for name in ("friction", "command_delay_s"):
        lo, hi = RANGES[name]
        values = [getattr(d, name) for d in draws]
        assert lo <= min(values) and max(values) <= hi + model.opt.timestep / 2
        assert max(values) - min(values) > 0.5 * (hi - lo)  # they spread over the range
    for name in ("mass", "servo_gain", "joint_damping"):
        lo, hi = RANGES[name]
        values = np.array([list(getattr(d, name).values()) for d in draws])
        assert lo <= values.min() and values.max() <= hi
        assert len(set(values[0].round(9))) == values.shape[1]  # a factor per link or joint
    # the delay is a whole number of physics steps
    steps = np.array([d.command_delay_s for d in draws]) / model.opt.timestep
    assert np.allclose(steps, steps.round())


@pytest.mark.parametrize("seed", [-1, 1.5, True])
def test_a_bad_seed_is_refused(model, seed) -> None:
    with pytest.raises(ValueError, match=r"^randomize:"):
        draw_physics(seed, model)


def test_the_draw_is_applied_to_the_model(model) -> None:
    base = build_world(Flat())  # a fresh copy
    edited = build_world(Flat())
    d = draw_physics(3, edited)
    apply_physics(edited, d)
    assert np.allclose(edited.geom_friction[:, 0], d.friction * base.geom_friction[:, 0])
    head = base.body("head").id
    assert edited.body_mass[head] == pytest.approx(d.mass["head"] * base.body_mass[head])
    a = base.actuator("l_knee").id
    k = d.servo_gain["l_knee"]
    assert edited.actuator_gainprm[a, 0] == pytest.approx(k * base.actuator_gainprm[a, 0])
    assert edited.actuator_biasprm[a, 1:3] == pytest.approx(k * base.actuator_biasprm[a, 1:3])
    dof = base.jnt_dofadr[base.joint("r_hip_pitch").id]
    want = d.joint_damping["r_hip_pitch"] * base.dof_damping[dof]
    assert edited.dof_damping[dof] == pytest.approx(want)


def test_commands_reach_the_servos_after_the_drawn_delay() -> None:
    seed = next(
        s for s in range(100) if draw_physics(s, build_world(Flat())).command_delay_s >= 0.01
    )
    robot = SimRobot(randomize=seed)
    delay = robot.physics.command_delay_s
    aid = robot.info.actuator_ids[0]
    before = float(robot.data.ctrl[aid])
    targets = robot.read().q + 0.01
    robot.command(targets)
    robot.advance(delay - 0.004)  # not yet
    assert robot.data.ctrl[aid] == before
    robot.advance(0.006)
    assert robot.data.ctrl[aid] == pytest.approx(targets[0])


def test_touch_noise_is_five_percent_plus_two_newtons() -> None:
    d = draw_physics(0, build_world(Flat()))
    rng = np.random.default_rng(1)
    noisy = np.array([noisy_touch(np.array([0.0, 100.0]), d, rng) for _ in range(4000)])
    assert noisy.min() >= 0.0
    assert noisy[:, 1].mean() == pytest.approx(100.0, abs=0.5)
    assert noisy[:, 1].std() == pytest.approx(np.hypot(5.0, 2.0), rel=0.05)
    # a robot on randomized physics reads its pads anew each time; a nominal one does not
    noisy_robot, plain = SimRobot(randomize=0), SimRobot()
    assert noisy_robot.read().touch != noisy_robot.read().touch
    assert plain.read().touch == plain.read().touch


def test_nominal_robots_report_no_draw() -> None:
    assert SimRobot().physics is None
