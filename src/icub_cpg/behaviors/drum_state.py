"""The typed state of a drumming run: the parameters sent, the clock, the hit reflex, the log."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from icub_cpg.behaviors.drum_plan import Stroke
from icub_cpg.robot.icub import LIMBS

REFRACTORY = 0.4
"""Beats after a limb's hit during which further hits of that limb do not freeze it again."""


@dataclass
class DrumLog:
    """What the run did, per control tick (for metrics and the seed's Fig. 5).

    ``t`` (s); ``target``, ``q``, ``goal`` (rad) and ``mu`` (rad^2) of the drumming DoFs;
    ``omega`` (rad/s); ``frozen`` (bool per DoF); ``heard``: (drum, time s, part) of every
    hit; ``score_changes``: (request time s, clock phase of the new bar); ``sightings``:
    (time s, drum, position m) of every stereo sighting.
    """

    t: list[float] = field(default_factory=list)
    target: list[np.ndarray] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    mu: list[np.ndarray] = field(default_factory=list)
    goal: list[np.ndarray] = field(default_factory=list)
    omega: list[float] = field(default_factory=list)
    frozen: list[np.ndarray] = field(default_factory=list)
    heard: list[tuple[str, float, str | None]] = field(default_factory=list)
    score_changes: list[tuple[float, float]] = field(default_factory=list)
    sightings: list[tuple[float, str, np.ndarray]] = field(default_factory=list)


@dataclass
class Drive:
    """The primitive parameters the manager sets, one entry per drumming DoF: ``goal`` (rad),
    ``mu`` (rad^2; > 0 oscillates with amplitude ``sqrt(mu)``), ``a`` (Hopf rate) and
    ``cphase`` (cycles behind the clock)."""

    goal: np.ndarray
    mu: np.ndarray
    a: np.ndarray
    cphase: np.ndarray


@dataclass
class BeatClock:
    """The network clock's phase unwrapped: ``c`` cycles (= beats) since the start."""

    c: float = 0.0
    theta: float = 0.0

    def follow(self, xc: float, zc: float) -> float:
        """Take the clock's new state ``(x_c, z_c)``; returns the phase before it (cycles)."""
        th = math.atan2(zc, xc)
        d = (th - self.theta + math.pi) % (2 * math.pi) - math.pi
        self.theta = th
        c_prev = self.c
        self.c += d / (2 * math.pi)
        return c_prev


@dataclass(eq=False)
class PendingStart:
    """A rhythm to switch on from rest when the clock reaches ``c`` (cycles)."""

    c: float
    part: str
    stroke: Stroke
    base: float  # the part's clock phase lag (cycles)


@dataclass
class HitReflex:
    """When a heard hit freezes its limb (Eqs 1-2): not within ``REFRACTORY`` beats of the
    limb's previous freeze."""

    last: dict[str, float] = field(default_factory=lambda: dict.fromkeys(LIMBS, -math.inf))

    def fires(self, part: str | None, t: float, tempo: float) -> bool:
        """True (and remembered) if a hit of ``part`` at ``t`` s freezes it."""
        if part in self.last and t - self.last[part] > REFRACTORY / tempo:
            self.last[part] = t
            return True
        return False
