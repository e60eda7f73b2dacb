"""A posture transition on its tuning runs: start seeds 4-19 on nominal physics and on tuning
draws 0-47 (seed 4+i with draw i, 16+i and 32+i), or with FRICTION the first 32 tuning draws
whose floor friction factor is at least that (start seed i mod 20 with the i-th), where the
transitions failed (the feet and knees grip the floor).  Prints the failing runs (seed, draw,
success, fell, self-contact peak N, failure) and the counts.

    PYTHONPATH=src .venv/bin/python experiments/transition_tuning.py FROM TO [FRICTION]

FROM/TO: ``all_fours`` and ``sitting``.  The held-out report is ``transition_report.py``.
"""

from __future__ import annotations

import statistics
import sys

from icub_cpg.runs.sweep import run_many


def job(a: tuple[str, str, int, int | None]) -> tuple:
    """One run: (from, to, start seed, physics draw or None)."""
    from icub_cpg.runs import transition as T

    start, end, seed, draw = a
    d = T.summary(T.transition_once(start, end, seed=seed, randomize=draw))
    return (seed, draw, d["success"], d["fell"], round(d["self_collision_peak_n"]),
            d["failure"])  # fmt: skip


if __name__ == "__main__":
    start, end = sys.argv[1], sys.argv[2]
    if len(sys.argv) > 3:
        sys.path.insert(0, "experiments")
        from scenario_tuning import grippy_draws

        runs = [(i % 20, d) for i, d in enumerate(grippy_draws(32, float(sys.argv[3])))]
    else:
        seeds = range(4, 20)
        runs = [(s, None) for s in seeds] + [(s, k * 16 + s - 4) for k in range(3) for s in seeds]
    rows = run_many([(start, end, s, d) for s, d in runs], job, workers=2, label="transition")
    for r in rows:
        if not r[2]:
            print(r)
    nominal = [r for r in rows if r[1] is None]
    drawn = [r for r in rows if r[1] is not None]
    print(f"nominal {sum(r[2] for r in nominal)}/{len(nominal)}, randomized "
          f"{sum(r[2] for r in drawn)}/{len(drawn)}, fell {sum(r[3] for r in rows)}, "
          f"self-contact peak median {statistics.median(r[4] for r in rows)} N, "
          f"max {max(r[4] for r in rows)} N")  # fmt: skip
