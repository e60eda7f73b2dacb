"""The random search: its objective, its candidates, its seeds, a tiny real search, writing."""

from __future__ import annotations

import datetime
import inspect
import json
import shutil
from pathlib import Path
from typing import Any

import pytest

from icub_cpg.behaviors.crawl_params import CrawlParams, check_values
from icub_cpg.data import parse
from icub_cpg.robot.icub import JOINT_NAMES, POSTURES, urdf_joint_limits
from icub_cpg.robot.safety import SafeRobot
from icub_cpg.runs import search as S
from icub_cpg.runs.search import SPACE, Screen, base_point, objective, round_points
from icub_cpg.runs.seeds import PHYSICS_SEEDS, TUNING_PHYSICS_SEEDS

EXACT = 1e-12


def run(speed: float = 0.1, heading: float = 0.0, gaps: Any = (0.05, 0.08), fell: bool = False):
    return {"fell": fell, "speed_mps": speed, "heading_change_deg": heading,
            "diagonals": list(gaps)}  # fmt: skip


def test_a_run_scores_its_speed_capped_less_its_heading_and_diagonal_gap() -> None:
    assert S.run_score(run()) == pytest.approx(1.0, abs=EXACT)
    assert S.run_score(run(speed=0.05)) == pytest.approx(0.5, abs=EXACT)
    assert S.run_score(run(speed=0.3)) == pytest.approx(1.2, abs=EXACT)  # capped
    assert S.run_score(run(heading=-6.0)) == pytest.approx(0.8, abs=EXACT)  # |6|/30
    assert S.run_score(run(gaps=(0.05, 0.25))) == pytest.approx(
        1 - 0.15 * S.DIAGONAL_WEIGHT, abs=EXACT
    )
    assert S.run_score(run(gaps=(0.05, None))) == pytest.approx(
        1 - 0.4 * S.DIAGONAL_WEIGHT, abs=EXACT
    )  # None: 0.5
    assert S.run_score(run(speed=0.3, heading=90.0, fell=True)) == 0.0


def test_the_diagonals_come_from_the_phase_when_not_given() -> None:
    trot = {"left_leg": 0.0, "right_arm": 0.0, "left_arm": 0.5, "right_leg": 0.3}
    r = {"fell": False, "speed_mps": 0.1, "heading_change_deg": 0.0, "phase": trot}
    assert S.run_score(r) == pytest.approx(1.0 - S.DIAGONAL_WEIGHT * (0.2 - 0.1), abs=EXACT)


def test_the_objective_charges_falls_and_the_slowest_surviving_run() -> None:
    value, terms = objective([run(), run()])
    assert value == pytest.approx(1.0, abs=EXACT) and terms["fall_cost"] == 0.0
    assert terms["slow_cost"] == 0.0 and terms["slowest_mps"] == 0.1

    value, terms = objective([run(), run(speed=0.5, fell=True)])  # mean 0.5, 1/2 fell
    assert value == pytest.approx(0.0, abs=EXACT)
    assert terms == pytest.approx({"run_score": 0.5, "fall_fraction": 0.5, "fall_cost": 0.5,
                                   "slowest_mps": 0.1, "slow_cost": 0.0, "hands_cost": 0.0,
                                   "drift_deg_per_min": None, "drift_cost": 0.0,
                                   "slope_cost": 0.0, "stance_ratio": None,
                                   "stance_cost": 0.0, "measured_stance_ratio": None,
                                   "measured_stance_cost": 0.0, "open_loop_ratio": None,
                                   "open_loop_cost": 0.0}, abs=EXACT)  # fmt: skip

    value, terms = objective([run(), run(speed=0.04)])  # mean 0.7; 0.04 short of 0.08
    assert terms["slow_cost"] == pytest.approx(0.5 * 0.04 / 0.08, abs=EXACT)
    assert value == pytest.approx(0.7 - 0.25, abs=EXACT)

    value, terms = objective([run(heading=15.0, gaps=(0.3, 0.1))])  # 1 - 0.5 - 4 x 0.2
    assert value == pytest.approx(1 - 0.5 - S.DIAGONAL_WEIGHT * 0.2, abs=EXACT)

    value, terms = objective([run(fell=True)] * 3)  # nothing survived: counts as 0 m/s
    assert value == pytest.approx(0.0 - 1.0 - 0.5, abs=EXACT) and terms["slowest_mps"] is None
    with pytest.raises(ValueError, match=r"^runs:"):
        objective([])


def probe(kind: str, **kw: Any) -> dict[str, Any]:
    return {**run(**kw), "kind": kind, "duration_s": 30.0}


def test_the_probes_charge_drift_slope_and_stance_and_late_hands() -> None:
    base = [run(), run()]
    # hands: one of two surviving randomized runs lifts its hands after its knees
    value, terms = objective([{**run(), "hands_lead_s": 0.05}, {**run(), "hands_lead_s": -0.01}])
    assert terms["hands_cost"] == pytest.approx(0.25 * 0.5, abs=EXACT)
    assert value == pytest.approx(1.0 - 0.125, abs=EXACT)
    # drift with the hold off: 7.5 and 12.5 deg in 30 s are 15 and 25 deg/min, mean 20: capped
    value, terms = objective([*base, probe("drift", heading=7.5), probe("drift", heading=-12.5)])
    assert terms["drift_deg_per_min"] == pytest.approx(20.0, abs=EXACT)
    assert terms["drift_cost"] == pytest.approx(0.5, abs=EXACT)
    _, terms = objective([*base, probe("drift", heading=6.0)])  # 12 deg/min: 0.2 over
    assert terms["drift_cost"] == pytest.approx(0.5 * 0.2, abs=EXACT)
    _, terms = objective([*base, probe("drift", heading=4.0)])  # 8 deg/min: within
    assert terms["drift_cost"] == 0.0 and terms["fall_fraction"] == 0.0
    # the drift probes are not randomized runs: their speed and heading leave run_score alone
    assert terms["run_score"] == pytest.approx(1.0, abs=EXACT)
    # slope: a run at 0.05 m/s scores 0.5; one that fell scores 0 and counts as a fall
    _, terms = objective([*base, probe("slope", speed=0.05)])
    assert terms["slope_cost"] == pytest.approx(0.5 * 0.5, abs=EXACT)
    _, terms = objective([*base, probe("slope", fell=True)])
    assert terms["slope_cost"] == pytest.approx(0.5, abs=EXACT)
    assert terms["fall_fraction"] == pytest.approx(1 / 3, abs=EXACT)
    # stance: slower at the longer stance by 25 % is within 0.8; 10 % slower is half the way
    _, terms = objective([*base, probe("stance", speed=0.12), probe("stance", speed=0.09)])
    assert terms["stance_ratio"] == pytest.approx(0.75, abs=EXACT) and terms["stance_cost"] == 0
    _, terms = objective([*base, probe("stance", speed=0.1), probe("stance", speed=0.09)])
    assert terms["stance_cost"] == pytest.approx(0.5 * 0.1 / 0.2, abs=EXACT)
    _, terms = objective([*base, probe("stance", speed=0.1), probe("stance", speed=0.2)])
    assert terms["stance_cost"] == pytest.approx(0.5, abs=EXACT)  # faster when slower: all
    _, terms = objective([*base, probe("stance", fell=True), probe("stance")])
    assert terms["stance_cost"] == pytest.approx(0.5, abs=EXACT) and terms["stance_ratio"] is None
    with pytest.raises(ValueError, match=r"^runs:"):
        objective([probe("drift")])


def test_the_stance_probe_charges_a_measured_stance_that_does_not_follow_the_command() -> None:
    base = [run(), run()]

    def stance(mean: float | None, **kw: Any) -> dict[str, Any]:
        return {**probe("stance", **kw), "stance_mean_s": mean}

    _, terms = objective([*base, stance(0.6), stance(0.78)])  # 1.3 >= 1.25: free
    assert terms["measured_stance_ratio"] == pytest.approx(1.3, abs=EXACT)
    assert terms["measured_stance_cost"] == 0.0
    _, terms = objective([*base, stance(0.6), stance(0.675)])  # 1.125: half of 0.25 short
    assert terms["measured_stance_cost"] == pytest.approx(0.5 * 0.5, abs=EXACT)
    _, terms = objective([*base, stance(0.7), stance(0.68)])  # shorter at the longer command
    assert terms["measured_stance_cost"] == pytest.approx(0.5, abs=EXACT)
    _, terms = objective([*base, stance(0.6), stance(None)])  # not measured: all of it
    assert terms["measured_stance_cost"] == pytest.approx(0.5, abs=EXACT)
    assert terms["measured_stance_ratio"] is None


def test_the_open_loop_probe_charges_feedback_that_goes_less_far() -> None:
    base = [run(), run()]

    def pair(fb: float, ol: float, fb_fell: bool = False) -> list[dict[str, Any]]:
        return [
            {**probe("drift", fell=fb_fell), "distance_m": fb},
            {**probe("openloop"), "distance_m": ol},
        ]

    value, terms = objective([*base, *pair(3.0, 2.9)])  # feedback further: free
    assert terms["open_loop_ratio"] == pytest.approx(3.0 / 2.9, abs=EXACT)
    assert terms["open_loop_cost"] == 0.0 and value == pytest.approx(1.0, abs=EXACT)
    _, terms = objective([*base, *pair(2.7, 3.0)])  # 10 % short: half of it
    assert terms["open_loop_cost"] == pytest.approx(0.5 * 0.1 / 0.2, abs=EXACT)
    _, terms = objective([*base, *pair(2.0, 3.0)])  # a third short: all of it
    assert terms["open_loop_cost"] == pytest.approx(0.5, abs=EXACT)
    _, terms = objective([*base, *pair(3.0, 3.0, fb_fell=True)])  # a fall goes nowhere
    assert terms["open_loop_cost"] == pytest.approx(0.5, abs=EXACT)
    assert terms["open_loop_ratio"] == 0.0


def test_a_screen_lists_its_probes_after_its_randomized_runs() -> None:
    screen = Screen.first(2, 1, 30.0, drift_seeds=2, slope_seeds=1, stance_probe=True,
                          open_loop_probe=True)  # fmt: skip
    assert screen.kinds() == (["random"] * 2 + ["drift"] * 2 + ["slope"] + ["stance"] * 2
                              + ["openloop"] * 2)  # fmt: skip
    jobs = screen.jobs(base_point())
    assert len(jobs) == len(screen) == 9
    assert [j.randomize for j in jobs] == [0, 1] + [None] * 7
    assert [j.params.get("heading_gain") for j in jobs[2:4]] == [0.0, 0.0]
    assert jobs[0].params["heading_gain"] == base_point()["params"]["heading_gain"]
    assert (jobs[4].slope_deg, jobs[4].duration) == (S.PROBE_SLOPE_DEG, S.PROBE_DURATION_S)
    assert [j.params["stance_s"] for j in jobs[5:7]] == list(S.PROBE_STANCES)
    assert [(j.seed, j.params["feedback"], j.params["heading_gain"]) for j in jobs[7:]] == [
        (jobs[2].seed, False, 0.0),
        (jobs[3].seed, False, 0.0),
    ]  # the drift crawls, open loop
    assert screen.cli_args() == ["--physics-seeds", "2", "--seeds", "1", "--duration", "30",
                                 "--drift-seeds", "2", "--slope-seeds", "1",
                                 "--stance-probe", "--open-loop-probe"]  # fmt: skip
    with pytest.raises(ValueError, match=r"^open_loop_probe: .*drift_seeds"):
        Screen(open_loop_probe=True)
    assert "heading hold off" in screen.describe() and "8 deg uphill" in screen.describe()
    with pytest.raises(ValueError, match=r"^drift_seeds: seed 20 is held out"):
        Screen(drift_seeds=(20,))
    with pytest.raises(ValueError, match=r"^slope_seeds:"):
        Screen.first(1, 1, 30.0, slope_seeds=-1)


def test_every_range_lies_inside_what_it_sets() -> None:
    for name, (lo, hi) in SPACE["params"].items():
        assert lo < hi, name
        assert getattr(CrawlParams(**{name: lo}), name) == lo  # (out of range: ValueError)
        assert getattr(CrawlParams(**{name: hi}), name) == hi
    limits = urdf_joint_limits()
    margin = inspect.signature(SafeRobot).parameters["margin"].default  # targets stop there
    for name, (lo, hi) in SPACE["posture"].items():
        for joint in S._sides(name):
            k = JOINT_NAMES.index(joint)
            assert limits.lower[k] + margin <= lo < hi <= limits.upper[k] - margin, joint


def test_candidates_start_at_the_defaults_and_are_reproducible() -> None:
    base = base_point()
    assert base["params"]["stance_s"] == CrawlParams().stance_s
    assert base["posture"]["elbow"] == POSTURES["all_fours"]["l_elbow"]
    first = round_points(0, base, 6, seed=5, scale=0.05)
    assert len(first) == 6 and first[0] == base
    assert round_points(0, base, 6, seed=5, scale=0.05) == first
    assert round_points(0, base, 6, seed=6, scale=0.05)[1:] != first[1:]
    later = round_points(1, first[3], 6, seed=5, scale=0.05)
    assert len(later) == 6 and first[3] not in later and later != first
    moved = 0
    for p in first[1:] + later:
        for group, ranges in SPACE.items():
            assert list(p[group]) == list(ranges)
            for name, (lo, hi) in ranges.items():
                assert lo <= p[group][name] <= hi and round(p[group][name], 3) == p[group][name]
                moved += p[group][name] != base[group][name]
    assert moved > 0.8 * 11 * (len(SPACE["params"]) + len(SPACE["posture"]))  # most move


def test_a_wide_step_is_clipped_into_the_range() -> None:
    points = round_points(0, base_point(), 40, seed=1, scale=1.0)
    values = [p["params"]["touchdown_from"] for p in points[1:]]
    assert min(values) == 0.25 and max(values) == 0.4  # the bounds themselves


def test_posture_values_set_both_sides() -> None:
    joints = S.posture_joints({"elbow": 0.3, "torso_pitch": 0.1})
    assert joints["l_elbow"] == joints["r_elbow"] == 0.3 and joints["torso_pitch"] == 0.1
    assert joints["l_knee"] == POSTURES["all_fours"]["l_knee"]


def test_held_out_seeds_are_refused() -> None:
    assert not set(PHYSICS_SEEDS) & set(TUNING_PHYSICS_SEEDS)
    with pytest.raises(ValueError, match=r"^physics_seeds: seed 1000 is held out"):
        Screen(physics_seeds=(3, 1000))
    with pytest.raises(ValueError, match=r"^seeds: seed 20 is held out"):
        Screen(seeds=(0, 20))
    with pytest.raises(ValueError, match=r"^physics_seeds: expected 1 to 1000"):
        Screen.first(1001, 1, 30.0)
    with pytest.raises(ValueError, match=r"^duration:"):
        Screen(duration=0.0)
    screen = Screen.first(2, 3, 5.0)
    jobs = screen.jobs(base_point())
    assert [(j.randomize, j.seed) for j in jobs] == [(0, 0), (0, 1), (0, 2), (1, 0), (1, 1),
                                                      (1, 2)]  # fmt: skip
    pose = POSTURES["all_fours"]  # the base posture; joints it does not name stay at 0
    assert all(j.duration == 5.0 and {k: j.posture[k] for k in pose} == dict(pose)
               and all(v == 0.0 for k, v in j.posture.items() if k not in pose)
               for j in jobs)  # fmt: skip


def test_bad_search_arguments_are_refused_naming_them(tmp_path: Path) -> None:
    for kw, field in (({"candidates": 0}, "candidates"), ({"rounds": 0}, "rounds"),
                      ({"scale": 0.0}, "scale"), ({"workers": 0}, "workers"),
                      ({"out": tmp_path / "no" / "s.jsonl"}, "out")):  # fmt: skip
        with pytest.raises(ValueError, match=rf"^{field}:"):
            S.search(**{"out": tmp_path / "s.jsonl", **kw})
    assert not (tmp_path / "s.jsonl").exists()


def _data_copy(where: Path) -> Path:
    where.mkdir()
    for name in ("crawl_params.yaml", "postures.yaml"):
        shutil.copy(S.data_directory() / name, where / name)
    return where


def test_a_tiny_search_on_a_local_cluster_and_writing_its_candidate(tmp_path: Path) -> None:
    out, data = tmp_path / "s.jsonl", _data_copy(tmp_path / "data")
    before = {p.name: p.read_text() for p in data.iterdir()}
    logged: list[str] = []
    result = S.search(out, Screen((0,), (0,), 2.0), candidates=2, rounds=1, seed=0, workers=2,
                      write=True, data_dir=data, log=logged.append)  # fmt: skip
    lines = [json.loads(s) for s in out.read_text().splitlines()]
    assert [(x["round"], x["index"]) for x in lines] == [(0, 0), (0, 1)]
    assert lines[0]["params"] == base_point()["params"] and lines[1] != lines[0]
    for line in lines:
        assert [(r["randomize"], r["seed"]) for r in line["runs"]] == [(0, 0)]
        assert line["runs"][0]["fell"] is False and line["runs"][0]["distance_m"] > 0.05
        assert line["objective"] == pytest.approx(objective(line["runs"])[0], abs=EXACT)
    assert result.evaluations == 2 and result.runs == 2 and len(logged) == 1
    assert result.best == max(lines, key=lambda x: x["objective"])
    if result.best["index"] == 0:  # the defaults stayed best: nothing written
        assert result.written == () and "nothing written" in result.warnings[0]
        assert {p.name: p.read_text() for p in data.iterdir()} == before
    else:
        assert len(result.written) == 2

    # write the perturbed candidate into another copy, as --write does
    data = _data_copy(tmp_path / "data2")
    S.write_defaults(lines[1], command="icub-cpg search --out s.jsonl", seeds="seeds 0",
                     objective=S.objective_text(lines[1], lines[0], 2, 1),
                     data_dir=data)  # fmt: skip
    crawl = parse("crawl_params", (data / "crawl_params.yaml").read_text())
    check_values(crawl["values"])
    CrawlParams(**crawl["values"])
    assert {k: crawl["values"][k] for k in SPACE["params"]} == lines[1]["params"]
    entry = crawl["provenance"][-1]
    assert entry["values"] == list(SPACE["params"]) and entry["seeds"] == "seeds 0"
    assert entry["command"] == "icub-cpg search --out s.jsonl"
    assert entry["date"] == datetime.date.today().isoformat()
    assert f"{lines[1]['objective']:+.3f}" in entry["objective"] and entry["commit"]
    assert not any(set(e["values"]) & set(SPACE["params"]) for e in crawl["provenance"][:-1])
    kept = [v for e in parse("crawl_params", before["crawl_params.yaml"])["provenance"]
            for v in e["values"] if v not in SPACE["params"]]  # fmt: skip
    assert [v for e in crawl["provenance"][:-1] for v in e["values"]] == kept
    text = (data / "crawl_params.yaml").read_text()
    assert text.splitlines()[:4] == before["crawl_params.yaml"].splitlines()[:4]  # the header

    pose = parse("postures", (data / "postures.yaml").read_text())
    assert pose["provenance"][-1]["values"] == ["all_fours"]
    assert pose["values"]["sitting"] == parse("postures", before["postures.yaml"])["values"][
        "sitting"]  # fmt: skip
    assert pose["values"]["all_fours"] == S.posture_joints(lines[1]["posture"])
    assert "# seated on the floor" in (data / "postures.yaml").read_text()
