"""Frequency-response curves by pseudo-arclength continuation of periodic orbits in Ω.

Each branch is followed through its folds by `omega_continuation.continue_branch`: backbone
bending (softening or hardening), folds, and between two folds the coexisting orbits behind
the jumps and hysteresis of sweeping Ω up and down (`orbit_events`).  All values are
normalised (docs/model.md): Ω in √(μ/ρ)/A, amplitudes in A.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NumericalError, check_finite
from ..membrane import Damping, Membrane, MembraneSpec, as_membrane
from .display import SummaryHTML
from .omega_continuation import continue_branch
from .orbit_events import Bending, Event, Jumps, find_events, find_jumps, peak_bending, resonance
from .period_map import PeriodMap
from .periodic import orbit_from
from .shooting import shoot_or_ramp
from .time_steps import DEFAULT_MEMORY_LIMIT, check_memory_limit, format_bytes

#: The most points asked of one frequency response (`count`); the continuation may take up
#: to five times as many orbits.
MAX_COUNT = 2000


@dataclass(frozen=True, eq=False)
class FrequencyResponse(SummaryHTML):
    """Periodic orbits along Ω, in the order of the continuation.

    orbits : the `PeriodicOrbit` at every point; branch : the branch index of each point
    (a second branch is continued down from the top of the range when the first does not
    reach it — as without damping, where the resonance curve has two branches).
    events : the folds, period doublings and Neimark–Sacker points between points
    (`orbit_events.Event`, linearly interpolated).
    jumps : where sweeping Ω up (or down) leaves the end of a stable branch at a fold.
    voltage : φdc of the curve (the excitation frequency is Ω, or 2Ω when it is 0).
    """

    orbits: list = field(repr=False)
    branch: np.ndarray = field(repr=False)
    events: list[Event]
    jumps: Jumps
    natural_frequencies: np.ndarray = field(repr=False)
    conservative: bool = False
    ac: float = 0.0
    voltage: float = 0.0
    stats: dict = field(default_factory=dict, repr=False)
    notes: list = field(default_factory=list)
    backbone: object = None  # `backbone.Backbone` of the resonant mode, if computed

    @property
    def omega(self) -> np.ndarray:
        return np.array([o.omega for o in self.orbits])

    @property
    def amplitude(self) -> np.ndarray:
        return np.array([o.amplitude for o in self.orbits])

    @property
    def stable(self) -> np.ndarray:
        return np.array([o.stable for o in self.orbits])

    @property
    def max_modulus(self) -> np.ndarray:
        return np.array([o.max_modulus for o in self.orbits])

    def bending(self) -> Bending | None:
        """The peak of the curve, the nearest natural frequency and how the resonance bends:
        from the backbone of that mode when computed (its free-oscillation frequency against
        amplitude), else from the side of the natural frequency the peak lies on (which
        damping also moves).  None for a curve without orbits."""
        return peak_bending(
            self.omega, self.amplitude, self.natural_frequencies, self.voltage, self.backbone
        )

    def _summary_fields(self) -> dict:
        return {
            "points": len(self.orbits),
            "ac": self.ac,
            "events": len(self.events),
            "conservative": self.conservative,
        }

    def to_dict(self, multipliers: int = 6) -> dict:
        return {
            "ac": self.ac,
            "conservative": self.conservative,
            "points": [
                o.to_dict(multipliers) | {"branch": int(b)}
                for o, b in zip(self.orbits, self.branch)
            ],
            "events": [e.to_dict() for e in self.events],
            "jumps": self.jumps.to_dict(),
            "bending": None if (b := self.bending()) is None else b.to_dict(),
            "backbone": self.backbone.to_dict() if self.backbone is not None else None,
            "natural_frequencies": self.natural_frequencies.tolist(),
            "notes": self.notes,
            "stats": self.stats,
        }

    def to_xarray(self):
        import xarray as xr

        mu = np.array([o.multipliers for o in self.orbits])
        return xr.Dataset(
            {
                "amplitude": ("point", self.amplitude, {"units": "A"}),
                "stable": ("point", self.stable.astype(int)),
                "max_modulus": ("point", self.max_modulus),
                "branch": ("point", self.branch),
                "flags": ("point", np.array(["; ".join(o.flags) for o in self.orbits], dtype=str)),
                "multiplier_real": (("point", "k"), mu.real),
                "multiplier_imag": (("point", "k"), mu.imag),
            },
            coords={"omega": ("point", self.omega)},
            attrs={"ac": self.ac, "conservative": int(self.conservative)},
        )

    def plot(self, ax=None):
        from ..plotting import plot_frequency_response

        return plot_frequency_response(self, ax=ax)


def frequency_response(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float,
    ac: float,
    omega_start: float,
    omega_stop: float,
    count: int = 100,
    *,
    damping: Damping | None = None,
    periods: int = 1,
    max_points: int | None = None,
    max_amplitude: float = 1.0,
    with_backbone: bool = True,
    breakdown_field: float | None = None,
    memory_limit: float = DEFAULT_MEMORY_LIMIT,
    progress=None,
) -> FrequencyResponse:
    """Continue the periodic response to P and φ = φdc + φac sin Ωt (eq 24) in Ω from
    `omega_start` to `omega_stop`.

    `membrane` is a `Membrane` or a `MembraneSpec`; `pressure` P, `voltage` φdc, `ac` φac
    and Ω are normalised (docs/model.md).  The step in arclength is at most the spacing
    (stop − start)/(count − 1), smaller where the curve bends.  If the branch from the
    start leaves the range elsewhere (or stops), a second branch is continued back from the
    stop.  A branch also ends where the amplitude (max − min of the apex height) passes
    `max_amplitude` (units A): without damping, resonant branches grow without bound.
    `count` ≤ `MAX_COUNT`; the orbits kept (each with its multipliers, eigenvectors and apex
    history) must fit `memory_limit` bytes.  Each orbit carries its flags (loss of tension;
    breakdown with `breakdown_field`, normalised by √(μ/ε)).  With `with_backbone`, the
    backbone of the mode nearest the peak tells how the resonance bends.  `progress`, if
    given, is called as ``progress(stage, done, total)``: per branch, the per cent of the
    range [Ω_start, Ω_stop] its last orbit has reached.
    """
    a, lo, hi = _check_range(ac, omega_start, omega_stop, count, max_points, max_amplitude)
    t0 = time.perf_counter()
    memory_limit = check_memory_limit(memory_limit)
    membrane = as_membrane(membrane, "dynamics")
    pm = PeriodMap(membrane, pressure, voltage, damping=damping, periods=periods, omega_min=lo)
    max_points = max_points or 5 * count
    _check_memory(pm, max_points, memory_limit)
    orbits, branch, tom, notes = _trace(
        pm, a, lo, hi, (hi - lo) / (count - 1), max_points, max_amplitude, breakdown_field,
        progress,
    )  # fmt: skip
    events = find_events(orbits, tom, branch)
    bb = None
    if with_backbone and orbits:
        bb = _backbone_of_peak(membrane, pressure, voltage, orbits, pm)
        if bb is not None:
            notes += bb.notes
    if pm.conservative:
        notes.append(
            "no damping: the system is conservative, so stability is at best neutral "
            "(multipliers on the unit circle) and the resonance curve has two branches"
        )
    stats = {
        "elapsed_s": time.perf_counter() - t0,
        "steps_per_orbit": pm.steps,
        "dc": pm.voltage,
        "pressure": pm.pressure,
        "points": len(orbits),
    }
    return FrequencyResponse(
        orbits,
        branch,
        events,
        find_jumps(orbits, events),
        pm.natural,
        pm.conservative,
        a,
        pm.voltage,
        stats,
        notes,
        bb,
    )


def _check_range(ac, omega_start, omega_stop, count, max_points, max_amplitude):
    """(φac, Ω start, Ω stop), each input checked (InputError naming it)."""
    a = check_finite("ac", ac)
    lo = check_finite("omega_start", omega_start)
    hi = check_finite("omega_stop", omega_stop)
    if lo <= 0:
        raise InputError(f"omega_start must be > 0, got {lo:g}", parameter="omega_start")
    if not hi > lo:
        raise InputError(
            f"omega_stop must exceed omega_start (the range runs upward), got {lo:g} to {hi:g}",
            parameter="omega_stop",
        )
    if not (isinstance(count, (int, np.integer)) and not isinstance(count, bool) and count >= 2):
        raise InputError(f"count must be an integer ≥ 2, got {count!r}", parameter="count")
    if count > MAX_COUNT:
        raise InputError(f"count must be at most {MAX_COUNT}, got {count}", parameter="count")
    if max_points is not None and not (
        isinstance(max_points, (int, np.integer)) and 1 <= max_points <= 5 * MAX_COUNT
    ):
        raise InputError(
            f"max_points must be an integer in 1…{5 * MAX_COUNT}, got {max_points!r}",
            parameter="max_points",
        )
    if not check_finite("max_amplitude", max_amplitude) > 0:
        raise InputError(
            f"max_amplitude must be > 0, got {max_amplitude!r}", parameter="max_amplitude"
        )
    if a < 0:
        raise InputError(f"ac must be ≥ 0, got {a:g}", parameter="ac")
    return a, lo, hi


def _check_memory(pm, max_points, memory_limit):
    """Refuse a curve whose `max_points` orbits (multipliers, eigenvectors, apex history)
    may take more than `memory_limit` bytes."""
    need = max_points * (16.0 * (2 * pm.n) ** 2 + 48.0 * (pm.steps + 1) + 64.0 * pm.n)
    if need > memory_limit:
        raise InputError(
            f"the frequency response may keep {max_points} orbits of {pm.steps} steps, about "
            f"{format_bytes(need)}, over memory_limit = {format_bytes(memory_limit)}: lower "
            "count, raise omega_start, or raise memory_limit",
            parameter="memory_limit",
        )


def _per_cent(progress, b, lo, hi):
    """Ω → ``progress(stage, per cent of [lo, hi] covered, 100)`` of branch `b` (up from
    `lo`, or down from `hi`); None without `progress`."""
    if progress is None:
        return None
    stage = "branch up from the start" if b == 0 else "branch down from the stop"

    def report(om):
        covered = (om - lo) if b == 0 else (hi - om)
        progress(stage, int(round(100 * min(max(covered / (hi - lo), 0.0), 1.0))), 100)

    return report


def _trace(pm, a, lo, hi, hmax, max_points, max_amplitude, breakdown_field, progress=None):
    """The orbits in [lo, hi] of the branch continued up from `lo` and, if it does not
    reach `hi`, of a second one continued down from `hi`: (orbits, branch index of each
    as an array, dΩ/ds at each, notes on where a branch ended early)."""
    orbits, branch, tom, notes = [], [], [], []
    reached_top = False
    for b, (om0, direction) in enumerate(((lo, 1.0), (hi, -1.0))):
        if b == 1 and reached_top:
            break
        y0, _, _, _ = shoot_or_ramp(pm, om0, a)
        pts, reason = continue_branch(
            pm, a, y0, om0, direction, lo, hi, hmax, max_points, max_amplitude,
            progress=_per_cent(progress, b, lo, hi),
        )  # fmt: skip
        if b == 0:
            reached_top = pts[-1][1] >= hi
        if reason != "range":
            notes.append(f"branch {b}: {reason} at Ω = {pts[-1][1]:.5g}")
        for y, om, mon, t_om in pts:
            if not (lo - 1e-12 <= om <= hi + 1e-12):
                continue
            orbits.append(
                orbit_from(pm, y, om, a, mon, 0, 0.0, 0.0, breakdown_field=breakdown_field)
            )
            branch.append(b)
            tom.append(t_om)
    top = max((o.omega for o in orbits), default=lo)
    if reached_top and top < hi * (1 - 1e-9):
        # the step that left the range is dropped: say where the returned curve ends
        notes.append(
            f"the last orbit in the range is at Ω = {top:.5g}: the next continuation step "
            "passed the end of the range (a larger count gives a finer curve up to it)"
        )
    return orbits, np.array(branch), tom, notes


def _backbone_of_peak(membrane, pressure, voltage, orbits, pm):
    """The backbone of the mode nearest the curve's peak, up to the peak's amplitude."""
    from .backbone import backbone

    amp = np.array([o.amplitude for o in orbits])
    k = int(np.argmax(amp))
    exc = orbits[k].omega * (2 if pm.voltage == 0.0 else 1)
    n = resonance(pm.natural, exc)[0] + 1
    psi = pm.modes[:, n - 1]
    if abs(psi[0]) < 1e-3:  # an in-plane mode: the apex hardly moves
        return None
    try:
        return backbone(membrane, pressure, voltage, n, max(amp[k], 1e-3) / (2 * abs(psi[0])), 10)
    except NumericalError:
        return None


__all__ = ["FrequencyResponse", "frequency_response"]
