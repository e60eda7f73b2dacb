"""The command-line contract: figures are written, bad input exits 2 with a one-line error."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

from icub_cpg.cli.main import main


@pytest.mark.parametrize("name", ["primitives", "swing-stance", "feedback", "trot"])
def test_figure_is_written(name: str, tmp_path: Path) -> None:
    out = tmp_path / f"{name}.png"
    assert main(["figure", name, "--out", str(out), "--dpi", "50"]) == 0
    img = mpimg.imread(out)
    assert img.shape[0] > 100 and img.shape[1] > 100
    assert np.std(img) > 0.05  # something is drawn


@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (["figure", "nope", "--out", "x.png"], "NAME"),
        (["figure", "trot", "--out", "x.txt"], "--out"),
        (["figure", "trot", "--out", "/no/such/dir/x.png"], "--out"),
    ],
)
def test_bad_input_exits_2_naming_the_field(
    argv: list[str], field: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0]


def test_unknown_command_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fly"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_pose_json(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    assert main(["pose", "all_fours", "--duration", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["stayed_up"] is True
    assert out["floor_contacts"] == ["l_hand", "l_lower_leg", "r_hand", "r_lower_leg"]
    assert 0.30 < out["torso_height_m"] < 0.46
    assert set(out["touch_n"]) == {"left_arm", "right_arm", "left_leg", "right_leg"}


@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (["pose", "handstand"], "NAME"),
        (["pose", "all_fours", "--duration", "-1"], "--duration"),
        (["pose", "all_fours", "--video", "x.avi"], "--video"),
        (["pose", "all_fours", "--model", "iCubMars"], "model"),
    ],
)
def test_pose_bad_input(argv: list[str], field: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0]


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"icub-cpg {version('icub-cpg')}"


def test_bare_command_prints_the_usage_and_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith("usage: icub-cpg")
    for command in ("crawl", "drum", "pose", "view", "figure", "bench"):
        assert command in err


def _refuse(name: str) -> None:
    raise ValueError(f"not strict JSON: {name}")


def test_strict_json_turns_nan_into_null_with_a_warning() -> None:
    import json
    import math

    from icub_cpg.cli.main import strict_json

    text = strict_json({"a": math.nan, "b": {"c": np.float64(math.inf)}, "d": np.arange(2),
                        "ok": True, "warnings": ["given"]})  # fmt: skip
    out = json.loads(text, parse_constant=_refuse)
    assert out["a"] is None and out["b"] == {"c": None} and out["d"] == [0, 1]
    assert out["ok"] is True
    assert out["warnings"][0] == "given" and len(out["warnings"]) == 3
    assert "warnings" not in json.loads(strict_json({"a": 1.0, "warnings": []}))


@pytest.mark.parametrize("duration", ["1", "2", "3"])
def test_a_short_crawl_prints_strict_json(duration: str, capsys) -> None:
    import json

    assert main(["crawl", "--duration", duration, "--json"]) == 0
    out = json.loads(capsys.readouterr().out, parse_constant=_refuse)
    assert out["cycle_s"] is None and set(out["phase"].values()) == {None}
    assert any("run too short for gait figures" in w for w in out["warnings"])
    assert out["speed_mps"] == pytest.approx(out["distance_m"] / out["duration_s"], rel=0.02)
    assert out["fell"] is False


def test_a_short_drum_run_prints_strict_json(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    assert main(["drum", "--score", "examples/scores/basic.yaml", "--duration", "2",
                 "--json"]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out, parse_constant=_refuse)
    assert out["hit_rate"] is None and out["timing_error_ms"]["median"] is None
    assert any("run too short" in w for w in out["warnings"])
