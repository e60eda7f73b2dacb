"""Gait plots drawn from run records."""

from __future__ import annotations

import numpy as np

from icub_cpg.analysis.gait_plots import slope_figure


def _run(turn_deg_per_s: float, fell_at_s: float | None = None) -> dict:
    t = np.arange(1, 2001) * 0.01
    heading = turn_deg_per_s * t
    step = 0.07 * 0.01  # 0.07 m/s along the heading
    xy = np.cumsum(step * np.column_stack([np.cos(np.radians(heading)),
                                           np.sin(np.radians(heading))]), axis=0)  # fmt: skip
    incline = np.column_stack([t[::25], np.full(len(t[::25]), 8.4)])
    return {"t": t, "xy": xy, "heading_deg": heading, "fell_at_s": fell_at_s, "incline": incline}


def test_slope_figure_draws_every_run_and_marks_falls() -> None:
    groups = [("straight", [_run(0.0), _run(0.5)]), ("turning", [_run(5.0), _run(-5.0, 12.0)])]
    fig = slope_figure(groups, 8.0)
    paths, headings, inclines = fig.axes
    fall_marks = [ln for ln in paths.lines if ln.get_marker() == "x"]
    assert len(paths.lines) - len(fall_marks) == 4 and len(fall_marks) == 1
    assert len(headings.lines) == 4 + 1  # four runs and the zero line
    # the heading is averaged over 1.3 s: a constant turn rate keeps its slope
    x, y = headings.lines[2].get_data()  # third run: 5 deg/s
    assert abs(np.polyfit(x, y, 1)[0] - 5.0) < 1e-6
    assert len(inclines.lines) == 4 + 1  # four estimates and the true incline
    assert [t.get_text() for t in paths.get_legend().get_texts()] == ["straight", "turning"]


def test_robustness_figure_puts_each_run_at_its_draw() -> None:
    from icub_cpg.analysis.gait_plots import robustness_figure

    runs = [{"physics": {"friction": f, "mass": {"each": {"a": m, "b": m}}}, "speed_mps": v,
             "heading_change_deg": h, "fell": fell}
            for f, m, v, h, fell in ((0.6, 0.95, 0.02, -90.0, False), (1.0, 1.0, 0.11, 3.0, False),
                                     (1.4, 1.05, 0.05, -40.0, True))]  # fmt: skip
    fig = robustness_figure(runs, 30.0)
    speed, heading, mass = fig.axes
    up, fell = speed.lines[0], speed.lines[1]
    assert list(up.get_xdata()) == [0.6, 1.0] and list(up.get_ydata()) == [0.02, 0.11]
    assert list(fell.get_xdata()) == [1.4] and fell.get_marker() == "x"
    assert list(heading.lines[0].get_ydata()) == [-90.0, 3.0]
    assert list(mass.lines[1].get_xdata()) == [1.05]
    assert "1 fell" in fig._suptitle.get_text()
