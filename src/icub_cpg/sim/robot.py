"""The MuJoCo backend of the :class:`~icub_cpg.robot.protocol.Robot` protocol.

:class:`SimRobot` owns a world (:mod:`icub_cpg.sim.worlds`), steps the physics, reads the touch
pads and applies position targets.  Simulation-only extras (pushes, touch faults, floor
contacts, video, per-step hooks) are methods of this class and are reached by the command-line
layer, never by behaviours.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import mujoco
import numpy as np

from icub_cpg.robot.icub import JOINT_NAMES, LIMBS, urdf_joint_limits
from icub_cpg.robot.protocol import Reading
from icub_cpg.sim.model import ModelInfo
from icub_cpg.sim.worlds import Flat, World, build_world, initial_state

TORSO_BODIES = ("root_link", "torso_1", "torso_2", "chest")
POSTURE_BANDS: dict[str, tuple[float, float]] = {"all_fours": (0.30, 0.46), "sitting": (0.12, 0.30)}
"""Root-link height bands (m above the floor) of a robot that stays up in each posture: all
fours settles at 0.380 m, sitting at 0.178 m (measured on the flat floor)."""
HEAD_BODIES = ("neck_1", "neck_2", "head")


class SimKinematics:
    """Forward kinematics on a private copy of the model's data (base fixed at the origin)."""

    def __init__(self, model: mujoco.MjModel, qpos_adr: np.ndarray) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.qpos_adr = qpos_adr
        self.free = model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE

    def point(self, q: np.ndarray, frame: str, offset: np.ndarray | None = None) -> np.ndarray:
        d = self.data
        d.qpos[:] = self.model.qpos0
        if self.free:
            d.qpos[0:7] = [0, 0, 0, 1, 0, 0, 0]
        d.qpos[self.qpos_adr] = q
        mujoco.mj_kinematics(self.model, d)
        b = self.model.body(frame).id
        root = self.model.body("root_link").id
        off = np.zeros(3) if offset is None else np.asarray(offset, float)
        world = d.xpos[b] + d.xmat[b].reshape(3, 3) @ off
        R = d.xmat[root].reshape(3, 3)
        return R.T @ (world - d.xpos[root])


class SimRobot:
    """The simulated iCub in a MuJoCo world (a :class:`Robot`)."""

    def __init__(
        self,
        world: World | None = None,
        model: str = "iCubGazeboV2_5",
        seed: int = 0,
        noise: float = 0.01,
        timestep: float | None = None,
        posture: str = "all_fours",
    ) -> None:
        self.world = world if world is not None else Flat()
        self.model_name = model
        self.model = build_world(self.world, model)
        if timestep is not None:
            if not (0 < timestep <= 2e-3):
                raise ValueError(f"timestep: expected a value in (0, 0.002] s, got {timestep!r}")
            self.model.opt.timestep = timestep
        self.info = ModelInfo.from_model(self.model)
        self.data = initial_state(self.model, self.world, posture=posture)
        self.rng = np.random.default_rng(seed)
        if noise > 0:  # a seeded small perturbation of the start posture (seeds differ)
            q = self.data.qpos[self.info.qpos_adr] + self.rng.normal(0.0, noise, len(JOINT_NAMES))
            lo, hi = self.info.joint_limits.T
            self.data.qpos[self.info.qpos_adr] = np.clip(q, lo, hi)
            self.data.ctrl[self.info.actuator_ids] = self.data.qpos[self.info.qpos_adr]
            mujoco.mj_forward(self.model, self.data)
        self._vel = urdf_joint_limits(model).velocity.copy()
        self._kin = SimKinematics(self.model, self.info.qpos_adr)
        self._touch_adr = np.array([self.info.touch_adr[limb] for limb in LIMBS])
        self._faulty: set[str] = set()
        self._hooks: list[Callable[[mujoco.MjData], None]] = []
        self._push: tuple[float, float, np.ndarray] | None = None
        self._free = self.model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
        self._torso_body = self.model.body("chest").id
        self._video = None
        floor = self.info.floor_geom
        self._floor = floor
        self._torso_ids = {self.model.body(b).id for b in TORSO_BODIES}
        self._head_ids = {self.model.body(b).id for b in HEAD_BODIES}

    # ---------------------------------------------------------------- Robot protocol
    @property
    def joint_names(self) -> tuple[str, ...]:
        return JOINT_NAMES

    @property
    def joint_limits(self) -> np.ndarray:
        return np.array(self.info.joint_limits)

    @property
    def velocity_limits(self) -> np.ndarray:
        return self._vel

    @property
    def kinematics(self) -> SimKinematics:
        return self._kin

    def read(self) -> Reading:
        d = self.data
        sens = d.sensordata[self._touch_adr]
        touch = {
            limb: (0.0 if limb in self._faulty else float(f))
            for limb, f in zip(LIMBS, sens, strict=True)
        }
        pos = quat = None
        if self._free:
            pos, quat = d.qpos[0:3].copy(), d.qpos[3:7].copy()
        return Reading(
            time=float(d.time),
            q=d.qpos[self.info.qpos_adr].copy(),
            dq=d.qvel[self.info.dof_adr].copy(),
            touch=touch,
            base_pos=pos,
            base_quat=quat,
        )

    def command(self, targets: np.ndarray) -> None:
        t = np.asarray(targets, dtype=float)
        if t.shape != (len(JOINT_NAMES),):
            raise ValueError(f"targets: expected shape ({len(JOINT_NAMES)},), got {t.shape}")
        self.data.ctrl[self.info.actuator_ids] = t

    def advance(self, dt: float) -> None:
        n = max(1, round(dt / self.model.opt.timestep))
        m, d = self.model, self.data
        if not self._hooks and self._video is None and self._push is None:
            mujoco.mj_step(m, d, nstep=n)
            return
        for _ in range(n):
            self._apply_push()
            mujoco.mj_step(m, d)
            for hook in self._hooks:
                hook(d)
            if self._video is not None:
                self._video.maybe_capture(d)

    # ---------------------------------------------------------------- simulation extras
    @property
    def time(self) -> float:
        return float(self.data.time)

    def add_step_hook(self, hook: Callable[[mujoco.MjData], None]) -> None:
        """Call ``hook(data)`` after every physics step (e.g. hit detection)."""
        self._hooks.append(hook)

    def fail_touch(self, limbs: Sequence[str]) -> None:
        """From now on these limbs' touch sensors read 0 N (a sensor fault)."""
        bad = [limb for limb in limbs if limb not in LIMBS]
        if bad:
            raise ValueError(f"touch_fault: unknown limb {bad[0]!r} (known: {', '.join(LIMBS)})")
        self._faulty |= set(limbs)

    def push(self, impulse: np.ndarray, at: float, duration: float = 0.1) -> None:
        """Apply ``impulse`` (N s, world frame, shape (3,)) to the chest, spread over
        ``duration`` s starting at sim time ``at``."""
        imp = np.asarray(impulse, float)
        if imp.shape != (3,) or not np.all(np.isfinite(imp)):
            raise ValueError("push: expected a finite impulse vector of shape (3,)")
        self._push = (at, duration, imp / duration)

    def _apply_push(self) -> None:
        if self._push is None:
            return
        at, dur, force = self._push
        t = self.data.time
        xf = self.data.xfrc_applied[self._torso_body]
        if at <= t < at + dur:
            xf[:3] = force
        else:
            xf[:3] = 0.0
            if t >= at + dur:
                self._push = None

    def floor_contacts(self) -> list[str]:
        """Names of the bodies touching the floor now (sorted)."""
        m, d = self.model, self.data
        names = set()
        for c in d.contact[: d.ncon]:
            if self._floor in (c.geom1, c.geom2):
                other = c.geom2 if c.geom1 == self._floor else c.geom1
                names.add(m.body(m.geom_bodyid[other]).name)
        return sorted(names)

    def upright_cosine(self) -> float:
        """Cosine between the root link's z axis and the floor normal (1: trunk upright)."""
        from icub_cpg.sim.worlds import floor_normal

        R = self.data.xmat[self.model.body("root_link").id].reshape(3, 3)
        return float(R[:, 2] @ floor_normal(self.model))

    def stayed_up(self, posture: str) -> bool:
        """No torso or head on the floor and the root link in its posture's height band
        (sitting: also the trunk within 45 deg of upright)."""
        lo, hi = POSTURE_BANDS[posture]
        ok = lo <= self.torso_height() <= hi
        if posture == "sitting":  # seated on the root link (the buttocks)
            return (
                ok
                and not self.torso_or_head_on_floor(allow=("root_link",))
                and (self.upright_cosine() > np.cos(np.pi / 4))
            )
        return ok and not self.torso_or_head_on_floor()

    def torso_or_head_on_floor(self, allow: Sequence[str] = ()) -> bool:
        """Whether a torso or head body (other than those in ``allow``) touches the floor."""
        m, d = self.model, self.data
        watched = (self._torso_ids | self._head_ids) - {m.body(b).id for b in allow}
        for c in d.contact[: d.ncon]:
            if self._floor in (c.geom1, c.geom2):
                other = c.geom2 if c.geom1 == self._floor else c.geom1
                if m.geom_bodyid[other] in watched:
                    return True
        return False

    def torso_height(self) -> float:
        """Height (m) of the root link above the floor, along the floor's normal."""
        from icub_cpg.sim.worlds import floor_normal

        n = floor_normal(self.model)
        floor_pos = self.model.geom_pos[self._floor]
        return float(n @ (self.data.xpos[self.model.body("root_link").id] - floor_pos))

    def record_video(self, path: str | Path, width: int = 640, height: int = 480) -> None:
        """Start recording an MP4 of the run (30 fps) from the tracking camera."""
        from icub_cpg.sim.render import VideoRecorder

        self._video = VideoRecorder(self.model, path, fps=30, width=width, height=height)

    def close(self) -> Path | None:
        """Finish the video, if one is being recorded; returns its path."""
        if self._video is None:
            return None
        path = self._video.close()
        self._video = None
        return path
