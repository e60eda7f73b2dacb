"""The browser pages: a live 3D view of the simulated robot, its controls and live plots.

Served by ``viser`` (three.js in the browser; the server sends body poses only, it renders
nothing); the view is ``mjviser``'s scene of the MuJoCo model, updated
:data:`VIEW_RATE_HZ` times a second from the running session
(:class:`~icub_cpg.runs.live.LiveSession`).  Every page has:

- ``status``: what the session is doing, and what was refused and why (the robot goes on
  with the last good value);
- ``plot joint``: the joint the plots follow, and the seed's Fig 5 live, over the last
  :data:`~icub_cpg.runs.live.TRACE_S` s: the target sent and the angle measured with the
  primitive's goal (rad), and the manager's ``mu`` (rad^2, above 0 the rhythm is on) and
  frequency (Hz).

:class:`DrumPage` adds the drummer's controls (tempo, per-part phase, the score grid, load and
save a score file) and a plot of the hits' timing; :class:`CrawlPage` the crawler's (all
fours, sit, start, stop, speed, turn, reset; in a room "go to the toy") and the pads' forces.

Several pages can be open at once; each sees the same session.  Closing a page leaves the
server running.
"""

from __future__ import annotations

import ipaddress
import math
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from icub_cpg.behaviors.score import PARTS, REFERENCE_PART
from icub_cpg.robot.icub import DRUM_DOFS, LIMBS
from icub_cpg.runs.live import LiveDrums, LiveSession
from icub_cpg.runs.live_crawl import SPEED_FIELDS, LiveCrawl

VIEW_RATE_HZ = 25.0
"""Updates of the 3D view per second."""
PLOT_RATE_HZ = 4.0
"""Updates of the plots and texts per second."""
PLOT_POINTS = 500
"""Most points per plotted line (the trace is thinned to it)."""
LAST_HITS = 6
"""Hits listed on the drumming page."""
DRUM_CAMERA = ((1.6, 1.1, 1.3), (0.3, 0.0, 0.55))
"""Where a new drumming page's camera starts and what it looks at (m, world: the robot faces
+x, its hips 0.6 m up): in front of the drummer and to its left."""
CRAWL_CAMERA = ((-0.4, -2.2, 1.1), (-0.4, 0.0, 0.3))
"""Where a new crawling page's camera is and what it looks at (m, from the robot's root on
the floor, world axes): on the robot's right, so that it crawls (+x) towards the left of the
page, away from the controls."""
FOLLOW_STEP_M = 0.05
"""A following camera moves each time the robot's root has moved this far (m)."""
TEMPO_LABEL = "tempo (beats/s)"
"""The tempo control's label (what a test or a user looks for)."""
BAR_LABEL = "beats per bar"
"""The drumming page's bar length control."""
DOF_LABEL = "dof"
"""The drumming page's DoF choice, and the chosen DoF's goal offset and rhythm controls."""
DOF_GOAL_LABEL = "goal offset (rad)"
DOF_RHYTHM_LABEL = "rhythm on"
PLOT_JOINT_LABEL = "plot joint"
REACH_TARGET_LABEL = "target (x,y,z m)"
"""The crawling page's reach target box ..."""
REACH_TARGET = "0.25,0.1,0.35"
"""... and its first value: seated, in front of the chest (docs/reaching.md)."""
"""The plotted joint's control."""


def is_loopback(host: str) -> bool:
    """True if ``host`` is a loopback address or ``localhost``."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _page(act: Callable[[], None]) -> Callable[[Any], None]:
    """A control's callback that acts on changes made in a page only (viser also calls it when
    the server sets the control, e.g. to show a loaded score)."""

    def on_update(event: Any) -> None:
        if event.client is not None:
            act()

    return on_update


def _bar(score: dict[str, Any]) -> int:
    """Beats per bar of a score given as data (its longest part)."""
    return max(len(b) for p, b in score.items() if p in PARTS)


def _thin(a: np.ndarray, n: int = PLOT_POINTS) -> np.ndarray:
    step = max(1, math.ceil(len(a) / n))
    return a[::step]


def _finite(a: np.ndarray) -> np.ndarray:
    return np.nan_to_num(a, nan=0.0)


class Page:
    """A page of a :class:`LiveSession` on ``host``:``port`` (see the module docstring);
    ``camera``: (position, look-at) of a new page's camera (m, world)."""

    def __init__(
        self,
        session: LiveSession,
        host: str = "127.0.0.1",
        port: int = 8080,
        camera: tuple[tuple[float, ...], tuple[float, ...]] = DRUM_CAMERA,
    ) -> None:
        import viser
        from mjviser import ViserMujocoScene

        self.session = session
        self.buttons: dict[str, Any] = {}
        """The page's buttons by label."""
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.server.gui.configure_theme(control_width="large")
        self.scene = ViserMujocoScene(self.server, session.sim.model, num_envs=1)
        self.server.initial_camera.position = camera[0]
        self.server.initial_camera.look_at = camera[1]
        self._stop = threading.Event()
        gui = self.server.gui
        self.status = gui.add_markdown("status: starting")
        self._controls()
        with gui.add_folder("plots (the seed's Fig 5, live)"):
            self.joint = gui.add_dropdown(PLOT_JOINT_LABEL, options=tuple(session.joints()),
                                          initial_value=session.watched)  # fmt: skip
            self.joint.on_update(_page(lambda: self._show(self.session.watch(self.joint.value))))
            self.angles = self._plot("angle (rad)", ("target", "measured", "goal"),
                                     ("#d62728", "#1f77b4", "#2ca02c"))  # fmt: skip
            self.manager = self._plot("manager", ("mu (rad^2)", "frequency (Hz)"),
                                      ("#9467bd", "#ff7f0e"), two_scales=True)  # fmt: skip
            self._extra_plot()
        self._thread = threading.Thread(target=self._refresh, name="icub-cpg view", daemon=True)
        self._thread.start()

    # ------------------------------------------------------------------ for subclasses
    def _controls(self) -> None:
        """Add the session's controls (below the status)."""

    def _extra_plot(self) -> None:
        """Add a plot after Fig 5's."""

    def _texts(self) -> None:
        """Refresh the status and what else the page writes (a few times a second)."""

    def _extra_update(self) -> None:
        """Refresh the extra plot."""

    # ------------------------------------------------------------------ shared
    def _plot(self, title: str, names: tuple[str, ...], colours: tuple[str, ...],
              two_scales: bool = False) -> Any:  # fmt: skip
        from viser import uplot

        series = [uplot.Series(label="time (s)")]
        for k, (name, colour) in enumerate(zip(names, colours, strict=True)):
            scale = "y2" if two_scales and k == 1 else "y"
            series.append(uplot.Series(label=name, stroke=colour, width=1.5, scale=scale))
        axes = [uplot.Axis(), uplot.Axis(scale="y")]
        if two_scales:
            axes.append(uplot.Axis(scale="y2", side=1))
        data = tuple(np.zeros(2) for _ in range(len(names) + 1))
        scales = {"x": uplot.Scale(time=False)}
        return self.server.gui.add_uplot(data=data, series=tuple(series), axes=tuple(axes),
                                         scales=scales, title=title, aspect=2.0)  # fmt: skip

    @property
    def port(self) -> int:
        """The port the page is served on."""
        return int(self.server.get_port())

    def _show(self, why: str | None) -> None:
        if why:  # the controls go back to what the robot does; the status says why
            self._sync()
        self._texts()

    def _sync(self) -> None:
        """Set the controls to the session's values (a refused change is not shown as if
        taken)."""
        self.joint.value = self.session.watched

    view_updates = 0
    """3D view updates sent so far (the poses of every body, to every tab)."""

    def _refused_line(self) -> str:
        err = self.session.error
        return f"\n\nrefused: {err} (the robot goes on as before)" if err else ""

    def _update_plots(self) -> None:
        tr = self.session.trace()
        if len(tr["t"]) < 2:
            return
        t = _thin(tr["t"])
        self.angles.data = (t, _thin(tr["target"]), _thin(tr["q"]), _finite(_thin(tr["goal"])))
        self.manager.data = (t, _finite(_thin(tr["mu"])),
                             _finite(_thin(tr["omega"])) / (2 * math.pi))  # fmt: skip
        self._extra_update()

    def _refresh(self) -> None:
        period = 1.0 / VIEW_RATE_HZ
        every = max(1, round(VIEW_RATE_HZ / PLOT_RATE_HZ))
        k = 0
        while not self._stop.is_set():
            t0 = time.perf_counter()
            with self.session.lock:
                self.scene.update_from_mjdata(self.session.sim.data)
            self.view_updates += 1
            self._follow()
            if k % every == 0:
                self._texts()
                self._update_plots()
            k += 1
            self._stop.wait(max(0.0, period - (time.perf_counter() - t0)))

    def _follow(self) -> None:
        """Move the pages' cameras with the robot (a crawling page)."""

    def close(self) -> None:
        """Stop the view and the server."""
        self._stop.set()
        self._thread.join(timeout=2.0)
        self.server.stop()


class DrumPage(Page):
    """The drumming page of a :class:`LiveDrums` session.  Controls: ``tempo (beats/s)``;
    ``phase <part>`` (cycles after the bass-drum leg); the score grid, one dropdown per part
    and beat (``right_arm 1`` ...): a drum, ``rest`` or ``nod``; ``load score`` (a YAML score
    file) and ``save score``; all played from the next bar.  ``hits``: the hits heard so far,
    the last few with their drum, limb and time; a plot of each heard beat's timing error."""

    def __init__(self, live: LiveDrums, host: str = "127.0.0.1", port: int = 8080) -> None:
        self.live = live
        super().__init__(live, host, port, DRUM_CAMERA)

    def _controls(self) -> None:
        live, gui = self.live, self.server.gui
        score = live.state().score
        self.tempo = gui.add_number(TEMPO_LABEL, initial_value=float(score["tempo"]), step=0.05)
        self.tempo.on_update(_page(lambda: self._show(live.set_tempo(self.tempo.value))))
        self.phases: dict[str, Any] = {}
        with gui.add_folder("phase (cycles after the bass drum)"):
            for part in (p for p in PARTS if p != REFERENCE_PART):
                now = float(score.get("phase", {}).get(part, 0.0))
                box = gui.add_number(f"phase {part}", initial_value=now, step=0.05)
                box.on_update(_page(lambda p=part, b=box: self._show(live.set_phase(p, b.value))))
                self.phases[part] = box
        self.bar = gui.add_number(BAR_LABEL, initial_value=_bar(score), step=1)
        self.bar.on_update(_page(self._set_bar))
        self.cells: dict[tuple[str, int], Any] = {}
        self.grid = gui.add_folder("score (from the next bar)")
        self._grid(score)
        with gui.add_folder("DoFs (from the next bar)"):
            self.dof = gui.add_dropdown(DOF_LABEL, options=DRUM_DOFS, initial_value=DRUM_DOFS[0])
            goal, rhythm = live.dof(DRUM_DOFS[0])
            self.dof_goal = gui.add_number(DOF_GOAL_LABEL, initial_value=goal, step=0.01)
            self.dof_rhythm = gui.add_checkbox(DOF_RHYTHM_LABEL, initial_value=rhythm)
            self.dof.on_update(_page(self._show_dof))
            self.dof_goal.on_update(_page(lambda: self._show(
                live.set_dof(self.dof.value, goal=self.dof_goal.value))))  # fmt: skip
            self.dof_rhythm.on_update(_page(lambda: self._show(
                live.set_dof(self.dof.value, rhythm=self.dof_rhythm.value))))  # fmt: skip
        with gui.add_folder("score file"):
            self.upload = gui.add_upload_button(
                "load score", mime_type=".yaml,.yml,text/yaml",
                hint="a score file (YAML), played from the next bar")  # fmt: skip
            self.upload.on_upload(lambda _: self._load())
            self.save = gui.add_button("save score", hint="download the score playing (YAML)")
            self.buttons["save score"] = self.save
            self.save.on_click(lambda ev: ev.client.send_file_download(
                "score.yaml", self.live.score_yaml().encode(), save_immediately=True)
                if ev.client else None)  # fmt: skip
        self.hits = gui.add_markdown("hits: none yet")

    def _grid(self, score: dict[str, Any]) -> None:
        """(Re)build the score grid for ``score``'s bar."""
        for cell in self.cells.values():
            cell.remove()
        self.cells = {}
        bar = _bar(score)
        gui, live = self.server.gui, self.live
        with self.grid:
            for part in PARTS:
                beats = score.get(part, ["rest"])
                for k in range(bar):
                    cell = gui.add_dropdown(f"{part} {k + 1}", options=live.choices(part),
                                            initial_value=beats[k % len(beats)])  # fmt: skip
                    cell.on_update(_page(lambda p=part, k=k, c=cell:
                                         self._show(live.set_beat(p, k, c.value))))  # fmt: skip
                    self.cells[(part, k)] = cell

    def _set_bar(self) -> None:
        why = self.live.set_bar(self.bar.value)
        if why is None:
            self._grid(self.live.state().score)
        self._show(why)

    def _show_dof(self) -> None:
        """Show the chosen DoF's setting in the score playing."""
        self.dof_goal.value, self.dof_rhythm.value = self.live.dof(self.dof.value)

    def _load(self) -> None:
        f = self.upload.value
        try:
            text = f.content.decode()
        except UnicodeDecodeError:
            self._show(self.live._refuse(f"{f.name}: not a text file"))
            return
        why = self.live.load(text, f.name)
        if why is None:
            self._sync()
        self._show(why)

    def _sync(self) -> None:
        """Show the score now playing in the controls (after a file was loaded, or a change
        was refused)."""
        super()._sync()
        score = self.live.state().score
        self.tempo.value = float(score["tempo"])
        for part, box in self.phases.items():
            box.value = float(score.get("phase", {}).get(part, 0.0))
        self.bar.value = _bar(score)
        if len(self.cells) != len(PARTS) * _bar(score):
            self._grid(score)
        for (part, k), cell in self.cells.items():
            beats = score.get(part, ["rest"])
            want = beats[k % len(beats)]
            if cell.value != want:
                cell.value = want
        self._show_dof()

    def _extra_plot(self) -> None:
        self.timing = self._plot("hit timing (ms late)", ("heard - scheduled",), ("#d62728",))

    def _extra_update(self) -> None:
        t, late = self.live.timing()
        if len(t) >= 2:
            self.timing.data = (t[-PLOT_POINTS:], 1000.0 * late[-PLOT_POINTS:])

    def _texts(self) -> None:
        st = self.live.state()
        playing = f"status: playing at {st.tempo:g} beats/s, {st.time_s:.1f} s"
        self.status.content = playing + self._refused_line()
        n = len(st.hits)
        last = ", ".join(f"{h.drum} ({h.part or '?'}) {h.time:.2f} s"
                         for h in st.hits[-LAST_HITS:])  # fmt: skip
        self.hits.content = f"hits: {n} in {st.time_s:.1f} s; last: {last or '-'}"


class CrawlPage(Page):
    """The crawling page of a :class:`LiveCrawl` session.  Controls: ``all fours``, ``sit``,
    ``start``, ``stop``, ``reset``, in a room ``go to the toy``; ``stance (s)`` (the speed:
    shorter is faster) and ``turn`` (-1 to 1, positive left), taken by a running crawl at
    once; ``follow the robot`` (the cameras move with it).  A plot of the four pads' forces."""

    def __init__(self, live: LiveCrawl, host: str = "127.0.0.1", port: int = 8080) -> None:
        self.live = live
        super().__init__(live, host, port, CRAWL_CAMERA)
        self.server.on_client_connect(self._place_camera)

    def _controls(self) -> None:
        live, gui = self.live, self.server.gui
        actions = [("all fours", live.all_fours), ("sit", live.sit), ("start", live.start_crawl),
                   ("stop", live.stop_crawl)]  # fmt: skip
        if live.layout is not None:
            actions.append(("go to the toy", live.go_to_toy))
        actions.append(("reset", live.reset))
        for label, act in actions:
            b = gui.add_button(label)
            b.on_click(_page(lambda act=act: self._show(act())))
            self.buttons[label] = b
        self.inputs = {}
        for name, label in SPEED_FIELDS.items():
            box = gui.add_number(label, initial_value=float(getattr(live.params, name)),
                                 step=0.05)  # fmt: skip
            box.on_update(_page(lambda n=name, b=box: self._show(live.set_input(n, b.value))))
            self.inputs[name] = box
        with gui.add_folder("reach (stop takes the hand back)"):
            self.target = gui.add_text(REACH_TARGET_LABEL, initial_value=REACH_TARGET,
                                       hint="m, the robot's frame: x forward, y left, z up, "
                                            "origin on the floor under the pelvis")  # fmt: skip
            self.hand = gui.add_dropdown("hand", options=("auto", "left", "right"),
                                         initial_value="auto")  # fmt: skip
            b = gui.add_button("reach")
            b.on_click(_page(lambda: self._show(live.reach(self.target.value, self.hand.value))))
            self.buttons["reach"] = b
        self.follow = gui.add_checkbox("follow the robot", initial_value=True)

    def _sync(self) -> None:
        super()._sync()
        for name, box in self.inputs.items():
            box.value = float(getattr(self.live.params, name))

    def _extra_plot(self) -> None:
        self.touch = self._plot("pad force (N)", LIMBS,
                                ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"))  # fmt: skip

    def _extra_update(self) -> None:
        tr = self.session.trace()
        if len(tr["t"]) >= 2:
            self.touch.data = (_thin(tr["t"]), *(_thin(tr[f"touch_{limb}"]) for limb in LIMBS))

    def _texts(self) -> None:
        st = self.live.status()
        mode = st.mode.replace("_", " ")
        if st.phase:
            mode += f" (phase: {st.phase.replace('_', ' ')})"
        line = (f"status: {mode}, {st.time_s:.1f} s; at x {st.base_xy[0]:.2f} m, "
                f"y {st.base_xy[1]:.2f} m, heading {math.degrees(st.heading_rad):.0f} deg; "
                f"stance {st.stance_s:g} s, turn {st.turn:g}")  # fmt: skip
        if st.reach_error_m is not None:
            line += f"; palm {100 * st.reach_error_m:.1f} cm from the target"
        if st.failure:
            line += f"\n\nfailed: {st.failure}"
        self.status.content = line + self._refused_line()

    _anchor: np.ndarray | None = None

    def _place_camera(self, client: Any) -> None:
        """A new page's camera: :data:`CRAWL_CAMERA` from where the robot is now."""
        x, y = self.live.status().base_xy
        at = np.array([x, y, 0.0])
        client.camera.position = at + np.array(CRAWL_CAMERA[0])  # (moves the look-at too)
        client.camera.look_at = at + np.array(CRAWL_CAMERA[1])

    def _follow(self) -> None:
        """Move each page's camera with the robot, keeping the view the user chose: once the
        root has moved :data:`FOLLOW_STEP_M` from where the cameras last moved."""
        xy = np.array(self.live.status().base_xy)
        if self._anchor is None or not self.follow.value:
            self._anchor = xy
            return
        d = xy - self._anchor
        if float(np.hypot(*d)) < FOLLOW_STEP_M:
            return
        self._anchor = xy
        shift = np.array([d[0], d[1], 0.0])
        for client in self.server.get_clients().values():
            cam = client.camera  # (viser moves the look-at point with the position)
            cam.position = np.asarray(cam.position) + shift
