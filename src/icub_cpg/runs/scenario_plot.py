"""The seed's Fig 14 from a scenario run: (a) the perceived map and the path crawled, (b) the
force field's surface of that map."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from icub_cpg.behaviors.steer import Field, Peak
from icub_cpg.runs.layout import start_frame
from icub_cpg.runs.scenario import ScenarioRun


def scenario_figure(run: ScenarioRun) -> Figure:
    """Fig 14 of the run (robot start frame, m): the map the robot built (filled: perceived;
    dashed outlines: the true boxes, for comparison only), the path of the steered point, and
    the surface ``U`` of :mod:`icub_cpg.behaviors.steer` for the final map."""
    nav = run.nav
    lay = start_frame(run.layout)
    tracks = nav.map.tracks
    fig = Figure(figsize=(11, 4.8), layout="constrained")
    ax = fig.add_subplot(1, 2, 1)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    path = np.array([(x, y) for _, x, y, _ in nav.path]) if nav.path else np.zeros((0, 2))
    for box in lay.objects:
        (x, y), (sx, sy, _) = box.pos, box.size
        colour = "tab:green" if box is lay.target else "tab:red"
        ax.add_patch(_rect(x, y, sx, sy, colour, fill=False, ls="--"))
        tr = tracks.get(box.marker_id)
        if tr is not None:
            ax.add_patch(_rect(tr.xy[0], tr.xy[1], sx, sy, colour, fill=True, alpha=0.5))
            ax.annotate(f"#{box.marker_id}", tr.xy, ha="center", va="center", fontsize=8)
    if len(path):
        ax.plot(path[:, 0], path[:, 1], "k-", lw=1.2, label="path crawled")
        ax.plot(*path[0], "ko", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    r = run.result
    ax.set_title(f"(a) perceived map: toy green, obstacles red (dashed: true)\narrived "
                 f"{r['arrived']}, collisions {r['collisions']}, map error "
                 f"{(r['map_error_m'] or float('nan')) * 100:.1f} cm", fontsize=9)  # fmt: skip
    ax.legend(fontsize=8, loc="lower right")
    pts = np.vstack([path, *[np.array(b.pos)[None] for b in lay.objects]])
    lo, hi = pts.min(axis=0) - 0.6, pts.max(axis=0) + 0.6
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    target = nav.map.target()
    goal = target.xy if target is not None else np.array(lay.target.pos)
    peaks = tuple(Peak((float(t.xy[0]), float(t.xy[1])), nav.catalogue[m].half_width)
                  for m, t in tracks.items() if t.kind == "obstacle")  # fmt: skip
    field = Field((float(goal[0]), float(goal[1])), peaks)
    X, Y = np.meshgrid(np.linspace(lo[0], hi[0], 90), np.linspace(lo[1], hi[1], 90))
    U = field.value(np.stack([X, Y], axis=-1))
    ax3.plot_surface(X, Y, U, cmap="viridis", linewidth=0, antialiased=True, alpha=0.9)
    if len(path):
        ax3.plot(path[:, 0], path[:, 1], field.value(path) + 0.02, "k-", lw=1.2)
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("U")
    ax3.set_title("(b) the field's surface: the toy a negative peak, obstacles positive",
                  fontsize=9)  # fmt: skip
    return fig


def _rect(x: float, y: float, sx: float, sy: float, colour: str, **kw: object):
    from matplotlib.patches import Rectangle

    return Rectangle((x - sx / 2, y - sy / 2), sx, sy, edgecolor=colour,
                     facecolor=colour if kw.pop("fill", False) else "none", **kw)  # fmt: skip
