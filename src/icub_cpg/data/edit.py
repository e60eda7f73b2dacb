"""Changing tuned values in a data file's text: the values set, a provenance entry for them.

The edit is made on the text, so that the file's comments and the layout of the entries it
keeps stay as they were; the result is checked against the same change on the parsed file.
"""

from __future__ import annotations

import re
import textwrap
from collections.abc import Mapping, Sequence

import yaml

from icub_cpg.data import PROVENANCE_KEYS, parse


def with_values(
    text: str, name: str, values: Mapping[str, float], under: str | None, fields: Mapping[str, str]
) -> str:
    """``text`` of data file ``name`` with ``values`` set (in the mapping ``under`` of its
    ``values`` when given: a posture's joints) and a new last provenance entry for them made
    of ``fields`` (``command``, ``seeds``, ``date``, ``objective``, ``commit``): it covers
    ``values`` (or ``under``), and older entries lose those names (one left with none is
    dropped).  Everything else in the text, comments included, is kept.  The result is
    checked against the same change made on the parsed file (a mismatch: RuntimeError);
    a file that lacks a value (outside ``under``) raises ValueError naming it."""
    missing = [k for k in PROVENANCE_KEYS[1:] if not isinstance(fields.get(k), str)
               or not fields[k]]  # fmt: skip
    if missing:
        raise ValueError(f"fields: {missing} must be non-empty text")
    before = parse(name, text)
    covered = [under] if under else list(values)
    m = re.search(r"(?m)^provenance:[ \t]*\n", text)
    if m is None:
        raise ValueError(f"{name}.yaml: no 'provenance:' line")
    head, body = text[: m.end()], text[m.end() :]
    head = _set_values(head, name, values, under)
    body = _drop_names(body, covered)
    if body and not body.endswith("\n"):
        body += "\n"
    body += _entry(covered, fields)
    new = head + body
    after = parse(name, new)
    want_values = before["values"]
    if under:
        want_values = {**want_values, under: {**want_values[under], **values}}
    else:
        want_values = {**want_values, **values}
    want_prov = [{**e, "values": [v for v in e["values"] if v not in covered]}
                 for e in before["provenance"]]  # fmt: skip
    want_prov = [e for e in want_prov if e["values"]]
    want_prov.append({"values": covered, **{k: fields[k] for k in PROVENANCE_KEYS[1:]}})
    if after["values"] != want_values or after["provenance"] != want_prov:
        raise RuntimeError(f"{name}.yaml: the edited text does not say what was meant")
    return new


def _yaml_float(value: float) -> str:
    text = repr(float(value) + 0.0)
    return text if "." in text and "e" not in text else f"{value:.6f}"


def _set_values(head: str, name: str, values: Mapping[str, float], under: str | None) -> str:
    """The ``values:`` part of a data file with ``values`` set line by line (comments kept);
    a name missing under ``under`` is added at the end of that mapping."""
    indent = "  "
    start, end = 0, len(head)
    if under:
        m = re.search(rf"(?m)^  {re.escape(under)}:[ \t]*\n", head)
        if m is None:
            raise ValueError(f"{name}.yaml: no mapping {under!r} under values")
        start = m.end()
        stop = re.compile(r"(?m)^(?!    |\s*$)").search(head, start)  # a line indented less
        end = stop.start() if stop else len(head)
        indent = "    "
    block = head[start:end]
    for key, value in values.items():
        pattern = re.compile(rf"(?m)^({indent}{re.escape(key)}:[ \t]+)[^#\n]*?([ \t]*(#.*)?)$")
        line = _yaml_float(value)
        block, count = pattern.subn(lambda mm, v=line: mm.group(1) + v + mm.group(2), block)
        if count > 1:
            raise ValueError(f"{name}.yaml: {key} appears {count} times")
        if count == 0:
            if not under:
                raise ValueError(f"{name}.yaml: no value {key}")
            content = block.rstrip()  # (then the last line's newline and any blank lines)
            block = f"{content}\n{indent}{key}: {line}{block[len(content) :] or chr(10)}"
    return head[:start] + block + head[end:]


def _drop_names(body: str, names: Sequence[str]) -> str:
    """The provenance entries of ``body`` without ``names`` in their ``values`` lists; an
    entry left with none is dropped."""
    chunks = re.split(r"(?m)^(?=  - )", body)
    out = []
    for chunk in chunks:
        m = re.search(r"values:\s*\[([^\]]*)\]", chunk) if chunk.startswith("  - ") else None
        if m is None:
            out.append(chunk)
            continue
        listed = [v.strip() for v in m.group(1).split(",") if v.strip()]
        keep = [v for v in listed if v not in names]
        if not keep:
            continue
        if keep != listed:
            col = m.start(1) - (chunk.rfind("\n", 0, m.start(1)) + 1)
            wrapped = textwrap.wrap(", ".join(keep), width=100 - col - 1,
                                    break_on_hyphens=False, break_long_words=False)  # fmt: skip
            chunk = chunk[: m.start(1)] + ("\n" + " " * col).join(wrapped) + chunk[m.end(1) :]
        out.append(chunk)
    return "".join(out)


def _fold(text: str, width: int) -> list[str] | None:
    """``text`` as the lines of a folded YAML block (joined again by single spaces), broken
    only at single spaces; None when it cannot be folded that way."""
    if not text or not text.isprintable() or text != text.strip():
        return None
    breaks = [i for i in range(1, len(text) - 1)
              if text[i] == " " and text[i - 1] != " " and text[i + 1] != " "]  # fmt: skip
    lines, start = [], 0
    while len(text) - start > width:
        fits = [i for i in breaks if start < i <= start + width]
        later = [i for i in breaks if i > start]
        if not fits and not later:
            break
        cut = fits[-1] if fits else later[0]
        lines.append(text[start:cut])
        start = cut + 1
    return [*lines, text[start:]]


def _entry(values: Sequence[str], fields: Mapping[str, str]) -> str:
    """A provenance entry as YAML text: the values' names, then each field as a double-quoted
    line when short, folded (``>-``) when long."""
    lines = textwrap.wrap(", ".join(values), width=100 - 13, break_on_hyphens=False,
                          break_long_words=False)  # fmt: skip
    out = ["  - values: [" + ("\n" + " " * 13).join(lines) + "]"]
    for key in PROVENANCE_KEYS[1:]:
        text = fields[key]
        quoted = yaml.safe_dump(text, default_style='"', width=10**9, allow_unicode=True)
        line = f"    {key}: {quoted.strip()}"
        folded = _fold(text, 94)
        if len(line) > 100 and folded is not None:
            block = f"    {key}: >-\n" + "\n".join("      " + w for w in folded)
            if yaml.safe_load(textwrap.dedent(block))[key] == text:
                line = block
        out.append(line)
    return "\n".join(out) + "\n"
