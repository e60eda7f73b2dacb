"""The drums of a DrumStand world at run time: contact forces, hits, moving a drum, markers.

Each drum (and pedal) has a touch sensor ``drum_<name>`` on its head (pedal: its top); a drum
also has ``pad_<name>`` covering the whole pad and 1 cm beyond, so that pad minus head is the
force on the rim (``sim.drumstand`` builds them).  A hit is a contact-force onset above a
threshold (:class:`HitDetector`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from icub_cpg.sim.aruco import MARKER_INNER
from icub_cpg.sim.util import finite

if TYPE_CHECKING:
    from icub_cpg.sim.worlds import Drum

__all__ = [
    "MARKER_RATIO",
    "PEDAL_SIZE",
    "HitDetector",
    "drum_forces",
    "drum_names",
    "marker_offset",
    "marker_size",
    "move_drum",
]

HEAD_SENSOR = "drum_"  # prefix of the head sensors' names
PAD_SENSOR = "pad_"  # prefix of the whole-pad sensors' names (drums only)
MARKER_RATIO = 1.0  # marker side / drum radius
MARKER_LIFT = 0.05  # marker card centre above the drum head [m]: on the far rim, in view
PEDAL_SIZE = (0.20, 0.10)  # pedal top (along the foot, across it) [m]: under a sole
MAX_SHIFT = 1.0  # largest move_drum shift per axis [m]: within the robot's reach and view


def drum_names(model: mujoco.MjModel) -> list[str]:
    """Names of the drums and pedals of ``model`` (those with a head sensor)."""
    return [model.sensor(i).name[len(HEAD_SENSOR):] for i in range(model.nsensor)
            if model.sensor(i).name.startswith(HEAD_SENSOR)]  # fmt: skip


def drum_forces(model: mujoco.MjModel, data: mujoco.MjData) -> dict[str, float]:
    """Normal contact force [N] on each drum head / pedal top."""
    return {n: float(data.sensordata[model.sensor_adr[model.sensor(f"{HEAD_SENSOR}{n}").id]])
            for n in drum_names(model)}  # fmt: skip


def move_drum(
    model: mujoco.MjModel, data: mujoco.MjData, name: str, dx: float, dy: float, dz: float = 0.0
) -> None:
    """Shift drum/pedal ``name`` by (dx, dy) [m] in the world's horizontal plane (and by ``dz``
    up its stand); each in [-1, 1] m."""
    dx, dy = finite("dx", dx, -MAX_SHIFT, MAX_SHIFT), finite("dy", dy, -MAX_SHIFT, MAX_SHIFT)
    dz = finite("dz", dz, -MAX_SHIFT, MAX_SHIFT)
    mid = model.body_mocapid[model.body(name).id]
    if mid < 0:
        raise ValueError(f"{name!r} is not a movable drum")
    data.mocap_pos[mid, 0] += dx
    data.mocap_pos[mid, 1] += dy
    data.mocap_pos[mid, 2] += dz


def marker_offset(drum: Drum) -> np.ndarray:
    """Centre of ``drum``'s marker card relative to its head centre (world axes, m)."""
    return np.array([drum.radius, 0.0, MARKER_LIFT])


def marker_size(drum: Drum) -> float:
    """Side (m) of the black square of ``drum``'s ArUco marker: on a drum a card of side
    ``MARKER_RATIO * radius`` (inside a white border); on a pedal's top ``MARKER_INNER`` of the
    box's width (the cube texture's face)."""
    if drum.kind == "drum":
        return MARKER_RATIO * drum.radius
    return MARKER_INNER * PEDAL_SIZE[1]


class HitDetector:
    """Detect hits: a drum's contact force crossing ``threshold`` [N] upwards, with its time, once
    per contact.

    After a hit a drum is re-armed only when its force has dropped to ``REARM * threshold``,
    i.e. when the stick (or foot) has left it: one contact is one sound event, as on an
    electronic drum, whose trigger answers a strike, not a stick left lying on the head.  A stick
    that bounces off and strikes again is a second hit (``SimRobot.HIT_MASK`` then merges
    onsets within 30 ms, the module's retrigger mask).  (A bare level crossing counted a stick
    held on the head after a stroke by the Eq 1-2 freeze, its force wobbling between 0.75 and
    1.13 N, as new hits 0.16-0.29 s after the stroke: 19 extra hits in 30 s at 1 beat/s; a
    "rise by ``threshold``" rule still counted a held stick whose press crept from 1.0 to 2.4 N
    when the other arm leaned on the tom's rim.)

    ``zone="head"`` (the default) watches each drum's head and each pedal's top (the hits the
    robot hears); ``zone="rim"`` each drum's rim (pad minus head force), to count rim strikes.
    """

    REARM = 0.1
    """Fraction of ``threshold`` below which a drum counts as left (re-armed) ..."""
    REARM_S = 0.02
    """... for at least this long (s): a stick held on a head, whose contact comes and goes
    for a step or two as its press fades, has not left it (``docs/drumming.md``)."""

    def __init__(self, model: mujoco.MjModel, threshold: float = 1.0, zone: str = "head"):
        self.threshold = finite("threshold", threshold, 0.0)
        if zone not in ("head", "rim"):
            raise ValueError(f"zone must be 'head' or 'rim', got {zone!r}")
        self.zone = zone
        self.names = drum_names(model)
        if zone == "rim":
            self.names = [n for n in self.names if mujoco.mj_name2id(
                model, mujoco.mjtObj.mjOBJ_SENSOR, f"{PAD_SENSOR}{n}") >= 0]  # fmt: skip
        self._adr = np.array([model.sensor_adr[model.sensor(f"{HEAD_SENSOR}{n}").id]
                              for n in self.names], dtype=int)  # fmt: skip
        self._pad = np.array([model.sensor_adr[model.sensor(f"{PAD_SENSOR}{n}").id]
                              for n in self.names] if zone == "rim" else [],
                             dtype=int)  # fmt: skip
        self._armed = np.ones(len(self.names), dtype=bool)
        self._low_from = np.full(len(self.names), -np.inf)  # since when (s) each is below REARM
        self.force = np.zeros(len(self.names))
        """Each drum's force (N) at the last :meth:`update`, in the order of ``names``."""
        self.quiet = True
        """True while nothing presses any drum and every drum is armed (as at the start)."""
        self.hits: list[tuple[str, float, float]] = []

    @property
    def armed(self) -> np.ndarray:
        """Per drum (order of ``names``): True once it was left, ready for the next hit."""
        return self._armed.copy()

    def update(self, data: mujoco.MjData) -> list[tuple[str, float, float]]:
        """Call after each step; returns the new hits as (name, time, force)."""
        f = data.sensordata[self._adr]
        if self.zone == "rim":
            f = data.sensordata[self._pad] - f  # below 0 only by round-off: "left" either way
        self.force = f
        rearm = self.REARM * self.threshold
        if self.quiet and f.max() <= rearm:  # nothing touches and every drum is armed: as is
            return []
        t = float(data.time)
        low = f <= rearm
        self._low_from = np.where(low, np.minimum(self._low_from, t), np.inf)
        armed = self._armed
        armed |= t - self._low_from >= self.REARM_S - 1e-9
        onset = armed & (f > self.threshold)
        self.quiet = bool(low.all() and armed.all())
        if not onset.any():
            return []
        armed &= ~onset
        new = [(self.names[i], float(data.time), float(f[i])) for i in np.flatnonzero(onset)]
        self.hits.extend(new)
        return new
