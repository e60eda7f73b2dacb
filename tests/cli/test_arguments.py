"""Every option of every command refuses a bad value with exit status 2 and one line naming
the option; anything else that goes wrong is a bug and surfaces as one."""

from __future__ import annotations

import pytest

from icub_cpg.cli import main as cli_main
from icub_cpg.cli.main import main
from icub_cpg.cli.options import name, number

SCORE = "examples/scores/basic.yaml"
SEARCH = ["search", "--out", "s.jsonl"]

BAD = [
    # (argv, what the one-line message must start with after "error: ")
    (["crawl", "--duration", "0"], "--duration: expected more than 0 to 3600 s, got 0"),
    (["crawl", "--duration", "inf"], "--duration:"),
    (["crawl", "--slope", "80"], "--slope: expected -20 to 20 deg, got 80"),
    (["crawl", "--slope", "abc"], "--slope: expected a number"),
    (["crawl", "--stance-duration", "9"], "--stance-duration:"),
    (["crawl", "--stance-duration", "nan"], "--stance-duration:"),
    (["crawl", "--swing-duration", "0.01"], "--swing-duration:"),
    (["crawl", "--step-amplitude", "1"], "--step-amplitude:"),
    (["crawl", "--turn", "x"], "--turn:"),
    (["crawl", "--turn", "2"], "--turn:"),
    (["crawl", "--model", "iCubMars"], "--model: expected one of iCubDarmstadt01"),
    (["crawl", "--model", "left_hand_mk3"], "--model:"),
    (["crawl", "--seed", "-1"], "--seed:"),
    (["crawl", "--seed", "1.5"], "--seed:"),
    (["crawl", "--push", "200"], "--push: expected -100 to 100 N s, got 200"),
    (["crawl", "--touch-fault", "tail"], "--touch-fault: expected one of left-arm"),
    (["crawl", "--randomize", "-3"], "--randomize: expected 0 to"),
    (["crawl", "--change", "x"], "--change:"),
    (["crawl", "--change", "5:stance=9"], "--change '5:stance=9': stance_s:"),
    (["crawl", "--change", "5:wings=2"], "--change '5:wings=2': wings:"),
    (["crawl", "--change", "50:stance=1"], "--change:"),
    (["crawl", "--video", "a.avi"], "--video:"),
    (["crawl", "--plot", "/no/such/dir/a.png"], "--plot:"),
    (["crawl", "--log", "a.txt"], "--log:"),
    (["crawl", "--bogus"], "unrecognized arguments: --bogus"),
    (["drum"], "one of the arguments --score --random-score is required"),
    (["drum", "--score", SCORE, "--random-score", "1"], "--random-score: not allowed with"),
    (["drum", "--random-score", "-1"], "--random-score: expected 0 to 4294967295, got -1"),
    (["drum", "--score", "no_such_score.yaml"], "no_such_score.yaml: --score: no such file"),
    (["drum", "--score", SCORE, "--duration", "-1"], "--duration:"),
    (["drum", "--score", SCORE, "--seed", "x"], "--seed:"),
    (["drum", "--score", SCORE, "--video", "a.gif"], "--video:"),
    (["drum", "--score", SCORE, "--plot", "a.jpg"], "--plot:"),
    (["pose", "handstand"], "NAME: expected one of all-fours, sitting, got 'handstand'"),
    (["pose", "all-fours", "--duration", "601"], "--duration:"),
    (["pose", "all-fours", "--model", "x"], "--model:"),
    (["pose", "all-fours", "--seed", "-3"], "--seed:"),
    (["pose", "all-fours", "--video", "a.avi"], "--video:"),
    (["view", "slope:abc"], "WORLD: slope:DEG expects DEG from -20 to 20, got 'abc'"),
    (["view", "slope:80"], "WORLD:"),
    (["view", "moon"], "WORLD: expected flat, slope:DEG or drums, got 'moon'"),
    (["view", "flat", "--model", "x"], "--model:"),
    (["figure", "nope", "--out", "x.png"], "NAME: unknown figure 'nope'"),
    (["figure", "trot", "--out", "x.txt"], "--out:"),
    (["figure", "trot", "--out", "x.png", "--dpi", "0"], "--dpi: expected 10 to 1200, got 0"),
    (["figure", "trot"], "the following arguments are required: --out"),
    (["bench", "--batch", "0"], "--batch: expected 1 to 1000000, got 0"),
    (["bench", "--batch", "many"], "--batch:"),
    (["search"], "the following arguments are required: --out"),
    ([*SEARCH, "--candidates", "0"], "--candidates: expected 1 to 10000, got 0"),
    ([*SEARCH, "--candidates", "-1"], "--candidates: expected 1 to 10000"),
    ([*SEARCH, "--candidates", "x"], "--candidates: expected an integer, got 'x'"),
    ([*SEARCH, "--rounds", "0"], "--rounds: expected 1 to 1000, got 0"),
    ([*SEARCH, "--scale", "0"], "--scale: expected more than 0 to 1, got 0"),
    ([*SEARCH, "--seed", "-1"], "--seed:"),
    ([*SEARCH, "--physics-seeds", "1001"], "--physics-seeds: expected 1 to 1000"),
    ([*SEARCH, "--seeds", "21"], "--seeds: expected 1 to 20, got 21"),
    ([*SEARCH, "--duration", "0"], "--duration: expected more than 0"),
    ([*SEARCH, "--workers", "0"], "--workers: expected 1 to 256, got 0"),
    ([*SEARCH, "--scheduler", "localhost:8786"], "--scheduler: expected tcp://"),
    ([*SEARCH, "--open-loop-probe"], "--open-loop-probe: compares with the drift probe"),
    (["search", "--out", "s.txt"], "--out: expected a .jsonl file name, got 's.txt'"),
    (["search", "--out", "/no/such/dir/s.jsonl"], "--out: folder '/no/such/dir' does not exist"),
    (["gui", "--world", "flat", "--layout", "room.yaml"], "--layout / --random-layout: only"),
    (["gui", "--layout", "room.yaml"], "--layout: only with --world flat or room"),
    (["gui", "--world", "room", "--start", "sitting"], "--start: only with --world flat"),
    (["gui", "--world", "flat", "--no-vision"], "--no-vision: only with --world drums"),
    (["gui", "--click", "start"], "--click: only with --screenshot"),
    (["gui", "--world", "room", "--layout", "/no/such.yaml"], "--layout /no/such.yaml:"),
    (["gui", "--world", "moon"], "--world: invalid choice"),
    (["gui", "--port", "70000"], "--port: expected 0 to 65535"),
    (["gui", "--screenshot", "a.jpg"], "--screenshot:"),
    (["gui", "--wait", "-1"], "--wait:"),
]


@pytest.mark.parametrize(("argv", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_exits_2_with_one_line_naming_the_option(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].split(": error: ", 1)[1].startswith(message), err[0]
    assert "could not convert" not in err[0] and "Traceback" not in err[0]


def test_an_internal_error_is_a_bug_not_bad_input(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(_args: object) -> int:
        raise ValueError("something inside went wrong")

    monkeypatch.setattr(cli_main, "cmd_bench", broken)
    with pytest.raises(ValueError, match="something inside"):
        main(["bench"])


def test_ctrl_c_exits_130_with_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def interrupted(_args: object) -> int:
        raise KeyboardInterrupt

    import signal

    monkeypatch.setattr(cli_main, "cmd_bench", interrupted)
    handler = signal.getsignal(signal.SIGINT)
    assert main(["bench", "--json"]) == 130
    out, err = capsys.readouterr()
    assert out == "" and err.strip().splitlines() == ["icub-cpg bench: interrupted"]
    assert signal.getsignal(signal.SIGINT) is handler  # Ctrl-C still works afterwards


@pytest.mark.parametrize("spelling", ["all-fours", "all_fours"])
def test_posture_names_take_hyphens_or_underscores(spelling: str) -> None:
    args = cli_main.build_parser().parse_args(["pose", spelling])
    assert args.name == "all_fours"


def test_limb_names_take_hyphens_or_underscores() -> None:
    parser = cli_main.build_parser()
    for spelling in ("left-leg", "left_leg"):
        assert parser.parse_args(["crawl", "--touch-fault", spelling]).touch_fault == "left_leg"


def test_option_types() -> None:
    import argparse

    between = number(-1.0, 2.0, "m", open_lo=True)
    assert between("2") == 2.0 and between("-0.5") == -0.5
    for text in ("-1", "2.01", "nan", "inf", "", "x"):
        with pytest.raises(argparse.ArgumentTypeError):
            between(text)
    assert name(("a_b", "c"))("a-b") == "a_b"
    with pytest.raises(argparse.ArgumentTypeError, match="expected one of a-b, c"):
        name(("a_b", "c"))("d")


def test_the_slope_bound_is_the_worlds() -> None:
    from icub_cpg.cli.sim_commands import MAX_SLOPE_DEG
    from icub_cpg.sim import worlds

    assert MAX_SLOPE_DEG == worlds.MAX_SLOPE_DEG


@pytest.mark.parametrize("command", ["crawl", "drum", "pose", "view", "figure", "bench", "search"])
def test_every_option_has_help_with_its_default_or_values(command: str) -> None:
    parser = cli_main.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    for action in sub._actions:
        if action.dest == "help":
            continue
        assert action.help, f"{command} {action.option_strings or action.dest}: no help"
        if action.option_strings and action.nargs != 0 and action.default is not None:
            assert "default" in action.help, f"{command} {action.option_strings}: no default"
