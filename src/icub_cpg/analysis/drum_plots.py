"""The seed's Fig. 5 from a drumming run: generator trajectories of one arm over the manager's
parameters, and the same arm with contact feedback (hits as vertical lines, frozen spans)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np
from matplotlib.figure import Figure

SETTLED = 2.5
"""Seconds after the start from which the window is shown: past the 2 s lead-in."""


class DrumRun(Protocol):
    """What the figure reads of a drumming run (``behaviors.drum.DrumBehavior``)."""

    log: Any  # a DrumLog: per-tick lists t, target, q, mu, goal, omega, frozen
    dofs: tuple[str, ...]
    t0: float

    @property
    def part_idx(self) -> Mapping[str, np.ndarray]: ...


def fig5(
    behavior: DrumRun, hits: Sequence[tuple[Any, ...]], part: str = "right_arm", span: float = 4.0
) -> Figure:
    """Figure: (a) desired (plain) vs actual (dotted) joint angles of ``part`` and, below, the
    amplitude (sqrt of mu when on), frequency and goals sent; (b) a window of ``span`` s with
    the hits (drum, time s[, part]) of ``part``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lg = behavior.log
    t = np.asarray(lg.t)
    ii = behavior.part_idx[part]
    names = [behavior.dofs[i] for i in ii]
    tgt, q = np.asarray(lg.target)[:, ii], np.asarray(lg.q)[:, ii]
    mu, goal = np.asarray(lg.mu)[:, ii], np.asarray(lg.goal)[:, ii]
    om = np.asarray(lg.omega)
    t0 = min(t[-1] - span, behavior.t0 + SETTLED)
    w = (t >= t0) & (t <= t0 + span)
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=False)
    for k, n in enumerate(names):
        (line,) = ax[0].plot(t[w], tgt[w, k], label=n)
        ax[0].plot(t[w], q[w, k], ":", color=line.get_color())
    ax[0].set_ylabel("angle (rad)")
    ax[0].set_title(f"(a) generator: {part}, desired (plain) and actual (dotted)")
    ax[0].legend(fontsize=7, ncol=4)
    amp = np.sqrt(np.clip(mu[w], 0, None))
    ax[1].plot(t[w], amp, "-", lw=1)
    ax[1].plot(t[w], om[w] / (2 * np.pi) / 10, "-.", color="k", label="frequency / 10 (Hz)")
    ax[1].plot(t[w], goal[w], ":", lw=1)
    ax[1].set_ylabel("manager")
    ax[1].set_title("manager: amplitude (plain), frequency (dash-dot), goals (dotted, rad)")
    ax[1].legend(fontsize=7)
    fr = np.asarray(lg.frozen)[:, ii].any(axis=1)
    ax[2].plot(t[w], tgt[w], lw=1)
    ax[2].fill_between(t[w], *ax[2].get_ylim(), where=fr[w], color="0.85", step="mid")
    for h in hits:
        if t0 <= h[1] <= t0 + span and (len(h) < 3 or h[2] == part):
            ax[2].axvline(h[1], ls="-.", color="r", lw=0.8)
    ax[2].set_title("(b) contact feedback: hits (dash-dot) freeze the arm (grey)")
    ax[2].set_xlabel("time (s)")
    fig.tight_layout()
    return fig
