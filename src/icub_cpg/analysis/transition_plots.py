"""Figures of posture transitions: goals and trajectories over time, snapshot strips."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from icub_cpg.robot.icub import JOINT_NAMES

PLOTTED = ("torso_pitch", "l_shoulder_pitch", "l_shoulder_roll", "l_elbow", "l_hip_pitch",
           "l_hip_roll", "l_knee", "l_ankle_pitch")  # fmt: skip
"""The joints a transition plot shows (the left side; the keyframes are symmetric)."""


def transition_figure(
    t: np.ndarray,
    goal: np.ndarray,
    target: np.ndarray,
    q: np.ndarray,
    phases: Sequence[tuple[str, float]],
    title: str,
) -> Figure:
    """Goals (dashed), the primitives' trajectories (targets) and the measured joints over
    time ``t`` (s), one panel per joint of :data:`PLOTTED`, keyframe starts ``phases``
    ((name, s)) marked; angles in degrees."""
    fig, axes = plt.subplots(len(PLOTTED) // 2, 2, figsize=(11, 8), sharex=True)
    for ax, name in zip(axes.T.ravel(), PLOTTED, strict=True):
        j = JOINT_NAMES.index(name)
        ax.plot(t, np.degrees(goal[:, j]), "--", color="tab:blue", lw=1, label="goal")
        ax.plot(t, np.degrees(target[:, j]), color="black", lw=1.2, label="primitive output")
        ax.plot(t, np.degrees(q[:, j]), color="tab:red", lw=1, alpha=0.7, label="measured")
        for k, (_, start) in enumerate(phases):
            ax.axvline(start, color="0.6", lw=0.8, ls=":" if k else "-")
        ax.set_ylabel(f"{name} (deg)", fontsize=8)
    top = axes[0, 0]
    for name, start in phases:
        top.annotate(name, (start, 1.02), xycoords=("data", "axes fraction"), fontsize=6,
                     rotation=35, ha="left", va="bottom")  # fmt: skip
    axes[0, 1].legend(loc="upper right", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(title, y=0.995)
    fig.tight_layout()
    return fig


def snapshot_strip(rows: Sequence[tuple[str, Sequence[tuple[str, float, np.ndarray]]]]) -> Figure:
    """Rows of snapshots (seed Fig. 12): per row a title and (keyframe name, time s, RGB
    image) frames."""
    cols = max(len(frames) for _, frames in rows)
    fig, axes = plt.subplots(len(rows), cols, figsize=(2.2 * cols, 2.0 * len(rows)),
                             squeeze=False)  # fmt: skip
    for r, (title, frames) in enumerate(rows):
        for c in range(cols):
            ax = axes[r, c]
            ax.axis("off")
            if c < len(frames):
                name, time_s, img = frames[c]
                ax.imshow(img)
                ax.set_title(f"{name}\n{time_s:.1f} s", fontsize=7)
        axes[r, 0].text(-0.05, 0.5, title, transform=axes[r, 0].transAxes, rotation=90,
                        ha="right", va="center", fontsize=8)  # fmt: skip
    fig.tight_layout()
    return fig
