"""Tests for icub_cpg.sim.aruco (marker images and their ids)."""

from __future__ import annotations

import pytest

cv2 = pytest.importorskip("cv2")
pytest.importorskip("mujoco")

from icub_cpg.sim.aruco import ARUCO_DICT, ARUCO_IDS, aruco_png, check_marker_id  # noqa: E402

pytestmark = pytest.mark.usefixtures("fresh_cache")


@pytest.mark.parametrize("bad", [True, -1, ARUCO_IDS, 1.5, "3", None])
def test_a_bad_marker_id_is_refused_naming_the_field(bad: object) -> None:
    with pytest.raises(ValueError, match=r"^marker_id must be"):
        check_marker_id("marker_id", bad)


@pytest.mark.parametrize("marker_id", [0, 17, ARUCO_IDS - 1])
def test_the_marker_image_is_read_back_as_its_id(marker_id: int) -> None:
    img = cv2.imread(str(aruco_png(marker_id)))
    detector = cv2.aruco.ArucoDetector(
        cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, ARUCO_DICT))
    )
    _, ids, _ = detector.detectMarkers(img)
    assert ids is not None and ids.ravel().tolist() == [marker_id]
