"""Score files: the format, validation with file/line/field in every error."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from icub_cpg.behaviors.score import (
    MAX_BEATS,
    TEMPO_MAX,
    TEMPO_MIN,
    ScoreError,
    load_score,
    parse_score,
)

EXAMPLE = Path(__file__).parents[2] / "examples" / "scores" / "basic.yaml"
GOOD = "tempo: 1.5\nright_arm: [snare, rest, tom, snare]\nright_leg: [bass, rest]\n"


def test_example_score_loads() -> None:
    s = load_score(EXAMPLE)
    assert s.tempo == 1.5 and s.bar == 4
    assert s.phase_of("left_arm") == 0.5 and s.phase_of("right_leg") == 0.0
    assert s.beat("head", 2) == "rest"  # parts left out rest


def test_loop_and_bar() -> None:
    s = parse_score(GOOD)
    assert s.bar == 4
    assert [s.beat("right_leg", k) for k in range(4)] == ["bass", "rest", "bass", "rest"]


def test_missing_file() -> None:
    with pytest.raises(ScoreError, match="no such file"):
        load_score("/nonexistent/score.yaml")


@pytest.mark.parametrize(
    ("text", "line", "field"),
    [
        ("tempo: 9\nright_arm: [snare]\n", 1, "tempo"),
        ("tempo: 1.0\nright_arm: [snare, kazoo]\n", 2, "right_arm[1]"),
        ("tempo: 1.0\nright_arm: [snare]\nleft_leg: [bass]\n", 3, "left_leg[0]"),
        ("tempo: 1.0\nright_arm: [snare]\ntail: [snare]\n", 3, "tail"),
        ("tempo: 1.0\nright_arm: [snare]\nphase: {right_leg: 0.5}\n", 3, "phase.right_leg"),
        ("tempo: 1.0\nright_arm: [snare]\nphase: {left_arm: 1.5}\n", 3, "phase.left_arm"),
        ("right_arm: [snare]\n", 1, "tempo"),
    ],
)
def test_errors_name_line_and_field(text: str, line: int, field: str) -> None:
    with pytest.raises(ScoreError) as e:
        parse_score(text, source="s.yaml")
    assert str(e.value).startswith(f"s.yaml:{line}: {field}:"), str(e.value)


@settings(max_examples=60, deadline=None)
@given(st.one_of(st.floats(allow_nan=True), st.integers(-100, 100), st.text(max_size=5)))
def test_bad_tempo_refused(value) -> None:
    ok = isinstance(value, int | float) and TEMPO_MIN <= value <= TEMPO_MAX
    text = f"tempo: {value!r}\nright_arm: [snare]\n"
    if ok:
        assert parse_score(text).tempo == float(value)
    else:
        with pytest.raises(ScoreError, match="tempo"):
            parse_score(text)


@settings(max_examples=60, deadline=None)
@given(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=8))
def test_unknown_or_unreachable_drum_refused(name: str) -> None:
    text = f"tempo: 1.0\nleft_leg: [rest, {name}]\n"
    if name in ("rest", "hihat"):
        parse_score(text)
        return
    with pytest.raises(
        ScoreError, match=r":2: left_leg\[1\]: (unknown drum|.*out of|expected a drum name)"
    ):
        parse_score(text)


@settings(max_examples=30, deadline=None)
@given(st.integers(MAX_BEATS + 1, 40))
def test_too_many_beats(n: int) -> None:
    with pytest.raises(ScoreError, match="right_arm: at most 16"):
        parse_score({"tempo": 1.0, "right_arm": ["snare"] * n})


def test_random_scores_are_valid_seeded_and_cover_the_kit() -> None:
    from icub_cpg.behaviors.score import (
        DEFAULT_REACH,
        RANDOM_BEATS,
        RANDOM_TEMPO,
        parse_score,
        random_score,
    )

    scores = [random_score(s) for s in range(40)]
    assert random_score(7) == scores[7]  # the same seed, the same score
    assert len({str(s.as_dict()) for s in scores}) == 40
    played: dict[str, set[str]] = {p: set() for p in DEFAULT_REACH}
    for s in scores:
        assert parse_score(s.as_dict()) == s  # what the validator accepts
        assert RANDOM_TEMPO[0] <= s.tempo <= RANDOM_TEMPO[1]
        assert round(s.tempo / 0.05, 6).is_integer()
        assert RANDOM_BEATS[0] <= s.bar <= RANDOM_BEATS[1]
        assert s.beat("right_leg", 0) == "bass"  # the phase reference plays the first beat
        for part, beats in s.parts.items():
            assert len(beats) == s.bar
            played[part] |= set(beats)
    for part, drums in DEFAULT_REACH.items():  # every drum of every part, and rests
        assert played[part] == {*drums, "rest"}, part
    tempos = [s.tempo for s in scores]  # spread over the range
    assert min(tempos) <= 1.2 and max(tempos) >= 1.8
    with pytest.raises(ValueError, match=r"^seed:"):
        random_score(-1)


def test_per_dof_goal_offsets_and_rhythms_round_trip() -> None:
    text = ("tempo: 1.5\nright_arm: [snare]\ndofs:\n  r_elbow: {goal: -0.2}\n"
            "  r_shoulder_yaw: {rhythm: off}\n  neck_yaw: {goal: 0.1, rhythm: on}\n")  # fmt: skip
    s = parse_score(text)
    assert s.dof("r_elbow").goal == -0.2 and s.dof("r_elbow").rhythm
    assert not s.dof("r_shoulder_yaw").rhythm and s.dof("r_shoulder_yaw").goal == 0.0
    assert s.dof("l_knee").goal == 0.0 and s.dof("l_knee").rhythm  # not given: the default
    again = parse_score(s.as_dict())
    assert again == s
    assert "neck_yaw" in s.as_dict()["dofs"] and "l_knee" not in s.as_dict()["dofs"]


@pytest.mark.parametrize(
    ("dofs", "match"),
    [
        ("  r_wrist_pitch: {goal: 0.1}", r":4: dofs.r_wrist_pitch: not a drumming DoF"),
        ("  r_elbow: {goal: 0.6}", r"dofs.r_elbow.goal: expected an offset in rad within \+-0.5"),
        ("  r_elbow: {goal: .nan}", r"dofs.r_elbow.goal:"),
        ("  r_elbow: {rhythm: 3}", r"dofs.r_elbow.rhythm: expected on or off, got 3"),
        ("  r_elbow: {gain: 1}", r"dofs.r_elbow: expected \{goal: rad, rhythm: on\|off\}"),
        ("  - r_elbow", r"dofs: expected a mapping joint: \{goal"),
    ],
)
def test_bad_per_dof_settings_refused_naming_the_field(dofs: str, match: str) -> None:
    with pytest.raises(ScoreError, match=match):
        parse_score(f"tempo: 1.5\nright_arm: [snare]\ndofs:\n{dofs}\n", "s.yaml")
