"""Which way each steering input turns the crawling iCub (the sign of the steering gains).

Crawls with ``turn = +0.3`` (left) for 30 s, seeds 0 and 1, with the default gains and with
each input alone at either sign; then 60 s straight ahead with both gains' signs flipped
(positive), to show what the heading hold does with the wrong sign.  Prints the heading
change (deg, positive = left) of each run.

    .venv/bin/python experiments/steering_sign.py
"""

from __future__ import annotations

from icub_cpg.behaviors.crawl import CrawlParams
from icub_cpg.runs.sweep import CrawlJob, run_many


def main() -> None:
    d = CrawlParams()
    roll, ratio = abs(d.turn_roll_gain), abs(d.turn_ratio_gain)
    cases = {
        "defaults (roll and ratio gains negative)": {},
        f"torso roll only, gain +{roll}": {"turn_roll_gain": roll, "turn_ratio_gain": 0.0},
        f"torso roll only, gain -{roll}": {"turn_roll_gain": -roll, "turn_ratio_gain": 0.0},
        f"step ratio only, gain +{ratio}": {"turn_roll_gain": 0.0, "turn_ratio_gain": ratio},
        f"step ratio only, gain -{ratio}": {"turn_roll_gain": 0.0, "turn_ratio_gain": -ratio},
    }
    jobs, labels = [], []
    for label, kw in cases.items():
        for seed in (0, 1):
            jobs.append(CrawlJob({**kw, "turn": 0.3}, seed, 30.0))
            labels.append(f"turn +0.3, {label}")
    flipped = {"turn_roll_gain": roll, "turn_ratio_gain": ratio}
    for seed in (0, 1):
        jobs.append(CrawlJob(flipped, seed, 60.0))
        labels.append("heading hold, both gains positive, 60 s")
    for label, r in zip(labels, run_many(jobs, label="steering"), strict=True):
        print(f"{label:55s} seed {r['seed']}: heading {r['heading_change_deg']:+6.1f} deg, "
              f"fell {r['fell']}")  # fmt: skip


if __name__ == "__main__":
    main()
