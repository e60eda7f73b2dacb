"""A network of the seed's motor primitives: discrete + rhythmic generator per DoF.

One :class:`MotorPrimitives` holds ``n`` DoFs (optionally ``batch`` independent copies of the
network).  Per DoF ``i`` it integrates

* the discrete primitive, Eqs 3-5::

      dh = d (p - h)                       h is reset to 0 at each new goal
      dy = h^4 v
      dv = p^4 (b^2/4 (g - y) - b v)       critically damped for every p (the 2010 code's form)

  The seed prints Eq 5 as ``p^4 (-b^2/4)(y - g) - b v``; only with ``p^4`` on both terms, as
  the original code had it, is the system critically damped for ``p != 1`` as the seed says.
* the rhythmic primitive riding on it, Eqs 9-10, coupled by Eq 13::

      dx = a (m - r^2)(x - y) - omega z
      dz = a (m - r^2) z + omega (x - y) + sum_j k_ij z_j + u_i
      r^2 = (x - y)^2 + z^2

  ``m > 0``: a limit cycle of amplitude ``sqrt(m)`` around ``y``; ``m < 0``: ``x`` settles on
  ``y`` (Hopf bifurcation at ``m = 0``).  The output angle is ``x``.
* swing/stance frequencies, Eq 14 (``z > 0`` is swing)::

      omega = omega_swing / (exp(-f z') + 1) + omega_stance / (exp(f z') + 1)

  with ``z' = z / sqrt(|m|)`` the normalised oscillator, so that ``f`` keeps the meaning it had
  in the 2010 code (oscillators of unit amplitude, ``f = 100``).
* goals slaved to a rhythmic unit during its swing, Eq 15: ``g_i = g0_i + w_i max(z_j, 0)``.
* the Eq 16 transitions (:meth:`MotorPrimitives.transition`): *fast* adds ``-sign(z) F sqrt(|m|)``
  to ``dz`` until ``z`` changes sign, *stop* cancels the rotation and coupling terms so the
  phase holds.  The zones in which a behaviour requests them are in :mod:`icub_cpg.cpg.feedback`.
* the drum-hit freeze, Eqs 1-2 (:meth:`MotorPrimitives.freeze`), with an unperturbed copy of
  ``(x, z)`` that the state is reset to once the copy comes back past the held position.
* optional phase biases on the couplings (``coupling_phase``, cycles): ``k_ij z_j`` becomes
  ``k_ij (z_j cos phi + (x_j - y_j) sin phi)``, which sets DoF i ``phi`` ahead of where Eq 13
  alone would put it; all zero (the default) is the seed's Eq 13 exactly.
* a clock (metronome): a unit Hopf oscillator per network, coupled one way into ``dz`` of any
  DoF by ``clock_coupling * sqrt(m) * z_clock(phase shifted by clock_phase cycles)``.

Units: angles in rad, ``omega`` in rad/s, ``m`` in rad^2.  Default constants are the 2010
crawling code's (``b = 5, p = 4, d = 0.5, f = 100, F = 200``) except ``a``: the original ran
oscillators of unit amplitude with ``a = 2``; in the seed's unnormalised form the same
convergence rate at a 0.2 rad amplitude is ``a = 2 / 0.2^2 = 50``, our default.  The freeze
gains ``alpha_x = alpha_y`` are 1000 (the drumming code's 100 let the arm drift by 6 % of its
amplitude while held; 1000 holds it within 1 %, measured in the tests).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from icub_cpg.cpg import kernel as K
from icub_cpg.cpg.parameters import (
    DEFAULTS,
    DERIVED_FROM,
    MAX_SUBSTEP,
    MU_OFF,
    PARAMETER_SET,
    PARAMETERS,
    ROW,
    SEED,
    STATE_ROW,
    check_bounds,
    finite_array,
)

__all__ = ["DEFAULTS", "MU_OFF", "PARAMETERS", "MotorPrimitives"]


class MotorPrimitives:
    """A network of ``n`` coupled motor primitives (seed Eqs 1-16), optionally batched.

    ``z > 0`` is swing and ``z < 0`` stance (Eq 14).  With ``batch=None`` arrays are of shape
    ``(n,)``; with ``batch=B`` they are ``(B, n)`` and the B networks evolve independently
    (same coupling structure, their own parameters and states).
    """

    def __init__(
        self,
        n: int,
        dt: float = 1e-3,
        coupling: np.ndarray | None = None,
        batch: int | None = None,
        **params: Any,
    ) -> None:
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise ValueError(f"n: expected a positive integer, got {n!r}")
        if batch is not None and (
            isinstance(batch, bool) or not isinstance(batch, int | np.integer) or batch < 1
        ):
            raise ValueError(f"batch: expected a positive integer or None, got {batch!r}")
        dt_arr = finite_array("dt", dt)
        if dt_arr.shape != () or float(dt_arr) <= 0.0:
            raise ValueError(f"dt: expected a positive finite number, got {dt!r}")
        self.n = int(n)
        self.batched = batch is not None
        self.batch = int(batch) if batch is not None else 1
        self.dt = float(dt_arr)
        self.substeps = max(1, math.ceil(self.dt / MAX_SUBSTEP - 1e-9))
        self._h = self.dt / self.substeps
        self.t = 0.0

        B = self.batch
        self._S = K.empty_state(B, self.n)
        self._P = np.zeros((B, K.NP, self.n))
        self._views()
        self._checked_dofs: set[tuple[int, ...]] = set()
        self._CL = np.zeros((B, K.NCL))
        self._CL[:, K.CX] = 1.0
        self._CL[:, K.COM] = DEFAULTS["omega_swing"]
        self._CL[:, K.CA] = 5.0
        self._C = np.zeros((0, 4))
        self._coupling = np.zeros((self.n, self.n))
        self._coupling_phase = np.zeros((self.n, self.n))
        self._phase = np.zeros((B, self.n))
        for name, value in DEFAULTS.items():
            if name in ROW:
                self._P[:, ROW[name], :] = value
        self._P[:, K.CPC, :] = 1.0
        self._derive()
        self._kernel = K.step_parallel if B >= 64 else K.step_serial
        if coupling is not None:
            self.set(coupling=coupling)
        if params:
            self.set(**params)
        # load (or compile) the integrator now, with zero substeps (no change), rather than in
        # the first step: loading costs ~0.25 s, which a timed control loop would count
        self._kernel(self._S, self._P, self._CL, self._C, self._h, 0)

    # ------------------------------------------------------------------ parameters
    def _broadcast(self, name: str, value: ArrayLike) -> np.ndarray:
        arr = finite_array(name, value)
        shape = (self.batch, self.n)
        if arr.shape == (self.n,) and not self.batched:
            return arr[None, :]  # the (1, n) view: same as broadcasting, but cheaper
        allowed = [(), (self.n,)]
        if self.batched:
            allowed.append(shape)
        if arr.shape not in allowed:
            raise ValueError(
                f"{name}: expected a scalar or an array of shape "
                f"{' or '.join(str(s) for s in allowed[1:])}, got shape {arr.shape}"
            )
        return np.broadcast_to(arr, shape)

    def _per_network(self, name: str, value: ArrayLike) -> np.ndarray:
        arr = finite_array(name, value)
        allowed = [()] + ([(self.batch,)] if self.batched else [])
        if arr.shape not in allowed:
            raise ValueError(f"{name}: expected a scalar per network, got shape {arr.shape}")
        return np.broadcast_to(arr, (self.batch,))

    def _square(self, name: str, value: ArrayLike) -> np.ndarray:
        arr = finite_array(name, value)
        if arr.shape != (self.n, self.n):
            raise ValueError(f"{name}: expected shape ({self.n}, {self.n}), got {arr.shape}")
        return arr

    def _coupling_entries(self, k: np.ndarray, phase: np.ndarray) -> np.ndarray:
        i, j = np.nonzero(k)
        ph = 2.0 * np.pi * phase[i, j]
        kc = np.where(phase[i, j] == 0.0, k[i, j], k[i, j] * np.cos(ph))
        return np.column_stack([i, j, kc, k[i, j] * np.sin(ph)]).astype(float)

    def set(self, *, restart: bool = True, **params: Any) -> None:
        """Change parameters; scalars broadcast, arrays have shape ``(n,)`` (or ``(B, n)``).

        ``omega`` sets both ``omega_swing`` and ``omega_stance``.  A new ``goal`` resets the
        go-command ``h`` of the DoFs whose goal changed (Eq 3), starting a new bell-shaped
        movement; with ``restart=False`` the goal moves without a restart, for goals that a
        manager modulates continuously (steering, tracking).  Everything is validated
        before anything is changed: a bad value raises ``ValueError`` naming the parameter
        and leaves the network as it was.
        """
        if not PARAMETER_SET.issuperset(params):
            unknown = sorted(set(params) - PARAMETER_SET)
            raise ValueError(
                f"{unknown[0]}: unknown parameter (known: {', '.join(sorted(PARAMETERS))})"
            )
        staged: dict[str, np.ndarray] = {}
        for name, value in params.items():
            if name in ("coupling", "coupling_phase"):
                staged[name] = self._square(name, value)
                continue
            if name in ("clock_omega", "clock_a"):
                arr = self._per_network(name, value)
            else:
                arr = self._broadcast(name, value)
            check_bounds(name, arr)
            if name == "slave_to":
                if np.any(arr != np.round(arr)) or np.any(arr < -1) or np.any(arr >= self.n):
                    raise ValueError(f"slave_to: expected DoF indices in [0, {self.n}) or -1")
                if np.any(arr == np.arange(self.n)):
                    raise ValueError("slave_to: a DoF cannot be slaved to itself")
            staged[name] = arr
        if "freeze_min_steps" in staged or "freeze_max_steps" in staged:
            mins = staged.get("freeze_min_steps", self._P[:, K.FMIN, :])
            maxs = staged.get("freeze_max_steps", self._P[:, K.FMAX, :])
            if np.any(np.asarray(maxs) < np.asarray(mins)):
                raise ValueError("freeze_max_steps: must be >= freeze_min_steps")

        if "coupling" in staged or "coupling_phase" in staged:
            self._coupling = staged.get("coupling", self._coupling)
            self._coupling_phase = staged.get("coupling_phase", self._coupling_phase)
            self._C = self._coupling_entries(self._coupling, self._coupling_phase)
        for name, arr in staged.items():
            if name in ("coupling", "coupling_phase"):
                continue
            if name == "omega":
                self._P[:, K.OSW, :] = arr
                self._P[:, K.OST, :] = arr
            elif name == "mu":
                self._seed_rhythm(arr)
                self._P[:, K.MU, :] = arr
            elif name == "goal":
                if restart:
                    changed = self._P[:, K.G0, :] != arr
                    self._S[:, K.H, :][changed] = 0.0
                self._P[:, K.G0, :] = arr
            elif name == "clock_phase":
                self._phase[:] = arr
                self._P[:, K.CPC, :] = np.cos(2.0 * np.pi * arr)
                self._P[:, K.CPS, :] = np.sin(2.0 * np.pi * arr)
            elif name == "clock_omega":
                self._CL[:, K.COM] = arr
            elif name == "clock_a":
                self._CL[:, K.CA] = arr
            else:
                self._P[:, ROW[name], :] = arr
        if not DERIVED_FROM.isdisjoint(staged):
            self._derive(staged)

    _DOF_PARAMS = frozenset({"mu", "goal", "slave_gain"})

    def _dof_index(self, dofs: Sequence[int]) -> Sequence[int]:
        """``dofs`` checked as indices; a tuple of ints already checked is not checked again
        (map() rather than generators: this runs a few times per control tick)."""
        if type(dofs) is tuple and dofs in self._checked_dofs:
            return dofs
        idx = list(map(int, dofs))
        if idx and (min(idx) < 0 or max(idx) >= self.n):
            raise ValueError(f"dofs: expected indices in [0, {self.n}), got {list(dofs)!r}")
        ints = type(dofs) is tuple and all(type(i) is int for i in dofs)
        if ints and len(self._checked_dofs) < 64:
            self._checked_dofs.add(dofs)
        return idx

    def set_dofs(
        self, dofs: Sequence[int], *, restart: bool = True, **params: Sequence[float]
    ) -> None:
        """:meth:`set` for a few DoFs of an unbatched network, in plain Python: ``mu``,
        ``goal`` and ``slave_gain`` only, each a sequence with one value per entry of
        ``dofs``; the other DoFs keep their values.  Same effect as :meth:`set` with the full
        arrays (tested equal), at a fraction of its cost for a manager that retunes a handful
        of entries every control tick.  Validated before anything changes."""
        if self.batched:
            raise ValueError("set_dofs: only for an unbatched network (use set)")
        idx = self._dof_index(dofs)
        staged: dict[str, list[float]] = {}
        for name, values in params.items():
            if name not in self._DOF_PARAMS:
                raise ValueError(f"{name}: set_dofs takes only mu, goal and slave_gain")
            vals = list(map(float, values))
            if len(vals) != len(idx):
                raise ValueError(
                    f"{name}: expected {len(idx)} values (one per DoF), got {len(vals)}"
                )
            if not all(map(math.isfinite, vals)):
                raise ValueError(f"{name}: values must be finite (got NaN or infinity)")
            staged[name] = vals
        for name, vals in staged.items():
            if name == "mu":
                mu, amp, anorm, sx, sy, sz = (self._mu, self._amp, self._anorm, self._sx,
                                              self._sy, self._sz)  # fmt: skip
                for i, v in zip(idx, vals, strict=True):
                    if mu[i] <= 0.0 < v:  # _seed_rhythm, one DoF
                        r2 = (sx[i] - sy[i]) ** 2 + sz[i] ** 2
                        if r2 < SEED**2 * v:
                            sz[i] = SEED * math.sqrt(v)
                    mu[i] = v
                    amp[i] = math.sqrt(max(v, 0.0))  # _derive, one DoF
                    anorm[i] = math.sqrt(abs(v)) if v != 0.0 else 1.0
            elif name == "goal":
                g0, sh = self._g0, self._sh
                for i, v in zip(idx, vals, strict=True):
                    if restart and g0[i] != v:
                        sh[i] = 0.0
                    g0[i] = v
            else:
                sw = self._sw
                for i, v in zip(idx, vals, strict=True):
                    sw[i] = v

    def _seed_rhythm(self, mu_new: np.ndarray) -> None:
        """Start a rhythm switched on from rest: (x - y, z) = (0, 0) is an equilibrium (unstable
        for m > 0) that the state would never leave; z (not the output x) is set to
        ``SEED * sqrt(m)``, from which the rhythm reaches 98 % of its amplitude in ~4/(a m) s."""
        S = self._S
        start = (self._P[:, K.MU, :] <= 0.0) & (mu_new > 0.0)
        if not start.any():  # no rhythm switched on (the common case: an amplitude change)
            return
        r2 = (S[:, K.X, :] - S[:, K.Y, :]) ** 2 + S[:, K.Z, :] ** 2
        start &= r2 < (SEED**2) * mu_new
        S[:, K.Z, :][start] = SEED * np.sqrt(mu_new[start])

    def _derive(self, changed: Any = DERIVED_FROM) -> None:
        """Recompute the kernel rows derived from the parameters in ``changed``."""
        P = self._P
        if "mu" in changed:
            mu = P[:, K.MU, :]
            P[:, K.AMP, :] = np.sqrt(np.maximum(mu, 0.0))
            P[:, K.ANORM, :] = np.where(mu != 0.0, np.sqrt(np.abs(mu)), 1.0)
        if "d" in changed:
            P[:, K.EXPD, :] = np.exp(-P[:, K.D_, :] * self._h)
        if "p" in changed or "b" in changed:
            p4 = P[:, K.P_, :] ** 4
            b = P[:, K.B_, :]
            P[:, K.KV, :] = self._h * p4 * 0.25 * b * b
            P[:, K.IV, :] = 1.0 / (1.0 + self._h * p4 * b)

    def get(self, name: str) -> np.ndarray:
        """The current value of a parameter (a copy), shape ``(n,)`` or ``(B, n)``."""
        if name == "omega":
            name = "omega_swing"
        if name == "clock_phase":
            out = self._phase.copy()
        elif name in ("clock_omega", "clock_a"):
            out = self._CL[:, K.COM if name == "clock_omega" else K.CA].copy()
            return out if self.batched else out[0]
        elif name == "coupling":
            return self._coupling.copy()
        elif name == "coupling_phase":
            return self._coupling_phase.copy()
        elif name in ROW:
            out = self._P[:, ROW[name], :].copy()
        else:
            raise ValueError(f"{name}: unknown parameter")
        return out if self.batched else out[0]

    # ------------------------------------------------------------------ state
    @property
    def state(self) -> dict[str, np.ndarray]:
        """Views of ``x, z, y, v, h``: writing into them sets the state."""
        if self.batched:
            return {k: self._S[:, r, :] for k, r in STATE_ROW.items()}
        return {k: self._S[0, r, :] for k, r in STATE_ROW.items()}

    @property
    def clock(self) -> np.ndarray:
        """View of the clock state ``(x_c, z_c)``, shape ``(2,)`` or ``(B, 2)``."""
        v = self._CL[:, K.CX : K.CZC + 1]
        return v if self.batched else v[0]

    @property
    def frozen(self) -> np.ndarray:
        """Which DoFs are currently frozen by a drum hit (bool copy)."""
        out = self._S[:, K.FROZEN, :] > 0.5
        return out if self.batched else out[0]

    @property
    def modes(self) -> np.ndarray:
        """The Eq 16 transition mode of each DoF (0 none, 1 fast, 2 stop)."""
        out = self._S[:, K.MODE, :].astype(int)
        return out if self.batched else out[0]

    def phase(self) -> np.ndarray:
        """Oscillator phase ``atan2(z, x - y)`` in cycles, in [0, 1) (swing is [0, 0.5))."""
        S = self._S
        ph = np.arctan2(S[:, K.Z, :], S[:, K.X, :] - S[:, K.Y, :]) / (2.0 * np.pi) % 1.0
        return ph if self.batched else ph[0]

    # ------------------------------------------------------------------ inputs
    def _mask(self, name: str, mask: ArrayLike) -> np.ndarray:
        arr = np.asarray(mask)
        if arr.dtype != bool:
            raise ValueError(f"{name}: expected a boolean mask")
        shape = (self.batch, self.n)
        if arr.shape not in [(), (self.n,)] + ([shape] if self.batched else []):
            raise ValueError(f"{name}: expected a mask of shape ({self.n},), got {arr.shape}")
        return np.broadcast_to(arr, shape)

    def feedback(self, u: ArrayLike) -> None:
        """Set the additive input ``u`` on ``dz`` (seed Eq 16's u_i); held until changed."""
        self._P[:, K.U, :] = self._broadcast("u", u)

    def transition(self, mode: ArrayLike) -> None:
        """Request Eq 16 transitions per DoF: 0 none, 1 fast (ends when z changes sign), 2 stop.

        Setting 1 on a DoF already in a fast transition keeps it going; 0 cancels any.
        """
        arr = self._broadcast("mode", mode)
        if np.any((arr != 0) & (arr != 1) & (arr != 2)):
            raise ValueError("mode: expected 0 (none), 1 (fast) or 2 (stop)")
        S = self._S
        cur = S[:, K.MODE, :]
        new_fast = (arr == K.MODE_FAST) & (cur != K.MODE_FAST)
        sign = np.where(S[:, K.Z, :] >= 0.0, 1.0, -1.0)
        S[:, K.MSIGN, :] = np.where(new_fast, sign, S[:, K.MSIGN, :])
        S[:, K.MODE, :] = arr

    def transition_dofs(self, dofs: Sequence[int], modes: Sequence[int]) -> None:
        """:meth:`transition` for a few DoFs of an unbatched network, in plain Python; the
        other DoFs keep their modes.  Same effect as :meth:`transition` with the full array
        (tested equal), for a manager that changes the modes of a handful of DoFs."""
        if self.batched:
            raise ValueError("transition_dofs: only for an unbatched network (use transition)")
        idx = self._dof_index(dofs)
        new = list(modes)
        if len(new) != len(idx):
            raise ValueError(f"mode: expected {len(idx)} values (one per DoF), got {len(new)}")
        if any(m not in (0, 1, 2) for m in new):
            raise ValueError("mode: expected 0 (none), 1 (fast) or 2 (stop)")
        mode, msign, sz = self._smode, self._smsign, self._sz
        for i, m in zip(idx, new, strict=True):
            if m == K.MODE_FAST and mode[i] != K.MODE_FAST:
                msign[i] = 1.0 if sz[i] >= 0.0 else -1.0
            mode[i] = float(m)

    def freeze(self, mask: ArrayLike) -> None:
        """Drum hit (Eqs 1-2): hold the masked DoFs where they are; they resume by themselves.

        An unperturbed copy of ``(x, z)`` runs on; once it comes back past the held position
        (after at least ``freeze_min_steps`` substeps), the state is reset to the copy, so the
        DoF goes on in phase with where it would have been.
        """
        m = self._mask("mask", mask) & (self._S[:, K.FROZEN, :] < 0.5)
        S = self._S
        S[:, K.XHAT, :][m] = S[:, K.X, :][m]
        S[:, K.XS, :][m] = S[:, K.X, :][m]
        S[:, K.ZS, :][m] = S[:, K.Z, :][m]
        S[:, K.FCOUNT, :][m] = 0.0
        S[:, K.FROZEN, :][m] = 1.0

    def thaw(self, mask: ArrayLike) -> None:
        """End a freeze where the DoFs are: each goes on from its held position at rest
        (``z`` = 0: at an extreme of its rhythm, no velocity; no jump), not from the unperturbed
        copy's phase.  For a manager that gives a frozen DoF something else to do (another
        goal, a rest), which the copy's phase no longer describes."""
        m = self._mask("mask", mask) & (self._S[:, K.FROZEN, :] > 0.5)
        self._S[:, K.Z, :][m] = 0.0
        self._S[:, K.FROZEN, :][m] = 0.0

    def release(self, mask: ArrayLike) -> None:
        """End a freeze now: the state jumps to the unperturbed copy."""
        m = self._mask("mask", mask) & (self._S[:, K.FROZEN, :] > 0.5)
        S = self._S
        S[:, K.X, :][m] = S[:, K.XS, :][m]
        S[:, K.Z, :][m] = S[:, K.ZS, :][m]
        S[:, K.FROZEN, :][m] = 0.0

    # ------------------------------------------------------------------ integration
    def step(self) -> np.ndarray:
        """Advance one ``dt``; returns the output angles ``x``, shape ``(n,)`` or ``(B, n)``."""
        self._kernel(self._S, self._P, self._CL, self._C, self._h, self.substeps)
        self.t += self.dt
        if self.batched:
            return self._S[:, K.X, :].copy()
        return self._S[0, K.X, :].copy()

    def run(self, duration: float) -> np.ndarray:
        """Advance ``duration`` seconds; returns x at every step, shape ``(steps, n)``.

        With a batch the shape is ``(steps, B, n)``.
        """
        d = finite_array("duration", duration)
        if d.shape != () or float(d) < 0.0:
            raise ValueError(f"duration: expected a non-negative number, got {duration!r}")
        steps = round(float(d) / self.dt)
        out = np.empty((steps, self.batch, self.n))
        K.run_serial(self._S, self._P, self._CL, self._C, self._h, self.substeps, steps, out)
        self.t += steps * self.dt
        return out if self.batched else out[:, 0, :]

    _VIEWS = ("_mu", "_amp", "_anorm", "_g0", "_sw", "_sx", "_sy", "_sz", "_sh", "_smode",
              "_smsign")  # fmt: skip

    def _views(self) -> None:
        """Memoryviews of the rows that set_dofs and transition_dofs write (item access on a
        1-D memoryview is the cheapest from plain Python; the arrays are never reallocated)."""
        P, S = self._P[0], self._S[0]
        rows = (P[K.MU], P[K.AMP], P[K.ANORM], P[K.G0], P[K.SW], S[K.X], S[K.Y], S[K.Z],
                S[K.H], S[K.MODE], S[K.MSIGN])  # fmt: skip
        for name, row in zip(self._VIEWS, rows, strict=True):
            setattr(self, name, memoryview(row))

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()  # memoryviews do not pickle: rebuilt on load
        for name in self._VIEWS:
            del state[name]
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._views()

    def snapshot(self) -> dict[str, np.ndarray]:
        """A copy of the whole internal state (for reset or comparison)."""
        return {"S": self._S.copy(), "CL": self._CL.copy(), "t": np.array(self.t)}

    def restore(self, snap: Mapping[str, np.ndarray]) -> None:
        """Put back a state taken by :meth:`snapshot`."""
        self._S[:] = snap["S"]
        self._CL[:] = snap["CL"]
        self.t = float(snap["t"])
