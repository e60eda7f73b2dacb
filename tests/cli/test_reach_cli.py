"""``icub-cpg reach``: bad input exits 2 naming the option (no simulation runs)."""

from __future__ import annotations

import pytest

from icub_cpg.cli.main import main


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--target", "1,2"], "--target"),
        (["--target", "1,nan,0"], "--target"),
        (["--target", "0.2,0,0.3", "--posture", "standing"], "--posture"),
        (["--moving", "0.05,0"], "--moving"),
        (["--target", "0.2,0,0.3", "--hand", "middle"], "--hand"),
        (["--target", "0.2,0,0.3", "--moving", "0.05"], "--moving"),
        (["--target", "0.2,0,0.3", "--plot", "out.txt"], "--plot"),
        ([], "--target"),
    ],
)
def test_bad_input_exits_2_naming_the_option(argv, option, capsys) -> None:
    assert main(["reach", *argv]) == 2
    err = capsys.readouterr().err
    assert option in err
    assert len(err.strip().splitlines()) == 1
