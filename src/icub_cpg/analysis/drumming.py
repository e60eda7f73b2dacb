"""Drumming metrics: heard hits matched to the beats a score scheduled (``icub-cpg drum``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

MATCH_WINDOW_S = 0.15
"""Largest distance (s) between a heard hit and the beat it is counted for."""
MATCH_WINDOW_BEATS = 0.25
"""The same, in beats: at fast tempi a quarter beat is the tighter bound."""


class Beat(Protocol):
    """A scheduled beat (``behaviors.drum_schedule.Scheduled``): ``part`` plays ``drum`` at
    clock phase ``c`` (cycles) of a score at ``tempo`` (beats/s); ``time`` (s) once the clock
    has passed it, else None."""

    part: str
    drum: str
    c: float
    tempo: float
    time: float | None


def evaluate(
    scheduled: Sequence[Beat],
    heard: Sequence[tuple[Any, ...]],
    end: float,
    window: float = MATCH_WINDOW_S,
) -> dict[str, Any]:
    """Match heard hits ``(drum, time[, part])`` (time in s) to scheduled beats on the same drum.

    A scheduled beat is hit if a heard hit on its drum lies within ``window`` s (or
    :data:`MATCH_WINDOW_BEATS`, whichever is smaller) and is not matched to another beat.
    Beats within that window of ``end`` (s) are not owed (neither counted nor missed), but a
    hit for one of them is not an extra hit either.  Beats the clock had not passed are placed
    on a line fitted through the timed ones.  Returns the ``icub-cpg drum`` JSON keys
    (``timing_error_ms`` NaN and ``hit_rate`` NaN when nothing can be measured).
    """
    timed = [s for s in scheduled if s.time is not None]
    due = [(s, float(s.time)) for s in timed]
    if len(timed) >= 2:  # beats the clock had not yet passed: project them on its steady cycle
        slope, offset = np.polyfit([s.c for s in timed], [s.time for s in timed], 1)
        due += [(s, float(offset + slope * s.c)) for s in scheduled if s.time is None]
    due.sort(key=lambda st: st[1])
    heard_l = sorted(((h[0], float(h[1]), h[2] if len(h) > 2 else None) for h in heard),
                     key=lambda h: h[1])  # fmt: skip
    used = [False] * len(heard_l)
    hits, errors, missed = [], [], 0
    counted = 0
    for s, when in due:
        w = min(window, MATCH_WINDOW_BEATS / s.tempo)
        if when > end + w:
            continue
        at_edge = when > end - w  # too close to the end to be owed: neither counted nor missed
        best, bi = None, -1
        for i, (drum, t, _p) in enumerate(heard_l):
            if used[i] or drum != s.drum or abs(t - when) > w:
                continue
            if best is None or abs(t - when) < abs(best - when):
                best, bi = t, i
        if at_edge:
            if bi >= 0:
                used[bi] = True  # a hit for this beat is not an extra hit either
            continue
        counted += 1
        if bi < 0:
            missed += 1
            continue
        used[bi] = True
        errors.append(abs(best - when) * 1000.0)
        hits.append({"part": s.part, "drum": s.drum, "time_s": best, "scheduled_s": when})
    extra = []
    for i, (drum, t, p) in enumerate(heard_l):
        if not used[i] and t <= end:
            extra.append({"part": p, "drum": drum, "time_s": t, "scheduled_s": None})
    e = np.asarray(errors) if errors else np.asarray([np.nan])
    return {
        "hits": hits + extra,
        "timing_error_ms": {
            "median": float(np.median(e)),
            "p95": float(np.percentile(e, 95)),
            "max": float(np.max(e)),
        },
        "missed": missed,
        "extra": len(extra),
        "scheduled": counted,
        "hit_rate": (counted - missed) / counted if counted else float("nan"),
    }
