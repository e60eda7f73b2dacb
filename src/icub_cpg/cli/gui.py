"""``icub-cpg gui``: the browser GUI (:mod:`icub_cpg.gui.page`) on a running session."""

from __future__ import annotations

import argparse
import sys
import time

from icub_cpg.cli.options import UsageError, add_seed, integer, number, output_path

WORLDS = ("drums", "flat", "room")
"""The worlds the issue names; only ``drums`` has a page yet."""


def cmd_gui(args: argparse.Namespace) -> int:
    from icub_cpg.gui.browser import screenshot
    from icub_cpg.gui.page import DrumPage, is_loopback

    if args.world != "drums":
        raise UsageError(f"--world {args.world}: no page yet (only 'drums'; issue 19)")
    shot = output_path("--screenshot", args.screenshot, (".png",))
    if not is_loopback(args.host):
        print(f"icub-cpg gui: warning: serving on {args.host}, reachable from other machines; "
              "the page can change what the robot does", file=sys.stderr)  # fmt: skip
    from icub_cpg.runs.live import LiveDrums

    live = LiveDrums(seed=args.seed, vision=not args.no_vision)
    page = DrumPage(live, host=args.host, port=args.port)
    live.start()
    url = f"http://{'127.0.0.1' if args.host in ('0.0.0.0', '::') else args.host}:{page.port}"
    print(f"icub-cpg gui: {url} (Ctrl-C stops it)", file=sys.stderr)
    try:
        if shot is not None:
            screenshot(url, str(shot), args.wait)
            print(f"wrote {shot}", file=sys.stderr)
            return 0
        while True:
            time.sleep(0.5)
    finally:
        page.close()
        live.stop()


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``gui`` command."""
    p = sub.add_parser("gui", help="a browser page: the robot live, its score changed as it plays")
    p.add_argument("--world", choices=WORLDS, default="drums",
                   help="the world (default drums; flat and room have no page yet)")  # fmt: skip
    p.add_argument("--host", default="127.0.0.1",
                   help="address to serve on (default 127.0.0.1: this machine only)")  # fmt: skip
    p.add_argument("--port", type=integer(0, 65535), default=8080,
                   help="port, 0 to 65535 (0: any free one; default 8080)")  # fmt: skip
    p.add_argument("--no-vision", action="store_true", help="nominal drum positions, no eyes")
    p.add_argument("--screenshot", metavar="F",
                   help="open the page in Chromium, save it as F (.png) and stop")  # fmt: skip
    p.add_argument("--wait", type=number(0, 60, "s"), default=4.0,
                   help="with --screenshot: seconds of playing before it (default 4)")  # fmt: skip
    add_seed(p)
    p.set_defaults(func=cmd_gui)
