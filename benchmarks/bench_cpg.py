"""CPG step cost for several batch sizes: numba kernel vs the plain-numpy twin, one run."""

from __future__ import annotations

import argparse
import json

from icub_cpg.bench import bench_cpg


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--batch", type=int, nargs="+", default=[64, 256, 1024, 4096])
    args = parser.parse_args()
    for b in args.batch:
        print(json.dumps({"batch": b, **bench_cpg(batch=b)}))


if __name__ == "__main__":
    main()
