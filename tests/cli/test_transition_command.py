"""``icub-cpg transition``: bad input exits 2 naming the option; a run prints the JSON keys."""

from __future__ import annotations

import json

import pytest

from icub_cpg.cli.main import main

BAD = [
    (["transition", "sitting", "standing"], "TO: expected one of sitting, all-fours"),
    (["transition", "lying", "sitting"], "FROM: expected one of sitting, all-fours"),
    (["transition", "sitting", "sitting"], "TO: expected the other posture than FROM"),
    (["transition", "sitting", "all-fours", "--seed", "-1"], "--seed:"),
    (["transition", "sitting", "all-fours", "--randomize", "x"], "--randomize:"),
    (["transition", "sitting", "all-fours", "--model", "iCubMars"], "--model:"),
    (["transition", "sitting", "all-fours", "--video", "a.avi"], "--video: expected a .mp4"),
    (["transition", "sitting", "all-fours", "--plot", "a.txt"], "--plot: expected a .png"),
    (["transition", "sitting", "all-fours", "--plot", "/nonexistent/a.png"], "--plot: folder"),
]


@pytest.mark.parametrize(("argv", "message"), BAD)
def test_bad_input_exits_2_with_one_line_naming_the_option(argv, message, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].split("error: ", 1)[1].startswith(message), err[0]


def test_a_run_prints_one_json_object_with_the_contract_keys(capsys) -> None:
    assert main(["transition", "all-fours", "sitting", "--seed", "21", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("success", "fell", "duration_s", "final_posture", "torso_height_m",
                "floor_contacts", "self_collision_peak_n", "max_joint_speed_radps", "phases",
                "failure"):  # fmt: skip
        assert key in out
    assert out["success"] is True and out["final_posture"] == "sitting"
    assert out["self_collision_peak_n"] > 0.0 and 0.0 < out["max_joint_speed_radps"] < 20.0


def test_mirror_runs_the_mirror_image(monkeypatch, capsys) -> None:
    """``--mirror`` reaches the run (the mirrored rise itself is measured in
    tests/runs/test_transition_runs.py)."""
    import icub_cpg.runs.transition as runs

    seen = {}
    real = runs.transition_once

    def spy(*a, **kw):
        seen.update(kw)
        return real(*a, **kw)

    monkeypatch.setattr(runs, "transition_once", spy)
    assert main(["transition", "sitting", "all-fours", "--seed", "21", "--mirror", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert seen["mirror"] is True
    assert out["success"] is True and out["final_posture"] == "all_fours"
