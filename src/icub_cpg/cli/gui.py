"""``icub-cpg gui``: the browser GUI (:mod:`icub_cpg.gui.page`) on a running session."""

from __future__ import annotations

import argparse
import sys
import time

from icub_cpg.cli.options import (
    UsageError,
    add_seed,
    integer,
    number,
    output_path,
    room_layout,
)

WORLDS = ("drums", "flat", "room")
"""The worlds a page is served for: the drum stand, a flat floor, a room with a toy."""


def _session(args: argparse.Namespace):
    """The session ``args`` ask for, and its page class."""
    from icub_cpg.gui.page import CrawlPage, DrumPage

    if args.world == "drums":
        for flag, value in (("--layout", args.layout), ("--random-layout", args.random_layout),
                            ("--randomize", args.randomize)):  # fmt: skip
            if value is not None:
                raise UsageError(f"{flag}: only with --world flat or room")
        from icub_cpg.runs.live import LiveDrums

        return LiveDrums(seed=args.seed, vision=not args.no_vision), DrumPage
    if args.no_vision:
        raise UsageError("--no-vision: only with --world drums")
    layout = None
    if args.world == "room":
        layout = room_layout(args.layout, args.random_layout, default_seed=0)
    elif args.layout is not None or args.random_layout is not None:
        raise UsageError("--layout / --random-layout: only with --world room")
    from icub_cpg.runs.live_crawl import LiveCrawl

    start = args.start.replace("-", "_")
    return LiveCrawl(layout, start=start, seed=args.seed, randomize=args.randomize), CrawlPage


def cmd_gui(args: argparse.Namespace) -> int:
    from icub_cpg.gui.browser import screenshot
    from icub_cpg.gui.page import is_loopback

    shot = output_path("--screenshot", args.screenshot, (".png",))
    if args.click and shot is None:
        raise UsageError("--click: only with --screenshot")
    if args.start is not None and args.world != "flat":
        raise UsageError("--start: only with --world flat (a room's robot starts sitting)")
    args.start = args.start or "all-fours"
    live, page_class = _session(args)
    if not is_loopback(args.host):
        print(f"icub-cpg gui: warning: serving on {args.host}, reachable from other machines; "
              "the page can change what the robot does", file=sys.stderr)  # fmt: skip
    page = page_class(live, host=args.host, port=args.port)
    unknown = [b for b in args.click or () if b not in page.buttons]
    if unknown:
        page.close()
        live.stop()
        raise UsageError(f"--click {unknown[0]}: no such button (the page has: "
                         f"{', '.join(page.buttons)})")  # fmt: skip
    live.start()
    url = f"http://{'127.0.0.1' if args.host in ('0.0.0.0', '::') else args.host}:{page.port}"
    print(f"icub-cpg gui: {url} (Ctrl-C stops it)", file=sys.stderr)
    try:
        if shot is not None:
            screenshot(url, str(shot), args.wait, args.click or ())
            print(f"wrote {shot}", file=sys.stderr)
            return 0
        while True:
            time.sleep(0.5)
    finally:
        page.close()
        live.stop()


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``gui`` command."""
    p = sub.add_parser("gui", help="a browser page: the robot live, changed as it runs")
    p.add_argument("--world", choices=WORLDS, default="drums",
                   help="drums (the drummer; default), flat (crawling on a flat floor) or room "
                        "(crawling, with a toy and obstacles: the scenario)")  # fmt: skip
    p.add_argument("--layout", metavar="FILE",
                   help="with --world room: a room layout (YAML, docs/scenario.md)")  # fmt: skip
    p.add_argument("--random-layout", metavar="SEED", type=integer(0, 2**32 - 1),
                   help="with --world room: a random room from SEED (default: room 0)")  # fmt: skip
    p.add_argument("--start", choices=("all-fours", "sitting"), default=None,
                   help="with --world flat: the posture it starts in (default all-fours; "
                        "a room's robot starts sitting)")  # fmt: skip
    p.add_argument("--randomize", metavar="SEED", type=integer(0, 2**32 - 1),
                   help="with --world flat or room: physics randomized from SEED")  # fmt: skip
    p.add_argument("--host", default="127.0.0.1",
                   help="address to serve on (default 127.0.0.1: this machine only)")  # fmt: skip
    p.add_argument("--port", type=integer(0, 65535), default=8080,
                   help="port, 0 to 65535 (0: any free one; default 8080)")  # fmt: skip
    p.add_argument("--no-vision", action="store_true",
                   help="with --world drums: nominal drum positions, no eyes")  # fmt: skip
    p.add_argument("--screenshot", metavar="F",
                   help="open the page in Chromium, save it as F (.png) and stop")  # fmt: skip
    p.add_argument("--click", metavar="BUTTON", action="append",
                   help="with --screenshot: click it first (repeatable; e.g. start)")  # fmt: skip
    p.add_argument("--wait", type=number(0, 60, "s"), default=4.0,
                   help="with --screenshot: seconds of running before it (default 4)")  # fmt: skip
    add_seed(p)
    p.set_defaults(func=cmd_gui)
