"""Tests for icub_cpg.sim.placement (the robot placed on all fours or sitting)."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("icub_models")

from icub_cpg.sim.floor import floor_normal  # noqa: E402
from icub_cpg.sim.placement import (  # noqa: E402
    CLEARANCE,
    lowest_point,
    place_all_fours,
    place_sitting,
    robot_geoms,
)
from icub_cpg.sim.worlds import Flat, Slope, build_world  # noqa: E402


def _segment_geoms(model, bodies):
    ids = {model.body(b).id for b in bodies}
    return [g for g in range(model.ngeom) if model.geom_bodyid[g] in ids and model.geom_contype[g]]


@pytest.mark.parametrize("degrees", [-8.0, 0.0, 8.0])
def test_all_fours_puts_hands_and_knees_level_just_above_the_floor(degrees: float) -> None:
    model = build_world(Slope(degrees))
    data = mujoco.MjData(model)
    place_all_fours(model, data, degrees)
    mujoco.mj_kinematics(model, data)
    normal = floor_normal(model)
    base = float(normal @ model.geom_pos[model.geom("floor").id])
    low = lowest_point(model, data, normal, robot_geoms(model)) - base
    assert low == pytest.approx(CLEARANCE, abs=1e-9)
    hands = lowest_point(model, data, normal, _segment_geoms(model, ("l_hand", "r_hand")))
    knees = lowest_point(model, data, normal, _segment_geoms(model, ("l_lower_leg", "r_lower_leg")))
    assert hands - base == pytest.approx(CLEARANCE, abs=2e-3)
    assert knees - base == pytest.approx(CLEARANCE, abs=2e-3)


def test_sitting_is_upright_just_above_the_floor() -> None:
    model = build_world(Flat())
    data = mujoco.MjData(model)
    place_sitting(model, data)
    mujoco.mj_kinematics(model, data)
    low = lowest_point(model, data, np.array([0.0, 0.0, 1.0]), robot_geoms(model))
    assert low == pytest.approx(CLEARANCE, abs=1e-9)
    root_z = data.xmat[model.body("root_link").id].reshape(3, 3)[:, 2]
    assert root_z[2] == pytest.approx(1.0)
