"""The ``icub-cpg`` command line.

Every run command accepts ``--json`` and then prints exactly one JSON object on stdout
(progress and logs go to stderr).  Bad input exits with status 2 and a one-line error.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any, NoReturn


class UsageError(Exception):
    """Bad user input: reported on one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _plain(obj: Any) -> Any:
    """numpy scalars and arrays as plain Python values (for JSON)."""
    if hasattr(obj, "tolist"):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _emit(result: dict[str, Any], as_json: bool) -> None:
    if as_json:
        sys.stdout.write(json.dumps(result, default=_plain) + "\n")
        return
    for k, v in result.items():
        if isinstance(v, dict):
            v = ", ".join(
                f"{a}={b:.4g}" if isinstance(b, float) else f"{a}={b}" for a, b in v.items()
            )
        sys.stdout.write(f"{k}: {v:.4g}\n" if isinstance(v, float) else f"{k}: {v}\n")


def cmd_figure(args: argparse.Namespace) -> int:
    from icub_cpg.analysis.figures import FIGURES
    from icub_cpg.runs.figures import SIM_FIGURES

    known = (*FIGURES, *SIM_FIGURES)
    if args.name not in known:
        raise UsageError(f"NAME: unknown figure {args.name!r} (known: {', '.join(known)})")
    from icub_cpg.cli.sim_commands import output_path

    out = output_path("--out", args.out, (".png", ".pdf", ".svg"))
    if args.name in SIM_FIGURES:
        function, doing = SIM_FIGURES[args.name]
        print(f"{doing} ...", file=sys.stderr)
        fig = function()
    else:
        fig = FIGURES[args.name]()
    fig.savefig(out, dpi=args.dpi)
    print(f"wrote {out}", file=sys.stderr)
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from icub_cpg.bench import bench_cpg, bench_crawl, bench_physics

    print("benchmarking the CPG network (numba vs numpy) ...", file=sys.stderr)
    result: dict[str, Any] = bench_cpg(batch=args.batch)
    print("benchmarking the physics (all fours, held) ...", file=sys.stderr)
    result.update(bench_physics())
    print("benchmarking a full crawl (20 s) ...", file=sys.stderr)
    result.update(bench_crawl())
    _emit(result, args.json)
    return 0


def build_parser() -> argparse.ArgumentParser:
    from icub_cpg.analysis.figures import FIGURES
    from icub_cpg.runs.figures import SIM_FIGURES

    p = _Parser(prog="icub-cpg", description="CPG control of the iCub (RobotCub D3.8).")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    f = sub.add_parser("figure", help="draw one of the seed's figures from real runs")
    f.add_argument("name", metavar="NAME", help=f"one of: {', '.join((*FIGURES, *SIM_FIGURES))}")
    f.add_argument("--out", required=True, help="output image (.png, .pdf or .svg)")
    f.add_argument("--dpi", type=int, default=120)
    f.set_defaults(func=cmd_figure)

    b = sub.add_parser("bench", help="measure the speed of the CPG and the simulation")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--batch", type=int, default=1024, help="networks in the batch benchmark")
    b.set_defaults(func=cmd_bench)

    from icub_cpg.cli import crawl, drum, sim_commands

    sim_commands.register(sub)
    crawl.register(sub)
    drum.register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``icub-cpg`` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if getattr(args, "emits", False):  # a run command: one result object
            _emit(args.func(args), args.json)
            return 0
        return int(args.func(args))
    except (UsageError, ValueError) as exc:
        sys.stderr.write(f"icub-cpg {args.command}: error: {exc}\n")
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
