"""Drum scores: the YAML file format, its validation, and the :class:`Score` value.

A score (YAML)::

    tempo: 1.5                        # beats per second, in [TEMPO_MIN, TEMPO_MAX]
    phase: {left_arm: 0.5}            # optional, per part, cycles in [0, 1), relative to
                                      # the bass-drum leg (right_leg, whose phase is 0)
    right_arm: [snare, rest, tom, snare]
    left_arm:  [rest, tom, rest, rest]
    right_leg: [bass, rest, bass, rest]
    left_leg:  [rest, hihat, rest, hihat]
    head:      [rest, nod, rest, nod]   # parts left out rest
    dofs:                             # optional, per drumming DoF (robot.icub.DRUM_DOFS)
      r_elbow: {goal: 0.1}            # goal offset (rad, within DOF_GOAL_MAX) on the planned one
      l_shoulder_yaw: {rhythm: off}   # its rhythm off (m < 0): it holds its goal

Each part is a list of 1 to 16 beats, each a drum name or ``rest`` (the head's only other
beat is ``nod``).  The bar is as long as the longest part; every part starts again at each bar
(beat ``k`` of a bar plays ``part[k % len(part)]``); bars loop.  A beat of a part with phase
``p`` sounds ``p`` beats after the bar's beat.  Errors name the file, the line and the field
(:class:`ScoreError`, a ``ValueError``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from icub_cpg.robot.icub import DRUM_DOFS

__all__ = [
    "DEFAULT_REACH",
    "DOF_GOAL_MAX",
    "MAX_BEATS",
    "PARTS",
    "REST",
    "TEMPO_MAX",
    "TEMPO_MIN",
    "DofSetting",
    "Score",
    "ScoreError",
    "load_score",
    "parse_score",
    "random_score",
]

PARTS: tuple[str, ...] = ("left_arm", "right_arm", "left_leg", "right_leg", "head")
"""Score parts (limb order of the seed's Table 1, then the head)."""
REST = "rest"
"""The beat on which a part plays nothing."""
NOD = "nod"
"""The head's only beat besides ``rest``: a nod of the neck."""
MAX_BEATS = 16
"""Most beats per part in a bar."""
TEMPO_MIN = 0.5
TEMPO_MAX = 2.5
"""Tempo range (beats/s): a stroke is one oscillator cycle per beat, and the arms' position
servos follow strokes up to 2.5 per second (docs/drumming.md)."""
REFERENCE_PART = "right_leg"
"""The leg that plays the bass drum: phases are relative to it."""

DEFAULT_REACH: dict[str, tuple[str, ...]] = {
    "left_arm": ("snare", "tom", "crash"),
    "right_arm": ("snare", "tom", "ride"),
    "left_leg": ("hihat",),
    "right_leg": ("bass",),
    "head": (NOD,),
}
"""What each part can play on the DrumStand kit (IK-checked: ``tests/sim/test_ik.py``)."""


DOF_GOAL_MAX = 0.5
"""Largest goal offset (rad) a score may give a DoF."""


@dataclass(frozen=True)
class DofSetting:
    """What a score sets on one drumming DoF: ``goal`` (rad, in [-DOF_GOAL_MAX,
    DOF_GOAL_MAX]) added to the goal the stroke planner gives it, and ``rhythm``: its
    rhythm's amplitude on (the stroke's) or off (``mu`` < 0: the DoF holds its goal; the
    seed's "amplitude m (on/off)").  In YAML ``rhythm: off`` (or ``false``)."""

    goal: float = 0.0
    rhythm: bool = True

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.goal != 0.0:
            out["goal"] = self.goal
        if not self.rhythm:
            out["rhythm"] = False
        return out


class ScoreError(ValueError):
    """A bad score; the message names the file, line and field."""


@dataclass(frozen=True)
class Score:
    """A validated score: tempo (beats/s), beats per part, phase per part (cycles)."""

    tempo: float
    parts: Mapping[str, tuple[str, ...]]
    phase: Mapping[str, float] = field(default_factory=dict)
    dofs: Mapping[str, DofSetting] = field(default_factory=dict)
    """Per-DoF settings by joint name (DoFs left out: no offset, rhythm on)."""

    def dof(self, name: str) -> DofSetting:
        """The setting of DoF ``name`` (the default if the score gives none)."""
        return self.dofs.get(name, _DEFAULT_DOF)

    @property
    def bar(self) -> int:
        """Beats per bar: the longest part's length."""
        return max(len(b) for b in self.parts.values())

    def beat(self, part: str, k: int) -> str:
        """What ``part`` plays on beat ``k`` of a bar (``rest`` for a part left out)."""
        beats = self.parts.get(part, (REST,))
        return beats[k % len(beats)]

    def phase_of(self, part: str) -> float:
        """``part``'s phase shift in cycles (0 if not given)."""
        return float(self.phase.get(part, 0.0))

    def drums(self) -> set[str]:
        """Every drum played somewhere in the score."""
        return {b for beats in self.parts.values() for b in beats if b not in (REST, NOD)}

    def as_dict(self) -> dict[str, Any]:
        """The score as plain data (the YAML's shape)."""
        out: dict[str, Any] = {"tempo": self.tempo}
        if self.phase:
            out["phase"] = dict(self.phase)
        out.update({p: list(b) for p, b in self.parts.items()})
        dofs = {k: d.as_dict() for k, d in self.dofs.items() if d.as_dict()}
        if dofs:
            out["dofs"] = dofs
        return out


def _where(source: str, node: yaml.Node | None) -> str:
    line = f":{node.start_mark.line + 1}" if node is not None else ""
    return f"{source}{line}"


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def parse_score(
    text: str | Mapping[str, Any],
    source: str = "<score>",
    reach: Mapping[str, tuple[str, ...]] | None = None,
) -> Score:
    """Validate a score given as YAML text or as a mapping; raises :class:`ScoreError`."""
    reach = DEFAULT_REACH if reach is None else reach
    known = sorted({d for ds in reach.values() for d in ds if d != NOD})
    nodes: dict[str, yaml.Node] = {}
    if isinstance(text, str):
        try:
            root = yaml.compose(text)
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            line = f":{mark.line + 1}" if mark is not None else ""
            raise ScoreError(f"{source}{line}: not valid YAML ({exc.__class__.__name__})") from None
        if isinstance(root, yaml.MappingNode):
            for k, v in root.value:
                nodes[str(k.value)] = v
    else:
        data, root = dict(text), None
    if not isinstance(data, dict):
        raise ScoreError(f"{_where(source, root)}: score: expected a mapping of fields")

    def err(field_name: str, msg: str, node: yaml.Node | None = None) -> ScoreError:
        n = node if node is not None else nodes.get(field_name.split(".")[0].split("[")[0])
        return ScoreError(f"{_where(source, n)}: {field_name}: {msg}")

    unknown = [k for k in data if k not in ("tempo", "phase", "dofs", *PARTS)]
    if unknown:
        k = unknown[0]
        raise err(str(k), f"unknown field (known: tempo, phase, dofs, {', '.join(PARTS)})",
                  next((kn for kn, _ in root.value if kn.value == k), None)
                  if isinstance(root, yaml.MappingNode) else None)  # fmt: skip
    if "tempo" not in data:
        raise err("tempo", "missing (beats per second)", root)
    tempo = _number(data["tempo"])
    if tempo is None or not math.isfinite(tempo):
        raise err("tempo", f"expected a number of beats per second, got {data['tempo']!r}")
    if not TEMPO_MIN <= tempo <= TEMPO_MAX:
        raise err("tempo", f"must be in [{TEMPO_MIN}, {TEMPO_MAX}] beats/s, got {tempo:g}")

    parts: dict[str, tuple[str, ...]] = {}
    for part in PARTS:
        if part not in data:
            continue
        beats = data[part]
        node = nodes.get(part)
        if not isinstance(beats, list) or not beats:
            raise err(part, f"expected a list of 1 to {MAX_BEATS} beats, got {beats!r}")
        if len(beats) > MAX_BEATS:
            raise err(part, f"at most {MAX_BEATS} beats, got {len(beats)}")
        items = node.value if isinstance(node, yaml.SequenceNode) else [None] * len(beats)
        for i, (b, bn) in enumerate(zip(beats, items, strict=True)):
            name = f"{part}[{i}]"
            if not isinstance(b, str):
                raise err(name, f"expected a drum name or 'rest', got {b!r}", bn)
            if b == REST:
                continue
            if b not in reach.get(part, ()):
                if b in known or (b == NOD and part != "head"):
                    can = ", ".join(d for d in reach.get(part, ()) if d != NOD) or "nothing"
                    raise err(name, f"{b!r} is out of {part}'s reach (it plays {can})", bn)
                allowed = "rest or nod" if part == "head" else f"rest or one of {', '.join(known)}"
                raise err(name, f"unknown drum {b!r} (expected {allowed})", bn)
        parts[part] = tuple(beats)
    if not parts:
        raise err("parts", f"no part given (expected some of {', '.join(PARTS)})", root)

    def mapping(field_name: str, what: str) -> tuple[dict, dict[str, yaml.Node]]:
        """A mapping field (empty if absent) and the YAML nodes of its values by key."""
        value = data.get(field_name, {})
        if not isinstance(value, dict):
            raise err(field_name, f"expected a mapping {what}, got {value!r}")
        node = nodes.get(field_name)
        items = {str(k.value): v for k, v in node.value} if isinstance(
            node, yaml.MappingNode) else {}  # fmt: skip
        return value, items

    phase: dict[str, float] = {}
    if "phase" in data:
        ph, pitems = mapping("phase", "part: cycles")
        for k, v in ph.items():
            name = f"phase.{k}"
            if k not in PARTS:
                raise err(name, f"unknown part (known: {', '.join(PARTS)})", pitems.get(str(k)))
            x = _number(v)
            if x is None or not math.isfinite(x) or not 0.0 <= x < 1.0:
                raise err(name, f"expected cycles in [0, 1), got {v!r}", pitems.get(str(k)))
            if k == REFERENCE_PART and x != 0.0:
                raise err(name, "the bass-drum leg is the phase reference (0)", pitems.get(k))
            phase[k] = x
    dofs: dict[str, DofSetting] = {}
    if "dofs" in data:
        dd, ditems = mapping("dofs", "joint: {goal: rad, rhythm: on|off}")
        for k, v in dd.items():
            name, node = f"dofs.{k}", ditems.get(str(k))
            if k not in DRUM_DOFS:
                raise err(name, "not a drumming DoF (robot.icub.DRUM_DOFS: "
                          f"{', '.join(DRUM_DOFS)})", node)  # fmt: skip
            if not isinstance(v, dict) or set(v) - {"goal", "rhythm"}:
                raise err(name, f"expected {{goal: rad, rhythm: on|off}}, got {v!r}", node)
            g = _number(v.get("goal", 0.0))
            if g is None or not math.isfinite(g) or abs(g) > DOF_GOAL_MAX:
                raise err(f"{name}.goal", f"expected an offset in rad within "
                          f"+-{DOF_GOAL_MAX}, got {v.get('goal')!r}", node)  # fmt: skip
            on = v.get("rhythm", True)
            if not isinstance(on, bool):
                raise err(f"{name}.rhythm", f"expected on or off, got {on!r}", node)
            dofs[k] = DofSetting(g, on)
    return Score(tempo=tempo, parts=parts, phase=phase, dofs=dofs)


_DEFAULT_DOF = DofSetting()


def load_score(path: str | Path, reach: Mapping[str, tuple[str, ...]] | None = None) -> Score:
    """Read and validate a score file; a missing or unreadable file is a :class:`ScoreError`."""
    p = Path(path)
    try:
        text = p.read_text()
    except FileNotFoundError:
        raise ScoreError(f"{p}: --score: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScoreError(f"{p}: --score: cannot read ({exc.__class__.__name__})") from None
    return parse_score(text, source=str(p), reach=reach)


RANDOM_TEMPO = (1.0, 2.0)
"""Tempo range (beats/s) of :func:`random_score` (steps of 0.05) ..."""
RANDOM_BEATS = (4, 8)
"""... its bar length range (beats) ..."""
RANDOM_REST = {"left_arm": 0.25, "right_arm": 0.25, "left_leg": 0.5, "right_leg": 0.5,
               "head": 0.75}  # fmt: skip
"""... and the chance of a rest on each beat of each part (the bass drum always on the first
beat: it is the phase reference)."""


def random_score(seed: int, reach: Mapping[str, tuple[str, ...]] | None = None) -> Score:
    """A score drawn from ``seed`` (0 or more): tempo uniform in :data:`RANDOM_TEMPO` (steps
    of 0.05 beats/s), a bar of :data:`RANDOM_BEATS` beats, every part as long as the bar, each
    beat a rest with the chance :data:`RANDOM_REST` of its part or else any drum of the part's
    ``reach`` (default :data:`DEFAULT_REACH`: any drum a stick can reach, the pedals for the
    feet, the nod for the head), equally likely; no phase shifts.  It is validated by
    :func:`parse_score` like a file; the same seed gives the same score."""
    import numpy as np

    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed: expected an integer of at least 0, got {seed!r}")
    reach = DEFAULT_REACH if reach is None else reach
    rng = np.random.default_rng([0x5C0, seed])
    lo, hi = RANDOM_TEMPO
    tempo = round(lo + 0.05 * int(rng.integers(0, round((hi - lo) / 0.05) + 1)), 2)
    n = int(rng.integers(RANDOM_BEATS[0], RANDOM_BEATS[1] + 1))
    data: dict[str, Any] = {"tempo": tempo}
    for part in PARTS:
        choices = reach.get(part, ())
        beats = []
        for k in range(n):
            if part == REFERENCE_PART and k == 0 and choices:
                beats.append(choices[0])
            elif not choices or rng.random() < RANDOM_REST[part]:
                beats.append(REST)
            else:
                beats.append(str(choices[int(rng.integers(0, len(choices)))]))
        data[part] = beats
    return parse_score(data, source=f"--random-score {seed}", reach=reach)
