"""Room layouts of the scenario: the robot's start, the toy and the obstacles (pure data).

A layout file (YAML, world frame, metres; ``docs/scenario.md``)::

    robot: {pos: [0.0, 0.0], heading_deg: 0}
    target: {pos: [2.5, 0.3], marker_id: 0}             # the toy; size optional
    obstacles:
      - {pos: [1.2, 0.1], size: [0.3, 0.3, 0.4], marker_id: 1}

Every object is an axis-aligned box standing on the floor at ``pos`` (its centre), ``size`` its
full extents (x, y, z), carrying a square ArUco plate (DICT_4X4_50, side :data:`MARKER_SIDE`)
low on each vertical face.  :func:`parse_layout` refuses a bad layout with a ``ValueError``
whose message starts with the field (``obstacles[1].size[2]: ...``): unknown or missing keys,
non-finite or out-of-range numbers, a marker id used twice, objects overlapping each other or
the robot's start footprint (:data:`START_FOOTPRINT`).  :func:`random_layout` draws one from a
seed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

__all__ = [
    "MARKER_SIDE",
    "Box",
    "Layout",
    "load_layout",
    "parse_layout",
    "random_layout",
    "start_frame",
]

MARKER_SIDE = 0.18
"""Side (m) of each object's ArUco plates (the black square is 0.75 of it: 0.135 m)."""
TOY_SIZE = (0.2, 0.2, 0.25)
"""The toy's size (m) when the layout gives none."""
FOOTPRINT = (MARKER_SIDE, 1.0)
"""Range (m) of an object's footprint sides (a plate must fit on every face)."""
HEIGHT = (MARKER_SIDE + 0.04, 1.5)
"""Range (m) of an object's height."""
POS = (-20.0, 20.0)
"""Range (m) of every coordinate: a room."""
START_FOOTPRINT = (-0.35, 0.5, 0.3)
"""The robot's start footprint on all fours, in its own frame (x forward): from ``x0`` to
``x1`` behind and ahead of ``robot.pos`` (the root link, above the hips) and ``half_width``
to either side (m), plus 5 cm: knees to hands and a little room."""
MARGIN = 0.05
"""Least gap (m) between objects, and between an object and the start footprint."""
MARKER_IDS = 50  # DICT_4X4_50


@dataclass(frozen=True)
class Box:
    """An object: ``pos`` (x, y) of its centre (m), ``size`` (x, y, z) extents (m), its marker."""

    pos: tuple[float, float]
    size: tuple[float, float, float]
    marker_id: int


@dataclass(frozen=True)
class Layout:
    """A room: the robot's start (``robot_pos`` m, ``robot_heading`` rad about +z, 0 = +x),
    the toy (``target``) and the ``obstacles``."""

    robot_pos: tuple[float, float]
    robot_heading: float
    target: Box
    obstacles: tuple[Box, ...]

    @property
    def objects(self) -> tuple[Box, ...]:
        """The toy first, then the obstacles."""
        return (self.target, *self.obstacles)


def _keys(field: str, value: object, allowed: Sequence[str], required: Sequence[str]) -> dict:
    if not isinstance(value, Mapping):
        raise ValueError(f"{field}: expected a mapping, got {value!r}")
    unknown = [k for k in value if k not in allowed]
    if unknown:
        raise ValueError(f"{field}.{unknown[0]}: unknown key (known: {', '.join(allowed)})")
    missing = [k for k in required if k not in value]
    if missing:
        raise ValueError(f"{field}.{missing[0]}: missing")
    return dict(value)


def _number(field: str, value: object, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{field}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{field}: expected a finite number, got {value!r}")
    if not lo <= v <= hi:
        raise ValueError(f"{field}: expected {lo:g} to {hi:g}, got {v:g}")
    return v


def _vector(field: str, value: object, n: int, ranges: Sequence[tuple[float, float]]) -> tuple:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise ValueError(f"{field}: expected a list of {n} numbers, got {value!r}")
    return tuple(_number(f"{field}[{i}]", v, *ranges[i]) for i, v in enumerate(value))


def _marker(field: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < MARKER_IDS:
        raise ValueError(f"{field}: expected an integer 0 to {MARKER_IDS - 1}, got {value!r}")
    return int(value)


def _box(field: str, value: object, default_size: tuple | None) -> Box:
    req = ("pos", "marker_id") if default_size else ("pos", "size", "marker_id")
    d = _keys(field, value, ("pos", "size", "marker_id"), req)
    pos = _vector(f"{field}.pos", d["pos"], 2, (POS, POS))
    size = (_vector(f"{field}.size", d["size"], 3, (FOOTPRINT, FOOTPRINT, HEIGHT))
            if "size" in d else default_size)  # fmt: skip
    return Box(pos, size, _marker(f"{field}.marker_id", d["marker_id"]))


def _rect(box: Box) -> tuple[float, float, float, float]:
    (x, y), (sx, sy, _) = box.pos, box.size
    return x - sx / 2, x + sx / 2, y - sy / 2, y + sy / 2


def _check(layout: Layout, names: Sequence[str]) -> None:
    """Marker ids unique, no overlaps (with :data:`MARGIN`), the start footprint free."""
    seen: dict[int, str] = {}
    for name, box in zip(names, layout.objects, strict=True):
        if box.marker_id in seen:
            raise ValueError(f"{name}.marker_id: {box.marker_id} is used twice "
                             f"(also by {seen[box.marker_id]})")  # fmt: skip
        seen[box.marker_id] = name
    rects = [_rect(b) for b in layout.objects]
    for i in range(len(rects)):
        for j in range(i):
            a, b = rects[i], rects[j]
            if (a[0] < b[1] + MARGIN and b[0] < a[1] + MARGIN and a[2] < b[3] + MARGIN
                    and b[2] < a[3] + MARGIN):  # fmt: skip
                raise ValueError(f"{names[i]}.pos: overlaps {names[j]} "
                                 f"(objects need {MARGIN:g} m between them)")  # fmt: skip
    x0, x1, hw = START_FOOTPRINT
    c, s = math.cos(layout.robot_heading), math.sin(layout.robot_heading)
    rx, ry = layout.robot_pos
    for name, box in zip(names, layout.objects, strict=True):
        # the box's corners and centre in the robot's frame, against the footprint rectangle
        (bx, by), (sx, sy, _) = box.pos, box.size
        pts = [(bx + u * sx / 2, by + v * sy / 2) for u in (-1, 0, 1) for v in (-1, 0, 1)]
        local = [((px - rx) * c + (py - ry) * s, -(px - rx) * s + (py - ry) * c)
                 for px, py in pts]  # fmt: skip
        lx = [p[0] for p in local]
        ly = [p[1] for p in local]
        if (min(lx) < x1 + MARGIN and max(lx) > x0 - MARGIN and min(ly) < hw + MARGIN
                and max(ly) > -hw - MARGIN):  # fmt: skip
            raise ValueError(f"{name}.pos: the robot's start footprint (x {x0:g} to {x1:g} m, "
                             f"y +-{hw:g} m around robot.pos) is not clear of it")  # fmt: skip


def parse_layout(data: object) -> Layout:
    """A :class:`Layout` from a layout mapping (a parsed YAML file); ``ValueError`` naming the
    field on any bad entry (see the module docstring)."""
    d = _keys("layout", data, ("robot", "target", "obstacles"), ("robot", "target"))
    r = _keys("robot", d["robot"], ("pos", "heading_deg"), ("pos",))
    pos = _vector("robot.pos", r["pos"], 2, (POS, POS))
    heading = math.radians(_number("robot.heading_deg", r.get("heading_deg", 0.0), -360, 360))
    target = _box("target", d["target"], TOY_SIZE)
    obs = d.get("obstacles") or []
    if not isinstance(obs, list):
        raise ValueError(f"obstacles: expected a list, got {obs!r}")
    if len(obs) > 20:
        raise ValueError(f"obstacles: at most 20, got {len(obs)}")
    obstacles = tuple(_box(f"obstacles[{i}]", o, None) for i, o in enumerate(obs))
    layout = Layout(pos, heading, target, obstacles)
    _check(layout, ["target", *(f"obstacles[{i}]" for i in range(len(obstacles)))])
    return layout


def load_layout(path: str | Path) -> Layout:
    """:func:`parse_layout` of a YAML file (``ValueError`` naming the file or the field)."""
    import yaml

    p = Path(path)
    try:
        text = p.read_text()
    except OSError as exc:
        raise ValueError(f"{p}: cannot read ({exc.strerror or exc})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError(f"{p}: not YAML ({str(exc).splitlines()[0]})") from None
    return parse_layout(data)


def start_frame(layout: Layout) -> Layout:
    """The same room in the robot's start frame: the robot at (0, 0) facing +x (boxes stay
    axis-aligned only for headings that are multiples of 90 deg; others are refused)."""
    quarter = layout.robot_heading / (math.pi / 2)
    if abs(quarter - round(quarter)) > 1e-9:
        raise ValueError("robot.heading_deg: only multiples of 90 deg are supported (boxes stay "
                         "axis-aligned in the robot's start frame)")  # fmt: skip
    c, s = math.cos(layout.robot_heading), math.sin(layout.robot_heading)
    rx, ry = layout.robot_pos
    swap = round(quarter) % 2 == 1

    def move(b: Box) -> Box:
        dx, dy = b.pos[0] - rx, b.pos[1] - ry
        size = (b.size[1], b.size[0], b.size[2]) if swap else b.size
        return replace(b, pos=(round(dx * c + dy * s, 12), round(-dx * s + dy * c, 12)),
                       size=size)  # fmt: skip

    return Layout((0.0, 0.0), 0.0, move(layout.target), tuple(move(o) for o in layout.obstacles))


# ----------------------------------------------------------------------------- random layouts
TOY_DISTANCE = (1.5, 3.0)
"""Range (m) of the toy's distance from the robot's start in a random layout."""
TOY_BEARING_DEG = 25.0
"""The toy's bearing from the robot's start heading is within this (deg) either way."""
ON_LINE_SHARE = 0.75
"""Chance that a random layout's first obstacle stands on the straight line to the toy."""
TOY_CLEARANCE = 0.75
"""Least distance (m) from an obstacle's centre to the toy's in a random layout (room to
arrive)."""


def random_layout(seed: int) -> Layout:
    """A random room from ``seed``: the toy 1.5-3 m away within 25 deg of straight ahead, 1-3
    obstacles (square footprint 0.2-0.45 m, 0.25-0.5 m tall) between the start and the toy; with
    probability :data:`ON_LINE_SHARE` the first one stands on the straight line (within 0.15 m)
    at 35-65 % of the way."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: expected a non-negative integer, got {seed!r}")
    rng = np.random.default_rng([int(seed), 0x5CE7A])
    for _ in range(1000):
        dist = rng.uniform(*TOY_DISTANCE)
        bearing = math.radians(rng.uniform(-TOY_BEARING_DEG, TOY_BEARING_DEG))
        tx, ty = dist * math.cos(bearing), dist * math.sin(bearing)
        target = Box((round(tx, 3), round(ty, 3)), TOY_SIZE, 0)
        n = int(rng.integers(1, 4))
        on_line = rng.random() < ON_LINE_SHARE
        obstacles: list[Box] = []
        for k in range(n):
            side = round(float(rng.uniform(0.2, 0.45)), 3)
            size = (side, side, round(float(rng.uniform(0.25, 0.5)), 3))
            for _ in range(200):
                if k == 0 and on_line:
                    f = rng.uniform(0.35, 0.65)
                    off = rng.uniform(-0.15, 0.15)
                else:
                    f = rng.uniform(0.25, 0.8)
                    off = rng.uniform(-0.8, 0.8)
                ox = f * tx - off * math.sin(bearing)
                oy = f * ty + off * math.cos(bearing)
                if math.hypot(ox - tx, oy - ty) < TOY_CLEARANCE:
                    continue
                cand = Box((round(ox, 3), round(oy, 3)), size, k + 1)
                try:
                    _check(
                        Layout((0.0, 0.0), 0.0, target, (*obstacles, cand)),
                        ["target", *(f"obstacles[{i}]" for i in range(len(obstacles) + 1))],
                    )
                except ValueError:
                    continue
                obstacles.append(cand)
                break
        if len(obstacles) == n:
            return Layout((0.0, 0.0), 0.0, target, tuple(obstacles))
    raise RuntimeError(f"random_layout: no layout found for seed {seed}")  # pragma: no cover


def on_line(layout: Layout, half_width: float = 0.3) -> bool:
    """Whether an obstacle's footprint comes within ``half_width`` (m) of the straight segment
    from the robot's start to the toy."""
    p = np.array(layout.robot_pos)
    t = np.array(layout.target.pos)
    seg = t - p
    for o in layout.obstacles:
        c = np.array(o.pos)
        u = float(np.clip((c - p) @ seg / (seg @ seg), 0.0, 1.0))
        gap = float(np.linalg.norm(p + u * seg - c)) - max(o.size[:2]) / 2
        if gap < half_width:
            return True
    return False
