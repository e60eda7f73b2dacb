"""Is the crawl's right drift in the controller or in the simulated robot?

Crawls 60 s straight ahead without the heading hold, seeds 0-3, twice: as usual, and with the
controller mirrored at the robot interface (it commands the right limbs where it means the
left ones and reads their sensors swapped; torso and neck roll and yaw change sign).  If the
controller made the drift, the mirrored runs would drift the other way.  Prints the heading
change (deg, positive = left) and speed of each run.

    .venv/bin/python experiments/mirror_drift.py
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from icub_cpg.runs.sweep import run_many

MIRRORED_SIGN = ("torso_roll", "torso_yaw", "neck_roll", "neck_yaw")
SWAP = {"left_arm": "right_arm", "right_arm": "left_arm", "left_leg": "right_leg",
        "right_leg": "left_leg"}  # fmt: skip


class Mirror:
    """A robot seen through a left/right mirror (the Robot protocol, for the crawler)."""

    def __init__(self, robot: Any) -> None:
        from icub_cpg.robot.icub import JOINT_NAMES

        names = list(JOINT_NAMES)

        def other(n: str) -> str:
            return {"l_": "r_", "r_": "l_"}.get(n[:2], n[:2]) + n[2:]

        self.robot = robot
        self.joint_names = JOINT_NAMES
        self.perm = np.array([names.index(other(n)) for n in names])
        self.sign = np.array([-1.0 if n in MIRRORED_SIGN else 1.0 for n in names])

    @property
    def joint_limits(self) -> np.ndarray:
        lim = np.asarray(self.robot.joint_limits)[self.perm].copy()
        neg = self.sign < 0
        lim[neg] = -lim[neg][:, ::-1]
        return lim

    @property
    def velocity_limits(self) -> np.ndarray:
        return np.asarray(self.robot.velocity_limits)[self.perm]

    @property
    def kinematics(self) -> Any:
        return self.robot.kinematics  # only used for the (symmetric) shoulder/hip ratio

    def read(self) -> Any:
        r = self.robot.read()
        return replace(r, q=self.sign * r.q[self.perm], dq=self.sign * r.dq[self.perm],
                       touch={SWAP[k]: v for k, v in r.touch.items()})  # fmt: skip

    def command(self, targets: np.ndarray) -> None:
        out = np.empty(len(targets))
        out[self.perm] = self.sign * np.asarray(targets, float)
        self.robot.command(out)

    def advance(self, dt: float) -> None:
        self.robot.advance(dt)


def _run(job: tuple[int, bool]) -> tuple[int, bool, float, float]:
    from icub_cpg.analysis.gait import summarize
    from icub_cpg.behaviors.crawl import Crawler, CrawlParams
    from icub_cpg.behaviors.loop import run
    from icub_cpg.robot.safety import SafeRobot
    from icub_cpg.sim.robot import SimRobot

    seed, mirrored = job
    robot = SimRobot(seed=seed)
    front = Mirror(robot) if mirrored else robot
    rows: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]] = []

    def tick(reading: Any) -> None:
        d = robot.data  # the true pose; touch back in the robot's own left/right
        touch = [reading.touch[SWAP[k] if mirrored else k] for k in SWAP]
        rows.append((d.time, d.qpos[0:3].copy(), d.qpos[3:7].copy(), np.array(touch)))

    run(SafeRobot(front), Crawler(CrawlParams(heading_gain=0.0)), 60.0, on_tick=tick)
    t, pos, quat, touch = (np.array(c) for c in zip(*rows, strict=True))
    s = summarize(t, touch, pos, quat)
    return seed, mirrored, s.heading_change_deg, s.speed_mps


def main() -> None:
    jobs = [(s, m) for m in (False, True) for s in range(4)]
    for seed, mirrored, head, speed in run_many(jobs, _run, label="mirror drift"):
        label = "mirrored controller" if mirrored else "as usual"
        print(f"{label:20s} seed {seed}: heading {head:+6.1f} deg, speed {speed:.3f} m/s")


if __name__ == "__main__":
    main()
