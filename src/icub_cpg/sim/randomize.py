"""Domain randomization: physics drawn from a seed, so a controller is tried on bodies and
floors it was not tuned on.

Every range lives in :data:`RANGES` (the one place they are written down):

* ``friction``: the sliding friction of every contact, scaled by one factor, x0.5-1.5 (a
  polished floor to a carpet; MuJoCo takes the larger of two geoms' coefficients, so every
  geom is scaled by the same factor);
* ``mass``: each link's mass and inertia, each link its own factor, x0.9-1.1;
* ``servo_gain``: each joint's position servo (stiffness ``kp`` and damping ``kv``
  together), each joint its own factor, x0.8-1.2;
* ``joint_damping``: each joint's passive damping, each joint its own factor, x0.7-1.3;
* ``touch_noise``: every pad reading gets Gaussian noise of 5 % of the reading plus 2 N
  (standard deviations), drawn anew each read, clipped at 0 N;
* ``command_delay_s``: every command reaches the servos this long after it is sent, 0-20 ms
  (one value per run, rounded to the physics step).

Factors are uniform in their range.  The same seed gives the same draw on the same model.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from icub_cpg.robot.icub import JOINT_NAMES

RANGES: dict[str, tuple[float, float]] = {
    "friction": (0.5, 1.5),
    "mass": (0.9, 1.1),
    "servo_gain": (0.8, 1.2),
    "joint_damping": (0.7, 1.3),
    "command_delay_s": (0.0, 0.020),
}
"""Uniform ranges of the drawn factors (and of the command delay, s)."""

TOUCH_NOISE_RELATIVE = 0.05
"""Standard deviation of the touch noise, as a share of the reading."""
TOUCH_NOISE_N = 2.0
"""Standard deviation (N) of the touch noise's constant part."""


@dataclass(frozen=True)
class PhysicsDraw:
    """One draw of the randomized physics (factors, dimensionless; delay in s)."""

    seed: int
    friction: float
    mass: dict[str, float]
    """Link name -> factor on its mass and inertia."""
    servo_gain: dict[str, float]
    """Joint name -> factor on its servo's kp and kv."""
    joint_damping: dict[str, float]
    """Joint name -> factor on its passive damping."""
    command_delay_s: float
    touch_noise_relative: float = TOUCH_NOISE_RELATIVE
    touch_noise_n: float = TOUCH_NOISE_N

    def as_dict(self) -> dict[str, object]:
        """The draw as JSON values, with the range of each per-link and per-joint factor."""

        def spread(d: dict[str, float]) -> dict[str, object]:
            v = list(d.values())
            return {"min": min(v), "max": max(v), "each": dict(d)}

        return {
            "seed": self.seed,
            "friction": self.friction,
            "mass": spread(self.mass),
            "servo_gain": spread(self.servo_gain),
            "joint_damping": spread(self.joint_damping),
            "command_delay_s": self.command_delay_s,
            "touch_noise": {"relative": self.touch_noise_relative, "n": self.touch_noise_n},
        }


def _robot_bodies(model: mujoco.MjModel) -> list[str]:
    """The robot's links: bodies below the world that are not a fixed part of a world."""
    root = model.body("root_link").id
    out = []
    for b in range(1, model.nbody):
        top = b
        while model.body_parentid[top] != 0:
            top = model.body_parentid[top]
        if top == root and model.body_mass[b] > 0:
            out.append(model.body(b).name)
    return out


def draw_physics(seed: int, model: mujoco.MjModel, timestep: float | None = None) -> PhysicsDraw:
    """Draw the physics for ``seed`` (a non-negative integer) on ``model``; the command delay
    is rounded to ``timestep`` (s; default the model's)."""
    if not isinstance(seed, int | np.integer) or isinstance(seed, bool) or seed < 0:
        raise ValueError(f"randomize: expected a seed >= 0, got {seed!r}")
    rng = np.random.default_rng([int(seed), 0x1CB])  # apart from SimRobot's own seed stream

    def u(name: str, n: int | None = None) -> np.ndarray:
        lo, hi = RANGES[name]
        return rng.uniform(lo, hi, n)

    bodies = _robot_bodies(model)
    step = model.opt.timestep if timestep is None else timestep
    delay = float(u("command_delay_s"))
    return PhysicsDraw(
        seed=int(seed),
        friction=float(u("friction")),
        mass=dict(zip(bodies, u("mass", len(bodies)).tolist(), strict=True)),
        servo_gain=dict(zip(JOINT_NAMES, u("servo_gain", len(JOINT_NAMES)).tolist(), strict=True)),
        joint_damping=dict(
            zip(JOINT_NAMES, u("joint_damping", len(JOINT_NAMES)).tolist(), strict=True)
        ),
        command_delay_s=round(delay / step) * step,
    )


def apply_physics(model: mujoco.MjModel, draw: PhysicsDraw) -> None:
    """Change ``model`` in place to the drawn physics (all but the touch noise and the command
    delay, which act while running: ``SimRobot``)."""
    model.geom_friction[:, 0] *= draw.friction
    for name, k in draw.mass.items():
        b = model.body(name).id
        model.body_mass[b] *= k
        model.body_inertia[b] *= k
    for name, k in draw.servo_gain.items():
        a = model.actuator(name).id
        model.actuator_gainprm[a, 0] *= k  # kp
        model.actuator_biasprm[a, 1] *= k  # -kp
        model.actuator_biasprm[a, 2] *= k  # -kv
    for name, k in draw.joint_damping.items():
        model.dof_damping[model.jnt_dofadr[model.joint(name).id]] *= k
    mujoco.mj_setConst(model, mujoco.MjData(model))


def noisy_touch(forces: np.ndarray, draw: PhysicsDraw, rng: np.random.Generator) -> np.ndarray:
    """``forces`` (N) with the draw's touch noise, clipped at 0."""
    f = np.asarray(forces, dtype=float)
    noise = rng.normal(0.0, 1.0, (2, len(f)))
    return np.maximum(0.0, f * (1.0 + draw.touch_noise_relative * noise[0])
                      + draw.touch_noise_n * noise[1])  # fmt: skip
