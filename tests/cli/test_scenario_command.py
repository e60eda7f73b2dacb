"""``icub-cpg scenario``: bad input exits 2 with a line naming the option or field."""

from __future__ import annotations

import pytest

from icub_cpg.cli.main import main


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        ([], "--layout / --random-layout"),
        (["--layout", "a.yaml", "--random-layout", "3"], "--layout / --random-layout"),
        (["--random-layout", "-1"], "--random-layout"),
        (["--random-layout", "1", "--plot", "fig.txt"], "--plot"),
        (["--random-layout", "1", "--video", "nodir/v.mp4"], "--video"),
        (["--random-layout", "1", "--seed", "x"], "--seed"),
        (["--layout", "missing.yaml"], "--layout missing.yaml"),
    ],
)
def test_bad_input_exits_2(argv, words, capsys) -> None:
    assert main(["scenario", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0], err


def test_a_bad_layout_field_is_named(tmp_path, capsys) -> None:
    f = tmp_path / "room.yaml"
    f.write_text("robot: {pos: [0, 0]}\ntarget: {pos: [2.5, .nan], marker_id: 0}\n")
    assert main(["scenario", "--layout", str(f), "--json"]) == 2
    err = capsys.readouterr()
    assert err.out == "" and "target.pos[1]" in err.err
