"""The seed's figures of the CPG layer, computed from the real integrator.

Each ``fig_*`` function runs :class:`icub_cpg.cpg.MotorPrimitives` and returns a matplotlib
``Figure``; :data:`FIGURES` maps the names of ``icub-cpg figure NAME`` to them.
"""

from __future__ import annotations

from collections.abc import Callable

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Wedge

from icub_cpg.cpg import LIMBS, TROT, MotorPrimitives
from icub_cpg.cpg.feedback import END_OF_STANCE, END_OF_SWING, eq16_modes, phase_of, zone

DT = 1e-3
BLUE, RED, BLACK, GREY = "tab:blue", "tab:red", "black", "0.6"


def _schedule(mp: MotorPrimitives, T: float, events: dict[float, dict]) -> dict[str, np.ndarray]:
    """Run ``mp`` for ``T`` s applying ``events`` (time -> set() kwargs); record signals."""
    steps = round(T / DT)
    keyed = {round(t / DT): kw for t, kw in events.items()}
    rec = {k: np.empty((steps, mp.n)) for k in ("x", "y", "z", "goal", "mu")}
    for k in range(steps):
        if k in keyed:
            mp.set(**keyed[k])
        mp.step()
        st = mp.state
        rec["x"][k], rec["y"][k], rec["z"][k] = st["x"], st["y"], st["z"]
        rec["goal"][k], rec["mu"][k] = mp.get("goal"), mp.get("mu")
    rec["t"] = np.arange(1, steps + 1) * DT
    return rec


def fig_primitives() -> Figure:
    """Seed Fig. 2: discrete, rhythmic and combined outputs under changing commands."""
    mp = MotorPrimitives(n=1, dt=DT)
    mp.state["x"][:] = 0.0
    events = {
        0.0: {"mu": -1.0, "goal": 0.0, "omega": 2 * np.pi * 0.5},
        2.0: {"goal": 0.5},
        6.0: {"mu": 0.04},
        11.0: {"goal": -0.3},
        16.0: {"mu": -1.0},
        19.0: {"goal": 0.2},
    }
    r = _schedule(mp, 24.0, events)
    t = r["t"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    ax1.plot(t, r["goal"][:, 0], color=BLUE, label="target g (rad)")
    amp = np.sqrt(np.maximum(r["mu"][:, 0], 0.0))
    ax1.plot(t, amp, color=RED, label="amplitude sqrt(m) (rad)")
    ax1.set_ylabel("commands")
    ax1.legend(loc="upper right", fontsize=8)
    ax2.plot(t, r["y"][:, 0], color=BLUE, label="discrete y")
    ax2.plot(t, r["x"][:, 0] - r["y"][:, 0], color=RED, label="rhythmic x - y")
    ax2.plot(t, r["x"][:, 0], color=BLACK, lw=1.2, label="combined output x")
    ax2.set_ylabel("angle (rad)")
    ax2.set_xlabel("time (s)")
    ax2.legend(loc="upper right", fontsize=8)
    fig.suptitle("Motor primitive (seed Eqs 3-5, 9-10): discrete + rhythmic")
    fig.tight_layout()
    return fig


def _shade(ax: plt.Axes, t: np.ndarray, where: np.ndarray, **kw: object) -> None:
    """Shade the full height of ``ax`` where ``where`` holds."""
    ax.fill_between(t, 0, 1, where=where, transform=ax.get_xaxis_transform(), **kw)


def fig_swing_stance() -> Figure:
    """Seed Fig. 10: (a) rhythm on/off through m; (b) independent swing and stance durations."""
    fig, axes = plt.subplots(3, 1, figsize=(9, 7))
    mp = MotorPrimitives(n=1, dt=DT)
    mp.state["x"][:] = 0.01
    r = _schedule(
        mp,
        16.0,
        {0.0: {"mu": -1.0, "omega": 2 * np.pi}, 2.0: {"mu": 0.04}, 7.0: {"mu": -1.0},
         10.0: {"mu": 0.09}},
    )  # fmt: skip
    ax = axes[0]
    ax.plot(r["t"], r["x"][:, 0], color=BLACK, label="x")
    ax.plot(r["t"], np.sign(r["mu"][:, 0]) * 0.1, color=RED, ls="--", label="sign(m) x 0.1")
    ax.set_title("(a) oscillations switched on and off through m (Hopf bifurcation at m = 0)")
    ax.set_ylabel("rad")
    ax.legend(loc="upper left", fontsize=8)
    for ax, (osw, ost) in zip(
        axes[1:], [(2 * np.pi, 2 * np.pi), (2 * np.pi, 2 * np.pi / 3)], strict=True
    ):
        mp = MotorPrimitives(n=1, dt=DT)
        mp.state["x"][:] = 0.2
        mp.set(mu=0.04, omega_swing=osw, omega_stance=ost)
        mp.run(3.0)
        r = _schedule(mp, 5.0, {})
        _shade(ax, r["t"], r["z"][:, 0] > 0, color=BLUE, alpha=0.15, label="swing (z > 0)")
        ax.plot(r["t"], r["x"][:, 0], color=BLACK, label="x")
        ax.plot(r["t"], r["z"][:, 0], color=GREY, ls=":", label="z")
        ax.set_title(
            f"(b) Eq 14: swing {np.pi / osw:.2f} s, stance {np.pi / ost:.2f} s "
            f"(omega_swing = {osw:.2f}, omega_stance = {ost:.2f} rad/s)"
        )
        ax.set_ylabel("rad")
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def _orbit(mode_at: Callable[[float, float, float], int], T: float) -> np.ndarray:
    mp = MotorPrimitives(n=1, dt=DT)
    mp.set(mu=0.04, omega=np.pi)
    mp.state["x"][:] = 0.2
    mp.state["z"][:] = 1e-6
    pts = np.empty((round(T / DT), 2))
    for k in range(len(pts)):
        st = mp.state
        mp.transition(mode_at(k * DT, st["x"][0] - st["y"][0], st["z"][0]))
        mp.step()
        pts[k] = st["x"][0] - st["y"][0], st["z"][0]
    return pts


def fig_feedback() -> Figure:
    """Seed Fig. 11: the feedback zones in phase space and the orbits they produce."""
    A = 0.2
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 5), gridspec_kw={"width_ratios": [1, 1.2]})
    width = 0.05
    # zones as wedges: END_OF_SWING just before phase 0.5, END_OF_STANCE just before 1.0
    for start, shade, where in [(180, "0.8", "swing"), (360, "0.55", "stance")]:
        wedge = Wedge((0, 0), 1.4 * A, start - 360 * width, start, color=shade)
        wedge.set_label(f"fast/stop zone: end of {where}")
        ax1.add_patch(wedge)
    free = _orbit(lambda t, x, z: 0, 2.0)

    def early_touch(t: float, x: float, z: float) -> int:
        # the ground is met at 70 % of the swing (and stays under the limb in stance):
        # Eq 16 requests a fast transition into stance
        contact = t > 0.7 or z < 0.0
        return int(eq16_modes(np.array([x]), np.array([z]), [contact], [True])[0])

    def no_support(t: float, x: float, z: float) -> int:
        # on the ground in stance; at the end of stance the other limbs cannot carry the
        # body until t = 2.6 s
        contact = not 0.0 < float(phase_of(x, z)) < 0.45  # touches down near the end of swing
        support = t > 2.6
        return int(eq16_modes(np.array([x]), np.array([z]), [contact], [support])[0])

    fast = _orbit(early_touch, 2.0)
    stop = _orbit(no_support, 4.0)
    ax1.plot(*free.T, color=BLACK, lw=1, label="unperturbed")
    ax1.plot(*fast.T, color=RED, lw=1.5, label="touch at 70 % of swing: fast transition")
    ax1.plot(*stop.T, color=BLUE, lw=1.5, ls="--", label="no support at end of stance: stop")
    ax1.set_aspect("equal")
    ax1.set_xlabel("x - y (rad)")
    ax1.set_ylabel("z  (z > 0: swing)")
    ax1.set_xlim(-1.5 * A, 1.5 * A)
    ax1.set_ylim(-1.5 * A, 1.5 * A)
    ax1.legend(loc="lower left", fontsize=7)
    ax1.set_title("phase space with the Eq 16 zones")
    t = np.arange(len(stop)) * DT
    zn = zone(stop[:, 0], stop[:, 1], width)
    ax0.plot(np.arange(len(free)) * DT, free[:, 0], color=BLACK, lw=1, label="unperturbed")
    ax0.plot(np.arange(len(fast)) * DT, fast[:, 0], color=RED, label="fast transition")
    ax0.plot(t, stop[:, 0], color=BLUE, ls="--", label="stop")
    _shade(ax0, t, zn == END_OF_SWING, color="0.8")
    _shade(ax0, t, zn == END_OF_STANCE, color="0.55")
    ax0.set_xlabel("time (s)")
    ax0.set_ylabel("x - y (rad)")
    ax0.set_title("x over time (shaded: zones of the stop orbit)")
    ax0.legend(loc="lower right", fontsize=7)
    fig.suptitle("Phase-dependent touch feedback (seed Eq 16, Fig. 11)")
    fig.tight_layout()
    return fig


def fig_trot() -> Figure:
    """Seed Fig. 9: the four limbs' outputs in trot (Table 1 coupling) from a random start."""
    mp = MotorPrimitives(n=4, dt=DT, coupling=TROT)
    rng = np.random.default_rng(0)
    mp.state["x"][:] = rng.uniform(-0.2, 0.2, 4)
    mp.state["z"][:] = rng.uniform(-0.2, 0.2, 4)
    mp.set(mu=0.04, omega_swing=2 * np.pi * 0.75, omega_stance=2 * np.pi * 0.375)
    r = _schedule(mp, 12.0, {})
    fig, (ax1, ax2) = plt.subplots(
        2, 1, figsize=(9, 5.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    for i, limb in enumerate(LIMBS):
        ax1.plot(r["t"], r["x"][:, i], color=colors[i], label=limb)
        on = r["z"][:, i] > 0
        ax2.fill_between(r["t"], i + 0.1, i + 0.9, where=on, color=colors[i], step="mid")
    ax1.set_ylabel("output x (rad)")
    ax1.legend(loc="upper right", ncol=4, fontsize=8)
    ax1.set_title("Trot from a random start: diagonal pairs in phase (seed Table 1)")
    ax2.set_yticks(np.arange(4) + 0.5, LIMBS)
    ax2.set_xlabel("time (s)")
    ax2.set_title("swing phases (z > 0); stance 2x longer than swing by Eq 14", fontsize=9)
    fig.tight_layout()
    return fig


FIGURES: dict[str, Callable[[], Figure]] = {
    "primitives": fig_primitives,
    "swing-stance": fig_swing_stance,
    "feedback": fig_feedback,
    "trot": fig_trot,
}
