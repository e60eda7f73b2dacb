"""``icub-cpg crawl``: the closed-loop trot of the simulated iCub, measured."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from icub_cpg.cli.options import (
    DEFAULT_MODEL,
    UsageError,
    add_seed,
    hyphenated,
    integer,
    model,
    model_help,
    name,
    number,
    output_path,
)
from icub_cpg.cli.sim_commands import MAX_SLOPE_DEG

if TYPE_CHECKING:
    from icub_cpg.behaviors.crawl import Crawler, CrawlParams
    from icub_cpg.behaviors.episode import Episode


CRAWL_FLAGS = {"stance_s": "--stance-duration", "swing_s": "--swing-duration",
               "step_amplitude": "--step-amplitude", "turn": "--turn"}  # fmt: skip
"""``CrawlParams`` fields set by their own ``crawl`` option: field -> option."""


def params_from_args(args: argparse.Namespace) -> CrawlParams:
    """The ``CrawlParams`` the options ask for (a bad value: UsageError naming its option)."""
    from icub_cpg.behaviors.crawl import CrawlParams

    kw: dict[str, Any] = {"feedback": not args.no_feedback}
    for key, flag in CRAWL_FLAGS.items():
        v = getattr(args, flag.removeprefix("--").replace("-", "_"))
        if v is not None:
            kw[key] = v
    try:
        return CrawlParams(**kw)
    except ValueError as exc:  # CrawlParams names the field first: "stance_s: expected ..."
        name, _, why = str(exc).partition(":")
        if name not in CRAWL_FLAGS:
            raise  # not one of the options: a bug
        raise UsageError(f"{CRAWL_FLAGS[name]}:{why}") from None


CHANGE_NAMES = {"stance": "stance_s", "swing": "swing_s", "step": "step_amplitude",
                "turn": "turn"}  # fmt: skip
"""Short names ``--change`` accepts (any ``CrawlParams`` field name works too)."""


def parse_changes(
    specs: Sequence[str], duration: float, params: CrawlParams
) -> list[tuple[float, dict[str, Any]]]:
    """``--change T:NAME=VALUE[,NAME=VALUE...]`` -> ``(t, {field: value})``, checked against
    the parameters they would produce (bad input raises UsageError naming ``--change``)."""
    from icub_cpg.behaviors.crawl import changed

    out: list[tuple[float, dict[str, Any]]] = []
    current = params
    for spec in specs:
        when, sep, rest = spec.partition(":")
        try:
            t = float(when)
        except ValueError:
            t = math.nan
        if not sep or not rest or not math.isfinite(t) or not 0.0 < t < duration:
            raise UsageError(f"--change: expected T:NAME=VALUE with 0 < T < {duration:g} s "
                             f"(e.g. 10:stance=0.8), got {spec!r}")  # fmt: skip
        kw: dict[str, Any] = {}
        for item in rest.split(","):
            name, eq, value = item.partition("=")
            name = CHANGE_NAMES.get(name.strip(), name.strip())
            try:
                if not eq:
                    raise ValueError
                if isinstance(getattr(params, name, None), bool):
                    word = value.strip().lower()
                    if word not in ("true", "false", "1", "0", "yes", "no"):
                        raise ValueError
                    kw[name] = word in ("true", "1", "yes")
                else:
                    kw[name] = float(value)
            except ValueError:
                msg = f"--change: expected NAME=VALUE, got {item!r} in {spec!r}"
                raise UsageError(msg) from None
        try:
            current = changed(current, **kw)
        except ValueError as exc:  # the field's own check, naming the field
            raise UsageError(f"--change {spec!r}: {exc}") from None
        out.append((t, kw))
    return out


def cmd_crawl(args: argparse.Namespace) -> dict[str, Any]:
    """Run ``icub-cpg crawl``: its JSON result."""
    from icub_cpg.sim.worlds import Flat, Slope

    params = params_from_args(args)
    changes = parse_changes(args.change or [], args.duration, params)
    video = output_path("--video", args.video, (".mp4",))
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    log = output_path("--log", args.log, (".npz", ".csv"))
    world = Slope(args.slope) if args.slope else Flat()
    from icub_cpg.runs.crawl import crawl_once, summary

    rec, crawler = crawl_once(params, args.duration, world=world, model=args.model,
                              seed=args.seed, randomize=args.randomize,
                              push_ns=args.push, touch_fault=args.touch_fault, video=video,
                              progress=None if args.json else "crawl",
                              changes=changes)  # fmt: skip
    result = summary(rec)
    if log is not None:
        write_log(log, rec, crawler)
        print(f"wrote {log}", file=sys.stderr)
    if plot is not None:
        from icub_cpg.analysis.gait_plots import crawl_figure

        crawl_figure(rec.arrays(), crawler.log, result).savefig(plot, dpi=110)
        print(f"wrote {plot}", file=sys.stderr)
    return result


def write_log(path: Path, rec: Episode, crawler: Crawler) -> None:
    """Trajectories to .npz (all arrays) or .csv (time, base, touch, joint targets and angles)."""
    from icub_cpg.robot.icub import JOINT_NAMES

    a = rec.arrays()
    osc = {f"osc_{k}": np.array(v) for k, v in crawler.log.items() if k != "t"}
    if path.suffix.lower() == ".npz":
        np.savez_compressed(path, joint_names=np.array(JOINT_NAMES), **a, **osc)
        return
    cols = ["t", "x", "y", "z", "qw", "qx", "qy", "qz", "touch_left_arm", "touch_right_arm",
            "touch_left_leg", "touch_right_leg"]  # fmt: skip
    cols += [f"q_{j}" for j in JOINT_NAMES] + [f"target_{j}" for j in JOINT_NAMES]
    data = np.column_stack([a["t"], a["base_pos"], a["base_quat"], a["touch"], a["q"], a["target"]])
    np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="", fmt="%.6g")


MAX_PUSH_NS = 100.0
"""Largest ``--push`` impulse (N s) either way."""


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``crawl`` command."""
    from icub_cpg.behaviors.crawl import CrawlParams
    from icub_cpg.robot.icub import LIMBS

    d = CrawlParams()
    p = sub.add_parser("crawl", help="crawl on all fours with the closed-loop trot (seed Sec. 4)")
    p.add_argument("--duration", type=number(0, 3600, "s", open_lo=True), default=20.0,
                   help="simulated seconds, more than 0 to 3600 (default 20)")  # fmt: skip
    p.add_argument("--stance-duration", type=float,
                   help=f"stance duration in s, 0.2 to 5 (default {d.stance_s:g})")  # fmt: skip
    p.add_argument("--swing-duration", type=float,
                   help=f"swing duration in s, 0.15 to 2 (default {d.swing_s:g})")  # fmt: skip
    p.add_argument("--step-amplitude", type=float,
                   help=f"hip pitch amplitude in rad, 0 to 0.45 "
                        f"(default {d.step_amplitude:g})")  # fmt: skip
    p.add_argument(
        "--turn",
        type=float,
        help=f"turning input, -1 to 1, positive turns left: 0 straight, 1 the "
        f"hardest turn (the inner side steps backwards) (default {d.turn:g})",
    )
    p.add_argument("--slope", type=number(-MAX_SLOPE_DEG, MAX_SLOPE_DEG, "deg"), default=0.0,
                   help=f"floor slope in deg, -{MAX_SLOPE_DEG:g} to {MAX_SLOPE_DEG:g}, "
                        "uphill > 0 (default 0)")  # fmt: skip
    p.add_argument("--no-feedback", action="store_true", help="open loop: no touch feedback")
    p.add_argument("--model", type=model, default=DEFAULT_MODEL, help=model_help())
    add_seed(p)
    p.add_argument("--randomize", metavar="SEED", type=integer(0, 2**32 - 1),
                   help="run on randomized physics drawn from SEED, 0 to 4294967295: friction "
                        "x0.5-1.5, link masses x0.9-1.1, servo gains x0.8-1.2, joint damping "
                        "x0.7-1.3, touch noise 5 %% + 2 N, command delay 0-20 ms; the JSON "
                        "reports the draw under physics (default: nominal physics)")  # fmt: skip
    p.add_argument("--push", type=number(-MAX_PUSH_NS, MAX_PUSH_NS, "N s"), default=0.0,
                   help=f"sideways impulse on the chest at mid-run, N s, -{MAX_PUSH_NS:g} to "
                        f"{MAX_PUSH_NS:g}: positive pushes the robot to its left (world +y), "
                        "negative to its right (default 0: none)")  # fmt: skip
    p.add_argument("--touch-fault", metavar="LIMB", type=name(LIMBS),
                   help=f"this limb's touch sensor reads no contact: {hyphenated(LIMBS)} "
                        "(default: none)")  # fmt: skip
    p.add_argument("--change", action="append", metavar="T:NAME=VALUE",
                   help="change a parameter while crawling, T s after the start (repeatable; "
                        "NAME: stance, swing, step, turn or a CrawlParams field), "
                        "e.g. 10:stance=0.8")  # fmt: skip
    p.add_argument("--video", help="write an MP4 of the run (.mp4)")
    p.add_argument("--plot", help="write the gait figure (.png, .pdf or .svg)")
    p.add_argument("--log", help="write the trajectories (.npz or .csv)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_crawl, emits=True)
