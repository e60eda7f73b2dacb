"""The room map: plates seen by the eye -> object centres; filtering, moved objects, forgetting."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.perception.room import (
    FORGET_MISSES,
    JUMP_AGREE,
    ObjectInfo,
    ObjectMap,
    Seen,
    quat_matrix,
)

CAT = {0: ObjectInfo(0, "target", 0.18, 0.1), 1: ObjectInfo(1, "obstacle", 0.18, 0.15)}


def test_the_filter_averages_and_trusts_near_sightings_more() -> None:
    m = ObjectMap(CAT)
    m.update(0.0, [Seen(1, np.array([1.00, 0.0]), 2.0)])  # far: noisy
    m.update(0.2, [Seen(1, np.array([1.10, 0.0]), 0.5)])  # near: trusted
    assert 1.09 < m.tracks[1].xy[0] < 1.10
    assert m.target() is None and [t.marker_id for t in m.obstacles()] == [1]


def test_a_moved_object_is_followed_once_sightings_agree() -> None:
    m = ObjectMap(CAT)
    for k in range(5):
        m.update(0.2 * k, [Seen(1, np.array([1.0, 0.0]), 1.0)])
    m.update(1.0, [Seen(1, np.array([1.0, 0.8]), 1.0)])  # one outlier: not believed yet
    assert m.tracks[1].xy == pytest.approx([1.0, 0.0], abs=1e-6)
    for k in range(JUMP_AGREE - 1):
        m.update(1.2 + 0.2 * k, [Seen(1, np.array([1.0, 0.8]), 1.0)])
    assert m.tracks[1].xy == pytest.approx([1.0, 0.8], abs=1e-6)


def test_an_object_missed_where_it_should_be_seen_is_forgotten() -> None:
    m = ObjectMap(CAT)
    m.update(0.0, [Seen(1, np.array([1.0, 0.0]), 1.0)])
    for k in range(FORGET_MISSES - 1):
        m.update(0.2 * (k + 1), [], expected={1})
    assert 1 in m.tracks
    m.update(5.0, [Seen(0, np.array([2.0, 0.0]), 1.0)], expected={1})
    assert 1 not in m.tracks and m.forgotten == [(5.0, 1)]
    m.update(5.2, [], expected=set())  # not expected: a miss does not count
    assert 0 in m.tracks


def test_quat_matrix_is_a_rotation() -> None:
    q = np.array([np.cos(0.4), 0.1, -0.3, np.sin(0.4)])
    q = q / np.linalg.norm(q)
    R = quat_matrix(q)
    assert R @ R.T == pytest.approx(np.eye(3), abs=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_sightings_in_sim_are_centimetre_accurate() -> None:
    import mujoco

    from icub_cpg.perception.markers import camera_pose
    from icub_cpg.perception.room import RoomSighter, root_to_map
    from icub_cpg.sim.robot import SimRobot
    from icub_cpg.sim.worlds import Flat, Target

    errors = []
    for dist in (1.0, 1.6, 2.2):
        toy = Target(size=(0.2, 0.2, 0.25), pos=(dist, 0.3), marker_id=0, marker_side=0.18,
                     solid=True, name="toy")  # fmt: skip
        r = SimRobot(world=Flat(objects=(toy,)), seed=21)
        r.data.qpos[r.model.jnt_qposadr[r.model.joint("neck_pitch").id]] = 0.37
        mujoco.mj_forward(r.model, r.data)
        rd = r.read()
        cam = r.camera_info("left_eye")
        hp, hR = r.kinematics.pose(rd.q, cam.frame)
        cp, cR = camera_pose(hp, hR, cam)
        cpos = root_to_map(rd.base_pos, rd.base_quat, cp)
        crot = quat_matrix(rd.base_quat) @ cR
        seen = RoomSighter(cam, {0: CAT[0]}).sightings(r.image("left_eye"), cpos, crot)
        assert [s.marker_id for s in seen] == [0]
        errors.append(float(np.linalg.norm(seen[0].xy - np.array([dist, 0.3]))))
        r.close()
    assert max(errors) < 0.08, errors  # mostly along the ray, ~3 % of the range
    assert errors[0] < 0.03, errors


def test_the_faces_angle_comes_from_any_face_seen() -> None:
    # a box turned 0.3 rad: plates on three of its faces, 90 deg apart, all give its yaw
    import math

    m = ObjectMap({1: ObjectInfo(1, "target", 0.1, 0.1)})
    m.update(0.0, [Seen(1, np.array([1.0, 0.0]), 1.0)])
    assert m.tracks[1].face_angle() is None  # no plate normal given
    for k, a in enumerate((0.3, 0.3 + math.pi / 2, 0.3 - math.pi, 0.3 + math.pi / 2)):
        n = np.array([math.cos(a), math.sin(a)])
        m.update(0.2 * (k + 1), [Seen(1, np.array([1.0, 0.0]), 1.0, n)])
    angle = m.tracks[1].face_angle()
    assert angle is not None and abs(angle - 0.3) < 1e-9
