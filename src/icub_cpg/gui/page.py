"""The drumming page: a live 3D view of the robot on its drum stand and the score's controls.

Served by ``viser`` (three.js in the browser; the server sends body poses only, it renders
nothing); the view is ``mjviser``'s scene of the MuJoCo model, updated
:data:`VIEW_RATE_HZ` times a second from the running simulation
(:class:`~icub_cpg.runs.live.LiveDrums`).  Controls:

- ``tempo (beats/s)``: the score's tempo, from the next bar;
- the score grid, one dropdown per part and beat (``right_arm 1`` ... ): a drum, ``rest`` or
  ``nod``, from the next bar;
- ``status``: what was refused and why (the robot goes on with the last good score), or the
  score playing;
- ``hits``: the hits heard so far, the last few with their drum, limb and time.

Several pages can be open at once; each sees the same session.  Closing a page leaves the
server running.
"""

from __future__ import annotations

import ipaddress
import threading
import time
from typing import Any

from icub_cpg.behaviors.score import PARTS
from icub_cpg.runs.live import LiveDrums

VIEW_RATE_HZ = 25.0
"""Updates of the 3D view per second."""
LAST_HITS = 6
"""Hits listed on the page."""
CAMERA_POSITION = (1.6, 1.1, 1.3)
"""Where a new page's camera starts (m, world: the robot faces +x, its hips 0.6 m up) ..."""
CAMERA_LOOK_AT = (0.3, 0.0, 0.55)
"""... and what it looks at (m): in front of the drummer and to its left."""
TEMPO_LABEL = "tempo (beats/s)"
"""The tempo control's label (what a test or a user looks for)."""


def is_loopback(host: str) -> bool:
    """True if ``host`` is a loopback address or ``localhost``."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


class DrumPage:
    """The page of a :class:`LiveDrums` session on ``host``:``port``."""

    def __init__(self, live: LiveDrums, host: str = "127.0.0.1", port: int = 8080) -> None:
        import viser
        from mjviser import ViserMujocoScene

        self.live = live
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.server.gui.configure_theme(control_width="large")
        self.scene = ViserMujocoScene(self.server, live.sim.model, num_envs=1)
        self.server.initial_camera.position = CAMERA_POSITION
        self.server.initial_camera.look_at = CAMERA_LOOK_AT
        self._stop = threading.Event()
        score = live.state().score
        gui = self.server.gui
        self.tempo = gui.add_number(TEMPO_LABEL, initial_value=float(score["tempo"]), step=0.05)
        self.tempo.on_update(lambda _: self._show(self.live.set_tempo(self.tempo.value)))
        self.cells: dict[tuple[str, int], Any] = {}
        bar = max(len(b) for p, b in score.items() if p in PARTS)
        with gui.add_folder("score (from the next bar)"):
            for part in PARTS:
                beats = score.get(part, ["rest"] * bar)
                for k in range(bar):
                    cell = gui.add_dropdown(f"{part} {k + 1}", options=live.choices(part),
                                            initial_value=beats[k])  # fmt: skip
                    cell.on_update(lambda _, p=part, k=k, c=cell:
                                   self._show(self.live.set_beat(p, k, c.value)))  # fmt: skip
                    self.cells[(part, k)] = cell
        self.status = gui.add_markdown("status: playing")
        self.hits = gui.add_markdown("hits: none yet")
        self._thread = threading.Thread(target=self._refresh, name="icub-cpg view", daemon=True)
        self._thread.start()

    @property
    def port(self) -> int:
        """The port the page is served on."""
        return int(self.server.get_port())

    def _show(self, why: str | None) -> None:
        if why:
            self.status.content = f"status: refused, still playing the last good score: {why}"
        else:
            self.status.content = "status: playing the new score from the next bar"

    def _refresh(self) -> None:
        period = 1.0 / VIEW_RATE_HZ
        while not self._stop.is_set():
            t0 = time.perf_counter()
            with self.live.lock:
                self.scene.update_from_mjdata(self.live.sim.data)
            st = self.live.state()
            last = ", ".join(f"{h.drum} ({h.part or '?'}) {h.time:.2f} s"
                             for h in st.hits[-LAST_HITS:])  # fmt: skip
            self.hits.content = f"hits: {len(st.hits)} in {st.time_s:.1f} s; last: {last or '-'}"
            self._stop.wait(max(0.0, period - (time.perf_counter() - t0)))

    def close(self) -> None:
        """Stop the view and the server."""
        self._stop.set()
        self._thread.join(timeout=2.0)
        self.server.stop()
