"""Events, jumps and bending of a frequency-response curve: dataclasses whose to_dict gives
the JSON layout of the curve's output (`FrequencyResponse.to_dict`)."""

import json
from types import SimpleNamespace

import numpy as np
import pytest

from demembrane.analyses.orbit_events import (
    Bending,
    EventKind,
    find_events,
    find_jumps,
    peak_bending,
)


def _orbit(om, amp, stable):
    return SimpleNamespace(omega=om, amplitude=amp, stable=stable, multipliers=np.array([0.5, 0.3]))


#: An S-shaped (hardening) curve: up to a fold at Ω ≈ 2.3, back to a fold at Ω ≈ 2.1, on up.
S_CURVE = [
    _orbit(om, a, st)
    for om, a, st in zip(
        [2.0, 2.1, 2.2, 2.3, 2.25, 2.15, 2.1, 2.15, 2.25, 2.35, 2.4],
        [0.1, 0.12, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.3],
        [True] * 4 + [False] * 3 + [True] * 4,
    )
]
TANGENTS = [1, 1, 1, 1, -1, -1, -1, 1, 1, 1, 1]  # dΩ/ds


def test_folds_and_the_jumps_of_sweeping_up_and_down():
    ev = find_events(S_CURVE, TANGENTS, np.zeros(len(S_CURVE), int))
    assert [e.kind for e in ev] == [EventKind.FOLD, EventKind.FOLD]
    # interpolated halfway, where dΩ/ds = ±1 changes sign
    assert ev[0].omega == pytest.approx(2.275) and ev[1].omega == pytest.approx(2.125)
    j = find_jumps(S_CURVE, ev)
    (up,), (down,) = j.sweep_up, j.sweep_down
    assert up.omega == ev[0].omega and up.from_amplitude == ev[0].amplitude
    # the landing orbits: on the stable upper branch (up), on the lower one (down)
    assert up.to_amplitude == [pytest.approx(0.4625)]
    assert down.to_amplitude == [pytest.approx(0.1275)]
    d = json.loads(json.dumps({"events": [e.to_dict() for e in ev], "jumps": j.to_dict()}))
    assert d["events"][0] == {"type": "fold", "omega": ev[0].omega, "amplitude": ev[0].amplitude,
                              "branch": 0}  # fmt: skip
    assert list(d["jumps"]) == ["sweep_up", "sweep_down"]
    assert list(d["jumps"]["sweep_up"][0]) == ["omega", "from_amplitude", "to_amplitude"]


def test_no_fold_no_jump():
    ev = find_events(S_CURVE[:4], TANGENTS[:4], np.zeros(4, int))
    assert ev == [] and find_jumps(S_CURVE[:4], ev).to_dict() == {"sweep_up": [], "sweep_down": []}


NATURAL = np.array([2.3, 3.8, 5.5])


def test_bending_from_the_peak_and_from_a_backbone():
    om, amp = np.array([2.0, 2.25, 2.4]), np.array([0.1, 0.3, 0.2])
    b = peak_bending(om, amp, NATURAL, voltage=0.1)
    assert b == Bending(2.25, 0.3, 1, 2.3, 1, "softening", "peak")  # the peak below ω1
    assert list(b.to_dict()) == [
        "peak_omega", "peak_amplitude", "mode", "natural_frequency", "order", "bending", "from",
    ]  # fmt: skip
    bb = SimpleNamespace(mode=1, bending="hardening", relative_shift=0.01)
    d = peak_bending(om, amp, NATURAL, voltage=0.1, backbone=bb).to_dict()
    assert (d["bending"], d["from"], d["relative_shift"]) == ("hardening", "backbone", 0.01)
    assert list(d)[-1] == "relative_shift"
    # φdc = 0: the excitation is at 2Ω, so the peak at Ω = 1.15 is mode 1's resonance
    b0 = peak_bending(om / 2, amp, NATURAL, voltage=0.0)
    assert (b0.mode, b0.order) == (1, 1)
    assert peak_bending(np.array([]), np.array([]), NATURAL, 0.1) is None
