"""Crawling on the simulated iCub: measured from touch and base pose, as the issue asks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from icub_cpg.behaviors.crawl import CrawlParams, heading
from icub_cpg.cli.crawl import crawl_once, summary
from icub_cpg.cli.main import main
from icub_cpg.sim.worlds import Slope


@pytest.fixture(scope="module")
def default_run() -> dict:
    rec, _ = crawl_once(CrawlParams(), 15.0, seed=0)
    return summary(rec)


def test_default_crawl_moves_forward_without_falling(default_run: dict) -> None:
    assert default_run["fell"] is False
    assert default_run["speed_mps"] >= 0.05
    assert default_run["distance_m"] > 0.5
    for limb, duty in default_run["duty_factor"].items():
        assert duty >= 0.5, limb  # walking trot: stance at least half the cycle
    d = CrawlParams()
    assert default_run["cycle_s"] == pytest.approx(d.stance_s + d.swing_s, rel=0.15)


def test_feedback_climbs_the_slope_the_open_loop_slides_down() -> None:
    # 8 deg uphill, 20 s: with touch feedback the robot climbs; open loop it slips back
    closed, _ = crawl_once(CrawlParams(feedback=True), 20.0, world=Slope(8.0), seed=0)
    opened, _ = crawl_once(CrawlParams(feedback=False), 20.0, world=Slope(8.0), seed=0)
    assert closed.fell_at_s is None
    assert summary(closed)["distance_m"] > 0.4
    assert summary(opened)["distance_m"] < 0.0


def test_touch_fault_on_the_left_arm_is_survived() -> None:
    rec, crawler = crawl_once(CrawlParams(), 20.0, seed=0, touch_fault="left_arm")
    assert crawler.faulty_at_start == ["left_arm"]
    assert rec.fell_at_s is None
    assert summary(rec)["distance_m"] > 0.5


def test_heading_of_the_root_frame() -> None:
    # root x points backwards: identity orientation heads along -x, i.e. pi
    assert abs(heading(np.array([1.0, 0, 0, 0]))) == pytest.approx(math.pi)
    assert heading(np.array([0.0, 0, 0, 1.0])) == pytest.approx(0.0, abs=1e-12)


def test_scalar_heading_equals_the_array_form() -> None:
    from icub_cpg.robot.icub import base_heading

    q = np.random.default_rng(3).normal(size=(200, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    # equal to rounding: numpy's vectorised arctan2 and libm's differ in the last bit
    assert np.allclose([heading(qi) for qi in q], base_heading(q), rtol=0, atol=1e-14)


FIELDS = {
    "stance_s": (0.2, 5.0),
    "swing_s": (0.15, 2.0),
    "step_amplitude": (0.0, 0.45),
    "turn": (-0.5, 0.5),
    "coupling": (0.0, 3.0),
    "fast_force": (0.0, 2000.0),
}


@settings(max_examples=60, deadline=None)
@given(
    field=st.sampled_from(sorted(FIELDS)),
    value=st.one_of(st.just(math.nan), st.just(math.inf), st.floats(-1e6, 1e6)),
)
def test_bad_params_name_the_field(field: str, value: float) -> None:
    lo, hi = FIELDS[field]
    if math.isfinite(value) and lo <= value <= hi:
        CrawlParams(**{field: value})
        return
    with pytest.raises(ValueError, match=rf"^{field}:"):
        CrawlParams(**{field: value})


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["crawl", "--stance-duration", "-1"], "--stance-duration"),
        (["crawl", "--turn", "2"], "--turn"),
        (["crawl", "--touch-fault", "tail"], "--touch-fault"),
        (["crawl", "--plot", "gait.txt"], "--plot"),
        (["crawl", "--log", "x.json"], "--log"),
        (["crawl", "--duration", "0"], "--duration"),
    ],
)
def test_crawl_bad_input(argv: list[str], flag: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and flag in err[0]
