"""What a frequency-response curve shows: its events, the jumps of a sweep in Ω, and how
its resonance bends (`frequency_response.FrequencyResponse`).

Events lie between two orbits of one branch, where a test function changes sign:
a fold (dΩ/ds), a period doubling (det(M + I), a multiplier through −1) or a
Neimark–Sacker point (the count of complex multipliers outside the unit circle), each
placed by linear interpolation in the test function.  All values are normalised
(docs/model.md): Ω in √(μ/ρ)/A, amplitudes (max − min of the apex height) in A.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np


class EventKind(str, Enum):
    """The kind of a bifurcation between two orbits of a curve."""

    FOLD = "fold"
    PERIOD_DOUBLING = "period doubling"
    NEIMARK_SACKER = "Neimark-Sacker"


@dataclass(frozen=True)
class Event:
    """A fold, period doubling or Neimark–Sacker point at (Ω, amplitude) on `branch`."""

    kind: EventKind
    omega: float
    amplitude: float
    branch: int

    def to_dict(self) -> dict:
        return {
            "type": self.kind.value,
            "omega": self.omega,
            "amplitude": self.amplitude,
            "branch": self.branch,
        }


@dataclass(frozen=True)
class Jump:
    """Where a sweep in Ω leaves a stable branch at a fold (Ω, `from_amplitude`), and the
    amplitudes of the stable orbits at that Ω elsewhere on the curve (None: none there)."""

    omega: float
    from_amplitude: float
    to_amplitude: list | None

    def to_dict(self) -> dict:
        return {
            "omega": self.omega,
            "from_amplitude": self.from_amplitude,
            "to_amplitude": self.to_amplitude,
        }


@dataclass(frozen=True)
class Jumps:
    """The jumps of sweeping Ω up (at folds that are local maxima of Ω) and down (minima)."""

    sweep_up: list
    sweep_down: list

    def to_dict(self) -> dict:
        return {
            "sweep_up": [j.to_dict() for j in self.sweep_up],
            "sweep_down": [j.to_dict() for j in self.sweep_down],
        }


@dataclass(frozen=True)
class Bending:
    """The peak of a curve and how its resonance bends.

    peak_omega, peak_amplitude : the orbit of largest amplitude; mode, natural_frequency :
    the resonant mode n and ω_n; order : m of the resonance m·Ω_e ≈ ω_n (1; 2, 3:
    superharmonic; Ω_e the excitation frequency); kind : "softening", "hardening" (or, from a
    backbone, "nearly linear", "undetermined"); source : "peak" (the side of ω_n the peak
    lies on, which damping also moves) or "backbone" (the free oscillation's frequency
    against amplitude, `backbone.Backbone`), whose relative frequency shift is
    `relative_shift` (None from the peak).
    """

    peak_omega: float
    peak_amplitude: float
    mode: int
    natural_frequency: float
    order: int
    kind: str
    source: str
    relative_shift: float | None = None

    def to_dict(self) -> dict:
        out = {
            "peak_omega": self.peak_omega,
            "peak_amplitude": self.peak_amplitude,
            "mode": self.mode,
            "natural_frequency": self.natural_frequency,
            "order": self.order,
            "bending": self.kind,
            "from": self.source,
        }
        if self.relative_shift is not None:
            out["relative_shift"] = self.relative_shift
        return out


def _outside_complex(o) -> int:
    """How many complex multipliers lie outside the unit circle."""
    mu = o.multipliers
    return int(np.sum((np.abs(mu) > 1 + 1e-6) & (np.abs(mu.imag) > 1e-9)))


def _event(a, b, fa, fb, kind, branch) -> Event:
    """An event between orbits a and b where a test function goes from fa to fb."""
    s = fa / (fa - fb) if fa != fb else 0.5
    return Event(
        kind,
        float(a.omega + s * (b.omega - a.omega)),
        float(a.amplitude + s * (b.amplitude - a.amplitude)),
        int(branch),
    )


def find_events(orbits, tangents_om, branch) -> list[Event]:
    """Folds (dΩ/ds, `tangents_om`, changes sign), period doubling (det(M + I) changes
    sign) and Neimark–Sacker points (the count of complex multipliers outside the circle
    changes) between consecutive orbits of one branch."""
    ev = []
    for i in range(len(orbits) - 1):
        if branch[i] != branch[i + 1]:
            continue
        a, b = orbits[i], orbits[i + 1]
        if tangents_om[i] * tangents_om[i + 1] < 0:
            ev.append(_event(a, b, tangents_om[i], tangents_om[i + 1], EventKind.FOLD, branch[i]))
        pa, pb = np.prod(a.multipliers + 1).real, np.prod(b.multipliers + 1).real
        if pa * pb < 0:
            ev.append(_event(a, b, pa, pb, EventKind.PERIOD_DOUBLING, branch[i]))
        na, nb = _outside_complex(a), _outside_complex(b)
        if na != nb:
            ev.append(_event(a, b, na - 1.0, nb - 1.0, EventKind.NEIMARK_SACKER, branch[i]))
    return ev


def find_jumps(orbits, events: list[Event]) -> Jumps:
    """A fold at a local maximum of Ω ends the stable curve for an upward sweep; one at a
    local minimum, for a downward sweep.  The landing orbit: a stable orbit at that Ω on
    another part of the curve (linearly interpolated), if the curve holds one."""
    om = np.array([o.omega for o in orbits])
    amp = np.array([o.amplitude for o in orbits])
    st = np.array([o.stable for o in orbits])
    up, down = [], []
    for e in events:
        if e.kind is not EventKind.FOLD:
            continue
        i = int(np.argmin(np.abs(om - e.omega) + np.abs(amp - e.amplitude)))
        lo, hi = max(0, i - 2), min(len(om), i + 3)
        is_max = om[i] >= om[lo:hi].max() - 1e-12
        land = []
        for j in range(len(om) - 1):
            if lo - 1 <= j <= hi:
                continue
            if (om[j] - e.omega) * (om[j + 1] - e.omega) <= 0 and st[j] and st[j + 1]:
                s = (e.omega - om[j]) / (om[j + 1] - om[j]) if om[j + 1] != om[j] else 0.0
                land.append(float(amp[j] + s * (amp[j + 1] - amp[j])))
        (up if is_max else down).append(Jump(e.omega, e.amplitude, land or None))
    return Jumps(up, down)


def resonance(natural, exc, orders=(1, 2, 3), tol=0.05) -> tuple[int, int]:
    """(index n, order m) of the resonance m·Ω_e ≈ ω_n behind a peak at excitation Ω_e:
    the lowest order with a natural frequency within `tol` (relative; a damped peak sits a
    little off ω_n), else the nearest of all."""
    w = np.asarray(natural)[:12]
    cands = [(abs(m * exc / wn - 1), i, m) for m in orders for i, wn in enumerate(w)]
    for m in orders:
        best = min(c for c in cands if c[2] == m)
        if best[0] < tol:
            return best[1], best[2]
    best = min(cands)
    return best[1], best[2]


def peak_bending(omega, amplitude, natural, voltage: float, backbone=None) -> Bending | None:
    """The `Bending` of a curve of orbits at Ω `omega` with `amplitude`: the peak, the
    resonance nearest it (`resonance`; the excitation frequency is Ω, or 2Ω when φdc =
    `voltage` = 0) and, with the `backbone` of that mode, its bending."""
    if len(omega) == 0:
        return None
    k = int(np.argmax(amplitude))
    om = omega[k]
    exc = om * (2 if voltage == 0.0 else 1)
    n, order = resonance(natural, exc)
    w = natural
    peak = (float(om), float(amplitude[k]), n + 1, float(w[n]), order)
    if backbone is not None and backbone.mode == n + 1:
        return Bending(*peak, backbone.bending, "backbone", backbone.relative_shift)
    return Bending(*peak, "softening" if order * exc < w[n] else "hardening", "peak")
