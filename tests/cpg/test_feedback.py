"""The Eq 16 zones and the modes they request (seed Fig. 11)."""

from __future__ import annotations

import numpy as np
import pytest

from icub_cpg.cpg import FAST, NONE, STOP, MotorPrimitives, eq16_mode, eq16_modes, phase_of, zone
from icub_cpg.cpg.feedback import END_OF_STANCE, END_OF_SWING, LATE_SWING, MID


def _at(phase: float, amp: float = 0.2) -> tuple[np.ndarray, np.ndarray]:
    th = 2 * np.pi * np.atleast_1d(phase)
    return amp * np.cos(th), amp * np.sin(th)


@pytest.mark.parametrize(
    ("phase", "expected"),
    [(0.1, MID), (0.3, LATE_SWING), (0.47, END_OF_SWING), (0.6, MID), (0.97, END_OF_STANCE)],
)
def test_zones(phase: float, expected: int) -> None:
    assert zone(*_at(phase))[0] == expected
    assert phase_of(*_at(phase))[0] == pytest.approx(phase)


def test_primitive_phase_agrees_with_zone_convention() -> None:
    mp = MotorPrimitives(n=1)
    mp.set(mu=0.04, omega=np.pi)
    mp.state["x"][:] = 0.2
    mp.state["z"][:] = 1e-9
    mp.run(0.5)  # a quarter cycle into the 2 s cycle: mid swing, z > 0
    assert mp.state["z"][0] > 0
    assert mp.phase()[0] == pytest.approx(0.25, abs=0.01)


def test_modes_follow_the_seed_policies() -> None:
    ph = np.array([0.97, 0.97, 0.97, 0.47, 0.47, 0.3, 0.3, 0.6])
    x, z = _at(ph)
    contact = np.array([True, True, False, True, False, True, False, False])
    support = np.array([False, True, True, True, True, True, True, True])
    modes = eq16_modes(x, z, contact, support)
    assert modes.tolist() == [STOP, NONE, FAST, FAST, STOP, FAST, NONE, NONE]


def test_late_swing_start_moves_the_touchdown_zone() -> None:
    """With ``late_swing`` 0.35 a touchdown at phase 0.3 no longer ends the swing; at 0.4 it
    still does, and the end-of-swing zone is unchanged."""
    ph = np.array([0.3, 0.34, 0.36, 0.4, 0.47])
    x, z = _at(ph)
    assert zone(x, z, late_swing=0.35).tolist() == [MID, MID, LATE_SWING, LATE_SWING, END_OF_SWING]
    on = np.ones(len(ph), bool)
    assert eq16_modes(x, z, on, on, late_swing=0.35).tolist() == [NONE, NONE, FAST, FAST, FAST]


def test_zone_width_is_checked() -> None:
    with pytest.raises(ValueError, match=r"^width:"):
        zone(*_at(0.1), width=0.3)
    with pytest.raises(ValueError, match=r"^late_swing:"):
        zone(*_at(0.1), late_swing=0.6)


def test_scalar_mode_equals_the_array_form() -> None:
    """The per-limb form the crawler calls every tick applies the same rules, including at the
    zone edges and with the swing-end stop switched off."""
    rng = np.random.default_rng(7)
    edges = np.array([0.0, 0.25, 0.35, 0.45, 0.5, 0.95, 0.999])
    ph = np.concatenate([rng.random(3000), np.repeat(edges, 40)])
    x, z = _at(ph)
    flags = rng.random((4, len(ph))) < 0.5
    for stop, late in ((True, 0.25), (False, 0.25), (True, 0.35), (True, 0.48), (False, 0.5)):
        ref = eq16_modes(x, z, flags[0], flags[1], stop_at_swing_end=stop,
                         touchdown=flags[2], lost=flags[3], late_swing=late)  # fmt: skip
        got = [eq16_mode(p, *f, stop_at_swing_end=stop, late_swing=late)
               for p, f in zip(phase_of(x, z), flags.T, strict=True)]  # fmt: skip
        assert np.array_equal(got, ref)
        assert set(np.unique(ref)) == {NONE, FAST, STOP}
