"""The score laid out on the clock: which beat each part plays next, and the beats owed.

The clock's unwrapped phase ``c`` (cycles) counts beats.  A score plays from a bar boundary on
(a :class:`Segment`); a score change starts a new segment at the next bar.  Each part has a
pointer ``(segment, beat j)`` to its next beat, whose clock phase is the segment's start plus
``j`` plus the part's phase shift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from icub_cpg.behaviors.drum_plan import StrokeKey
from icub_cpg.behaviors.score import NOD, PARTS, REST, Score

MIN_BEAT_GAP = 0.25
"""Beats: a part's next beat is not sent until this long after its previous one (a phase
change at a bar can bring a beat's send time before the old bar's last beat has sounded)."""
MATCH_WINDOW = 0.35
"""Beats: a heard hit is matched to the nearest unclaimed beat on its drum at most this far."""
PHASE_EPS = 1e-9
"""Cycles: a segment whose start is within this of the clock has started."""


@dataclass
class Segment:
    """A score played from clock phase ``start`` (cycles, a bar boundary) on."""

    start: float
    score: Score


@dataclass
class Scheduled:
    """A beat a part must sound.

    ``c``: its clock phase (cycles); ``tempo`` (beats/s) of its score; ``time`` (s): when the
    clock passed ``c`` (None until then); ``hit`` (s): the heard hit matched to it, if any;
    ``stroke``: its kind of stroke, whose learned lag it uses.
    """

    part: str
    drum: str
    c: float
    tempo: float
    time: float | None = None
    hit: float | None = None
    stroke: StrokeKey | None = None


@dataclass
class BeatSchedule:
    """Segments of scores on the clock, each part's next beat, and the beats sent so far."""

    segments: list[Segment]
    ptr: dict[str, tuple[int, int]] = field(default_factory=lambda: {p: (0, 0) for p in PARTS})
    last_c: dict[str, float] = field(default_factory=lambda: dict.fromkeys(PARTS, -math.inf))
    scheduled: list[Scheduled] = field(default_factory=list)

    @classmethod
    def starting(cls, score: Score, start: float) -> BeatSchedule:
        """``score`` played from clock phase ``start`` (cycles) on."""
        return cls([Segment(start, score)])

    def beat(self, p: str, si: int, j: int) -> tuple[float, str]:
        """Clock phase (cycles) and what ``p`` plays (drum, ``rest`` or ``nod``) on beat
        ``j`` of segment ``si``."""
        seg = self.segments[si]
        return seg.start + j + seg.score.phase_of(p), seg.score.beat(p, j % seg.score.bar)

    def advance(self, si: int, j: int) -> tuple[int, int]:
        """The beat after beat ``j`` of segment ``si`` (the next segment's first at its start)."""
        j += 1
        if (
            si + 1 < len(self.segments)
            and self.segments[si].start + j >= self.segments[si + 1].start
        ):
            return si + 1, 0
        return si, j

    def next_drum(self, p: str, si: int, j: int) -> str | None:
        """The next drum ``p`` plays from beat (si, j) on, within one bar."""
        seg = self.segments[si]
        for k in range(seg.score.bar):
            b = seg.score.beat(p, (j + k) % seg.score.bar)
            if b not in (REST, NOD):
                return b
        return None

    def tempo_at(self, c: float) -> float:
        """Tempo (beats/s) of the segment playing at clock phase ``c`` (cycles)."""
        cur = [s for s in self.segments if s.start <= c + PHASE_EPS]
        return (cur[-1] if cur else self.segments[0]).score.tempo

    def due(self, p: str, c: float, lead: float) -> tuple[int, int] | None:
        """``p``'s next beat (si, j) if it is due to be sent at clock phase ``c``, ``lead``
        beats before it sounds; the pointer then moves on.  None if not yet due."""
        si, j = self.ptr[p]
        c_beat, _ = self.beat(p, si, j)
        if c < max(c_beat - lead, self.last_c[p] + MIN_BEAT_GAP):
            return None
        self.last_c[p] = c_beat
        self.ptr[p] = self.advance(si, j)
        return si, j

    def change(self, score: Score, c: float) -> float:
        """Play ``score`` from the first bar boundary after clock phase ``c`` (cycles); returns
        that boundary.  Beats of that bar already sent are dropped and sent again."""
        seg_i = max(i for i, s in enumerate(self.segments) if s.start <= max(c, 0.0)) if any(
            s.start <= c for s in self.segments) else 0  # fmt: skip
        seg = self.segments[seg_i]
        if c < seg.start:
            start = seg.start
            self.segments = self.segments[:seg_i]
        else:
            bar = seg.score.bar
            start = seg.start + bar * (math.floor((c - seg.start) / bar) + 1)
            self.segments = self.segments[: seg_i + 1]
        self.segments.append(Segment(start, score))
        new_i = len(self.segments) - 1
        for p in PARTS:  # beats of the new bar already sent go again with the new score
            si, j = self.ptr[p]
            if si >= new_i or (si < len(self.segments) and self.segments[si].start + j >= start):
                self.ptr[p] = (new_i, 0)
            elif si >= len(self.segments):
                self.ptr[p] = (new_i, 0)
        self.scheduled = [s for s in self.scheduled if s.c < start or s.time is not None]
        for p in PARTS:
            si, j = self.ptr[p]
            if si < len(self.segments) - 1 and self.segments[si].start + j >= start:
                self.ptr[p] = (len(self.segments) - 1, 0)
        return start

    def claim(self, drum: str, c_hit: float, part: str | None = None) -> Scheduled | None:
        """The unclaimed beat on ``drum`` nearest to clock phase ``c_hit`` (cycles), within
        :data:`MATCH_WINDOW`, of ``part`` (the limb heard striking, when known) if it has
        one there, else of any part; None if there is none.  The caller marks it hit."""
        near = [s for s in self.scheduled if s.drum == drum and s.hit is None]
        near = [s for s in near if abs(s.c - c_hit) < MATCH_WINDOW]
        own = [s for s in near if s.part == part]
        return min(own or near, key=lambda s: abs(s.c - c_hit), default=None)

    def pass_clock(self, c_prev: float, c: float, t: float, dt: float) -> None:
        """The clock went from ``c_prev`` to ``c`` (cycles) over the ``dt`` s from ``t``:
        beats it passed get their time, interpolated."""
        for s in self.scheduled:
            if s.time is None and c_prev <= s.c < c:
                s.time = t + (s.c - c_prev) / (c - c_prev) * dt
