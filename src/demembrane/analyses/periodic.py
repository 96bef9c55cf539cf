"""Periodic steady states by shooting, and their Floquet stability.

A periodic response of period k·T_e (k = 1: harmonic; k = 2: the subharmonic route) is a
fixed point of the period map (`period_map.PeriodMap`), found by Newton (`shooting`).  The
eigenvalues of the monodromy are the Floquet multipliers: the orbit is stable when all lie
inside the unit circle; it loses stability through +1 (a fold of the response curve: jumps
and hysteresis), −1 (period doubling: a subharmonic response grows) or a complex pair
(Neimark–Sacker: a quasi-periodic response).

Without damping the system is conservative: the period map is symplectic, the multipliers
come in pairs μ, 1/μ, and the best a periodic orbit can be is *neutrally* stable — all
multipliers on the unit circle, nothing decays.  Results say so (``conservative``).

Every orbit is checked to stay in the material's domain, and carries the flags of
`response.motion_flags` (loss of tension, breakdown).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_finite
from ..membrane import Membrane, MembraneSpec, as_membrane
from .display import SummaryHTML
from .integrate import check_motion_state
from .krylov import dense_monodromy
from .period_map import PeriodMap
from .shooting import shoot, shoot_or_ramp
from .trajectory import motion_flags

#: |μ| − 1 above which a multiplier counts as outside the unit circle.  The period map is
#: symplectic without damping, so there the multipliers of an elliptic orbit sit on the
#: circle to rounding (≈1e-12, tests/verification/test_periodic.py); 1e-6 leaves room for
#: the conditioning of the 2n×2n eigenproblem.
UNIT_TOL = 1e-6


#: The most time steps of the settling run before a shooting (guess="integrate"): the
#: bound on one forced run (`response.MAX_STEPS`).
SETTLE_MAX_STEPS = 10**9


def classify_multipliers(mu: np.ndarray, tol: float = UNIT_TOL) -> tuple[bool, str]:
    """(stable, how it is lost): '' if stable, else 'fold' (a real multiplier beyond +1),
    'period doubling' (beyond −1) or 'Neimark-Sacker' (a complex pair outside the circle)."""
    mod = np.abs(mu)
    k = int(np.argmax(mod))
    if mod[k] <= 1 + tol:
        return True, ""
    mk = mu[k]
    if abs(mk.imag) > 1e-9 * mod[k]:
        return False, "Neimark-Sacker"
    return False, ("period doubling" if mk.real < 0 else "fold")


@dataclass(frozen=True, eq=False)
class PeriodicOrbit(SummaryHTML):
    """A periodic response and its Floquet multipliers.

    omega : AC frequency Ω; ac : Φac; periods : the orbit period in excitation periods.
    y : the state (x, v) at t = 0 on the orbit (x as `Membrane` state vectors).
    multipliers : all Floquet multipliers (complex, 2n, largest modulus first).
    amplitude : max − min of the apex height over the orbit (units A), as the paper's.
    mean_apex : mean apex height over the orbit.
    stable : all |μ| ≤ 1 + UNIT_TOL; loss : how stability is lost ('' if stable).
    conservative : no damping — stability is then at best neutral.
    """

    omega: float
    ac: float
    periods: int
    y: np.ndarray = field(repr=False)
    multipliers: np.ndarray = field(repr=False)
    amplitude: float
    mean_apex: float
    stable: bool
    loss: str
    conservative: bool
    iterations: int = 0
    residual: float = 0.0
    t: np.ndarray = field(default=None, repr=False)
    apex: np.ndarray = field(default=None, repr=False)
    eigenvectors: np.ndarray = field(default=None, repr=False)
    elapsed_s: float = 0.0
    notes: tuple = ()
    flags: tuple = ()  # physical limits reached on the orbit (`response.motion_flags`)

    @property
    def max_modulus(self) -> float:
        return float(np.abs(self.multipliers).max())

    @property
    def stability(self) -> str:
        if not self.stable:
            return f"unstable ({self.loss})"
        return "neutrally stable (conservative)" if self.conservative else "stable"

    def _summary_fields(self) -> dict:
        d = self.to_dict(multipliers=4)
        d.pop("multipliers")
        return d

    def to_dict(self, multipliers: int | None = 8) -> dict:
        mu = self.multipliers if multipliers is None else self.multipliers[:multipliers]
        return {
            "omega": self.omega,
            "ac": self.ac,
            "periods": self.periods,
            "amplitude": self.amplitude,
            "mean_apex": self.mean_apex,
            "stable": bool(self.stable),
            "stability": self.stability,
            "loss": self.loss,
            "conservative": bool(self.conservative),
            "max_modulus": self.max_modulus,
            "multipliers": [[float(c.real), float(c.imag)] for c in mu],
            "iterations": self.iterations,
            "residual": self.residual,
            "notes": list(self.notes),
            "flags": list(self.flags),
        }

    def to_xarray(self):
        import xarray as xr

        k = np.arange(self.multipliers.size)
        return xr.Dataset(
            {
                "apex_height": ("t", self.apex, {"units": "A"}),
                "multiplier_real": ("k", self.multipliers.real),
                "multiplier_imag": ("k", self.multipliers.imag),
            },
            coords={"t": ("t", self.t, {"units": "A*sqrt(rho/mu)"}), "k": k},
            attrs={
                key: (str(v) if isinstance(v, bool) else "; ".join(v) if key == "flags" else v)
                for key, v in self.to_dict().items()
                if key != "multipliers"
            },
        )

    def plot(self, axes=None):
        """Apex height over the orbit and the multipliers against the unit circle."""
        from ..plotting import plot_orbit

        return plot_orbit(self, axes=axes)


#: States of an orbit checked for the material's domain and for the flags.
ORBIT_CHECKS = 200


def orbit_from(
    pm, y, omega, ac, mon, iterations, residual, elapsed, notes=(), breakdown_field=None
) -> PeriodicOrbit:
    """The `PeriodicOrbit` through the fixed point `y` of the period map `pm` at Ω, Φac.

    `mon` is the monodromy at `y` (an array or a matrix-free `krylov.Monodromy`, formed
    whole here: every multiplier is reported; its eigenvalues are the Floquet multipliers, sorted by
    modulus); the orbit is integrated once more to record the apex height and to check
    `ORBIT_CHECKS` of its states for the material's domain (InadmissibleStateError) and for
    the flags of `response.motion_flags` (`breakdown_field` normalised by √(μ/ε)).
    `iterations`, `residual` and `elapsed` (s) describe the shooting; `notes` are kept.
    """
    mu, vec = np.linalg.eig(dense_monodromy(mon))
    order = np.argsort(-np.abs(mu))
    mu, vec = mu[order], vec[:, order]
    stable, loss = classify_multipliers(mu)
    _, _, apex, xs = pm(y, omega, ac, tangent=False, states=True, strict=True)
    t = np.linspace(0.0, pm.period(omega), apex.size)
    pick = np.unique(np.linspace(0, apex.size - 1, min(apex.size, ORBIT_CHECKS)).astype(int))
    phis = np.abs(pm.voltage + ac * np.sin(omega * t[pick]))
    for k, f in zip(pick, phis):
        check_motion_state(pm.membrane, xs[k], f, f"the orbit at Ω={omega:g}, φac={ac:g}")
    flags = motion_flags(pm.membrane, xs[pick], t[pick], phis, breakdown_field)
    return PeriodicOrbit(
        float(omega),
        float(ac),
        pm.periods,
        y.copy(),
        mu,
        float(apex.max() - apex.min()),
        float(apex[:-1].mean()),
        stable,
        loss,
        pm.conservative,
        iterations,
        residual,
        t,
        apex,
        vec,
        elapsed,
        tuple(notes),
        tuple(f.replace("during the motion", "on the orbit") for f in flags),
    )


def periodic_orbit(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float,
    ac: float,
    omega: float,
    *,
    periods: int = 1,
    damping=None,
    guess=None,
    steps: int | None = None,
    tol: float = 1e-10,
    settle_periods: int = 400,
    breakdown_field: float | None = None,
) -> PeriodicOrbit:
    """The periodic response of period `periods`·T_e to P and Φdc + Φac sin Ωt, by shooting.

    `membrane` is a `Membrane` or a `MembraneSpec` (use the dynamics mesh); `pressure` P,
    `voltage` the DC part Φdc, `ac` Φac and `omega` Ω, all normalised (docs/model.md, eq 24).

    `guess`: None (the static state; if Newton fails there, the orbit is continued in Φac
    from 0), a state (x, v) at t = 0, or "integrate": the state after `settle_periods`
    excitation periods of time integration from rest, with the same time step — the way to
    reach an attracting subharmonic orbit (``periods=2`` inside a period-doubling tongue,
    with damping).  Raises NumericalError if no orbit is found.  A ``periods ≥ 2`` result
    that is in fact T_e-periodic (the harmonic orbit) says so in `notes`.  An orbit that
    leaves the material's domain is refused (InadmissibleStateError); its flags name the
    physical limits reached on it: loss of tension, and with `breakdown_field` (normalised
    by √(μ/ε)) a true field above it.
    """
    ac = check_finite("ac", ac)
    omega = check_finite("omega", omega)
    if ac < 0:
        raise InputError(f"ac must be ≥ 0, got {ac:g}", parameter="ac")
    if omega <= 0:
        raise InputError(f"omega must be > 0, got {omega:g}", parameter="omega")
    t0 = time.perf_counter()
    membrane = as_membrane(membrane, "dynamics")
    pm = PeriodMap(
        membrane, pressure, voltage, damping=damping, periods=periods, omega_min=omega, steps=steps
    )
    if isinstance(guess, str):
        if guess != "integrate":
            raise InputError(
                f"guess must be a state or 'integrate', got {guess!r}", parameter="guess"
            )
        guess = settled_state(pm, omega, ac, settle_periods)
    if guess is None:
        y, mon, it, res = shoot_or_ramp(pm, omega, ac, tol=tol)
    else:
        y, mon, it, res = shoot(pm, omega, ac, guess, tol)
    notes = ()
    if pm.periods > 1:
        one = PeriodMap(
            membrane,
            pressure,
            voltage,
            damping=damping,
            omega_min=omega,
            steps=pm.steps // pm.periods,
        )
        yT, mon1 = one(y, omega, ac)
        if np.linalg.norm(yT - y) <= 1e-6 * (1 + np.linalg.norm(y)):
            # the harmonic orbit: over k periods a period-doubling multiplier μ would read
            # μ^k, so it is returned with the multipliers of one excitation period
            pm, mon = one, mon1
            notes = (
                f"asked for period {periods}·T_e, found the harmonic orbit (period T_e); for a "
                "subharmonic one inside a period-doubling tongue start from a settled run "
                "(guess='integrate', settle_periods) with damping",
            )
    return orbit_from(
        pm, y, omega, ac, mon, it, res, time.perf_counter() - t0, notes, breakdown_field
    )


def settled_state(pm, omega, ac, settle_periods):
    """(x, v) after about `settle_periods` excitation periods from rest: the period map
    `pm` itself, iterated at Ω, Φac (the same discrete dynamics and step)."""
    if not (isinstance(settle_periods, (int, np.integer)) and settle_periods >= 1):
        raise InputError(
            f"settle_periods must be an integer ≥ 1, got {settle_periods!r}",
            parameter="settle_periods",
        )
    maps = max(1, settle_periods // pm.periods)
    if maps * pm.steps > SETTLE_MAX_STEPS:  # sized before it runs, as every other run
        raise InputError(
            f"settle_periods = {settle_periods} needs {maps * pm.steps:.3g} time steps, more "
            f"than the {SETTLE_MAX_STEPS:.0e} allowed: lower settle_periods",
            parameter="settle_periods",
        )
    y = pm.static_state()
    for _ in range(maps):
        y = pm(y, omega, ac, tangent=False, strict=True)[0]
    return y
