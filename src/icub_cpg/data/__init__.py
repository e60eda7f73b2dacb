"""Tuned values shipped with the package as YAML files, each with its provenance.

A data file holds ``values`` (a mapping of names to values) and ``provenance``: a list of
entries, each naming the ``values`` it covers and giving the ``command`` that produced them,
the ``seeds``, the ``date``, the ``objective`` and its value, and the ``commit`` that set them.
Every value is covered by exactly one entry.  Where a detail was not recorded the entry says so.
"""

from __future__ import annotations

from importlib import resources
from typing import Any

import yaml

PROVENANCE_KEYS = ("values", "command", "seeds", "date", "objective", "commit")
"""The keys of every provenance entry."""


def load(name: str) -> dict[str, Any]:
    """The data file ``name`` (``crawl_params``, ``postures``), freshly parsed: a dict with
    ``values`` and ``provenance``; a file that breaks the layout raises ValueError."""
    text = resources.files(__name__).joinpath(f"{name}.yaml").read_text(encoding="utf-8")
    return parse(name, text)


def parse(name: str, text: str) -> dict[str, Any]:
    """The YAML ``text`` of data file ``name`` checked for the layout (see :func:`load`)."""
    doc = yaml.safe_load(text)
    if not isinstance(doc, dict) or set(doc) != {"values", "provenance"}:
        raise ValueError(f"{name}.yaml: expected the keys 'values' and 'provenance'")
    values, provenance = doc["values"], doc["provenance"]
    if not isinstance(values, dict) or not isinstance(provenance, list):
        raise ValueError(f"{name}.yaml: 'values' must be a mapping, 'provenance' a list")
    covered: list[str] = []
    for i, entry in enumerate(provenance):
        missing = [k for k in PROVENANCE_KEYS if not isinstance(entry, dict) or k not in entry]
        if missing:
            raise ValueError(f"{name}.yaml: provenance entry {i} lacks {missing}")
        empty = [k for k in PROVENANCE_KEYS[1:] if not isinstance(entry[k], str) or not entry[k]]
        if empty or not isinstance(entry["values"], list):
            raise ValueError(f"{name}.yaml: provenance entry {i}: {empty or 'values'} must be "
                             "text (values: a list of names)")  # fmt: skip
        covered.extend(entry["values"])
    if sorted(covered) != sorted(values):
        raise ValueError(f"{name}.yaml: provenance must cover every value exactly once")
    return {"values": values, "provenance": provenance}
