"""Signal measurements: zero crossings, periods, relative phases (pure numpy)."""

from __future__ import annotations

import numpy as np


def crossings(sig: np.ndarray, dt: float) -> np.ndarray:
    """Times (s) of upward zero crossings of ``sig``, linearly interpolated."""
    s = np.asarray(sig)
    k = np.nonzero((s[:-1] < 0.0) & (s[1:] >= 0.0))[0]
    frac = -s[k] / (s[k + 1] - s[k])
    return (k + frac) * dt


def period(sig: np.ndarray, dt: float) -> float:
    """Mean period of ``sig`` from its upward zero crossings."""
    return float(np.mean(np.diff(crossings(sig, dt))))


def relative_phase(a: np.ndarray, b: np.ndarray, dt: float) -> float:
    """Lag of ``a`` behind ``b`` in cycles, in [0, 1), from upward zero crossings."""
    ta, tb = crossings(a, dt), crossings(b, dt)
    T = np.mean(np.diff(tb))
    lags = [((t - tb[tb <= t][-1]) / T) % 1.0 for t in ta if np.any(tb <= t)]
    return float(np.angle(np.mean(np.exp(2j * np.pi * np.array(lags)))) / (2 * np.pi) % 1.0)


def cycle_distance(phi: float, target: float) -> float:
    """Distance between two phases in cycles, in [0, 0.5]."""
    d = (phi - target) % 1.0
    return min(d, 1.0 - d)
