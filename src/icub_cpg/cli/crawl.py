"""``icub-cpg crawl``: the closed-loop trot of the simulated iCub, measured."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from icub_cpg.behaviors.crawl import Crawler
    from icub_cpg.behaviors.episode import Episode


def params_from_args(args: argparse.Namespace) -> Any:
    from icub_cpg.behaviors.crawl import CrawlParams

    kw: dict[str, Any] = {"feedback": not args.no_feedback}
    for flag, key in (("stance_duration", "stance_s"), ("swing_duration", "swing_s"),
                      ("step_amplitude", "step_amplitude"), ("turn", "turn")):  # fmt: skip
        v = getattr(args, flag)
        if v is not None:
            kw[key] = v
    try:
        return CrawlParams(**kw)
    except ValueError as exc:
        name = str(exc).split(":", 1)[0]
        flag = {"stance_s": "--stance-duration", "swing_s": "--swing-duration",
                "step_amplitude": "--step-amplitude", "turn": "--turn"}.get(name, name)  # fmt: skip
        raise ValueError(f"{flag}:{str(exc).split(':', 1)[1]}") from None


CHANGE_NAMES = {"stance": "stance_s", "swing": "swing_s", "step": "step_amplitude",
                "turn": "turn"}  # fmt: skip
"""Short names ``--change`` accepts (any ``CrawlParams`` field name works too)."""


def parse_changes(
    specs: Sequence[str], duration: float, params: Any
) -> list[tuple[float, dict[str, Any]]]:
    """``--change T:NAME=VALUE[,NAME=VALUE...]`` -> ``(t, {field: value})``, checked against
    the parameters they would produce (bad input raises ValueError naming ``--change``)."""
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
            raise ValueError(f"--change: expected T:NAME=VALUE with 0 < T < {duration:g} s "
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
                raise ValueError(msg) from None
        try:
            current = changed(current, **kw)
        except ValueError as exc:
            raise ValueError(f"--change {spec!r}: {exc}") from None
        out.append((t, kw))
    return out


def cmd_crawl(args: argparse.Namespace) -> dict[str, Any]:
    from icub_cpg.robot.icub import LIMBS
    from icub_cpg.sim.worlds import Flat, Slope

    if not 0 < args.duration <= 3600:
        raise ValueError(f"--duration: expected 0 to 3600 s, got {args.duration!r}")
    if args.touch_fault is not None and args.touch_fault not in LIMBS:
        raise ValueError(
            f"--touch-fault: expected one of {', '.join(LIMBS)}, got {args.touch_fault!r}"
        )
    if not math.isfinite(args.push) or abs(args.push) > 100:
        raise ValueError(f"--push: expected an impulse within +-100 N s, got {args.push!r}")
    params = params_from_args(args)
    changes = parse_changes(args.change or [], args.duration, params)
    from icub_cpg.cli.sim_commands import output_path

    video = output_path("--video", args.video, (".mp4",))
    plot = output_path("--plot", args.plot, (".png", ".pdf", ".svg"))
    log = output_path("--log", args.log, (".npz", ".csv"))
    world = Slope(args.slope) if args.slope else Flat()
    from icub_cpg.runs.crawl import crawl_once, summary

    rec, crawler = crawl_once(params, args.duration, world=world, model=args.model, seed=args.seed,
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


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``crawl`` command."""
    from icub_cpg.behaviors.crawl import CrawlParams

    d = CrawlParams()
    p = sub.add_parser("crawl", help="crawl on all fours with the closed-loop trot (seed Sec. 4)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated seconds (default 20)")
    p.add_argument("--stance-duration", type=float,
                   help=f"stance duration in s (default {d.stance_s:g})")  # fmt: skip
    p.add_argument("--swing-duration", type=float,
                   help=f"swing duration in s (default {d.swing_s:g})")  # fmt: skip
    p.add_argument("--step-amplitude", type=float,
                   help=f"hip pitch amplitude in rad (default {d.step_amplitude:g})")  # fmt: skip
    p.add_argument("--turn", type=float, help="turning input in rad, positive turns left")
    p.add_argument("--slope", type=float, default=0.0, help="floor slope in degrees (uphill > 0)")
    p.add_argument("--no-feedback", action="store_true", help="open loop: no touch feedback")
    p.add_argument("--model", default="iCubGazeboV2_5", help="icub-models robot name")
    p.add_argument("--seed", type=int, default=0, help="start-posture noise seed")
    p.add_argument("--push", type=float, default=0.0, help="lateral impulse at mid-run, N s")
    p.add_argument("--touch-fault", metavar="LIMB", help="this limb's touch reads no contact")
    p.add_argument("--change", action="append", metavar="T:NAME=VALUE",
                   help="change a parameter while crawling, T s after the start (repeatable; "
                        "NAME: stance, swing, step, turn or a CrawlParams field), "
                        "e.g. 10:stance=0.8")  # fmt: skip
    p.add_argument("--video", help="write an MP4 of the run")
    p.add_argument("--plot", help="write the gait figure (.png/.pdf/.svg)")
    p.add_argument("--log", help="write the trajectories (.npz or .csv)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_crawl, emits=True)
