"""Coupling matrices for Eq 13 (``dz_i += sum_j k_ij z_j``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

LIMBS = ("left_arm", "right_arm", "left_leg", "right_leg")
"""Limb order everywhere in the project (the seed's Table 1)."""

TROT = np.array(
    [
        [0.0, -1.0, -1.0, 1.0],
        [-1.0, 0.0, 1.0, -1.0],
        [-1.0, 1.0, 0.0, -1.0],
        [1.0, -1.0, -1.0, 0.0],
    ]
)
"""The seed's Table 1: diagonal pairs (left arm/right leg, right arm/left leg) in phase (+1),
the others in anti-phase (-1).  Rows receive, columns send; order as :data:`LIMBS`."""
TROT.setflags(write=False)


def embed(block: np.ndarray, indices: Sequence[int], n: int, gain: float = 1.0) -> np.ndarray:
    """Place a ``k x k`` coupling block on the DoFs ``indices`` of an ``n``-DoF network."""
    block = np.asarray(block, dtype=float)
    idx = np.asarray(indices, dtype=int)
    if block.ndim != 2 or block.shape[0] != block.shape[1] or block.shape[0] != idx.size:
        raise ValueError(
            f"block: expected a square matrix of size {idx.size}, got shape {block.shape}"
        )
    if idx.size and (idx.min() < 0 or idx.max() >= n or np.unique(idx).size != idx.size):
        raise ValueError(f"indices: expected distinct DoF indices in [0, {n})")
    out = np.zeros((n, n))
    out[np.ix_(idx, idx)] = gain * block
    return out
