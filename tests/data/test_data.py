"""The package's data files: layout, provenance, and that they ship with the package."""

from __future__ import annotations

import pytest

from icub_cpg.data import PROVENANCE_KEYS, load, parse

GOOD = """
values: {a: 1.0, b: true}
provenance:
  - {values: [a], command: "x --y", seeds: "0-3", date: "2026-12-14", objective: "r -0.9",
     commit: "abc 'subject'"}
  - {values: [b], command: not tuned, seeds: none, date: "2026-12-13", objective: none,
     commit: "def 'subject'"}
"""


@pytest.mark.parametrize("name", ["crawl_params", "postures", "transitions"])
def test_every_value_has_one_provenance_entry_with_every_key(name: str) -> None:
    doc = load(name)
    covered = [v for entry in doc["provenance"] for v in entry["values"]]
    assert sorted(covered) == sorted(doc["values"])
    for entry in doc["provenance"]:
        assert set(PROVENANCE_KEYS) <= set(entry)
        assert all(isinstance(entry[k], str) and entry[k] for k in PROVENANCE_KEYS[1:])


def test_load_parses_afresh_so_callers_cannot_change_what_others_read() -> None:
    first = load("crawl_params")
    first["values"]["stance_s"] = 99.0
    assert load("crawl_params")["values"]["stance_s"] != 99.0


def test_a_well_formed_file_parses() -> None:
    assert parse("t", GOOD)["values"] == {"a": 1.0, "b": True}


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (GOOD.replace("  - {values: [b]", "  - {values: [a]"), "exactly once"),
        (GOOD.replace("seeds: none, ", ""), "lacks"),
        (GOOD.replace('objective: "r -0.9"', 'objective: ""'), "must be text"),
        ("values: {a: 1.0}\n", "expected the keys"),
        ("values: [1]\nprovenance: []\n", "must be a mapping"),
    ],
)
def test_a_broken_file_is_refused_naming_it(text: str, match: str) -> None:
    with pytest.raises(ValueError, match=rf"^t\.yaml: .*{match}"):
        parse("t", text)
