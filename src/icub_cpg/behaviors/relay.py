"""Behaviours one after the other, handed over without a jump in any joint target.

:class:`Relay` runs stages in turn; when a stage says it is done, the next one starts from the
targets the last one sent (its ``start`` gets the reading with ``q`` replaced by those
targets), so every trajectory carries on from where the previous behaviour left it.
:class:`CrawlStop` ends a crawl the seed's way: the rhythms are switched off (``mu < 0``) and
their amplitudes decay through the primitives, the goals held, until the body is still.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from icub_cpg.behaviors.crawl import Crawler
from icub_cpg.behaviors.crawl_dofs import PITCH, PITCH_SLICE
from icub_cpg.behaviors.loop import Behavior, probe
from icub_cpg.robot.protocol import Reading, Robot

__all__ = ["REST_RAD", "REST_RADPS", "STOP_MU", "STOP_TIMEOUT_S", "CrawlStop", "Relay", "Stage"]

REST_RAD = 0.02
"""A stopped crawl's rhythms count as off when every offset ``|x - y|`` is below this (rad)..."""
REST_RADPS = 0.5
"""... and no joint moves faster than this (rad/s)."""
STOP_MU = -0.04
"""``mu`` (rad^2) below the couplings' hold a stopped crawl's rhythms are switched off with
(:class:`CrawlStop`): their offsets then decay at the rate ``a (|mu| + r^2)``, a few per
second, instead of within two ticks (``MU_OFF``)."""
STOP_TIMEOUT_S = 5.0
"""Longest wait (s) for a stopped crawl to come to rest before handing over anyway."""


@dataclass
class Stage:
    """A behaviour and when it hands over: ``done(reading, seconds since it started)``."""

    name: str
    behavior: Behavior
    done: Callable[[Reading, float], bool]


class Relay:
    """Run :class:`Stage` s in turn (a behaviour); ``handovers`` lists (stage name, start s)."""

    def __init__(self, stages: Sequence[Stage]) -> None:
        if not stages:
            raise ValueError("stages: expected at least one stage")
        self.stages = list(stages)
        self.index = 0
        self.handovers: list[tuple[str, float]] = []
        self._robot: Robot | None = None
        self._last: np.ndarray | None = None
        self._since = 0.0
        self._finished = False

    @property
    def finished(self) -> bool:
        """The last stage says it is done."""
        return self._finished

    def start(self, robot: Robot, reading: Reading) -> None:
        self._robot = robot
        self._finished = False
        self.index = 0
        self._begin(reading)

    def _begin(self, reading: Reading) -> None:
        stage = self.stages[self.index]
        start = reading if self._last is None else dataclasses.replace(reading, q=self._last)
        assert self._robot is not None
        stage.behavior.start(self._robot, start)
        self._since = reading.time
        self.handovers.append((stage.name, reading.time))

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed`: the running stage's."""
        return probe(self.stages[self.index].behavior, joint)

    def update(self, reading: Reading) -> np.ndarray:
        stage = self.stages[self.index]
        if not self._finished and stage.done(reading, reading.time - self._since):
            if self.index + 1 < len(self.stages):
                self.index += 1
                self._begin(reading)
                stage = self.stages[self.index]
            else:
                self._finished = True
        out = np.asarray(stage.behavior.update(reading), dtype=float)
        self._last = out.copy()
        return out


class CrawlStop:
    """Stop a running :class:`Crawler` (a behaviour): the heading hold and the start-up ramp are
    switched off and every rhythm with ``mu = mu_off - kappa / (2 a)`` (rad^2, < 0), so that it
    decays through the primitives (``x - y`` shrinks at the rate ``a (|mu| + r^2)``) onto the
    all-fours goals.  ``kappa`` is the largest row sum of the couplings' magnitudes and ``a`` the
    Hopf rate: locked together, Eq 13 holds ``r^2 = mu + kappa / (2 a)``, so a ``mu`` above
    ``-kappa / (2 a)`` would leave the coupled rhythms running on a small orbit.
    the Eq 15 lifts keep their gains and fade with the oscillators' ``z`` (setting them to zero
    at once would drop a swinging hand's lift in one tick); ``still`` turns True once every
    rhythm's offset ``|x - y|`` is below ``rest_rad`` (rad) and no joint moves faster than
    ``rest_radps`` (rad/s).

    (The crawler's own switch-off value, ``MU_OFF = -1``, would pull ``x`` onto ``y`` within two
    control ticks at the crawl's Hopf rate: a jump in the targets.)"""

    def __init__(self, crawler: Crawler, rest_rad: float = REST_RAD,
                 rest_radps: float = REST_RADPS, mu_off: float = STOP_MU) -> None:  # fmt: skip
        if not mu_off < 0.0:
            raise ValueError(f"mu_off: expected a negative value (rad^2), got {mu_off!r}")
        self.crawler = crawler
        self.rest_rad = rest_rad
        self.rest_radps = rest_radps
        self.mu_off = mu_off
        self.still = False

    def start(self, robot: Robot, reading: Reading) -> None:
        # the crawler keeps running: no restart, no new start state; the step amplitude stays
        # (the Eq 15 gains are lift / amplitude), only the rhythms' mu goes below zero
        self.crawler.set_params(self.crawler.with_changes(ramp_s=0.0, heading_gain=0.0,
                                                          turn=0.0))  # fmt: skip
        mp = self.crawler.mp
        assert mp is not None, "the crawler must be running"
        kappa = float(np.abs(mp.get("coupling")).sum(axis=-1).max())
        mu = self.mu_off - kappa / (2.0 * self.crawler.params.hopf_rate)
        mp.set_dofs(PITCH, mu=[mu] * len(PITCH))

    def primitive(self, joint: int) -> tuple[float, float, float] | None:
        """See :class:`~icub_cpg.behaviors.loop.Probed`: the crawler's."""
        return self.crawler.primitive(joint)

    def update(self, reading: Reading) -> np.ndarray:
        out = self.crawler.update(reading)
        mp = self.crawler.mp
        assert mp is not None
        st = mp.state
        offset = float(np.abs(st["x"][PITCH_SLICE] - st["y"][PITCH_SLICE]).max())
        speed = float(np.abs(np.asarray(reading.dq)).max())
        self.still = offset < self.rest_rad and speed < self.rest_radps
        return out
