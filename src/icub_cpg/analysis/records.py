"""Results as strict JSON: plain Python values, no NaN or infinity, and why a value is missing."""

from __future__ import annotations

import json
import math
from typing import Any


def plain(obj: Any, warnings: list[str] | None = None, path: str = "") -> Any:
    """``obj`` as plain JSON values: numpy scalars and arrays to Python, tuples to lists, and
    each NaN or infinity to None, with a line naming its key (``path``) added to
    ``warnings`` when given."""
    if hasattr(obj, "tolist") and not isinstance(obj, bool | int | str):
        obj = obj.tolist()
    if isinstance(obj, dict):
        return {k: plain(v, warnings, f"{path}.{k}" if path else str(k)) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [plain(v, warnings, f"{path}[{i}]") for i, v in enumerate(obj)]
    if isinstance(obj, float) and not math.isfinite(obj):
        if warnings is not None:
            warnings.append(f"{path}: not measured ({obj!r})")
        return None
    return obj


def strict_json(result: dict[str, Any], indent: int | None = None) -> str:
    """``result`` as one strict JSON object: every NaN or infinity in it becomes null and
    ``warnings`` (kept from ``result`` and added to) names each; the key is left out when
    nothing needed a warning."""
    given = [str(w) for w in result.get("warnings") or ()]
    found: list[str] = []
    out = plain({k: v for k, v in result.items() if k != "warnings"}, found)
    if given or found:
        out["warnings"] = given + found
    return json.dumps(out, allow_nan=False, indent=indent)
