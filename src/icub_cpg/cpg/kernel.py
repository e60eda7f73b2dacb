"""Numba integrator of the seed's motor-primitive network (Eqs 1-2, 3-5, 9-10, 12-16).

Everything is packed into a few float64 arrays so that one call costs little:

* ``S`` state, shape ``(B, NS, n)``: rows ``X, Z, Y, V, H`` (the seed's variables) and the
  book-keeping of the drum-hit freeze and of the Eq 16 transitions.
* ``P`` parameters, shape ``(B, NP, n)``: one row per parameter, one column per DoF.
* ``CL`` clock state and parameters, shape ``(B, NCL)``.
* ``C`` coupling entries, shape ``(nnz, 4)``: ``(i, j, k_ij cos phi_ij, k_ij sin phi_ij)``, the
  sparse form of Eq 13 with optional phase biases: ``dz_i += k cos(phi) z_j + k sin(phi)
  (x_j - y_j)``, i.e. ``k`` times ``z_j`` seen ``phi`` ahead; ``phi = 0`` is the seed's Eq 13.

Integration scheme, per step of length ``dt`` (split into ``ceil(dt / 1 ms)`` substeps):

* ``h`` (Eq 3) is integrated exactly: ``h <- p - (p - h) exp(-d dt)``.
* ``(y, v)`` (Eqs 4-5) by semi-implicit Euler: the stiff damping ``p^4 b v`` is implicit,
  which keeps the critically damped convergence monotone at dt = 1 ms (measured).
* ``(x, z)`` (Eqs 9-10, 12-13) by symplectic Euler for the rotation (no spurious growth of
  the amplitude) with the radial term ``a (m - r^2)`` implicit when it contracts, so large
  kicks cannot blow up.  The freeze attractor of Eq 1 is implicit for the same reason.

Sign convention (seed Eq 14): ``z > 0`` is swing, ``z < 0`` is stance.  With the rotation
``dx = -omega z``, ``dz = omega x`` a cycle runs swing from ``x - y = +A`` to ``-A`` and stance
back from ``-A`` to ``+A``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

# ---- state rows -------------------------------------------------------------------------
X, Z, Y, V, H = 0, 1, 2, 3, 4
XS, ZS = 5, 6  # unperturbed copy of (x, z) while frozen (drum hit, Eqs 1-2)
XHAT = 7  # position held while frozen
FROZEN = 8  # 1.0 while frozen
FCOUNT = 9  # substeps spent frozen
FSIDE = 10  # side of XHAT the copy is on once FMIN substeps have passed
MODE = 11  # Eq 16 transition mode: 0 none, 1 fast, 2 stop
MSIGN = 12  # sign of z when a fast transition was requested
ZOLD = 13  # scratch: z at the start of the substep (couplings read it)
CZ = 14  # scratch: coupling sum of Eq 13
NS = 15

# ---- parameter rows ---------------------------------------------------------------------
MU, G0, OSW, OST, A_, B_, P_, D_, FSW, FFB, U = range(11)
SLAVE, SW, KC, CPC, CPS, AX, AY, FMIN, FMAX, AMP, ANORM, EXPD = range(11, 23)
KV, IV = 23, 24  # derived: dt p^4 b^2 / 4 and 1 / (1 + dt p^4 b)
NP = 25

# ---- clock (per network) ----------------------------------------------------------------
CX, CZC, COM, CA = range(4)
NCL = 4

MODE_NONE, MODE_FAST, MODE_STOP = 0, 1, 2
TINY = 1e-200


@numba.njit(cache=True, inline="always")
def _sigmoid(s: float) -> float:
    if s >= 0.0:
        return 1.0 / (1.0 + math.exp(-s))
    e = math.exp(s)
    return e / (1.0 + e)


@numba.njit(cache=True, inline="always")
def _omega(p, i, z):
    """Eq 14 on the normalised oscillator: swing frequency for z > 0, stance for z < 0."""
    osw = p[OSW, i]
    ost = p[OST, i]
    if osw == ost:
        return osw
    if z == 0.0:  # sigmoid(0) = 1/2, without the exp
        return 0.5 * (osw + ost)
    s = _sigmoid(p[FSW, i] * z / p[ANORM, i])
    return osw * s + ost * (1.0 - s)


@numba.njit(cache=True, inline="always")
def _radial(p, i, e, z, dt):
    """Factor applied to (x - y, z) by the Hopf radial term over dt (implicit when contracting)."""
    g = dt * p[A_, i] * (p[MU, i] - (e * e + z * z))
    if g >= 0.0:
        return 1.0 + g
    return 1.0 / (1.0 - g)


@numba.njit(cache=True)
def _network_substep(s, p, cl, c, dt):
    n = s.shape[1]
    # clock: Hopf oscillator with m = 1 (unit amplitude), integrated like the primitives
    xc = cl[CX]
    zc = cl[CZC]
    g = dt * cl[CA] * (1.0 - (xc * xc + zc * zc))
    fac = 1.0 + g if g >= 0.0 else 1.0 / (1.0 - g)
    xc_new = fac * xc - dt * cl[COM] * zc
    zc_new = fac * zc + dt * cl[COM] * xc_new

    for i in range(n):
        s[ZOLD, i] = s[Z, i]
        s[CZ, i] = 0.0
    for e in range(c.shape[0]):
        i = int(c[e, 0])
        j = int(c[e, 1])
        s[CZ, i] += c[e, 2] * s[ZOLD, j]
        if c[e, 3] != 0.0:
            s[CZ, i] += c[e, 3] * (s[X, j] - s[Y, j])

    for i in range(n):
        # ---- discrete primitive, Eqs 3-5 (goal slaved to a rhythmic unit by Eq 15) ----
        pp = p[P_, i]
        h = pp - (pp - s[H, i]) * p[EXPD, i]
        goal = p[G0, i]
        src = int(p[SLAVE, i])
        if src >= 0:
            zs = s[ZOLD, src]
            if zs > 0.0:
                goal += p[SW, i] * zs
        v = (s[V, i] + p[KV, i] * (goal - s[Y, i])) * p[IV, i]
        h2 = h * h
        y = s[Y, i] + dt * h2 * h2 * v
        s[H, i] = h
        s[V, i] = v
        s[Y, i] = y

        # ---- inputs on dz: coupling (Eq 13), clock, feedback (Eq 16) ----
        inp = s[CZ, i] + p[U, i]
        kc = p[KC, i]
        if kc != 0.0:  # one-way coupling from the clock, phase-shifted
            inp += kc * p[AMP, i] * (zc * p[CPC, i] - xc * p[CPS, i])

        # ---- the unperturbed copy while frozen (Eqs 1-2 are applied to the real state) ----
        frozen = s[FROZEN, i] > 0.5
        if frozen:
            ex = s[XS, i] - y
            zz = s[ZS, i]
            om = _omega(p, i, zz)
            fr = _radial(p, i, ex, zz, dt)
            e1 = fr * ex - dt * om * zz
            s[XS, i] = y + e1
            s[ZS, i] = fr * zz + dt * (om * e1 + inp)

        # ---- rhythmic primitive on the discrete offset, Eqs 9-10 / 12-13 ----
        x = s[X, i]
        z = s[Z, i]
        e0 = x - y
        om = _omega(p, i, z)
        fr = _radial(p, i, e0, z, dt)
        xn = y + fr * e0 - dt * om * z
        if frozen:  # Eq 1: high-gain attractor to the held position (implicit)
            ax = p[AX, i]
            xn = (xn + dt * ax * s[XHAT, i]) / (1.0 + dt * ax)
        e1 = xn - y
        mode = int(s[MODE, i])
        if mode == MODE_STOP:  # Eq 16 stop: cancel the rotation and the couplings
            dz = (fr - 1.0) * z
        else:
            dz = (fr - 1.0) * z + dt * (om * e1 + inp)
            if mode == MODE_FAST:  # Eq 16 fast: u = -sign(z) F (F in amplitudes per second)
                dz -= dt * s[MSIGN, i] * p[FFB, i] * p[ANORM, i]
        if frozen:  # Eq 2: slowed dynamics
            dh = s[XHAT, i] - xn
            dz /= 1.0 + p[AY, i] * dh * dh
        zn = z + dz
        if abs(zn) < TINY:  # flush states that decayed to nothing (avoids slow subnormals)
            zn = 0.0
        if abs(xn - y) < TINY:
            xn = y
        s[X, i] = xn
        s[Z, i] = zn
        if mode == MODE_FAST and zn * s[MSIGN, i] <= 0.0:
            s[MODE, i] = 0.0  # the phase has changed: the fast transition is done

        # ---- release from the freeze: the copy has come back past the held position ----
        if frozen:
            cnt = s[FCOUNT, i] + 1.0
            s[FCOUNT, i] = cnt
            side = 1.0 if s[XS, i] >= s[XHAT, i] else -1.0
            if cnt == p[FMIN, i]:
                s[FSIDE, i] = side
            elif (cnt > p[FMIN, i] and side != s[FSIDE, i]) or cnt >= p[FMAX, i]:
                s[X, i] = s[XS, i]
                s[Z, i] = s[ZS, i]
                s[FROZEN, i] = 0.0

    cl[CX] = xc_new
    cl[CZC] = zc_new


@numba.njit(cache=True)
def step_serial(S, P, CL, C, dt, nsub):
    """Advance every network of the batch by ``nsub`` substeps of ``dt``, one after another."""
    for b in range(S.shape[0]):
        for _ in range(nsub):
            _network_substep(S[b], P[b], CL[b], C, dt)


@numba.njit(cache=True, parallel=True)
def step_parallel(S, P, CL, C, dt, nsub):
    """Same as :func:`step_serial`, the networks of the batch spread over the cores."""
    for b in numba.prange(S.shape[0]):
        for _ in range(nsub):
            _network_substep(S[b], P[b], CL[b], C, dt)


@numba.njit(cache=True)
def run_serial(S, P, CL, C, dt, nsub, steps, out):
    """Advance ``steps`` steps, writing the output x of every step into ``out[k]``."""
    for k in range(steps):
        for b in range(S.shape[0]):
            for _ in range(nsub):
                _network_substep(S[b], P[b], CL[b], C, dt)
            for i in range(S.shape[2]):
                out[k, b, i] = S[b, X, i]


def empty_state(batch: int, n: int) -> np.ndarray:
    """A zeroed state array of shape (batch, NS, n)."""
    return np.zeros((batch, NS, n))
