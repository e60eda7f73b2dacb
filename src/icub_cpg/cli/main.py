"""The ``icub-cpg`` command line.

Every run command accepts ``--json`` and then prints exactly one strict JSON object on stdout
(no NaN or infinity: a value that cannot be measured is null, and a ``warnings`` list, present
only then, says why); progress and logs go to stderr.  Exit status: 0 done; 2 bad user input
(one line on stderr naming the option or field), or no command given (the usage on stderr);
130 interrupted by Ctrl-C (one line; a video being written is finished and kept); 1 an
internal error, which is a bug (its traceback is printed).
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Sequence
from typing import Any, NoReturn

from icub_cpg.analysis.records import strict_json
from icub_cpg.cli.options import UsageError, integer, output_path

__all__ = ["UsageError", "build_parser", "main", "strict_json"]


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        # "argument --slope: expected ..." -> "--slope: expected ..."
        sys.stderr.write(f"{self.prog}: error: {message.removeprefix('argument ')}\n")
        raise SystemExit(2)


def _emit(result: dict[str, Any], as_json: bool) -> None:
    if as_json:
        sys.stdout.write(strict_json(result) + "\n")
        return
    for k, v in result.items():
        if k == "warnings":
            for w in v or ():
                sys.stdout.write(f"warning: {w}\n")
            continue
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


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("icub-cpg")
    except PackageNotFoundError:  # run from a source tree that is not installed
        from icub_cpg import __version__

        return __version__


def build_parser() -> argparse.ArgumentParser:
    """The parser of every ``icub-cpg`` command."""
    from icub_cpg.analysis.figures import FIGURES
    from icub_cpg.runs.figures import SIM_FIGURES

    p = _Parser(
        prog="icub-cpg",
        description="CPG control of the iCub (RobotCub D3.8).",
        epilog="Run 'icub-cpg COMMAND --help' for a command's options.  Exit status: 0 done, "
        "2 bad input or no command, 130 interrupted (Ctrl-C), 1 an internal error (a bug).",
    )
    p.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    f = sub.add_parser("figure", help="draw one of the seed's figures from real runs")
    f.add_argument("name", metavar="NAME", help=f"one of: {', '.join((*FIGURES, *SIM_FIGURES))}")
    f.add_argument("--out", required=True, help="output image (.png, .pdf or .svg)")
    f.add_argument("--dpi", type=integer(10, 1200), default=120,
                   help="resolution, dots per inch, 10 to 1200 (default 120)")  # fmt: skip
    f.set_defaults(func=cmd_figure)

    b = sub.add_parser("bench", help="measure the speed of the CPG and the simulation")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--batch", type=integer(1, 1_000_000), default=1024,
                   help="networks in the batch benchmark, 1 to 1000000 (default 1024)")  # fmt: skip
    b.set_defaults(func=cmd_bench)

    from icub_cpg.cli import crawl, drum, gui, reach, scenario, search, sim_commands, transition

    sim_commands.register(sub)
    crawl.register(sub)
    transition.register(sub)
    drum.register(sub)
    reach.register(sub)
    scenario.register(sub)
    search.register(sub)
    gui.register(sub)
    return p


def _finish_videos() -> list[str]:
    """Finish any video still being written; what to say about each."""
    render = sys.modules.get("icub_cpg.sim.render")  # (not imported: no video was started)
    if render is None:
        return []
    return [f"kept {path} ({frames} frames)" for path, frames in render.finish_videos()]


def _finish_videos_uninterrupted() -> list[str]:
    """:func:`_finish_videos` with Ctrl-C ignored meanwhile (a second one must not cut them)."""
    if threading.current_thread() is not threading.main_thread():
        return _finish_videos()
    before = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        return _finish_videos()
    finally:
        signal.signal(signal.SIGINT, before)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``icub-cpg`` command; returns the exit status."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version (0) or a bad option (2, already reported)
        return exc.code if isinstance(exc.code, int) else 2
    except KeyboardInterrupt:
        sys.stderr.write("icub-cpg: interrupted\n")
        return 130
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        if getattr(args, "emits", False):  # a run command: one result object
            _emit(args.func(args), args.json)
            return 0
        return int(args.func(args))
    except UsageError as exc:
        sys.stderr.write(f"icub-cpg {args.command}: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        kept = _finish_videos_uninterrupted()
        sys.stderr.write(f"icub-cpg {args.command}: interrupted{'; ' if kept else ''}"
                         f"{', '.join(kept)}\n")  # fmt: skip
        return 130
    except BaseException:
        _finish_videos()  # keep what was recorded before the failure
        raise


if __name__ == "__main__":
    raise SystemExit(main())
