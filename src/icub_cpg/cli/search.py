"""``icub-cpg search``: a seeded random search of the crawl defaults and the all-fours posture."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from icub_cpg.cli.options import UsageError, add_seed, integer, number, output_path
from icub_cpg.cli.options import scheduler_address as address

DESCRIPTION = """\
A local random search, on Dask, over the crawl parameters and the all-fours posture
(runs.search.SPACE).  Round 0 crawls the current defaults and CANDIDATES-1 Gaussian steps
around them (SCALE x each range, clipped, 3 decimals); each later round takes CANDIDATES
steps around the best candidate so far.  Every candidate crawls K1 x K2 runs: the first K1
draws of randomized physics (--physics-seeds) from runs.seeds.TUNING_PHYSICS_SEEDS, each
with the first K2 start seeds (--seeds) of runs.seeds.TUNING_SEEDS, DURATION s on the flat
floor; held-out seeds are never used.  Probes on nominal physics, each on the first K tuning
start seeds, are added on request: --drift-seeds K (DURATION s with the heading hold off),
--slope-seeds K (20 s up an 8 deg slope), --stance-probe (20 s at stance 0.8 and 1.2 s),
--open-loop-probe (the drift crawls again without touch feedback).  Its
objective (runs.search.objective, higher is better): per run 0 if it fell, else
min(speed/0.1 m/s, 1.2) - min(|heading change|/30 deg, 2) - 4 x (worse diagonal gap - 0.1
cycle, if positive); averaged over the randomized runs, minus the share of all runs that fell,
minus 0.5 x the slowest surviving run's shortfall below 0.08 m/s as a share of it, minus 0.25
x the share whose hands do not lead; the probes cost up to 0.5 each: drift above 10 deg/min,
slope runs scoring below 1, a stance-1.2 s speed above 0.8 of the stance-0.8 s one, a
touch-measured stance at 1.2 s below 1.25 times that at 0.8 s, feedback crawls 20 % shorter
than open-loop ones.
Every candidate is appended to --out as one JSON line when its round ends (an interrupted
search keeps its finished rounds).  The same options give the same candidates and scores.
--write puts the best candidate into the package's data files (crawl_params.yaml,
postures.yaml) with a provenance entry naming this command, the seeds, the date, the
objective and the commit.
"""
EPILOG = """\
Example: icub-cpg search --out search.jsonl (the defaults: 3 rounds x 16 candidates x 4
runs = 192 crawls of 30 s, a few minutes on 2 cores); add --write to make the best candidate
the package's defaults, --scheduler tcp://HOST:PORT to run on a bigger cluster.  Ctrl-C
stops it (exit 130); the rounds already finished stay in --out.
"""


def cmd_search(args: argparse.Namespace) -> dict[str, Any]:
    """Run ``icub-cpg search``: its JSON result."""
    from icub_cpg.runs.search import Screen, data_directory, search

    out = output_path("--out", args.out, (".jsonl",))
    assert out is not None  # (required)
    if args.write:
        for name in ("crawl_params.yaml", "postures.yaml"):
            path = data_directory() / name
            if not os.access(path, os.W_OK):
                raise UsageError(f"--write: the package's {path} is not writable")
    if args.scheduler:
        _reach(args.scheduler)
    if args.open_loop_probe and not args.drift_seeds:
        raise UsageError("--open-loop-probe: compares with the drift probe; give --drift-seeds "
                         "K (1 or more)")  # fmt: skip
    screen = Screen.first(args.physics_seeds, args.seeds, args.duration, args.drift_seeds,
                          args.slope_seeds, args.stance_probe, args.open_loop_probe)  # fmt: skip
    print(f"searching {args.rounds} round(s) of {args.candidates} candidate(s), "
          f"{len(screen)} run(s) each; candidates go to {out}",
          file=sys.stderr)  # fmt: skip
    result = search(out, screen, candidates=args.candidates, rounds=args.rounds,
                    scale=args.scale, seed=args.seed, workers=args.workers,
                    scheduler=args.scheduler, write=args.write,
                    log=lambda line: print(line, file=sys.stderr))  # fmt: skip
    for path in result.written:
        print(f"wrote {path}", file=sys.stderr)
    best = result.best
    return {
        "params": best["params"],
        "posture": best["posture"],
        "objective": best["objective"],
        "terms": best["terms"],
        "round": best["round"],
        "index": best["index"],
        "base_objective": result.base["objective"],
        "evaluations": result.evaluations,
        "runs": result.runs,
        "out": str(out),
        "written": bool(result.written),
        "warnings": list(result.warnings),
    }


def _reach(scheduler: str) -> None:
    """Refuse (``--scheduler``) a scheduler that does not answer within 10 s."""
    from distributed import Client

    try:
        Client(scheduler, timeout="10s").close()
    except OSError as exc:  # (TimeoutError is one)
        raise UsageError(f"--scheduler: no Dask scheduler answers at {scheduler} "
                         f"({type(exc).__name__})") from None  # fmt: skip


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``search`` command."""
    from icub_cpg.runs.seeds import TUNING_PHYSICS_SEEDS, TUNING_SEEDS

    p = sub.add_parser("search", help="random search of the crawl defaults and posture, on Dask",
                       description=DESCRIPTION, epilog=EPILOG)  # fmt: skip
    p.add_argument("--candidates", type=integer(1, 10_000), default=16,
                   help="candidates per round, 1 to 10000 (default 16)")  # fmt: skip
    p.add_argument("--rounds", type=integer(1, 1000), default=3,
                   help="rounds, 1 to 1000 (default 3)")  # fmt: skip
    p.add_argument("--scale", type=number(0, 1, open_lo=True), default=0.05,
                   help="step standard deviation as a share of each range, more than 0 to 1 "
                        "(default 0.05)")  # fmt: skip
    add_seed(p, "the search's steps")
    p.add_argument("--physics-seeds", metavar="K1", type=integer(1, len(TUNING_PHYSICS_SEEDS)),
                   default=4, help=f"draws of randomized physics per candidate (the first K1 of "
                   f"the tuning draws), 1 to {len(TUNING_PHYSICS_SEEDS)} (default 4)")  # fmt: skip
    p.add_argument("--seeds", metavar="K2", type=integer(1, len(TUNING_SEEDS)), default=1,
                   help=f"start seeds per draw (the first K2 tuning seeds), 1 to "
                        f"{len(TUNING_SEEDS)} (default 1)")  # fmt: skip
    p.add_argument("--duration", type=number(0, 3600, "s", open_lo=True), default=30.0,
                   help="simulated seconds per run, more than 0 to 3600 (default 30; gait "
                        "figures need more than 4)")  # fmt: skip
    p.add_argument("--drift-seeds", metavar="K3", type=integer(0, len(TUNING_SEEDS)), default=0,
                   help="probe: crawls on nominal physics with the heading hold off (the "
                        f"first K3 tuning start seeds), 0 to {len(TUNING_SEEDS)} "
                        "(default 0)")  # fmt: skip
    p.add_argument("--slope-seeds", metavar="K4", type=integer(0, len(TUNING_SEEDS)), default=0,
                   help="probe: 20 s crawls up an 8 deg slope (the first K4 tuning start "
                        f"seeds), 0 to {len(TUNING_SEEDS)} (default 0)")  # fmt: skip
    p.add_argument("--stance-probe", action="store_true",
                   help="probe: 20 s crawls at stance 0.8 s and 1.2 s (speed should fall with "
                        "stance, and the touch-measured stance rise)")  # fmt: skip
    p.add_argument("--open-loop-probe", action="store_true",
                   help="probe: the --drift-seeds crawls again without touch feedback (the "
                        "feedback should go at least as far; needs --drift-seeds)")  # fmt: skip
    p.add_argument("--out", required=True, metavar="FILE.jsonl",
                   help="JSON-lines file the candidates are appended to (required)")  # fmt: skip
    p.add_argument("--write", action="store_true",
                   help="write the best candidate into the package's crawl_params.yaml and "
                        "postures.yaml with a provenance entry (not when the current defaults "
                        "stay best)")  # fmt: skip
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", type=address,
                   help="a running Dask scheduler to use (default: a local cluster on "
                        "127.0.0.1 for this search)")  # fmt: skip
    p.add_argument("--workers", type=integer(1, 256), default=2,
                   help="processes of the local cluster, 1 to 256 (default 2; unused with "
                        "--scheduler)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_search, emits=True)
