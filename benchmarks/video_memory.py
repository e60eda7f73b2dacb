"""Peak memory of ``icub-cpg crawl --video`` for several durations, measured in one run.

    MUJOCO_GL=egl PYTHONPATH=src .venv/bin/python benchmarks/video_memory.py --durations 5 60

Each crawl runs in a fresh process, under a fresh wrapper process whose
``getrusage(RUSAGE_CHILDREN).ru_maxrss`` is the peak resident memory of the largest process in
the crawl's tree (the Python process; the encoder, ffmpeg, is its child).  Frames stream to the
encoder as they are rendered, so the peak should not grow with the duration.  A 640x480 frame
takes ~0.3 s to render on 2 cores here: 60 s of video is ~10 min of wall time.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

_WRAPPER = """
import resource, subprocess, sys
done = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
if done.returncode:
    sys.exit(done.stderr.decode()[-2000:])
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)  # KiB on Linux
"""


def peak_rss_mb(duration: float, video: Path) -> float:
    """Peak resident memory (MB) of one ``crawl --duration D --video`` run."""
    cli = [sys.executable, "-m", "icub_cpg.cli.main", "crawl", "--duration", f"{duration:g}",
           "--video", str(video), "--json"]  # fmt: skip
    out = subprocess.run([sys.executable, "-c", _WRAPPER, *cli], capture_output=True, text=True,
                         check=True)  # fmt: skip
    return int(out.stdout.strip()) / 1024.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--durations", type=float, nargs="+", default=[5.0, 60.0],
                        help="simulated seconds of each crawl (default 5 60)")  # fmt: skip
    args = parser.parse_args()
    result: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for d in args.durations:
            mb = peak_rss_mb(d, Path(tmp) / f"crawl_{d:g}.mp4")
            result[f"peak_rss_mb_{d:g}s"] = round(mb, 1)
            print(f"{d:g} s: peak RSS {mb:.1f} MB", file=sys.stderr)
    first, last = args.durations[0], args.durations[-1]
    result["ratio"] = round(result[f"peak_rss_mb_{last:g}s"] / result[f"peak_rss_mb_{first:g}s"], 3)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
