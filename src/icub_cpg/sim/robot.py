"""The MuJoCo backend of the :class:`~icub_cpg.robot.protocol.Robot` protocol.

:class:`SimRobot` owns a world (:mod:`icub_cpg.sim.worlds`), steps the physics, reads the touch
pads and applies position targets.  Simulation-only extras (pushes, touch faults, floor
contacts, video, per-step hooks) are methods of this class and are reached by the command-line
layer, never by behaviours.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import mujoco
import numpy as np

from icub_cpg.robot.icub import JOINT_NAMES, LIMBS, posture_angles, urdf_joint_limits
from icub_cpg.robot.protocol import CameraInfo, DrumInfo, Hit, Reading
from icub_cpg.sim.drums import PEDAL_SIZE, marker_offset, marker_size, move_drum
from icub_cpg.sim.floor import floor_normal
from icub_cpg.sim.kinematics import SimKinematics
from icub_cpg.sim.model import TIMESTEP, ModelInfo, TouchReader
from icub_cpg.sim.pads import GROUND_POINTS, PALM_SITE
from icub_cpg.sim.placement import robot_geoms
from icub_cpg.sim.randomize import PhysicsDraw, apply_physics, draw_physics, noisy_touch
from icub_cpg.sim.worlds import DrumStand, Flat, World, build_world, initial_state

TORSO_BODIES = ("root_link", "torso_1", "torso_2", "chest")

POSTURE_BANDS: dict[str, tuple[float, float]] = {"all_fours": (0.30, 0.46), "sitting": (0.12, 0.30)}
"""Root-link height bands (m above the floor) of a robot that stays up in each posture: all
fours settles at 0.403 m, sitting at 0.178 m (measured on the flat floor)."""
HEAD_BODIES = ("neck_1", "neck_2", "head")


def robot_geoms_mask(model: mujoco.MjModel) -> list[bool]:
    """Per geom of ``model``: whether it is one of the robot's colliding geoms."""
    mask = [False] * model.ngeom
    for g in robot_geoms(model):
        mask[g] = True
    return mask


ModelEdit = Callable[[mujoco.MjModel], None]
"""A change made in place to a freshly built model (``SimRobot(edit_model=...)``)."""


class SimRobot:
    """The simulated iCub in a MuJoCo world (a :class:`Robot`).

    ``world``: a ``sim.worlds`` world (default ``Flat()``); ``model``: an ``icub-models`` robot
    name; ``seed``: of the start-posture perturbation, ``noise`` its standard deviation [rad];
    ``timestep``: physics step in (0, ``MAX_TIMESTEP``] s (default the model's 2 ms);
    ``posture``: the start posture's placement, ``all_fours`` or ``sitting``;
    ``posture_joints`` (rad, by joint name) places other joint angles that way instead of
    ``POSTURES[posture]``; ``edit_model``: called with the freshly built model (this
    robot's own copy) before the robot is placed, to run on a variant of it (other masses,
    mirrored parts); ``randomize``: a seed of randomized physics (``sim.randomize``:
    friction, masses, servo gains, damping, touch noise, command delay), None for nominal.
    """

    MAX_TIMESTEP = TIMESTEP
    """Largest physics step [s]: the model's default (``sim.model.TIMESTEP``), no coarser."""

    def __init__(
        self,
        world: World | None = None,
        model: str = "iCubGazeboV2_5",
        seed: int = 0,
        noise: float = 0.01,
        timestep: float | None = None,
        posture: str = "all_fours",
        posture_joints: Mapping[str, float] | None = None,
        edit_model: ModelEdit | None = None,
        randomize: int | None = None,
    ) -> None:
        self.world = world if world is not None else Flat()
        self.model_name = model
        self.model = build_world(self.world, model)
        if edit_model is not None:  # a variant of the model, before the robot is placed
            edit_model(self.model)
        if timestep is not None:
            if not (0 < timestep <= self.MAX_TIMESTEP):
                raise ValueError(
                    f"timestep: expected a value in (0, {self.MAX_TIMESTEP}] s, got {timestep!r}"
                )
            self.model.opt.timestep = timestep
        self.physics: PhysicsDraw | None = None
        """The randomized physics this robot runs on (``randomize``), else None."""
        if randomize is not None:
            self.physics = draw_physics(randomize, self.model)
            apply_physics(self.model, self.physics)
        self.info = ModelInfo.from_model(self.model)
        joints = None if posture_joints is None else posture_angles(posture_joints)
        self.data = initial_state(self.model, self.world, posture=posture, joints=joints)
        self.rng = np.random.default_rng(seed)
        if noise > 0:  # a seeded small perturbation of the start posture (seeds differ)
            q = self.data.qpos[self.info.qpos_adr] + self.rng.normal(0.0, noise, len(JOINT_NAMES))
            lo, hi = self.info.joint_limits.T
            self.data.qpos[self.info.qpos_adr] = np.clip(q, lo, hi)
            self.data.ctrl[self.info.actuator_ids] = self.data.qpos[self.info.qpos_adr]
            mujoco.mj_forward(self.model, self.data)
        self._ground_points = GROUND_POINTS
        self._vel = urdf_joint_limits(model).velocity.copy()
        self._kin = SimKinematics(self.model, self.info.qpos_adr)
        self._touch = TouchReader(self.model)
        self._faulty: set[str] = set()
        self._hooks: list[Callable[[mujoco.MjData], None]] = []
        self._pending: deque[tuple[float, np.ndarray]] = deque()  # delayed commands
        self._delay = self.physics.command_delay_s if self.physics is not None else 0.0
        self._touch_rng = (np.random.default_rng([randomize, 0x70C]) if randomize is not None
                           else None)  # fmt: skip
        self._push: tuple[float, float, np.ndarray] | None = None
        self._free = self.model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
        self._torso_body = self.model.body("chest").id
        self._video = None
        self._eye_renderers: dict = {}  # (width, height) -> renderer (eyes, snapshots)
        floor = self.info.floor_geom
        self._floor = floor
        self._torso_ids = {self.model.body(b).id for b in TORSO_BODIES}
        self._head_ids = {self.model.body(b).id for b in HEAD_BODIES}
        self._watch_default = self._watched(())
        self._normal = floor_normal(self.model)
        self._root = self.model.body("root_link").id
        # views made once: each MjData/MjModel attribute access builds a new array object,
        # and these are read every control tick (the buffers live as long as the data)
        d = self.data
        self._qpos, self._qvel, self._ctrl = d.qpos, d.qvel, d.ctrl
        self._qadr, self._dadr = self.info.qpos_adr, self.info.dof_adr
        self._aids = self.info.actuator_ids
        self._root_pos = d.xpos[self._root]
        self._root_z = d.xmat[self._root].reshape(3, 3)[:, 2]
        self._floor_pos = self.model.geom_pos[floor]
        self._self_peak: float | None = None  # self_contact_peak_n, once asked for
        self._self_ids = np.zeros(0, dtype=bool)
        self._force6 = np.zeros(6)
        self._hits: list[Hit] = []
        self.hit_log: list[Hit] = []
        self.hit_detector = None
        if isinstance(self.world, DrumStand):
            self._setup_drums()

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

    @property
    def ground_points(self) -> dict[str, tuple[str, tuple[float, float, float]]]:
        """Where each limb meets the ground on all fours: limb -> (frame, point in it, m), for
        the touch pads this model has (``sim.pads.GROUND_POINTS``)."""
        return self._ground_points

    def read(self) -> Reading:
        d = self.data
        forces = self._touch.forces(d)
        if self.physics is not None and self._touch_rng is not None:
            forces = noisy_touch(forces, self.physics, self._touch_rng).tolist()
        touch = dict(zip(LIMBS, forces, strict=True))
        for limb in self._faulty:
            touch[limb] = 0.0
        pos = quat = None
        qpos = self._qpos
        if self._free:
            pos, quat = qpos[0:3].copy(), qpos[3:7].copy()
        return Reading(
            time=float(d.time),
            q=qpos[self._qadr],  # integer-array indexing copies
            dq=self._qvel[self._dadr],
            touch=touch,
            base_pos=pos,
            base_quat=quat,
        )

    def heard(self) -> list[Hit]:
        """The drum and pedal hits since the previous call, in time order (none off the
        DrumStand); :class:`~icub_cpg.robot.protocol.Hearing`."""
        hits, self._hits = self._hits, []
        return hits

    def command(self, targets: np.ndarray) -> None:
        t = np.asarray(targets, dtype=float)
        if t.shape != (len(JOINT_NAMES),):
            raise ValueError(f"targets: expected shape ({len(JOINT_NAMES)},), got {t.shape}")
        if self._delay > 0.0:  # reaches the servos command_delay_s from now
            self._pending.append((float(self.data.time) + self._delay, t.copy()))
            return
        self._ctrl[self._aids] = t

    def advance(self, dt: float) -> None:
        n = max(1, round(dt / self.model.opt.timestep))
        m, d = self.model, self.data
        pending = self._pending
        if not self._hooks and self._video is None and self._push is None and not pending:
            mujoco.mj_step(m, d, nstep=n)
            return
        half_step = 0.5 * m.opt.timestep
        for _ in range(n):
            while pending and pending[0][0] <= d.time + half_step:
                self._ctrl[self._aids] = pending.popleft()[1]
            self._apply_push()
            mujoco.mj_step(m, d)
            for hook in self._hooks:
                hook(d)
            if self._video is not None:
                self._video.maybe_capture(d)

    # ---------------------------------------------------------------- drums (DrumStand only)
    HIT_THRESHOLD = 1.0
    """Force (N) whose upward crossing on a drum head or pedal top is a hit."""
    HIT_MASK = 0.03
    """Retrigger mask (s): a drum ignores onsets this soon after its previous hit, as an
    electronic drum module does (the stick's rebound chatter within one stroke)."""

    def _setup_drums(self) -> None:
        from icub_cpg.sim.worlds import HitDetector

        m = self.model
        self.hit_detector = HitDetector(m, threshold=self.HIT_THRESHOLD)
        self._last_hit = dict.fromkeys(self.hit_detector.names, -np.inf)
        # per drum, the limbs that struck it since it was last left (re-armed)
        self._striking: dict[str, set[str | None]] = {n: set() for n in self.hit_detector.names}
        self._shell = {m.geom(f"{n}_shell").id: n for n in self.hit_detector.names}
        # body-name parts of an arm and a leg (after the l_ / r_ side): a geom of one of these
        # bodies belongs to that limb, and a hit it makes is the limb's
        limb_bodies = {
            "arm": ("shoulder", "upper_arm", "elbow", "forearm", "wrist", "hand"),
            "leg": ("hip", "upper_leg", "lower_leg", "ankle", "foot"),
        }
        self._geom_part: dict[int, str] = {}  # geom -> the limb whose body carries it
        for g in range(m.ngeom):
            body = m.body(m.geom_bodyid[g]).name
            if body[:2] not in ("l_", "r_"):
                continue
            side = "left" if body[0] == "l" else "right"
            for limb in LIMBS:
                kind = limb.split("_")[1]
                if limb.startswith(side) and any(b in body for b in limb_bodies[kind]):
                    self._geom_part[g] = limb
        self._hooks.append(self._detect_hits)

    def _detect_hits(self, d: mujoco.MjData) -> None:
        det = self.hit_detector
        before = det.force
        for name, t, _force in det.update(d):
            if t - self._last_hit[name] < self.HIT_MASK:
                continue
            self._last_hit[name] = t
            part = self._hit_part(d, name)
            self._striking[name] = {part}
            self._hear(Hit(name, t, part))
        if det.quiet:
            return
        # a second limb striking a head another one holds: its force jumps by more than the
        # threshold within one step, and the limb is not one that struck it since it was left
        jump = ~det.armed & (det.force - before > det.threshold)
        for i in np.flatnonzero(jump):
            name = det.names[i]
            for part, force in self._parts_on(d, name).items():
                if force > det.threshold and part not in self._striking[name]:
                    self._striking[name].add(part)
                    self._hear(Hit(name, float(d.time), part))

    def _hear(self, hit: Hit) -> None:
        self._hits.append(hit)
        self.hit_log.append(hit)

    def _parts_on(self, d: mujoco.MjData, drum: str) -> dict[str, float]:
        """Normal force (N) of each limb in contact with ``drum``'s shell."""
        out: dict[str, float] = {}
        force = np.zeros(6)
        for i, c in enumerate(d.contact[: d.ncon]):
            for a, b in ((c.geom1, c.geom2), (c.geom2, c.geom1)):
                if self._shell.get(a) == drum and b in self._geom_part:
                    mujoco.mj_contactForce(self.model, d, i, force)
                    part = self._geom_part[b]
                    out[part] = out.get(part, 0.0) + float(force[0])
        return out

    def _hit_part(self, d: mujoco.MjData, drum: str) -> str | None:
        """The body part in contact with ``drum``'s shell (largest normal force), if any."""
        forces = self._parts_on(d, drum)
        return max(forces, key=forces.__getitem__) if forces else None

    def drum_kit(self) -> tuple[DrumInfo, ...]:
        """The drums and pedals of the DrumStand, nominal positions in the root frame."""
        if not isinstance(self.world, DrumStand):
            return ()
        q = self.data.qpos[self.info.qpos_adr]
        out = []
        for dr in self.world.drums:
            pos = self._kin.point(q, dr.name)  # mocap body: its start position
            radius = dr.radius if dr.kind == "drum" else PEDAL_SIZE[1] / 2
            root = self.model.body("root_link").id
            R = self.data.xmat[root].reshape(3, 3)
            off = R.T @ marker_offset(dr) if dr.kind == "drum" else np.zeros(3)
            out.append(DrumInfo(dr.name, dr.kind, pos, radius, dr.marker_id, marker_size(dr), off))
        return tuple(out)

    def move_drum(self, name: str, dx: float, dy: float, dz: float = 0.0) -> None:
        """Slide drum/pedal ``name`` by (dx, dy, dz) m in the world (see ``drums.move_drum``)."""
        move_drum(self.model, self.data, name, dx, dy, dz)

    def drum_position(self, name: str) -> np.ndarray:
        """True centre of a drum head / pedal top now, in the root frame (ground truth)."""
        m, d = self.model, self.data
        root = m.body("root_link").id
        R = d.xmat[root].reshape(3, 3)
        mid = m.body_mocapid[m.body(name).id]
        return R.T @ (d.mocap_pos[mid] - d.xpos[root])

    # ---------------------------------------------------------------- eyes
    def image(self, camera: str = "left_eye", width: int = 320, height: int = 240) -> np.ndarray:
        """RGB image (height, width, 3) of an eye camera (``left_eye``/``right_eye``) now."""
        from icub_cpg.sim.render import eye_image

        if camera not in ("left_eye", "right_eye"):
            raise ValueError(f"camera: expected left_eye or right_eye, got {camera!r}")
        return eye_image(self.model, self.data, camera[: -len("_eye")], width, height,
                         renderers=self._eye_renderers)  # fmt: skip

    def camera_info(self, camera: str = "left_eye", width: int = 320,
                    height: int = 240) -> CameraInfo:  # fmt: skip
        """Intrinsics of an eye camera and its pose on the ``head`` link (OpenCV axes)."""
        m = self.model
        cid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cid < 0:
            raise ValueError(f"camera: no camera called {camera!r}")
        body = m.body(m.cam_bodyid[cid]).name
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, m.cam_quat[cid])
        # MuJoCo cameras look along -z with y up; OpenCV's look along +z with y down
        rot_cv = rot.reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        return CameraInfo(width=width, height=height, fovy=float(np.radians(m.cam_fovy[cid])),
                          frame=body, pos=m.cam_pos[cid].copy(), rot=rot_cv)  # fmt: skip

    def touch_forces(self) -> np.ndarray:
        """Normal force (N) between each limb's hand or shin and the world, LIMBS order."""
        return self._touch(self.data)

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

    def self_contact_peak_n(self) -> float:
        """The largest normal force (N) between two of the robot's bodies over the physics
        steps since the previous call (:class:`~icub_cpg.robot.protocol.SelfContact`); the
        first call starts the measurement (every physics step from then on) and returns the
        force now."""
        if self._self_peak is None:
            self._self_ids = np.array(robot_geoms_mask(self.model), dtype=bool)
            self._self_peak = self._self_force(self.data)
            self._hooks.append(self._watch_self)
        peak, self._self_peak = self._self_peak, 0.0
        return peak

    def _self_force(self, d: mujoco.MjData) -> float:
        """The largest normal force (N) of a robot-robot contact in ``d`` now."""
        if d.ncon == 0:
            return 0.0
        geoms = d.contact.geom
        mine = self._self_ids
        both = np.flatnonzero(mine[geoms[:, 0]] & mine[geoms[:, 1]])
        best = 0.0
        force = self._force6
        for i in both.tolist():
            mujoco.mj_contactForce(self.model, d, i, force)
            best = max(best, float(force[0]))
        return best

    def _watch_self(self, d: mujoco.MjData) -> None:
        f = self._self_force(d)
        if f > self._self_peak:
            self._self_peak = f

    def floor_contacts(self) -> list[str]:
        """Names of the bodies touching the floor now (sorted)."""
        m, d = self.model, self.data
        names = set()
        for c in d.contact[: d.ncon]:
            if self._floor in (c.geom1, c.geom2):
                other = c.geom2 if c.geom1 == self._floor else c.geom1
                names.add(m.body(m.geom_bodyid[other]).name)
        return sorted(names)

    def palm_position(self, hand: str) -> np.ndarray:
        """Where the ``left`` or ``right`` palm (``sim.pads.PALM_SITE``) is now, world frame (m):
        the physics' answer, for measuring a reach."""
        if hand not in PALM_SITE:
            raise ValueError(f"hand: expected left or right, got {hand!r}")
        return self.data.site(PALM_SITE[hand]).xpos.copy()

    def set_mark(self, pos: np.ndarray) -> None:
        """Move the reach mark (a world built with ``Flat(mark=True)``) to ``pos`` (world, m):
        the disc's underside at ``pos``, so that a mark at floor height lies on the floor."""
        from icub_cpg.sim.worlds import MARK_THICKNESS

        bid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "reach_mark")
        if bid < 0:
            raise ValueError("set_mark: this world has no reach mark (Flat(mark=True))")
        p = np.array(pos, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"pos: expected 3 finite coordinates, got {pos!r}")
        p[2] += MARK_THICKNESS / 2
        self.data.mocap_pos[self.model.body_mocapid[bid]] = p

    def upright_cosine(self) -> float:
        """Cosine between the root link's z axis and the floor normal (1: trunk upright)."""
        return float(self._root_z @ self._normal)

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
        d = self.data
        if d.ncon == 0:
            return False
        watched = self._watch_default if not allow else self._watched(allow)
        floor = self._floor
        for g0, g1 in d.contact.geom.tolist():  # a handful of contacts: a loop is cheapest
            if (g0 == floor and watched[g1]) or (g1 == floor and watched[g0]):
                return True
        return False

    def _watched(self, allow: Sequence[str]) -> list[bool]:
        m = self.model
        bodies = (self._torso_ids | self._head_ids) - {m.body(b).id for b in allow}
        return np.isin(m.geom_bodyid, list(bodies)).tolist()

    def torso_height(self) -> float:
        """Height (m) of the root link above the floor, along the floor's normal."""
        return float(self._normal @ (self._root_pos - self._floor_pos))

    def snapshot(self, width: int = 320, height: int = 240, azimuth: float = 150.0,
                 elevation: float = -15.0, distance: float = 1.5) -> np.ndarray:  # fmt: skip
        """An RGB image (height, width, 3) of the robot now, from a camera looking at the root
        link from ``azimuth``/``elevation`` (deg, MuJoCo's free camera) ``distance`` m away."""
        from icub_cpg.sim.render import make_renderer, scene_option

        key = ("snapshot", width, height)
        r = self._eye_renderers.get(key)
        if r is None:
            r = self._eye_renderers[key] = make_renderer(self.model, width, height)
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = self._root_pos * np.array([1.0, 1.0, 0.0]) + np.array([0.0, 0.0, 0.2])
        cam.distance, cam.azimuth, cam.elevation = distance, azimuth, elevation
        r.update_scene(self.data, cam, scene_option=scene_option())
        return r.render().copy()

    def record_video(self, path: str | Path, width: int = 640, height: int = 480) -> None:
        """Start recording an MP4 of the run (30 fps) from the tracking camera."""
        from icub_cpg.sim.render import VideoRecorder

        self._video = VideoRecorder(self.model, path, fps=30, width=width, height=height)

    def close(self) -> Path | None:
        """Free the eye cameras' renderers and finish the video, if one is being recorded;
        returns the video's path (None without one)."""
        for r in self._eye_renderers.values():
            r.close()
        self._eye_renderers.clear()
        if self._video is None:
            return None
        path = self._video.close()
        self._video = None
        return path
