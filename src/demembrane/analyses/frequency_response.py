"""Frequency-response curves by pseudo-arclength continuation of periodic orbits in Ω.

The unknowns are the orbit's start state y and the AC frequency Ω; the equations are
Φ(y; Ω) − y = 0 (`periodic.PeriodMap`) and the arclength condition, whose bordered
Jacobian [[∂Φ/∂y − I, ∂Φ/∂Ω], [tᵀ]] stays regular at folds, so the curve is followed through
them: backbone bending (softening or hardening), folds, and between two folds the
coexisting orbits behind the jumps and hysteresis of sweeping Ω up and down.  ∂Φ/∂Ω is a
central difference of the period map (two plain integrations, cheap beside the monodromy).

The arclength metric weighs Ω against the orbit state through `STATE_SCALE`: an RMS change
of STATE_SCALE in the components of y counts as much as a unit change of Ω.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NumericalError, check_finite
from ..membrane import Membrane
from .display import SummaryHTML
from .periodic import PeriodicOrbit, PeriodMap, _orbit_from, shoot_or_ramp
from .response import DEFAULT_MEMORY_LIMIT, _gib, check_memory_limit

#: The most points asked of one frequency response (`count`); the continuation may take up
#: to five times as many orbits.
MAX_COUNT = 2000

#: The state change (RMS over the components of y, units A and A/time) that the arclength
#: metric equates with a unit change of Ω.
STATE_SCALE = 1.0


@dataclass(frozen=True, eq=False)
class FrequencyResponse(SummaryHTML):
    """Periodic orbits along Ω, in the order of the continuation.

    orbits : the `PeriodicOrbit` at every point; branch : the branch index of each point
    (a second branch is continued down from the top of the range when the first does not
    reach it — as without damping, where the resonance curve has two branches).
    events : folds, period doublings and Neimark–Sacker points between points, each
    {"type", "omega", "amplitude", "branch"} (linearly interpolated).
    jumps : where sweeping Ω up (or down) leaves the end of a stable branch at a fold.
    """

    orbits: list = field(repr=False)
    branch: np.ndarray = field(repr=False)
    events: list
    jumps: dict
    natural_frequencies: np.ndarray = field(repr=False)
    conservative: bool = False
    ac: float = 0.0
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

    def bending(self) -> dict | None:
        """The peak of the curve, the nearest natural frequency and how the resonance bends:
        from the backbone of that mode when computed (its free-oscillation frequency against
        amplitude), else from the side of the natural frequency the peak lies on (which
        damping also moves)."""
        if not self.orbits:
            return None
        k = int(np.argmax(self.amplitude))
        om = self.omega[k]
        # the excitation frequency is Ω, or 2Ω when Φdc = 0
        exc = om * (2 if self.stats.get("dc", 1.0) == 0.0 else 1)
        n, order = _resonance(self.natural_frequencies, exc)
        w = self.natural_frequencies
        out = {
            "peak_omega": float(om),
            "peak_amplitude": float(self.amplitude[k]),
            "mode": n + 1,
            "natural_frequency": float(w[n]),
            "order": order,  # the peak is where order·Ω_e ≈ ω_n (2, 3: superharmonic)
            "bending": "softening" if order * exc < w[n] else "hardening",
            "from": "peak",
        }
        if self.backbone is not None and self.backbone.mode == n + 1:
            out.update(
                bending=self.backbone.bending,
                relative_shift=self.backbone.relative_shift,
                **{"from": "backbone"},
            )
        return out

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
            "events": self.events,
            "jumps": self.jumps,
            "bending": self.bending(),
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


def _outside_complex(o) -> int:
    """How many complex multipliers lie outside the unit circle."""
    mu = o.multipliers
    return int(np.sum((np.abs(mu) > 1 + 1e-6) & (np.abs(mu.imag) > 1e-9)))


def _event(a, b, fa, fb, typ, branch):
    """An event between orbits a and b where a test function goes from fa to fb."""
    s = fa / (fa - fb) if fa != fb else 0.5
    return {
        "type": typ,
        "omega": float(a.omega + s * (b.omega - a.omega)),
        "amplitude": float(a.amplitude + s * (b.amplitude - a.amplitude)),
        "branch": int(branch),
    }


def _events(orbits, tangents_om, branch):
    """Folds (dΩ/ds changes sign), period doubling (det(M + I) changes sign) and
    Neimark–Sacker points (the count of complex multipliers outside the circle changes)."""
    ev = []
    for i in range(len(orbits) - 1):
        if branch[i] != branch[i + 1]:
            continue
        a, b = orbits[i], orbits[i + 1]
        if tangents_om[i] * tangents_om[i + 1] < 0:
            ev.append(_event(a, b, tangents_om[i], tangents_om[i + 1], "fold", branch[i]))
        pa, pb = np.prod(a.multipliers + 1).real, np.prod(b.multipliers + 1).real
        if pa * pb < 0:
            ev.append(_event(a, b, pa, pb, "period doubling", branch[i]))
        na, nb = _outside_complex(a), _outside_complex(b)
        if na != nb:
            ev.append(_event(a, b, na - 1.0, nb - 1.0, "Neimark-Sacker", branch[i]))
    return ev


def _jumps(orbits, events):
    """A fold at a local maximum of Ω ends the stable curve for an upward sweep; one at a
    local minimum, for a downward sweep.  The landing orbit: a stable orbit at that Ω on
    another part of the curve (linearly interpolated), if the curve holds one."""
    om = np.array([o.omega for o in orbits])
    amp = np.array([o.amplitude for o in orbits])
    st = np.array([o.stable for o in orbits])
    up, down = [], []
    for e in events:
        if e["type"] != "fold":
            continue
        i = int(np.argmin(np.abs(om - e["omega"]) + np.abs(amp - e["amplitude"])))
        lo, hi = max(0, i - 2), min(len(om), i + 3)
        is_max = om[i] >= om[lo:hi].max() - 1e-12
        land = []
        for j in range(len(om) - 1):
            if lo - 1 <= j <= hi:
                continue
            if (om[j] - e["omega"]) * (om[j + 1] - e["omega"]) <= 0 and st[j] and st[j + 1]:
                s = (e["omega"] - om[j]) / (om[j + 1] - om[j]) if om[j + 1] != om[j] else 0.0
                land.append(float(amp[j] + s * (amp[j + 1] - amp[j])))
        jump = {"omega": e["omega"], "from_amplitude": e["amplitude"], "to_amplitude": land or None}
        (up if is_max else down).append(jump)
    return {"sweep_up": up, "sweep_down": down}


def _continue(pm, ac, y, om, direction, lo, hi, hmax, max_points, max_amplitude, tol=1e-9):
    """One branch from the orbit (y, Ω) in the direction of sign(dΩ) = `direction`."""
    n2 = y.size
    I = np.eye(n2)
    w = 1.0 / (STATE_SCALE * np.sqrt(n2))  # metric weight of the state components

    def jac(y, om):
        F, mon = pm(y, om, ac)
        e = 1e-6 * om
        Fom = (pm(y, om + e, ac, tangent=False)[0] - pm(y, om - e, ac, tangent=False)[0]) / (2 * e)
        return F - y, mon, Fom

    def tangent(mon, Fom, prev):
        J = np.zeros((n2 + 1, n2 + 1))
        J[:n2, :n2] = mon - I
        J[:n2, n2] = Fom
        J[n2, :] = prev
        rhs = np.zeros(n2 + 1)
        rhs[n2] = 1.0
        t = np.linalg.solve(J, rhs)
        t /= np.sqrt(w**2 * t[:n2] @ t[:n2] + t[n2] ** 2)
        return t if t @ prev > 0 else -t

    G, mon, Fom = jac(y, om)
    prev = np.zeros(n2 + 1)
    prev[n2] = direction
    t = tangent(mon, Fom, prev)
    pts = [(y.copy(), om, mon, t[n2])]
    h = 0.5 * hmax
    reason = "range"
    while len(pts) < max_points:
        Yp = np.concatenate([y, [om]]) + h * t
        Y = Yp.copy()
        ok = False
        its = 0
        for its in range(6):  # noqa: B007  (its is read after the loop)
            yy, oo = Y[:n2], Y[n2]
            if oo <= 0:
                break
            try:
                G, mon, Fom = jac(yy, oo)
            except NumericalError:
                break
            R = np.concatenate([G, [(w**2 * t[:n2]) @ (Y[:n2] - Yp[:n2]) + t[n2] * (oo - Yp[n2])]])
            if np.linalg.norm(G) / (1 + np.linalg.norm(yy)) < tol and abs(R[-1]) < 1e-9:
                ok = True
                break
            J = np.zeros((n2 + 1, n2 + 1))
            J[:n2, :n2] = mon - I
            J[:n2, n2] = Fom
            J[n2, :n2] = w**2 * t[:n2]
            J[n2, n2] = t[n2]
            Y = Y + np.linalg.solve(J, -R)
        if not ok:
            h *= 0.5
            if h < 1e-5 * hmax:
                reason = "the continuation stalled (the orbit may lose admissibility)"
                break
            continue
        y, om = Y[:n2].copy(), float(Y[n2])
        t = tangent(mon, Fom, t)
        pts.append((y.copy(), om, mon, t[n2]))
        if not (lo <= om <= hi):
            break
        if np.ptp(pm(y, om, ac, tangent=False, record=True)[2]) > max_amplitude:
            reason = f"the amplitude passed max_amplitude = {max_amplitude:g} A"
            break
        h = min(hmax, h * (1.5 if its <= 2 else (1.0 if its <= 3 else 0.6)))
    else:
        reason = "the point budget ran out"
    return pts, reason


def frequency_response(
    membrane: Membrane,
    pressure: float,
    dc: float,
    ac: float,
    omega_start: float,
    omega_stop: float,
    count: int = 100,
    *,
    damping=None,
    periods: int = 1,
    max_points: int | None = None,
    max_amplitude: float = 1.0,
    with_backbone: bool = True,
    breakdown_field: float | None = None,
    memory_limit: float = DEFAULT_MEMORY_LIMIT,
) -> FrequencyResponse:
    """Continue the periodic response in Ω from `omega_start` to `omega_stop`.

    The step in arclength is at most the spacing (stop − start)/(count − 1), smaller where
    the curve bends.  If the branch from the start leaves the range elsewhere (or stops),
    a second branch is continued back from the stop.  A branch also ends where the
    amplitude (max − min of the apex height) passes `max_amplitude` (units A): without
    damping, resonant branches grow without bound.  `count` ≤ `MAX_COUNT`; the orbits kept
    (each with its multipliers, eigenvectors and apex history) must fit `memory_limit`
    bytes.  Each orbit carries its flags (loss of tension; breakdown with
    `breakdown_field`, normalised by √(μ/ε)).
    """
    a = check_finite("ac", ac)
    lo = check_finite("omega_start", omega_start)
    hi = check_finite("omega_stop", omega_stop)
    if lo <= 0:
        raise InputError(f"omega_start must be > 0, got {lo:g}")
    if not hi > lo:
        raise InputError(
            f"omega_stop must exceed omega_start (the range runs upward), got {lo:g} to {hi:g}"
        )
    if not (isinstance(count, (int, np.integer)) and not isinstance(count, bool) and count >= 2):
        raise InputError(f"count must be an integer ≥ 2, got {count!r}")
    if count > MAX_COUNT:
        raise InputError(f"count must be at most {MAX_COUNT}, got {count}")
    if max_points is not None and not (
        isinstance(max_points, (int, np.integer)) and 1 <= max_points <= 5 * MAX_COUNT
    ):
        raise InputError(f"max_points must be an integer in 1…{5 * MAX_COUNT}, got {max_points!r}")
    if not check_finite("max_amplitude", max_amplitude) > 0:
        raise InputError(f"max_amplitude must be > 0, got {max_amplitude!r}")
    if a < 0:
        raise InputError(f"ac must be ≥ 0, got {a:g}")
    t0 = time.perf_counter()
    memory_limit = check_memory_limit(memory_limit)
    pm = PeriodMap(membrane, pressure, dc, damping=damping, periods=periods, omega_min=lo)
    hmax = (hi - lo) / (count - 1)
    max_points = max_points or 5 * count
    need = max_points * (16.0 * (2 * pm.n) ** 2 + 48.0 * (pm.steps + 1) + 64.0 * pm.n)
    if need > memory_limit:
        raise InputError(
            f"the frequency response may keep {max_points} orbits of {pm.steps} steps, about "
            f"{_gib(need)}, over memory_limit = {_gib(memory_limit)}: lower count, raise "
            "omega_start, or raise memory_limit"
        )
    orbits, branch, tom, notes = [], [], [], []
    reached_top = False
    for b, (om0, direction) in enumerate(((lo, 1.0), (hi, -1.0))):
        if b == 1 and reached_top:
            break
        y0, _, _, _ = shoot_or_ramp(pm, om0, a)
        pts, reason = _continue(pm, a, y0, om0, direction, lo, hi, hmax, max_points, max_amplitude)
        if b == 0:
            reached_top = pts[-1][1] >= hi
        if reason != "range":
            notes.append(f"branch {b}: {reason} at Ω = {pts[-1][1]:.5g}")
        for y, om, mon, t_om in pts:
            if not (lo - 1e-12 <= om <= hi + 1e-12):
                continue
            orbits.append(
                _orbit_from(pm, y, om, a, mon, 0, 0.0, 0.0, breakdown_field=breakdown_field)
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
    branch = np.array(branch)
    events = _events(orbits, tom, branch)
    bb = None
    if with_backbone and orbits:
        bb = _backbone_of_peak(membrane, pressure, dc, orbits, pm)
        if bb is not None:
            notes += bb.notes
    if pm.conservative:
        notes.append(
            "no damping: the system is conservative, so stability is at best neutral "
            "(multipliers on the unit circle) and the resonance curve has two branches"
        )
    return FrequencyResponse(
        orbits,
        branch,
        events,
        _jumps(orbits, events),
        pm.natural,
        pm.conservative,
        a,
        {
            "elapsed_s": time.perf_counter() - t0,
            "steps_per_orbit": pm.steps,
            "dc": pm.dc,
            "pressure": pm.pressure,
            "points": len(orbits),
        },
        notes,
        bb,
    )


def _resonance(natural, exc, orders=(1, 2, 3), tol=0.05):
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


def _backbone_of_peak(membrane, pressure, dc, orbits, pm):
    """The backbone of the mode nearest the curve's peak, up to the peak's amplitude."""
    from .backbone import backbone

    amp = np.array([o.amplitude for o in orbits])
    k = int(np.argmax(amp))
    exc = orbits[k].omega * (2 if pm.dc == 0.0 else 1)
    n = _resonance(pm.natural, exc)[0] + 1
    psi = pm.modes[:, n - 1]
    if abs(psi[0]) < 1e-3:  # an in-plane mode: the apex hardly moves
        return None
    try:
        return backbone(membrane, pressure, dc, n, max(amp[k], 1e-3) / (2 * abs(psi[0])), 10)
    except NumericalError:
        return None


__all__ = ["FrequencyResponse", "PeriodicOrbit", "frequency_response"]
