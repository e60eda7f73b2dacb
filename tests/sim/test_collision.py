"""Tests for icub_cpg.sim.collision (primitive fitting of the link meshes)."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from icub_cpg.sim.collision import fit_primitive  # noqa: E402
from icub_cpg.sim.util import quat2mat  # noqa: E402


def _cylinder_cloud(rng, radius, length, n=20000):
    a = rng.uniform(0, 2 * np.pi, n)
    r = radius * np.sqrt(rng.uniform(0, 1, n))
    return np.column_stack([r * np.cos(a), r * np.sin(a), rng.uniform(-length / 2, length / 2, n)])


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_an_elongated_cloud_becomes_a_capsule_along_its_axis(axis: int) -> None:
    rng = np.random.default_rng(0)
    centre = np.array([0.1, -0.2, 0.05])
    pts = np.roll(_cylinder_cloud(rng, 0.03, 0.3), axis + 1, axis=1) + centre
    gtype, size, pos, quat = fit_primitive(pts)
    assert gtype == mujoco.mjtGeom.mjGEOM_CAPSULE
    radius, halflen = size[0], size[1]
    assert 0.025 < radius <= 0.03  # covers most of the cloud, trimmed of the outliers
    assert halflen + radius == pytest.approx(0.15 * 0.98, abs=0.005)  # 1st-99th percentile
    np.testing.assert_allclose(pos, centre, atol=0.005)
    capsule_axis = quat2mat(quat)[:, 2]
    assert abs(capsule_axis[axis]) > 0.999


def test_a_compact_cloud_becomes_its_box() -> None:
    rng = np.random.default_rng(1)
    half = np.array([0.05, 0.04, 0.03])
    pts = rng.uniform(-half, half, size=(20000, 3))
    gtype, size, pos, quat = fit_primitive(pts)
    assert gtype == mujoco.mjtGeom.mjGEOM_BOX
    np.testing.assert_allclose(sorted(size, reverse=True), half * 0.98, atol=0.002)
    np.testing.assert_allclose(pos, 0.0, atol=0.002)
    assert np.linalg.det(quat2mat(quat)) == pytest.approx(1.0)
