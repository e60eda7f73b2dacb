"""The seed's scenario as a sequence of phases: sit -> all fours -> look -> crawl to the toy
around the obstacles the eyes see -> stop within reach -> reach -> sit.

:class:`Sequencer` runs a list of phases, one after the other; each phase is a behaviour that
also says when it is over (:class:`Phase`: ``outcome()`` -> None while it runs, ``"done"``, or
``"failed: why"``).  A failing phase ends the run with its reason.  A phase given as None is
one this code cannot do yet (the reach, and so the sit-down after it): it is recorded as not
run, never as done, and the sequence goes on with the next phase that can run.  The start on
all fours skips the first phase the same way (the robot is then placed on all fours).  Each
phase starts from the joint targets the previous one sent last (its ``start`` gets the reading
with ``q`` replaced by them), so no target jumps at a hand-over.

The navigation phases share a :class:`Navigation`: the eyes, the tracked map
(:mod:`icub_cpg.perception.room`), the force-field planner (:mod:`icub_cpg.behaviors.steer`)
and the robot's own pose (:meth:`Navigation.pose`).  Object positions come only from the
eyes; the robot's own pose is the reading's ``base_pos`` / ``base_quat`` (the map frame is the
frame they are given in), or, on a body that does not report ``base_pos``, dead reckoning at
:data:`ODOMETRY_SPEED` along the base orientation's heading while crawling.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np

from icub_cpg.behaviors.crawl import Crawler, CrawlParams, heading
from icub_cpg.behaviors.posture import PostureHold
from icub_cpg.behaviors.steer import HEADING_GAIN, FieldPlanner, Peak, turn_input
from icub_cpg.behaviors.transition import PostureTransition
from icub_cpg.perception.markers import camera_pose
from icub_cpg.perception.room import (
    ObjectInfo,
    ObjectMap,
    RoomSighter,
    quat_matrix,
)
from icub_cpg.robot.icub import JOINT_NAMES
from icub_cpg.robot.protocol import Eyes, Reading, Robot, find

__all__ = [
    "PHASES",
    "CrawlToTarget",
    "LookAround",
    "Navigation",
    "Phase",
    "PhaseRecord",
    "Sequencer",
    "StopCrawl",
    "TransitionPhase",
    "navigation_phases",
]

PHASES = ("sit_to_all_fours", "look", "crawl", "stop", "reach", "sit")
"""The scenario's phases, in order."""
EYE = "left_eye"
"""The eye the room is seen with (one eye: half the rendering of two)."""
VISION_EVERY = 20
"""Control ticks (10 ms) between two images: 5 images a second."""
NECK_PITCH = 0.37
"""Neck pitch (rad) while navigating: near its 0.38 upper limit, as far up as the head looks
(on all fours the eyes' optical axis is still 36 deg below the horizon)."""
LOOK_S = 4.0
"""Duration (s) of the look-around before crawling: one neck-yaw sweep."""
LOOK_YAW = 0.8
"""Amplitude (rad) of the look-around's neck-yaw sweep (limit 0.87)."""
SCAN_YAW = 0.45
"""Amplitude (rad) of the slow neck-yaw scan while crawling ..."""
SCAN_PERIOD_S = 5.0
"""... and its period (s)."""
SEARCH_PERIOD_S = 4.0
"""While the toy is not on the map, the neck's yaw sweeps +-:data:`LOOK_YAW` with this period
(s) instead: a toy hidden behind an obstacle at first is beside the robot once it is passed."""
GAZE_TARGET_M = 1.2
"""Closer than this (m) to the mapped toy, the head looks at it instead of scanning."""
BODY_AHEAD = 0.1
"""The point the planner steers: this far (m) ahead of the root link (the body's middle)."""
ARRIVE_M = 0.17
"""The crawl stops once the mapped toy's near face is this close (m) to a shoulder (the stop
coasts a few cm more; the reach distance of ``runs.scenario.REACH_M`` is 0.25 m) ..."""
BEHIND = math.radians(120.0)
"""A heading error beyond this (rad) is clamped to it (see :class:`CrawlToTarget`)."""
ARRIVE_BEARING = math.radians(60.0)
"""... and the toy within this bearing (rad) of the heading, seen from that shoulder."""
CRAWL_TIMEOUT_S = 110.0
"""The crawl phase fails after this long (s)."""
SEARCH_M = 3.5
"""Until the toy is seen the crawl heads for a point this far (m) straight ahead of its start
(round the obstacles seen); getting that far without seeing the toy fails the crawl."""
STOP_S = 2.0
"""Time (s) the stop phase lets the rhythms die out with the step amplitude at 0."""
ODOMETRY_SPEED = 0.19
"""Forward speed (m/s) dead reckoning assumes while crawling (the crawl's measured speed)."""
SHOULDERS = ("l_shoulder_1", "r_shoulder_1")
"""The frames the reach is measured from."""
OCCLUDED_RAD = math.radians(8.0)
"""A mapped object behind another within this bearing (rad) is not expected to be seen."""
PLATE_CENTRE_Z = 0.1
"""Height (m) of the plates' centres (``runs.layout.MARKER_SIDE`` / 2 + 1 cm lift)."""


class Phase(Protocol):
    """A behaviour that says when it is over."""

    def start(self, robot: Robot, reading: Reading) -> None: ...

    def update(self, reading: Reading) -> np.ndarray: ...

    def outcome(self) -> str | None:
        """None while running; ``"done"``; or ``"failed: <reason>"``."""
        ...


@dataclass
class PhaseRecord:
    """What became of a phase: ``status`` is ``done``, ``failed``, ``running`` (the run ended
    during it, e.g. by a fall) or ``not_run``; ``start_s`` the robot's clock at its start."""

    name: str
    start_s: float | None = None
    status: str = "not_run"
    reason: str | None = None

    def as_dict(self) -> dict[str, object]:
        return {"name": self.name, "start_s": self.start_s, "status": self.status,
                "reason": self.reason}  # fmt: skip


class Sequencer:
    """Runs ``phases`` ((name, phase or None) pairs) in order (see the module docstring)."""

    def __init__(self, phases: Sequence[tuple[str, Phase | None]]) -> None:
        self.phases = list(phases)
        self.records = [PhaseRecord(n) for n, _ in self.phases]
        self._i = -1
        self._robot: Robot | None = None
        self._last: np.ndarray | None = None
        self.finished = False
        """True once every phase that can run is over, or one failed."""
        self.failure: str | None = None

    def start(self, robot: Robot, reading: Reading) -> None:
        self._robot = robot
        self._next(reading)

    def _next(self, reading: Reading) -> None:
        self._i += 1
        while self._i < len(self.phases) and self.phases[self._i][1] is None:
            self._i += 1  # (its record stays not_run)
        if self._i >= len(self.phases):
            self.finished = True
            return
        rec = self.records[self._i]
        rec.start_s, rec.status = reading.time, "running"
        phase = self.phases[self._i][1]
        assert phase is not None and self._robot is not None
        if self._last is not None:  # carry on from the last targets: no jump
            reading = replace(reading, q=self._last.copy())
        phase.start(self._robot, reading)

    @property
    def current(self) -> str | None:
        """The name of the phase running now (None when finished)."""
        return None if self.finished else self.phases[self._i][0]

    def update(self, reading: Reading) -> np.ndarray:
        if not self.finished:
            phase = self.phases[self._i][1]
            assert phase is not None
            self._last = phase.update(reading)
            out = phase.outcome()
            if out is not None:
                rec = self.records[self._i]
                if out == "done":
                    rec.status = "done"
                    self._next(reading)
                else:
                    rec.status, rec.reason = "failed", out.removeprefix("failed: ")
                    self.failure = f"{rec.name}: {rec.reason}"
                    self.finished = True
        assert self._last is not None
        return self._last

    def end(self, reason: str) -> None:
        """The run ended from outside (a fall): the running phase failed with ``reason``."""
        if not self.finished and 0 <= self._i < len(self.records):
            rec = self.records[self._i]
            rec.status, rec.reason = "failed", reason
            self.failure = f"{rec.name}: {reason}"
            self.finished = True


# ----------------------------------------------------------------------------- navigation
@dataclass
class Navigation:
    """What the navigation phases share: the catalogue, eyes, map, planner, pose, logs.

    ``catalogue``: the objects the robot may meet (:class:`ObjectInfo` by marker id)."""

    catalogue: Mapping[int, ObjectInfo]
    map: ObjectMap = field(init=False)
    planner: FieldPlanner = field(default_factory=FieldPlanner)
    path: list[tuple[float, float, float, float]] = field(default_factory=list)
    """(t s, x m, y m, heading rad) of the steered point, every image."""
    map_log: list[tuple[float, dict[int, tuple[float, float]]]] = field(default_factory=list)
    """(t s, {marker id: mapped (x, y)}) after every image."""
    images: int = 0
    crawler: Crawler | None = None
    facing: float | None = None
    """The heading (rad, map frame) the robot faced when the scenario started seated, facing
    the room: where the crawl heads while the toy is not mapped yet (None: its own start)."""

    def __post_init__(self) -> None:
        self.map = ObjectMap(self.catalogue)
        self._robot: Robot | None = None
        self._eyes: Eyes | None = None
        self._sighter: RoomSighter | None = None
        self._tick = 0
        self._odo: np.ndarray | None = None
        self._odo_t: float | None = None
        self.crawling = False
        self._neck = [JOINT_NAMES.index(j) for j in ("neck_pitch", "neck_roll", "neck_yaw")]

    def attach(self, robot: Robot) -> None:
        """Use ``robot``'s eyes (once, from the first navigation phase)."""
        if self._robot is not None:
            return
        self._robot = robot
        self._eyes = find(robot, Eyes)
        if self._eyes is not None:
            self._sighter = RoomSighter(self._eyes.camera_info(EYE), self.catalogue)

    @property
    def sees(self) -> bool:
        """True when the robot has eyes to map the room with."""
        return self._sighter is not None

    # -- the robot's own pose
    def pose(self, reading: Reading) -> tuple[np.ndarray, np.ndarray, float]:
        """(root position (3,), root rotation (3, 3), heading rad) in the map frame."""
        quat = reading.base_quat if reading.base_quat is not None else np.array([0, 0, 1.0, 0])
        psi = heading(quat)
        if reading.base_pos is not None:
            return np.asarray(reading.base_pos, float), quat_matrix(quat), psi
        if self._odo is None:  # dead reckoning from the start (the map frame's origin)
            self._odo, self._odo_t = np.zeros(3), reading.time
        dt = reading.time - (self._odo_t or reading.time)
        self._odo_t = reading.time
        if self.crawling:
            self._odo = self._odo + ODOMETRY_SPEED * dt * np.array(
                [math.cos(psi), math.sin(psi), 0]
            )
        return self._odo.copy(), quat_matrix(quat), psi

    def point(self, reading: Reading) -> tuple[np.ndarray, float]:
        """The steered point (x, y) (m, map frame) and the heading (rad)."""
        pos, _, psi = self.pose(reading)
        return pos[:2] + BODY_AHEAD * np.array([math.cos(psi), math.sin(psi)]), psi

    def shoulders(self, reading: Reading) -> list[np.ndarray]:
        """Each shoulder's (x, y) (m, map frame)."""
        pos, R, _ = self.pose(reading)
        assert self._robot is not None
        kin = self._robot.kinematics
        return [(pos + R @ kin.point(reading.q, f))[:2] for f in SHOULDERS]

    # -- seeing
    def see(self, reading: Reading) -> None:
        """Every :data:`VISION_EVERY` calls: take an image and fold it into the map."""
        self._tick += 1
        if self._sighter is None or (self._tick - 1) % VISION_EVERY:
            return
        assert self._eyes is not None and self._robot is not None
        cam = self._sighter.camera
        pos, R, _ = self.pose(reading)
        hp, hR = self._robot.kinematics.pose(reading.q, cam.frame)  # type: ignore[attr-defined]
        cp, cR = camera_pose(hp, hR, cam)
        cam_pos, cam_rot = pos + R @ cp, R @ cR
        image = self._eyes.image(EYE)
        seen = self._sighter.sightings(image, cam_pos, cam_rot)
        self.images += 1
        expected = set()
        tracks = list(self.map.tracks.values())
        for tr in tracks:
            if not self._sighter.should_see(tr.xy, PLATE_CENTRE_Z, cam_pos, cam_rot):
                continue
            d = tr.xy - cam_pos[:2]
            b = math.atan2(d[1], d[0])
            hidden = False
            for other in tracks:
                if other is tr:
                    continue
                e = other.xy - cam_pos[:2]
                if (
                    np.linalg.norm(e) < np.linalg.norm(d)
                    and abs((math.atan2(e[1], e[0]) - b + math.pi) % (2 * math.pi) - math.pi)
                    < OCCLUDED_RAD
                ):
                    hidden = True
            if not hidden:
                expected.add(tr.marker_id)
        self.map.update(reading.time, seen, expected)
        p, psi = self.point(reading)
        self.path.append((reading.time, float(p[0]), float(p[1]), psi))
        self.map_log.append((reading.time, {i: (float(t.xy[0]), float(t.xy[1]))
                                            for i, t in self.map.tracks.items()}))  # fmt: skip

    def peaks(self) -> list[Peak]:
        """The mapped obstacles as the field's peaks."""
        return [Peak((float(t.xy[0]), float(t.xy[1])), self.catalogue[t.marker_id].half_width)
                for t in self.map.obstacles()]  # fmt: skip

    def gaze(self, targets: np.ndarray, reading: Reading, yaw: float) -> np.ndarray:
        """``targets`` with the neck pitched up (:data:`NECK_PITCH`), level, at ``yaw`` (rad)."""
        out = np.array(targets, dtype=float)
        out[self._neck[0]] = NECK_PITCH
        out[self._neck[1]] = 0.0
        out[self._neck[2]] = max(-LOOK_YAW, min(LOOK_YAW, yaw))
        return out


class LookAround:
    """Hold all fours and sweep the neck's yaw once (:data:`LOOK_S`), mapping the room."""

    def __init__(self, nav: Navigation) -> None:
        self.nav = nav
        self.hold = PostureHold("all_fours")
        self._t0 = 0.0
        self._t = 0.0

    def start(self, robot: Robot, reading: Reading) -> None:
        self.nav.attach(robot)
        self.hold.start(robot, reading)
        self._t0 = self._t = reading.time

    def update(self, reading: Reading) -> np.ndarray:
        self._t = reading.time
        self.nav.see(reading)
        s = (reading.time - self._t0) / LOOK_S
        yaw = LOOK_YAW * math.sin(2 * math.pi * s)
        return self.nav.gaze(self.hold.update(reading), reading, yaw)

    def outcome(self) -> str | None:
        if self._t - self._t0 < LOOK_S:
            return None
        return "done" if self.nav.sees else "failed: the robot has no eyes"


class CrawlToTarget:
    """Crawl, steered by the field of the mapped room, until the toy is within reach.

    The heading controller is the crawler's own heading hold (``turn = 0``), made
    proportional (gain :data:`~icub_cpg.behaviors.steer.HEADING_GAIN`, limit 1, no integral)
    and given the planner's heading as its reference (:meth:`Crawler.hold_heading`), so its
    error is the heading minus the wanted one.  (A commanded ``turn`` would be eased in only
    from 3 s after the crawl starts, a straight run-in of ~0.6 m; the hold steers at once.)
    A wanted heading more than :data:`BEHIND` off is clamped to that, on the side of the
    circulation (or of the previous turn), so that the turn cannot flip between +-180 deg."""

    def __init__(self, nav: Navigation, params: CrawlParams | None = None) -> None:
        self.nav = nav
        base = params or CrawlParams()
        self.params = replace(base, turn=0.0, heading_gain=HEADING_GAIN, heading_limit=1.0,
                              heading_integral_s=0.0)  # fmt: skip
        self.crawler = Crawler(self.params)
        self._out: str | None = None
        self._t0 = 0.0
        self._start_xy = np.zeros(2)
        self._psi0 = 0.0
        self._turn = 0.0
        self._seen_toy = False
        self.turn_log: list[tuple[float, float]] = []
        """(t s, the turn input the heading error asks for) at every change."""

    def start(self, robot: Robot, reading: Reading) -> None:
        self.nav.attach(robot)
        self.nav.crawler = self.crawler
        self.nav.crawling = True
        self.crawler.start(robot, reading)
        self._t0 = reading.time
        self._start_xy, self._psi0 = self.nav.point(reading)
        if self.nav.facing is not None:  # look for the toy the way the seated robot faced
            self._psi0 = self.nav.facing

    def update(self, reading: Reading) -> np.ndarray:
        nav = self.nav
        nav.see(reading)
        p, psi = nav.point(reading)
        tr = nav.map.target()
        t = reading.time - self._t0
        if tr is None and self._seen_toy:
            self._out = "failed: the toy was lost from the map"
        self._seen_toy = self._seen_toy or tr is not None
        if tr is None:  # straight on, looking for it, round the obstacles already seen
            ahead = self._start_xy + SEARCH_M * np.array([math.cos(self._psi0),
                                                          math.sin(self._psi0)])  # fmt: skip
            wanted = nav.planner.heading(p, ahead, nav.peaks())
            if np.linalg.norm(p - self._start_xy) > SEARCH_M:
                self._out = "failed: the toy was never seen"
        else:
            wanted = nav.planner.heading(p, tr.xy, nav.peaks())
            hw = nav.catalogue[tr.marker_id].half_width
            for sh in nav.shoulders(reading):
                d = tr.xy - sh
                face = float(np.linalg.norm(d)) - hw
                bearing = abs(_wrap(math.atan2(d[1], d[0]) - psi))
                if face <= ARRIVE_M and bearing <= ARRIVE_BEARING:
                    self._out = "done"
        if t > CRAWL_TIMEOUT_S and self._out is None:
            self._out = f"failed: the toy not reached in {CRAWL_TIMEOUT_S:g} s"
        err = _wrap(wanted - psi)
        if abs(err) > BEHIND:  # keep turning the same way
            way = nav.planner.side_now or (1 if self._turn >= 0 else -1)
            err = way * BEHIND
        wanted = psi + err
        turn = round(turn_input(psi, wanted), 2)
        if turn != self._turn:
            self._turn = turn
            self.turn_log.append((reading.time, turn))
        self.crawler.hold_heading(_wrap(wanted))
        targets = self.crawler.update(reading)
        if tr is not None and np.linalg.norm(tr.xy - p) < GAZE_TARGET_M:
            d = tr.xy - p
            yaw = _wrap(math.atan2(d[1], d[0]) - psi)
        elif tr is None:  # searching: the whole of the neck's yaw range
            yaw = LOOK_YAW * math.sin(2 * math.pi * t / SEARCH_PERIOD_S)
        else:
            yaw = 0.5 * err + SCAN_YAW * math.sin(2 * math.pi * t / SCAN_PERIOD_S)
        return nav.gaze(targets, reading, yaw)

    def outcome(self) -> str | None:
        return self._out


class TransitionPhase:
    """A posture transition (:class:`~icub_cpg.behaviors.transition.PostureTransition`, by its
    ``transitions.yaml`` name) as a phase: done when its last keyframe's conditions held,
    failed with its reason when a keyframe timed out."""

    def __init__(self, name: str, nav: Navigation | None = None) -> None:
        self.transition = PostureTransition(name)
        self.nav = nav
        """Given: its ``facing`` is set to the heading at the start (the seated robot's)."""

    def start(self, robot: Robot, reading: Reading) -> None:
        if self.nav is not None:
            self.nav.facing = self.nav.point(reading)[1]
        self.transition.start(robot, reading)

    def update(self, reading: Reading) -> np.ndarray:
        return self.transition.update(reading)

    def outcome(self) -> str | None:
        if self.transition.succeeded:
            return "done"
        if self.transition.failure is not None:
            return f"failed: {self.transition.failure}"
        return None


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class StopCrawl:
    """Switch the rhythms off (step amplitude 0, no turn) and let them die out (:data:`STOP_S`)."""

    def __init__(self, nav: Navigation) -> None:
        self.nav = nav
        self._t0 = 0.0
        self._t = 0.0
        self._yaw = 0.0

    def start(self, robot: Robot, reading: Reading) -> None:
        crawler = self.nav.crawler
        if crawler is None:
            raise RuntimeError("StopCrawl: no crawl to stop")
        crawler.set_params(crawler.with_changes(step_amplitude=0.0, turn=0.0))
        self._t0 = self._t = reading.time

    def update(self, reading: Reading) -> np.ndarray:
        self._t = reading.time
        nav = self.nav
        assert nav.crawler is not None
        nav.see(reading)
        if self._t - self._t0 > 0.5 * STOP_S:
            nav.crawling = False
        tr = nav.map.target()
        if tr is not None:
            p, psi = nav.point(reading)
            d = tr.xy - p
            self._yaw = (math.atan2(d[1], d[0]) - psi + math.pi) % (2 * math.pi) - math.pi
        return nav.gaze(nav.crawler.update(reading), reading, self._yaw)

    def outcome(self) -> str | None:
        return "done" if self._t - self._t0 >= STOP_S else None


def navigation_phases(
    catalogue: Mapping[int, ObjectInfo],
    params: CrawlParams | None = None,
    start: str = "sitting",
) -> tuple[Navigation, list[tuple[str, Phase | None]]]:
    """The scenario's phases (:data:`PHASES`) with what this code can do: from ``start``
    (``sitting``: the transition onto all fours first; ``all_fours``: that phase not run), look,
    crawl and stop; the reach and the sit-down after it are None (not run)."""
    if start not in ("sitting", "all_fours"):
        raise ValueError(f"start: expected 'sitting' or 'all_fours', got {start!r}")
    nav = Navigation(catalogue)
    rise = TransitionPhase("sitting_to_all_fours", nav) if start == "sitting" else None
    phases: list[tuple[str, Phase | None]] = [
        ("sit_to_all_fours", rise),
        ("look", LookAround(nav)),
        ("crawl", CrawlToTarget(nav, params)),
        ("stop", StopCrawl(nav)),
        ("reach", None),
        ("sit", None),
    ]
    return nav, phases
