"""Pictures of a crawl: joint trajectories, oscillator states, and the gait diagram."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from icub_cpg.analysis.gait import LIMBS, clean, contacts

COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red")
PITCH_JOINTS = ("l_shoulder_pitch", "r_shoulder_pitch", "l_hip_pitch", "r_hip_pitch")


def crawl_figure(
    rec: dict[str, np.ndarray], osc: dict[str, list], result: dict[str, Any]
) -> Figure:
    """Three panels: pitch joints (target and actual), oscillator z, touch gait diagram."""
    from icub_cpg.robot.icub import JOINT_NAMES

    t = rec["t"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True,
                             gridspec_kw={"height_ratios": [2, 1.3, 1]})  # fmt: skip
    ax = axes[0]
    for c, j in zip(COLORS, PITCH_JOINTS, strict=True):
        k = JOINT_NAMES.index(j)
        ax.plot(t, rec["target"][:, k], color=c, lw=1.0, label=f"{j} target")
        ax.plot(t, rec["q"][:, k], color=c, lw=0.8, ls=":")
    ax.set_ylabel("rad")
    ax.set_title("pitch joints: target (solid) and actual (dotted)")
    ax.legend(loc="upper right", ncol=2, fontsize=7)
    ax = axes[1]
    z = np.array(osc["z"])
    tz = np.array(osc["t"])
    for i, limb in enumerate(LIMBS):
        ax.plot(tz, z[:, i], color=COLORS[i], lw=1.0, label=limb)
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_ylabel("z (> 0: swing)")
    ax.set_title("oscillator states")
    ax.legend(loc="upper right", ncol=4, fontsize=7)
    ax = axes[2]
    dt = t[1] - t[0]
    for i in range(len(LIMBS)):
        stance = clean(contacts(rec["touch"][:, i]), max(1, round(0.05 / dt)))
        ax.fill_between(t, i + 0.1, i + 0.9, where=stance, color=COLORS[i], step="mid")
    ax.set_yticks(np.arange(4) + 0.5, LIMBS)
    ax.set_xlabel("time (s)")
    duty = result.get("duty_factor") or {}
    label = ", ".join(
        f"{k.split('_')[0][0]}{k.split('_')[1][0]} {v:.2f}"
        for k, v in duty.items()
        if v is not None
    )
    ax.set_title(f"stance from the touch sensors (duty factor: {label})", fontsize=9)
    speed = result.get("speed_mps")
    fell = f" - FELL at {result['fell_at_s']:.1f} s" if result.get("fell") else ""
    fig.suptitle(f"crawl: {speed:.3f} m/s{fell}" if speed is not None else "crawl")
    fig.tight_layout()
    return fig


def _limb_mean(d: dict[str, float | None]) -> float:
    vals = [v for v in d.values() if v is not None]
    return float(np.mean(vals)) if vals else float("nan")


def infant_stats(runs: list[dict[str, Any]]) -> dict[str, float]:
    """Across runs that did not fall: swing-duration CV, Pearson r of speed vs stance duration,
    the smallest duty factor, and the speed range."""
    ok = [r for r in runs if not r["fell"]]
    speed = np.array([r["speed_mps"] for r in ok])
    stance = np.array([_limb_mean(r["stance_s"]) for r in ok])
    swing = np.array([_limb_mean(r["swing_s"]) for r in ok])
    duty = [v for r in ok for v in r["duty_factor"].values() if v is not None]
    return {
        "runs": len(runs),
        "fell": len(runs) - len(ok),
        "swing_cv": float(np.std(swing) / np.mean(swing)) if len(ok) > 1 else float("nan"),
        "pearson_speed_stance": float(np.corrcoef(speed, stance)[0, 1])
        if len(ok) > 2
        else float("nan"),
        "min_duty_factor": float(min(duty)) if duty else float("nan"),
        "speed_min_mps": float(speed.min()) if len(ok) else float("nan"),
        "speed_max_mps": float(speed.max()) if len(ok) else float("nan"),
    }


def infant_figure(runs: list[dict[str, Any]]) -> Figure:
    """Seed's infant features from real runs: speed against measured stance duration, and
    measured swing duration against speed (stance/swing from the touch sensors)."""
    ok = [r for r in runs if not r["fell"]]
    speed = np.array([r["speed_mps"] for r in ok])
    stance = np.array([_limb_mean(r["stance_s"]) for r in ok])
    swing = np.array([_limb_mean(r["swing_s"]) for r in ok])
    st = infant_stats(runs)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    a1.plot(stance, speed, "o", color="tab:blue")
    if len(ok) > 1:
        c = np.polyfit(stance, speed, 1)
        xs = np.linspace(stance.min(), stance.max(), 10)
        a1.plot(xs, np.polyval(c, xs), color="tab:blue", lw=1)
    a1.set_xlabel("stance duration (s, touch sensors)")
    a1.set_ylabel("speed (m/s)")
    a1.set_title(f"speed vs stance: Pearson r = {st['pearson_speed_stance']:.2f}")
    a2.plot(speed, swing, "o", color="tab:orange")
    a2.set_xlabel("speed (m/s)")
    a2.set_ylabel("swing duration (s, touch sensors)")
    a2.set_ylim(0, max(0.6, float(np.nanmax(swing)) * 1.2) if len(ok) else 1)
    a2.set_title(f"swing vs speed: CV = {100 * st['swing_cv']:.1f} %")
    fell = f", {st['fell']} of {st['runs']} runs fell" if st["fell"] else ""
    fig.suptitle(f"Infant crawling features from {st['runs']} simulated runs{fell} "
                 f"(min duty factor {st['min_duty_factor']:.2f})")  # fmt: skip
    fig.tight_layout()
    return fig


def slope_figure(groups: list[tuple[str, list[dict[str, Any]]]], degrees: float) -> Figure:
    """Crawls up a slope, one colour per variant: the root link's path seen from above (uphill
    to the right), its heading change over time (averaged over 1.3 s, about one gait cycle),
    and the incline the crawler estimated.  Each run is a dict with ``t``, ``xy``,
    ``heading_deg``, ``fell_at_s`` and ``incline`` ((time, deg) rows)."""
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.4))
    colours = ("tab:green", "tab:red", "tab:gray", "tab:blue", "tab:orange")
    for (label, runs), colour in zip(groups, colours, strict=False):
        for k, r in enumerate(runs):
            name = label if k == 0 else None
            xy = np.asarray(r["xy"])
            a1.plot(xy[:, 0] - xy[0, 0], xy[:, 1] - xy[0, 1], color=colour, lw=1.2, label=name)
            if r["fell_at_s"] is not None:
                a1.plot(xy[-1, 0] - xy[0, 0], xy[-1, 1] - xy[0, 1], "x", color=colour, ms=9)
            t, h = np.asarray(r["t"]), np.asarray(r["heading_deg"])
            dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.01
            w = max(1, round(1.3 / dt))
            smooth = np.convolve(h, np.ones(w) / w, mode="valid") if len(h) >= w else h
            a2.plot(t[: len(smooth)] + (w - 1) * dt / 2, smooth, color=colour, lw=1.2,
                    label=name)  # fmt: skip
            inc = np.asarray(r["incline"])
            if len(inc):
                a3.plot(inc[:, 0], inc[:, 1], ".-", color=colour, lw=0.8, ms=3, label=name)
    a1.set_aspect("equal", adjustable="datalim")
    a1.set_xlabel("uphill (m)")
    a1.set_ylabel("across the slope, left (m)")
    a1.set_title("paths from above (x: fell)")
    a1.legend(fontsize=8, loc="best")
    a2.axhline(0.0, color="k", lw=0.5)
    a2.set_xlabel("time (s)")
    a2.set_ylabel("heading change (deg, left +)")
    a2.set_title("heading, averaged over a gait cycle")
    a3.axhline(degrees, color="k", lw=0.5, ls="--")
    a3.set_xlabel("time (s)")
    a3.set_ylabel("estimated incline (deg)")
    a3.set_title("incline estimate (true: dashed)")
    a3.legend(fontsize=8, loc="best")
    fig.suptitle(f"Crawling up a {degrees:g} deg slope, {len(groups[0][1])} seeds per variant")
    fig.tight_layout()
    return fig


def robustness_figure(runs: list[dict[str, Any]], duration: float) -> Figure:
    """Crawls on randomized physics: speed and heading change against the floor friction
    factor, and speed against the mean link-mass factor; a cross marks a fall.  Each run is a
    crawl summary with its ``physics`` draw (``icub-cpg crawl --randomize``)."""
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.4))
    friction = np.array([r["physics"]["friction"] for r in runs])
    mass = np.array([np.mean(list(r["physics"]["mass"]["each"].values())) for r in runs])
    speed = np.array([r["speed_mps"] if r["speed_mps"] is not None else np.nan for r in runs])
    head = np.array([r["heading_change_deg"] if r["heading_change_deg"] is not None else np.nan
                     for r in runs])  # fmt: skip
    fell = np.array([bool(r["fell"]) for r in runs])
    for ax, x, y in ((a1, friction, speed), (a2, friction, head), (a3, mass, speed)):
        ax.plot(x[~fell], y[~fell], "o", color="tab:blue", label="stayed up")
        ax.plot(x[fell], y[fell], "x", color="tab:red", ms=9, label="fell")
    a1.axhline(0.08, color="gray", lw=0.8, ls="--")
    a3.axhline(0.08, color="gray", lw=0.8, ls="--")
    a2.axhspan(-10, 10, color="tab:green", alpha=0.12, lw=0)
    a1.set_xlabel("floor friction factor")
    a1.set_ylabel("speed (m/s)")
    a1.set_title("speed (dashed: 0.08 m/s)")
    a2.set_xlabel("floor friction factor")
    a2.set_ylabel("heading change (deg, left +)")
    a2.set_title("heading (band: +-10 deg)")
    a3.set_xlabel("mean link-mass factor")
    a3.set_ylabel("speed (m/s)")
    a3.set_title("speed against mass")
    a1.legend(loc="lower right", fontsize=8)
    fig.suptitle(f"Default crawl on {len(runs)} draws of randomized physics, {duration:g} s each, "
                 f"{int(fell.sum())} fell")  # fmt: skip
    fig.tight_layout()
    return fig
