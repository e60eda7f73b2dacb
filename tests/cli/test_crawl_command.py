"""``icub-cpg crawl``: a bad option exits 2 with one line naming it."""

from __future__ import annotations

import pytest

from icub_cpg.cli.main import main


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["crawl", "--stance-duration", "-1"], "--stance-duration"),
        (["crawl", "--turn", "2"], "--turn"),
        (["crawl", "--touch-fault", "tail"], "--touch-fault"),
        (["crawl", "--plot", "gait.txt"], "--plot"),
        (["crawl", "--log", "x.json"], "--log"),
        (["crawl", "--duration", "0"], "--duration"),
        (["crawl", "--change", "10:stanze=0.8"], "--change"),
        (["crawl", "--change", "10:stance=9"], "--change"),
        (["crawl", "--change", "25:stance=0.8"], "--change"),
        (["crawl", "--change", "ten:stance=0.8"], "--change"),
        (["crawl", "--change", "10:stance"], "--change"),
        (["crawl", "--change", "10:feedback=maybe"], "--change"),
    ],
)
def test_crawl_bad_input(argv: list[str], flag: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and flag in err[0]


def test_randomize_reports_the_draw_and_changes_the_run(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    runs = {}
    for extra in ([], ["--randomize", "5"]):
        assert main(["crawl", "--duration", "3", "--json", *extra]) == 0
        runs[bool(extra)] = json.loads(capsys.readouterr().out)
    assert "physics" not in runs[False]
    p = runs[True]["physics"]
    assert p["seed"] == 5 and 0.5 <= p["friction"] <= 1.5
    assert 0.9 <= p["mass"]["min"] <= p["mass"]["max"] <= 1.1 and "head" in p["mass"]["each"]
    assert runs[True]["distance_m"] != runs[False]["distance_m"]
