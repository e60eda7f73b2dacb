"""A reach drawn like the seed's Fig. 2: goals and trajectories of the arm joints, and the
palm's distance to the target."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from icub_cpg.behaviors.reach import REACH_TOL

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from icub_cpg.runs.reach import ReachRun


def reach_figure(run: ReachRun) -> Figure:
    """Top: each arm joint's goal (dotted), primitive output (plain), measured angle (dashed), deg;
    bottom: the simulated palm's distance to the target (cm) and the reach tolerance."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for k, joint in enumerate(run.joints):
        color = f"C{k}"
        top.plot(run.t, np.degrees(run.output[:, k]), color=color, label=joint)
        top.plot(run.t, np.degrees(run.goal[:, k]), color=color, ls=":")
        top.plot(run.t, np.degrees(run.q[:, k]), color=color, ls="--", lw=0.8)
    top.set_ylabel("angle (deg)")
    top.set_title("goals (dotted), primitive output (plain), measured (dashed)")
    top.legend(fontsize=7, loc="best")
    dist = np.linalg.norm(run.palm - run.target, axis=1) * 100
    bottom.plot(run.t, dist, color="k")
    bottom.axhline(REACH_TOL * 100, color="r", ls="--", lw=0.8, label=f"{REACH_TOL * 100:g} cm")
    bottom.set_ylabel("palm to target (cm)")
    bottom.set_xlabel("time (s)")
    bottom.legend(fontsize=7)
    fig.tight_layout()
    return fig
