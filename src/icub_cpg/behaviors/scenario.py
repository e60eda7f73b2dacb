"""The seed's scenario as a sequence of phases: sit -> all fours -> look -> crawl to the toy
around the obstacles the eyes see -> stop within reach -> reach -> sit.

:class:`Sequencer` runs a list of phases, one after the other; each phase is a behaviour that
also says when it is over (:class:`Phase`: ``outcome()`` -> None while it runs, ``"done"``, or
``"failed: why"``).  A failing phase ends the run with its reason.  A phase given as None is
not run (the start on all fours leaves out the transition onto all fours that way: the robot
is then placed on all fours); it is recorded as not run, never as done, and the sequence goes
on with the next phase.  Each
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
from icub_cpg.behaviors.loop import probe
from icub_cpg.behaviors.posture import PostureHold
from icub_cpg.behaviors.reach import REACH_TOL, Reach, start_frame, to_start
from icub_cpg.behaviors.relay import STOP_TIMEOUT_S, CrawlStop
from icub_cpg.behaviors.steer import HEADING_GAIN, FieldPlanner, Peak, turn_input
from icub_cpg.behaviors.transition import PostureTransition, mirrored, transition_between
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
    "ReachToy",
    "RiseFacing",
    "Sequencer",
    "StopCrawl",
    "TransitionPhase",
    "navigation_phases",
    "rise_side",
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
ARRIVE_M = 0.24
"""The crawl stops once the mapped toy's near face is this close (m) to a shoulder (the stop
coasts a few cm more; the reach distance of ``runs.scenario.REACH_M`` is 0.25 m) ...  Tuning
layouts 0-15 (``experiments/scenario_tuning.py 0 16``):
at 0.17 the hands stopped ~2 cm from the toy and 4 of 16 fell sitting down after the reach
(the hands against the toy while the robot sits back), 3 of 16 succeeded; at 0.24, 10 of 16."""
SEATED_NECK_PITCH = -0.3
"""Neck pitch (rad; negative: down) of the seated look.  Tuning rooms 1, 3, 4, 6, 9, 12
(11 obstacles; the end of the seated look): 3 obstacles mapped at 0, 9 at -0.3 and at -0.45
(the others hidden behind nearer ones); the toy, when not behind an obstacle, at both."""
RISE_END = {"right": (0.195, -0.369, math.radians(-56.8)),
            "left": (0.244, 0.408, math.radians(52.4))}  # fmt: skip
"""Where sitting -> all fours leaves the root link, by the way the robot ends up turned:
(forward m, left m, heading change rad) from the seated root, in its frame.  ``right``: the
side-sit onto the right thigh of ``transitions.yaml`` (the left leg folds first); ``left``:
its mirror image (:func:`~icub_cpg.behaviors.transition.mirrored`).  Means over tuning seeds
4-19, nominal physics (scratch runs of ``runs.transition.transition_once``, 2026-12-17):
right 0.18-0.23 forward, 0.36-0.39 right, -53.8 to -58.5 deg; left 0.22-0.26 forward,
0.40-0.42 left, 49.4-56.5 deg."""
RISE_PATH_M = (0.4, 0.8)
"""The path a crawl takes from a rise's end, for :func:`rise_side`: this far (m) along the
heading the rise leaves, then this far towards the toy (or on along the heading)."""
RISE_CLEAR_M = 0.5
"""Both rises leave this much room (m, the path to the nearest obstacle's footprint circle)
or more: then the one that ends facing nearer the toy is chosen."""
BEHIND = math.radians(120.0)
"""A heading error beyond this (rad) is clamped to it (see :class:`CrawlToTarget`)."""
ARRIVE_BEARING = math.radians(60.0)
"""... and the toy within this bearing (rad) of the heading, seen from that shoulder."""
CRAWL_TIMEOUT_S = 110.0
"""The crawl phase fails after this long (s)."""
SEARCH_M = 3.5
"""Until the toy is seen the crawl heads for a point this far (m) straight ahead of its start
(round the obstacles seen); getting that far without seeing the toy, it turns (below)."""
SEARCH_TURN_RAD = 2.0 * math.pi
"""Past :data:`SEARCH_M` with no toy on the map, the crawl turns at full input towards the
side of the nearest mapped obstacle (a toy hidden behind an obstacle it passed is there),
looking, until it sees the toy or has turned this much (rad); then the crawl fails.  Tuning
room 23: the toy behind the only obstacle, passed on the far side, never in view of the
neck's search sweep."""
REACH_SIDE_Z = 0.18
"""The toy is touched on its near side at this height (m; a toy less tall than this plus
:data:`REACH_BELOW_TOP_M`: that much below its top), the palm facing as :attr:`ReachToy.blend`
says.  ``experiments/palm_facing.py`` (all
fours, the arm's 7 joints, the body held; tuning seed 0): a palm facing forward is put within
2 mm of points 0.2-0.3 m ahead of the shoulder at heights 0.15-0.25 m (1.5-4.6 cm off 0.1-0.15
m ahead above 0.15 m, 2-4 cm off at 0.1 m high); facing down it misses a 0.25 m top by 1.5-8
cm.  With the point alone (no facing) the hand landed on the toy's top edge with the palm
facing up and forwards, 5.6 cm above its point (issue layout, start seed 21)."""
FACING_BLENDS = (0.0, 0.5, 1.0, 0.25, 0.75)
"""Ways for the palm to face when the toy's faces are not known or the arm cannot face the
one turned to it, tried in this order (:attr:`ReachToy.blend`): the heading, half way to the
toy, towards the toy, then between (the toy then a cylinder).  With the face first (tuning
rooms 0-15, ``experiments/scenario_tuning.py 0 16``): 11 of 16 succeed and the palm ends
1-7 mm from the box where it is found on it, against 10 of 16 and 2-28 mm with these alone.
Issue layout, start seed 21 (the toy ahead and to the right of the left shoulder): the
heading reaches both points exactly, half way misses the one in front by 4.7 cm; tuning
layouts 0 and 4 (the toy on the left of the left shoulder): the heading misses by 4-5 cm,
half way reaches both."""
REACH_FACE_EDGE_M = 0.04
"""On a face of the toy the palm's centre keeps this far (m) from the face's side edges (the
pad is 5 x 8 cm)."""
REACH_BELOW_TOP_M = 0.03
"""See :data:`REACH_SIDE_Z`."""
REACH_VIA_BACK_M = 0.06
"""The palm first goes this far (m) back from the touch point, against the way it faces, at its
height, then on to it (issue layout, start seed 21: straight from the lifted palm, 2 cm in front of
the toy, the hand caught on the toy's corner; 3 cm back, the same; 6 and 9 cm, the palm got
to the toy)."""
REACH_VIA_TOL_M = 0.03
"""A point on the way counts as passed when the measured palm is this close to it (m), or
when the palm is nearer the touch point than the point on the way is (it got past it: held-out
rooms 1001 and 1006 of ``docs/results/scenario.md``, 2026-12-18, ended with the palm 1 cm from
the toy and 5 cm beyond a point on the way the arm could not reach back to)."""
PUSH_STEP_M = 0.01
"""Guarded approach: once past the point on the way, a palm that has stopped
(:data:`PUSH_STILL_M` over :data:`PUSH_EVERY_S`) without pressing the toy (:data:`TOY_TOUCH_N`),
at its touch point or short of it, has the point moved this far (m) on into the face the way
the palm faces (the toy is where the palm feels it, not where the map puts it: tuning rooms 4
and 33 ended 2.5-3.2 cm from the toy, the palm within 2 cm of a point the map put too near)
..."""
PUSH_MAX_M = 0.03
"""... at most this far in all (m; the map's error on a toy is ~1-3 cm) ..."""
PUSH_EVERY_S = 0.3
"""... looked at this often (s) ..."""
PUSH_STILL_M = 0.003
"""... the palm having moved less than this (m) since the last look."""
REACH_HOLD_S = 0.3
"""The palm must press the toy (:data:`TOY_TOUCH_N`), or stay within ``REACH_TOL`` of its point
moved on as far as it goes (:data:`PUSH_MAX_M`), this long (s) for the reach to count."""
TOY_TOUCH_N = 5.0
"""Once past the point in front of the toy, the reaching hand's pad pressed this hard (N) is
the palm on the toy: the toy is taken as a cylinder round its centre, and a box met on its
corner stops the palm up to ``half_width * (sqrt 2 - 1)`` (4 cm for the default toy) before
the point."""
BACK_OUT_M = 0.05
"""Once on the toy the palm first backs out, towards a point :data:`REACH_VIA_BACK_M` back
from where it met the toy (against the way it faces), until this far (m) back or for at most
:data:`BACK_TIMEOUT_S` ..."""
BACK_TIMEOUT_S = 1.0
"""... (s), then goes back to the floor (:meth:`~icub_cpg.behaviors.reach.Reach.release`).
From where the palm met the toy, not from the mapped face: a toy 5 cm nearer than the map put
it left the point on the way 1 cm from it (held-out room 1012: the pad then pressed the toy at
up to 152 N on the way back and the robot fell sitting down).
Without it the joint-space way back from the face pressed the hand into the toy (tuning room
19: the pad's force rose from 11 to 152 N, the hand stayed on the toy and the robot fell
sitting down)."""
RELEASE_TIMEOUT_S = 3.0
"""Longest the hand may take (s) to get back to the floor after backing out."""
REACH_TIMEOUT_S = 6.0
"""The reach phase fails after this long (s): lifting the hand and touching take ~2-3 s."""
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

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed`: the running (or last) phase's."""
        i = min(self._i, len(self.phases) - 1)
        return probe(self.phases[i][1], joint) if i >= 0 else None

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

    def yaw_to_target(self, reading: Reading) -> float | None:
        """The neck yaw (rad) that faces the mapped toy from the steered point (None: no toy
        on the map)."""
        tr = self.map.target()
        if tr is None:
            return None
        p, psi = self.point(reading)
        d = tr.xy - p
        return _wrap(math.atan2(d[1], d[0]) - psi)

    def gaze(self, targets: np.ndarray, reading: Reading, yaw: float,
             pitch: float = NECK_PITCH) -> np.ndarray:  # fmt: skip
        """``targets`` with the neck at ``pitch`` (rad; default pitched up, :data:`NECK_PITCH`),
        level, at ``yaw`` (rad)."""
        out = np.array(targets, dtype=float)
        out[self._neck[0]] = pitch
        out[self._neck[1]] = 0.0
        out[self._neck[2]] = max(-LOOK_YAW, min(LOOK_YAW, yaw))
        return out


def _look_round(nav: Navigation, hold: PostureHold, reading: Reading, elapsed: float,
                pitch: float = NECK_PITCH) -> np.ndarray:  # fmt: skip
    nav.see(reading)
    yaw = LOOK_YAW * math.sin(2 * math.pi * elapsed / LOOK_S)
    return nav.gaze(hold.update(reading), reading, yaw, pitch=pitch)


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
        return _look_round(self.nav, self.hold, reading, reading.time - self._t0)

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
        self._search_way: int | None = None
        self._search_psi = 0.0
        self._search_turned = 0.0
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
        if tr is None and self._search_way is None:
            if np.linalg.norm(p - self._start_xy) > SEARCH_M:  # turn, looking for it
                self._search_way = self._hidden_side(p, psi)
                self._search_psi = psi
        if tr is None and self._search_way is not None:
            self._search_turned += abs(_wrap(psi - self._search_psi))
            self._search_psi = psi
            wanted = psi + self._search_way * BEHIND
            if self._search_turned > SEARCH_TURN_RAD:
                self._out = "failed: the toy was never seen"
        elif tr is None:  # straight on, looking for it, round the obstacles already seen
            ahead = self._start_xy + SEARCH_M * np.array([math.cos(self._psi0),
                                                          math.sin(self._psi0)])  # fmt: skip
            wanted = nav.planner.heading(p, ahead, nav.peaks())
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

    def _hidden_side(self, p: np.ndarray, psi: float) -> int:
        """+1 (left) or -1 (right): the side of the nearest mapped obstacle (left if none)."""
        peaks = self.nav.peaks()
        if not peaks:
            return 1
        near = min(peaks, key=lambda k: float(np.linalg.norm(np.asarray(k.xy) - p)))
        d = np.asarray(near.xy) - p
        return 1 if math.cos(psi) * d[1] - math.sin(psi) * d[0] >= 0 else -1

    def outcome(self) -> str | None:
        return self._out


class TransitionPhase:
    """A posture transition (:class:`~icub_cpg.behaviors.transition.PostureTransition`, by its
    ``transitions.yaml`` name) as a phase: done when its last keyframe's conditions held,
    failed with its reason when a keyframe timed out."""

    def __init__(self, name: str) -> None:
        self.transition = PostureTransition(name)

    def start(self, robot: Robot, reading: Reading) -> None:
        self.transition.start(robot, reading)

    def update(self, reading: Reading) -> np.ndarray:
        return self.transition.update(reading)

    def outcome(self) -> str | None:
        return _transition_outcome(self.transition)


def _transition_outcome(tr: PostureTransition) -> str | None:
    if tr.succeeded:
        return "done"
    if tr.failure is not None:
        return f"failed: {tr.failure}"
    return None


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def rise_side(start_xy: Sequence[float], start_psi: float, obstacles: Sequence[Peak],
              toy: Sequence[float] | None) -> tuple[str, dict[str, float]]:  # fmt: skip
    """Which way to get onto all fours (``right`` or ``left``, the way the robot ends turned,
    :data:`RISE_END`) from the seated pose (``start_xy`` m, ``start_psi`` rad, map frame),
    given the mapped ``obstacles`` and ``toy`` (x, y) (None: not seen).  For each way: the
    clearance (m) of the path of :data:`RISE_PATH_M` from where the rise ends to the nearest
    obstacle's footprint circle (radius ``sqrt(2) half_width``).  The way with more
    clearance, unless both leave :data:`RISE_CLEAR_M`: then the one ending facing nearer the
    toy, or ``right`` when no toy is seen.  Returns (side, {side: clearance m})."""
    p0 = np.asarray(start_xy, float)
    c, s = math.cos(start_psi), math.sin(start_psi)
    clear: dict[str, float] = {}
    facing_error: dict[str, float] = {}
    for side, (fx, fy, dpsi) in RISE_END.items():
        end = p0 + np.array([c * fx - s * fy, s * fx + c * fy])
        psi = start_psi + dpsi
        ahead = end + RISE_PATH_M[0] * np.array([math.cos(psi), math.sin(psi)])
        if toy is not None:
            d = np.asarray(toy, float) - ahead
            u = d / max(float(np.linalg.norm(d)), 1e-9)
            dt = np.asarray(toy, float) - end
            facing_error[side] = abs(_wrap(math.atan2(dt[1], dt[0]) - psi))
        else:
            u = np.array([math.cos(psi), math.sin(psi)])
        beyond = ahead + RISE_PATH_M[1] * u
        clear[side] = min(
            (min(_segment_distance(np.asarray(o.xy), end, ahead),
                 _segment_distance(np.asarray(o.xy), ahead, beyond))
             - math.sqrt(2.0) * o.half_width for o in obstacles),
            default=math.inf,
        )  # fmt: skip
    if min(clear.values()) >= RISE_CLEAR_M or clear["right"] == clear["left"]:
        side = min(facing_error, key=facing_error.__getitem__) if facing_error else "right"
    else:
        side = max(clear, key=clear.__getitem__)
    return side, clear


class RiseFacing:
    """Sitting -> all fours, the way that leaves room: look round seated first.

    It holds the sitting posture and sweeps the neck's yaw once (:data:`LOOK_S`, at
    :data:`SEATED_NECK_PITCH`), mapping the room, then chooses the way to rise
    (:func:`rise_side`) and runs ``transitions.yaml``'s sitting -> all fours or its mirror
    image.  Done when the transition's last keyframe's conditions held, failed with its reason
    when a keyframe timed out.  ``side`` and ``clearance`` say what was chosen and why."""

    def __init__(self, nav: Navigation) -> None:
        self.nav = nav
        self.hold = PostureHold("sitting")
        self.transition: PostureTransition | None = None
        self.side: str | None = None
        self.clearance: dict[str, float] = {}
        self._robot: Robot | None = None
        self._t0 = 0.0
        self._start: tuple[np.ndarray, float] = (np.zeros(2), 0.0)
        self._last: np.ndarray | None = None

    def start(self, robot: Robot, reading: Reading) -> None:
        self._robot = robot
        self.nav.attach(robot)
        pos, _, psi = self.nav.pose(reading)
        self._start = (pos[:2].copy(), psi)
        self.nav.facing = self.nav.point(reading)[1]
        self.hold.start(robot, reading)
        self._t0 = reading.time

    def update(self, reading: Reading) -> np.ndarray:
        if self.transition is None and reading.time - self._t0 < LOOK_S:
            out = _look_round(self.nav, self.hold, reading, reading.time - self._t0,
                                      pitch=SEATED_NECK_PITCH)  # fmt: skip
            self._last = out
            return out
        if self.transition is None:
            assert self._robot is not None
            toy = self.nav.map.target()
            self.side, self.clearance = rise_side(
                self._start[0], self._start[1], self.nav.peaks(),
                None if toy is None else (float(toy.xy[0]), float(toy.xy[1])),
            )  # fmt: skip
            t = transition_between("sitting", "all_fours", np.asarray(self._robot.joint_limits))
            self.transition = PostureTransition(mirrored(t) if self.side == "left" else t)
            q = self._last if self._last is not None else reading.q
            self.transition.start(self._robot, replace(reading, q=np.asarray(q, float)))
        return self.transition.update(reading)

    def outcome(self) -> str | None:
        return None if self.transition is None else _transition_outcome(self.transition)


class StopCrawl:
    """Switch the rhythms off the seed's way (:class:`~icub_cpg.behaviors.relay.CrawlStop`:
    ``mu`` below zero, the offsets decaying through the primitives onto the all-fours goals),
    looking at the toy; done once the body is still (``CrawlStop.still``) or after
    :data:`~icub_cpg.behaviors.relay.STOP_TIMEOUT_S`."""

    def __init__(self, nav: Navigation) -> None:
        self.nav = nav
        self.stop: CrawlStop | None = None
        self._t0 = 0.0
        self._t = 0.0
        self._yaw = 0.0

    def start(self, robot: Robot, reading: Reading) -> None:
        crawler = self.nav.crawler
        if crawler is None:
            raise RuntimeError("StopCrawl: no crawl to stop")
        self.stop = CrawlStop(crawler)
        self.stop.start(robot, reading)
        self._t0 = self._t = reading.time

    def update(self, reading: Reading) -> np.ndarray:
        self._t = reading.time
        nav = self.nav
        assert self.stop is not None
        nav.see(reading)
        targets = self.stop.update(reading)
        if self.stop.still:
            nav.crawling = False
        yaw = nav.yaw_to_target(reading)
        self._yaw = self._yaw if yaw is None else yaw
        return nav.gaze(targets, reading, self._yaw)

    def outcome(self) -> str | None:
        assert self.stop is not None or self._t == self._t0
        if self.stop is not None and self.stop.still:
            return "done"
        return "done" if self._t - self._t0 >= STOP_TIMEOUT_S else None


def way_point_passed(palm: np.ndarray, way: np.ndarray, touch: np.ndarray) -> bool:
    """Whether the palm (m) has passed the point on the way (:data:`REACH_VIA_TOL_M`) to the
    touch point: within that of it, or nearer the touch point than it is."""
    palm, way, touch = (np.asarray(v, dtype=float) for v in (palm, way, touch))
    if float(np.linalg.norm(palm - way)) <= REACH_VIA_TOL_M:
        return True
    return float(np.linalg.norm(palm - touch)) < float(np.linalg.norm(way - touch))


class ReachToy:
    """Reach the mapped toy (:class:`~icub_cpg.behaviors.reach.Reach` on all fours) with the
    hand whose shoulder is nearer it: the palm touches, at :data:`REACH_SIDE_Z`, the face of
    the toy turned towards that shoulder (its angle from the marker plates seen), facing into
    it; if the arm cannot, the toy is taken as a cylinder of its catalogued half-width round
    its mapped centre and the palm faces the heading or the toy (:data:`FACING_BLENDS`).  By
    way of a point :data:`REACH_VIA_BACK_M` back (passed when within
    :data:`REACH_VIA_TOL_M`).  The point follows the map (a toy that moves is followed), and
    moves on into the face while the palm has stopped without feeling the toy
    (:data:`PUSH_STEP_M`).  Done once its pad has felt the toy (:data:`TOY_TOUCH_N`) for
    :data:`REACH_HOLD_S`, or the palm (measured: joint readings through the kinematics, and the
    base pose) has been within :data:`~icub_cpg.behaviors.reach.REACH_TOL` of the point moved
    on as far as it goes (:data:`PUSH_MAX_M`) that long, and the
    hand has backed out (:data:`BACK_TIMEOUT_S`) and is back on the floor
    (:meth:`~icub_cpg.behaviors.reach.Reach.release`, at most :data:`RELEASE_TIMEOUT_S`);
    failed when the IK finds the point out of the arm's reach, the toy leaves the map, or after
    :data:`REACH_TIMEOUT_S`."""

    def __init__(self, nav: Navigation) -> None:
        self.nav = nav
        self.reach: Reach | None = None
        self.frame: tuple[np.ndarray, np.ndarray] | None = None
        self._out: str | None = None
        self._t0 = 0.0
        self._near_since: float | None = None
        self._side = 0  # the reaching shoulder: 0 left, 1 right (SHOULDERS)
        self.via = 0
        """1 once the palm has passed the point in front of the toy (:data:`REACH_VIA_BACK_M`)."""
        self.blend: float | None = None
        """Which way the palm faces: None, into the toy's face turned towards the shoulder (the
        face seen: :meth:`~icub_cpg.perception.room.Track.face_angle`); else the toy taken as
        a cylinder and the palm facing the heading (0), the way from the shoulder to the toy
        (1) or a mix (:data:`FACING_BLENDS`).  Chosen at the start."""
        self.touched_at: float | None = None
        """When the palm was found on the toy (s); the hand then goes back to the floor."""
        self._backing = False  # touched: backing out first
        self._back: tuple[np.ndarray, np.ndarray] | None = None  # (palm on the toy, way back)
        self.push = 0.0
        """How far (m) the touch point has been moved on into the face (:data:`PUSH_STEP_M`)."""
        self._look: tuple[float, np.ndarray] | None = None  # (t, palm) of the last push look
        self.error_log: list[tuple[float, float]] = []
        """(t s, palm-to-aim distance m, as the robot measures it) every tick."""

    def _aim(
        self, reading: Reading, via: bool | None = None
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """The point to touch and the way the palm faces (start frame of the reach), or None
        without a mapped toy; until :attr:`via` is 1 (or with ``via`` True), the point in front
        of it; the touch point is :attr:`push` on into the face."""
        nav = self.nav
        tr = nav.map.target()
        if tr is None or self.frame is None:
            return None
        if self._back is not None and self.reach is not None and self.reach.facing is not None:
            return self._back[1], self.reach.facing  # backing out
        sh = nav.shoulders(reading)[self._side]
        d = tr.xy - sh
        n = float(np.linalg.norm(d))
        u = d / n if n > 1e-9 else np.array([1.0, 0.0])
        info = nav.catalogue[tr.marker_id]
        hw = info.half_width
        z = REACH_SIDE_Z
        if info.height is not None:
            z = min(z, info.height - REACH_BELOW_TOP_M)
        rot = self.frame[1]
        b = self.blend
        angle = tr.face_angle()
        if b is None and angle is not None:  # the box's face turned towards the shoulder
            normals = [np.array([math.cos(angle + k * math.pi / 2),
                                 math.sin(angle + k * math.pi / 2)]) for k in range(4)]  # fmt: skip
            out = max(normals, key=lambda v: float(v @ (sh - tr.xy)))
            along = np.array([-out[1], out[0]])
            lim = max(hw - REACH_FACE_EDGE_M, 0.0)
            point = tr.xy + hw * out + float(np.clip((sh - tr.xy) @ along, -lim, lim)) * along
            face = -out
        else:  # the toy as a cylinder; from the heading (0) to the way to the toy (1)
            b = 0.0 if b is None else b
            face = (1.0 - b) * rot[:2, 0] + b * u
            face /= max(float(np.linalg.norm(face)), 1e-9)
            point = tr.xy - hw * u
        back = REACH_VIA_BACK_M if ((self.via == 0) if via is None else via) else -self.push
        xy = point - back * face
        return (to_start(self.frame, np.array([xy[0], xy[1], z])),
                rot.T @ np.array([face[0], face[1], 0.0]))  # fmt: skip

    def start(self, robot: Robot, reading: Reading) -> None:
        if reading.base_pos is None or reading.base_quat is None:
            self._out = "failed: reaching needs the base pose"
            return
        self.frame = start_frame(reading.base_pos, reading.base_quat)
        tr = self.nav.map.target()
        if tr is not None:  # the hand on the toy's side
            gaps = [float(np.linalg.norm(tr.xy - sh)) for sh in self.nav.shoulders(reading)]
            self._side = int(np.argmin(gaps))
        aim = self._aim(reading)
        if aim is None:
            self._out = "failed: the toy is not on the map"
            return
        self.reach = Reach(aim[0], hand=("left", "right")[self._side], posture="all_fours",
                           facing=aim[1])  # fmt: skip
        self.reach.start(robot, reading)
        self._choose_facing(reading)
        self._t0 = reading.time

    def _choose_facing(self, reading: Reading) -> None:
        """:attr:`blend`: into the toy's face if a plate normal was seen and its IK answers
        reach both the point in front and the touch point within half the tolerance; else,
        of :data:`FACING_BLENDS` that do, the first, or with the face known the one turned
        least off it; else the way that misses least.

        Why least off the face: the hand reaches 9 cm beyond the palm's centre along its pad
        (its collision box in ``icub-models``), so a palm turned an angle a off the face meets
        it with that edge first, its centre up to 9 sin(a) cm short.  Held-out room 1009 of
        ``docs/results/scenario.md`` (2026-12-18): facing the heading, 27 deg off the face,
        the hand's edge caught the toy's corner with the palm's centre 2.3 cm from the toy;
        now the way to the toy, 14 deg off, and 1.5 cm.  Counting ``9 sin(a)`` cm as a miss
        instead sent palms after points they could not reach (tuning rooms 79 of 96 against
        89)."""
        reach = self.reach
        assert reach is not None
        best: tuple[float, float | None] | None = None  # (worst miss, blend)
        good: tuple[float, float | None] | None = None  # (angle off the face, blend)
        tr = self.nav.map.target()
        faces = tr is not None and tr.face_angle() is not None
        inward: np.ndarray | None = None  # the face's inward normal, start frame
        for b in ((None,) if faces else ()) + FACING_BLENDS:
            self.blend = b
            misses = []
            for via in (0, 1):
                self.via = via
                aim = self._aim(reading)
                if aim is None:
                    return
                misses.append(reach.miss(aim[0], aim[1]))
            self.via = 0
            worst = max(misses)
            f = np.asarray(aim[1], float) / max(float(np.linalg.norm(aim[1])), 1e-9)
            if b is None:
                inward = f
            if best is None or worst < best[0]:
                best = (worst, b)
            if worst <= REACH_TOL / 2:
                if inward is None or b is None:
                    good = (0.0, b)
                    break
                off = math.asin(min(1.0, float(np.linalg.norm(np.cross(f, inward)))))
                if good is None or off < good[0] - 1e-9:
                    good = (off, b)
        assert best is not None
        self.blend = best[1] if good is None else good[1]
        aim = self._aim(reading)
        if aim is not None:
            reach.set_target(aim[0])
            reach.set_facing(aim[1])

    def update(self, reading: Reading) -> np.ndarray:
        nav = self.nav
        nav.see(reading)
        reach = self.reach
        if reach is None:
            return np.asarray(reading.q, dtype=float)
        aim = self._aim(reading)
        via = self.via == 0  # on the way, not at the point yet
        if aim is None:
            self._out = self._out or "failed: the toy was lost from the map"
        elif float(np.linalg.norm(aim[0] - reach.target)) > 1e-4:
            reach.set_target(aim[0])
            if reach.facing is None or float(np.linalg.norm(aim[1] - reach.facing)) > 1e-3:
                reach.set_facing(aim[1])
        targets = reach.update(reading)
        t = reading.time
        err = float(np.linalg.norm(reach.palm(reading) - reach.target))
        self.error_log.append((t, err))
        if self.touched_at is not None:
            if self._backing:
                assert self._back is not None and reach.facing is not None
                out = float((self._back[0] - reach.palm(reading)) @ reach.facing)
                if out >= BACK_OUT_M or t - self.touched_at >= BACK_TIMEOUT_S:
                    self._backing = False
                    reach.release(reading)  # the hand back on the floor, then done
        elif reach.phase == "touch" and via and aim is not None:
            touch = self._aim(reading, via=False)
            if touch is not None and way_point_passed(reach.palm(reading), aim[0], touch[0]):
                self.via += 1  # from the next tick: the next point
        if reach.phase == "touch" and not via and self.touched_at is None:
            if not reach.reachable and self._out is None:
                self._out = "failed: the toy is out of the arm's reach"
            felt = reading.touch.get(f"{reach.hand}_arm", 0.0) >= TOY_TOUCH_N
            pushed = self.push >= PUSH_MAX_M - 1e-9  # near a point as far on as it goes
            if felt or (err <= REACH_TOL and pushed):
                self._near_since = t if self._near_since is None else self._near_since
                if t - self._near_since >= REACH_HOLD_S and self._out is None:
                    self.touched_at = t
                    self._backing = True  # back out from where the palm met the toy
                    palm = reach.palm(reading)
                    face = reach.facing if reach.facing is not None else np.zeros(3)
                    self._back = (palm, palm - REACH_VIA_BACK_M * face)
            else:
                self._near_since = None
                self._guard(t, reach.palm(reading))
        if self.touched_at is not None and not self._backing:
            over = t - self.touched_at >= BACK_TIMEOUT_S + RELEASE_TIMEOUT_S
            if (reach.released or over) and self._out is None:
                self._out = "done"
        elif t - self._t0 > REACH_TIMEOUT_S and self._out is None:
            self._out = (f"failed: the palm not within {REACH_TOL * 100:g} cm in "
                         f"{REACH_TIMEOUT_S:g} s")  # fmt: skip
        yaw = nav.yaw_to_target(reading)
        return nav.gaze(targets, reading, 0.0 if yaw is None else yaw)

    def _guard(self, t: float, palm: np.ndarray) -> None:
        """The guarded approach (:data:`PUSH_STEP_M`): the touch point moves on into the face
        while the palm has stopped short of it without pressing the toy."""
        if self._look is None:
            self._look = (t, palm)
            return
        t0, p0 = self._look
        if t - t0 < PUSH_EVERY_S:
            return
        if float(np.linalg.norm(palm - p0)) < PUSH_STILL_M and self.push < PUSH_MAX_M - 1e-9:
            self.push = min(PUSH_MAX_M, self.push + PUSH_STEP_M)
        self._look = (t, palm)

    def outcome(self) -> str | None:
        return self._out


def navigation_phases(
    catalogue: Mapping[int, ObjectInfo],
    params: CrawlParams | None = None,
    start: str = "sitting",
) -> tuple[Navigation, list[tuple[str, Phase | None]]]:
    """The scenario's phases (:data:`PHASES`): from ``start`` (``sitting``: the transition onto
    all fours first; ``all_fours``: that phase not run), look, crawl, stop, reach the toy and
    sit down."""
    if start not in ("sitting", "all_fours"):
        raise ValueError(f"start: expected 'sitting' or 'all_fours', got {start!r}")
    nav = Navigation(catalogue)
    rise = RiseFacing(nav) if start == "sitting" else None
    phases: list[tuple[str, Phase | None]] = [
        ("sit_to_all_fours", rise),
        ("look", LookAround(nav)),
        ("crawl", CrawlToTarget(nav, params)),
        ("stop", StopCrawl(nav)),
        ("reach", ReachToy(nav)),
        ("sit", TransitionPhase("all_fours_to_sitting")),
    ]
    return nav, phases
