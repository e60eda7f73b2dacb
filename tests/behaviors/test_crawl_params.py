"""CrawlParams: defaults from the data file, ranges as documented, validated changes."""

from __future__ import annotations

import ast
import inspect
import math
import re
from dataclasses import fields

import pytest

from icub_cpg.behaviors import crawl_params
from icub_cpg.behaviors.crawl_params import CrawlParams, changed
from icub_cpg.data import load


def _field_docs() -> dict[str, str]:
    """Each field's docstring, read from the source."""
    tree = ast.parse(inspect.getsource(crawl_params))
    cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "CrawlParams")
    out = {}
    for node, after in zip(cls.body, cls.body[1:], strict=False):
        if isinstance(node, ast.AnnAssign) and isinstance(after, ast.Expr):
            out[node.target.id] = " ".join(str(after.value.value).split())
    return out


DOCS = _field_docs()
RANGE = re.compile(r"in \[(-?[\d.]+), (-?[\d.]+)\]")


def test_the_defaults_are_the_data_file_bit_for_bit() -> None:
    values = load("crawl_params")["values"]
    d = CrawlParams()
    assert sorted(values) == sorted(f.name for f in fields(CrawlParams))
    for name, value in values.items():
        got = getattr(d, name)
        assert type(got) is type(value) and got == value, name
        if isinstance(value, float):
            assert got.hex() == value.hex(), name
    assert d == CrawlParams(**values)


def test_every_field_has_a_docstring() -> None:
    assert sorted(DOCS) == sorted(f.name for f in fields(CrawlParams))


@pytest.mark.parametrize("name", sorted(n for n, doc in DOCS.items() if RANGE.search(doc)))
def test_the_documented_range_is_the_validated_one(name: str) -> None:
    lo, hi = (float(v) for v in RANGE.search(DOCS[name]).groups())
    # contact_on_n must also stay above contact_off_n (its own docstring says so)
    base = CrawlParams(contact_off_n=0.0) if name == "contact_on_n" else CrawlParams()
    for inside in (lo, hi, (lo + hi) / 2):
        changed(base, **{name: inside})
    span = hi - lo
    for outside in (lo - 1e-6 * span, hi + 1e-6 * span, math.nan):
        with pytest.raises(ValueError, match=rf"^{name}:"):
            changed(base, **{name: outside})


def test_every_number_documents_its_range() -> None:
    numbers = [f.name for f in fields(CrawlParams) if f.type in ("float", float)]
    # roll_reversal_deg: "0 (off) or in (dead zone, 30]"; contact_off_n: "in [0, contact_on_n]"
    special = {"roll_reversal_deg", "contact_off_n"}
    assert [n for n in numbers if n not in special and not RANGE.search(DOCS[n])] == []
    assert "30]" in DOCS["roll_reversal_deg"] and "contact_on_n``]" in DOCS["contact_off_n"]


@pytest.mark.parametrize("word", ["seeds", "measured", "earlier", "experiments/", "fell"])
def test_the_docstrings_carry_no_tuning_history(word: str) -> None:
    assert [n for n, doc in DOCS.items() if word in doc] == []


def test_changed_validates_names_and_values() -> None:
    assert changed(CrawlParams(), stance_s=0.8).stance_s == 0.8
    with pytest.raises(ValueError, match=r"^stanze: not a crawl parameter"):
        changed(CrawlParams(), stanze=0.8)
    with pytest.raises(ValueError, match=r"^contact_off_n:"):
        changed(CrawlParams(), contact_off_n=CrawlParams().contact_on_n + 1.0)


def test_the_arm_lead_reference_stance_is_the_default_stance() -> None:
    assert crawl_params.ARM_LEAD_STANCE_S == CrawlParams().stance_s
