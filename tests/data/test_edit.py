"""Editing a data file's text: values set, a new provenance entry, everything else kept."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from icub_cpg.data import parse
from icub_cpg.data.edit import with_values

TEXT = """\
# header comment
values:
  a: 1.0   # a's comment
  b: 2.0
  c: true
  pose:
    j1: 0.5
    j2: 0.25
  # between
  other:
    j1: 9.0

provenance:
  - values: [a, b,
             pose]
    command: >-
      a long command
      over two lines
    seeds: none
    date: "2026-12-14"
    objective: not tuned
    commit: "abc 'subject'"
  - values: [c, other]
    command: x
    seeds: none
    date: "2026-12-13"
    objective: none
    commit: "def 'subject'"
"""
FIELDS = {"command": "icub-cpg search --out s.jsonl", "seeds": "0-3", "date": "2026-12-17",
          "objective": "+0.5", "commit": "123 'now'"}  # fmt: skip


def test_values_are_set_in_place_and_covered_by_a_new_last_entry() -> None:
    new = with_values(TEXT, "t", {"a": 0.125, "b": -0.0}, None, FIELDS)
    doc = parse("t", new)
    assert doc["values"]["a"] == 0.125 and str(doc["values"]["b"]) == "0.0"
    assert [e["values"] for e in doc["provenance"]] == [["pose"], ["c", "other"], ["a", "b"]]
    assert doc["provenance"][-1] == {"values": ["a", "b"], **FIELDS}
    assert "  a: 0.125   # a's comment\n" in new and new.startswith("# header comment\n")
    assert doc["provenance"][0]["command"] == "a long command over two lines"


def test_a_mapping_is_set_joint_by_joint_and_its_old_entry_dropped() -> None:
    new = with_values(TEXT, "t", {"j2": 0.75, "j3": 1.5}, "pose", FIELDS)
    doc = parse("t", new)
    assert doc["values"]["pose"] == {"j1": 0.5, "j2": 0.75, "j3": 1.5}
    assert doc["values"]["other"] == {"j1": 9.0} and "  # between\n" in new
    assert [e["values"] for e in doc["provenance"]] == [["a", "b"], ["c", "other"], ["pose"]]


def test_a_missing_value_or_field_is_refused() -> None:
    with pytest.raises(ValueError, match=r"^t\.yaml: no value d"):
        with_values(TEXT, "t", {"d": 1.0}, None, FIELDS)
    with pytest.raises(ValueError, match=r"^fields:"):
        with_values(TEXT, "t", {"a": 1.0}, None, {**FIELDS, "seeds": ""})


ANY_TEXT = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), min_size=1,
                   max_size=300)  # fmt: skip
WORDS = st.lists(st.text("ab:#'\"-.>|", min_size=1, max_size=12), min_size=1,
                 max_size=40).map(" ".join)  # long sentences are folded  # fmt: skip


@settings(max_examples=80, deadline=None)
@given(st.one_of(ANY_TEXT, WORDS, WORDS.map(lambda t: t.replace(" a", "  a"))).filter(str.strip))
def test_any_text_of_an_entry_reads_back_as_written(text: str) -> None:
    doc = parse("t", with_values(TEXT, "t", {"a": 3.0}, None, {**FIELDS, "objective": text}))
    assert doc["provenance"][-1]["objective"] == text
