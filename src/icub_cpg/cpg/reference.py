"""Plain-numpy twin of the numba integrator in :mod:`icub_cpg.cpg.kernel`.

Same scheme and the same packed arrays, vectorised over the batch and the DoFs instead of
looping.  It serves two purposes: an independent check that the jitted kernel computes the
equations it claims (the tests compare both), and the baseline of ``icub-cpg bench``.
"""

from __future__ import annotations

import numpy as np

from icub_cpg.cpg import kernel as K


def _sigmoid(s: np.ndarray) -> np.ndarray:
    out = np.empty_like(s)
    pos = s >= 0.0
    out[pos] = 1.0 / (1.0 + np.exp(-s[pos]))
    e = np.exp(s[~pos])
    out[~pos] = e / (1.0 + e)
    return out


def _omega(P: np.ndarray, z: np.ndarray) -> np.ndarray:
    osw, ost = P[:, K.OSW], P[:, K.OST]
    s = _sigmoid(P[:, K.FSW] * z / P[:, K.ANORM])
    s = np.where(z == 0.0, 0.5, s)
    return np.where(
        osw == ost, osw, np.where(z == 0.0, 0.5 * (osw + ost), osw * s + ost * (1.0 - s))
    )


def _radial(P: np.ndarray, e: np.ndarray, z: np.ndarray, dt: float) -> np.ndarray:
    g = dt * P[:, K.A_] * (P[:, K.MU] - (e * e + z * z))
    return np.where(g >= 0.0, 1.0 + g, 1.0 / (1.0 - np.minimum(g, 0.0)))


def substep(S: np.ndarray, P: np.ndarray, CL: np.ndarray, C: np.ndarray, dt: float) -> None:
    """One substep of every network, in place (same arithmetic as the numba kernel)."""
    xc, zc = CL[:, K.CX].copy(), CL[:, K.CZC].copy()
    g = dt * CL[:, K.CA] * (1.0 - (xc * xc + zc * zc))
    fac = np.where(g >= 0.0, 1.0 + g, 1.0 / (1.0 - np.minimum(g, 0.0)))
    xc_new = fac * xc - dt * CL[:, K.COM] * zc
    zc_new = fac * zc + dt * CL[:, K.COM] * xc_new

    zold = S[:, K.Z].copy()
    cz = np.zeros_like(zold)
    for i, j, k, kx in C:  # sequential, as in the kernel, so that sums round the same way
        cz[:, int(i)] += k * zold[:, int(j)]
        if kx != 0.0:
            cz[:, int(i)] += kx * (S[:, K.X, int(j)] - S[:, K.Y, int(j)])

    # discrete primitive with the Eq 15 slaved goal
    pp = P[:, K.P_]
    h = pp - (pp - S[:, K.H]) * P[:, K.EXPD]
    src = P[:, K.SLAVE].astype(int)
    zsrc = np.take_along_axis(zold, np.maximum(src, 0), axis=1)
    goal = P[:, K.G0] + np.where((src >= 0) & (zsrc > 0.0), P[:, K.SW] * zsrc, 0.0)
    v = (S[:, K.V] + P[:, K.KV] * (goal - S[:, K.Y])) * P[:, K.IV]
    h2 = h * h
    y = S[:, K.Y] + dt * h2 * h2 * v
    S[:, K.H], S[:, K.V], S[:, K.Y] = h, v, y

    amp = P[:, K.AMP]
    zshift = zc[:, None] * P[:, K.CPC] - xc[:, None] * P[:, K.CPS]
    inp = cz + P[:, K.KC] * amp * zshift + P[:, K.U]

    frozen = S[:, K.FROZEN] > 0.5
    if np.any(frozen):
        ex = S[:, K.XS] - y
        zz = S[:, K.ZS]
        om = _omega(P, zz)
        fr = _radial(P, ex, zz, dt)
        e1 = fr * ex - dt * om * zz
        S[:, K.XS] = np.where(frozen, y + e1, S[:, K.XS])
        S[:, K.ZS] = np.where(frozen, fr * zz + dt * (om * e1 + inp), S[:, K.ZS])

    x, z = S[:, K.X], S[:, K.Z]
    e0 = x - y
    om = _omega(P, z)
    fr = _radial(P, e0, z, dt)
    xn = y + fr * e0 - dt * om * z
    ax = P[:, K.AX]
    xn = np.where(frozen, (xn + dt * ax * S[:, K.XHAT]) / (1.0 + dt * ax), xn)
    e1 = xn - y
    mode = S[:, K.MODE].astype(int)
    dz = (fr - 1.0) * z + dt * (om * e1 + inp)
    dz = np.where(mode == K.MODE_FAST, dz - dt * S[:, K.MSIGN] * P[:, K.FFB] * P[:, K.ANORM], dz)
    dz = np.where(mode == K.MODE_STOP, (fr - 1.0) * z, dz)
    dh = S[:, K.XHAT] - xn
    dz = np.where(frozen, dz / (1.0 + P[:, K.AY] * dh * dh), dz)
    zn = z + dz
    zn = np.where(np.abs(zn) < K.TINY, 0.0, zn)
    xn = np.where(np.abs(xn - y) < K.TINY, y, xn)
    S[:, K.X], S[:, K.Z] = xn, zn
    done = (mode == K.MODE_FAST) & (zn * S[:, K.MSIGN] <= 0.0)
    S[:, K.MODE] = np.where(done, 0.0, S[:, K.MODE])

    if np.any(frozen):
        cnt = S[:, K.FCOUNT] + 1.0
        S[:, K.FCOUNT] = np.where(frozen, cnt, S[:, K.FCOUNT])
        side = np.where(S[:, K.XS] >= S[:, K.XHAT], 1.0, -1.0)
        at_min = frozen & (cnt == P[:, K.FMIN])
        S[:, K.FSIDE] = np.where(at_min, side, S[:, K.FSIDE])
        rel = frozen & (((cnt > P[:, K.FMIN]) & (side != S[:, K.FSIDE])) | (cnt >= P[:, K.FMAX]))
        S[:, K.X] = np.where(rel, S[:, K.XS], S[:, K.X])
        S[:, K.Z] = np.where(rel, S[:, K.ZS], S[:, K.Z])
        S[:, K.FROZEN] = np.where(rel, 0.0, S[:, K.FROZEN])

    CL[:, K.CX], CL[:, K.CZC] = xc_new, zc_new


def step(S: np.ndarray, P: np.ndarray, CL: np.ndarray, C: np.ndarray, dt: float, nsub: int) -> None:
    """Advance ``nsub`` substeps (the numpy counterpart of ``kernel.step_serial``)."""
    for _ in range(nsub):
        substep(S, P, CL, C, dt)
