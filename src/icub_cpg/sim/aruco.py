"""ArUco marker images and the MuJoCo materials that show them on objects and drums.

A marker is ``cv2.aruco`` DICT_4X4_50 id ``marker_id``; its PNG (the black square inside a
white border, ``MARKER_INNER`` of the image's side) is written once to
``<cache_dir>/aruco/`` and used as a cube texture (the same image on every face).
"""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from icub_cpg.sim.model import cache_dir

__all__ = [
    "ARUCO_DICT",
    "ARUCO_IDS",
    "MARKER_INNER",
    "aruco_png",
    "check_marker_id",
    "marker_material",
]

ARUCO_DICT = "DICT_4X4_50"
ARUCO_IDS = 50  # the dictionary's marker count: ids 0-49
MARKER_INNER = 0.75
"""Side of the black square / side of the marker image (the rest is the white border)."""
MARKER_PIXELS = 240  # side of a marker image [px]: sharp at the 320x240 eyes' distances


def check_marker_id(name: str, value: object) -> int:
    """``value`` as a marker id of ``ARUCO_DICT``; ``ValueError`` naming ``name`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an int, got {value!r}")
    if not 0 <= int(value) < ARUCO_IDS:
        raise ValueError(f"{name} must be in [0, {ARUCO_IDS - 1}] ({ARUCO_DICT}), got {value}")
    return int(value)


def aruco_png(marker_id: int, pixels: int = MARKER_PIXELS) -> Path:
    """PNG of ArUco marker ``marker_id`` (DICT_4X4_50) with a white border, in the cache."""
    import cv2

    marker_id = check_marker_id("marker_id", marker_id)
    out = cache_dir() / "aruco" / f"{ARUCO_DICT.lower()}_{marker_id}_{pixels}.png"
    if out.exists():
        return out
    dic = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, ARUCO_DICT))
    inner = pixels * 3 // 4  # MARKER_INNER, in whole pixels
    img = cv2.aruco.generateImageMarker(dic, marker_id, inner)
    pad = (pixels - inner) // 2
    img = cv2.copyMakeBorder(img, pad, pixels - inner - pad, pad, pixels - inner - pad,
                             cv2.BORDER_CONSTANT, value=255)  # fmt: skip
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(f".{os.getpid()}.tmp.png")
    cv2.imwrite(str(tmp), cv2.cvtColor(img, cv2.COLOR_GRAY2BGR))
    tmp.replace(out)
    return out


def marker_material(spec: mujoco.MjSpec, marker_id: int) -> str:
    """Name of the material showing marker ``marker_id`` in ``spec`` (added on first use)."""
    name = f"aruco_{marker_id}"
    if spec.material(name) is None:
        tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_CUBE,
                               file=str(aruco_png(marker_id)))  # fmt: skip
        mat = spec.add_material(name=name)
        mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    return name
