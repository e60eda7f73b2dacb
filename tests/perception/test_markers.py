"""ArUco markers on the rendered eye images -> drum positions in the root frame."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from icub_cpg.perception.markers import MarkerLocator, camera_pose, locate_stereo
from icub_cpg.sim.render import renderer_available
from icub_cpg.sim.robot import SimRobot
from icub_cpg.sim.worlds import DrumStand

pytestmark = pytest.mark.skipif(not renderer_available()[0], reason="no offscreen rendering")


def test_stereo_finds_moved_drums_within_1cm() -> None:
    r = SimRobot(DrumStand(), noise=0.0)
    m, d = r.model, r.data
    d.qpos[m.jnt_qposadr[m.joint("neck_pitch").id]] = -0.5
    r.move_drum("crash", 0.02, -0.03, -0.02)  # not where the kit says
    mujoco.mj_forward(m, d)
    kit = {k.name: k for k in r.drum_kit()}
    sizes = {k.marker_id: k.marker_size for k in kit.values()}
    cams = [r.camera_info(f"{s}_eye") for s in ("left", "right")]
    locs = [MarkerLocator(c, sizes) for c in cams]
    q = r.read().q
    hp, hR = r.kinematics.pose(q, "head")
    poses = tuple(camera_pose(hp, hR, c) for c in cams)
    seen = locate_stereo(*locs, (r.image("left_eye"), r.image("right_eye")), poses)
    # in the start pose the raised hands hide snare and tom; the cymbals are in view
    for name in ("crash", "ride"):
        s = seen[kit[name].marker_id]
        est = s.position - kit[name].marker_offset
        assert np.linalg.norm(est - r.drum_position(name)) < 0.01, (name, est)
