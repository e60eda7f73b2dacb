"""Hash the trajectories of a fixed set of runs, to check that a refactor changed no behaviour.

    .venv/bin/python experiments/regression_hashes.py --out before.json
    (change the code)
    .venv/bin/python experiments/regression_hashes.py --compare before.json

Every run goes through the command line (the stable contract), in a fresh process of this
interpreter (so ``PYTHONPATH=src`` in a work tree hashes that tree's code).  Crawls are hashed
on every array of their ``--log`` (time, touch, base pose, joint angles and targets, oscillator
states); drumming and postures on their JSON result less the wall-time keys.  The hashes hold
on one machine and one set of installed packages, not across them.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

CRAWLS: dict[str, list[str]] = {
    "default": ["--duration", "12"],
    "seed3": ["--duration", "12", "--seed", "3"],
    "slope8": ["--duration", "12", "--slope", "8", "--seed", "1"],
    "downhill": ["--duration", "8", "--slope", "-8", "--seed", "2"],
    "push": ["--duration", "12", "--push", "3", "--seed", "4"],
    "open_loop": ["--duration", "8", "--no-feedback", "--seed", "5"],
    "turn": ["--duration", "12", "--turn", "0.3", "--seed", "6"],
    "fault": ["--duration", "8", "--touch-fault", "left_leg", "--seed", "7"],
    "change": ["--duration", "12", "--change", "5:stance=0.8", "--change", "9:stance=1.1"],
    "fast": ["--duration", "8", "--stance-duration", "0.8", "--seed", "8"],
}
"""Crawl runs: name -> ``icub-cpg crawl`` arguments."""

JSON_RUNS: dict[str, list[str]] = {
    "drum_basic": ["drum", "--score", "examples/scores/basic.yaml", "--duration", "8"],
    "drum_moving": [
        "drum",
        "--score",
        "examples/scores/issue.yaml",
        "--duration",
        "8",
        "--moving-drums",
    ],
    "pose_all_fours": ["pose", "all_fours", "--duration", "2"],
    "pose_sitting": ["pose", "sitting", "--duration", "2"],
}
"""Other runs: name -> ``icub-cpg`` arguments; their JSON result is hashed."""

WALL_KEYS = {"realtime_factor", "controller_share", "wall_s"}


def _cli(args: list[str], env: dict[str, str]) -> str:
    cmd = [sys.executable, "-m", "icub_cpg.cli.main", *args]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed ({done.returncode}):\n{done.stderr[-2000:]}")
    return done.stdout


def _hash_arrays(path: Path) -> str:
    h = hashlib.sha256()
    with np.load(path) as data:
        for key in sorted(data.files):
            if key == "joint_names":
                continue
            h.update(key.encode())
            h.update(np.ascontiguousarray(data[key]).tobytes())
    return h.hexdigest()[:16]


def _strip(obj: object) -> object:
    if isinstance(obj, dict):
        return {k: _strip(v) for k, v in obj.items() if k not in WALL_KEYS}
    if isinstance(obj, list):
        return [_strip(v) for v in obj]
    return obj


def hashes(only: list[str] | None = None) -> dict[str, str]:
    """Run every case (or those named in ``only``) and hash what it produced."""
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    out: dict[str, str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in CRAWLS.items():
            if only and name not in only:
                continue
            log = Path(tmp) / f"{name}.npz"
            _cli(["crawl", *args, "--log", str(log), "--json"], env)
            out[name] = _hash_arrays(log)
            print(f"{name}: {out[name]}", file=sys.stderr)
        for name, args in JSON_RUNS.items():
            if only and name not in only:
                continue
            result = _strip(json.loads(_cli([*args, "--json"], env)))
            text = json.dumps(result, sort_keys=True)
            out[name] = hashlib.sha256(text.encode()).hexdigest()[:16]
            print(f"{name}: {out[name]}", file=sys.stderr)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--out", help="write the hashes to this JSON file")
    ap.add_argument("--compare", help="compare with the hashes in this JSON file")
    ap.add_argument("--only", nargs="*", help="run only these cases")
    args = ap.parse_args()
    got = hashes(args.only)
    if args.out:
        Path(args.out).write_text(json.dumps(got, indent=1) + "\n")
    if args.compare:
        want = json.loads(Path(args.compare).read_text())
        diff = [k for k in got if want.get(k) != got[k]]
        for k in got:
            print(f"{k:16s} {'same' if k not in diff else 'DIFFERENT'}")
        return 1 if diff else 0
    print(json.dumps(got, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
