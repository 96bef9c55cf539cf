"""Periodic steady states by shooting, and their Floquet stability.

Under static P and Φ = Φdc + Φac sin Ωt (eq 24) the membrane is forced with the period of
Φ², the *excitation period* T_e = 2π/Ω (π/Ω when Φdc = 0, eq 25).  A periodic response of
period k·T_e (k = 1: harmonic; k = 2: the subharmonic route) is a fixed point of the
discrete period map y = (x, v) ↦ Φ(y) of velocity Verlet (`membrane.integrator`), found by
Newton on Φ(y) − y = 0 with the monodromy matrix ∂Φ/∂y from the compiled variational
equations.  The eigenvalues of the monodromy are the Floquet multipliers: the orbit is
stable when all lie inside the unit circle; it loses stability through +1 (a fold of the
response curve: jumps and hysteresis), −1 (period doubling: a subharmonic response grows) or
a complex pair (Neimark–Sacker: a quasi-periodic response).

Without damping the system is conservative: the period map is symplectic, the multipliers
come in pairs μ, 1/μ, and the best a periodic orbit can be is *neutrally* stable — all
multipliers on the unit circle, nothing decays.  Results say so (``conservative``).

The time step is that of the dynamics (`response.time_step`): stable (cfl·2/ω_max) and
resolving the forcing (`response.STEPS_PER_PERIOD` steps per period 2π/Ω, at least), fitted
so that a whole number of steps spans the period; the orbit is therefore the exact periodic
orbit of the same discrete dynamics `integrate` steps.  Every orbit is checked to stay in
the material's domain, and carries the flags of `response.motion_flags` (loss of tension,
breakdown).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh

from ..errors import InputError, NumericalError, check_finite
from ..membrane import Membrane
from ..membrane.integrator import Integrator
from ..solvers import banded
from .display import SummaryHTML
from .response import (
    FREQUENCY,
    STEPS_PER_PERIOD,
    _check_admissible,
    check_cfl,
    motion_flags,
    quantity_error,
    stable_time_step,
    time_step,
)
from .solve import solve_equilibrium

#: |μ| − 1 above which a multiplier counts as outside the unit circle.  The period map is
#: symplectic without damping, so there the multipliers of an elliptic orbit sit on the
#: circle to rounding (≈1e-12, tests/verification/test_periodic.py); 1e-6 leaves room for
#: the conditioning of the 2n×2n eigenproblem.
UNIT_TOL = 1e-6


#: The most time steps per orbit of a period map (each step also carries the 2n tangent
#: vectors: about 1e6 steps is already minutes of CPU).
MAX_ORBIT_STEPS = 10**6
#: The highest Ω a period map takes, as a multiple of the mesh's highest natural frequency
#: ω_max.  The mesh represents no mode above ω_max: far above it every modal response falls
#: as (ω_n/Ω)², the step is set by the forcing alone, and the orbit reflects the truncation
#: of the mesh rather than the membrane.  At 100·ω_max the modal responses are ≤ 1e-4 of
#: their static values; beyond about 1e8·ω_max they fall below rounding and the orbit is the
#: static state itself (amplitude 0 after 0 Newton steps), a degenerate result.  Above the
#: bound Ω is refused.
OMEGA_MAX_FACTOR = 100.0

#: The most time steps of the settling run before a shooting (guess="integrate"): the
#: bound on one forced run (`response.MAX_STEPS`).
SETTLE_MAX_STEPS = 10**9


def excitation_period(omega: float, dc: float) -> float:
    """T_e = 2π/Ω, or π/Ω when Φdc = 0 (Φ² then has twice the frequency, eq 25)."""
    return (np.pi if dc == 0.0 else 2 * np.pi) / omega


class PeriodMap:
    """The period map of the membrane under P and Φdc + Φac sin Ωt, with its derivative.

    Parameters
    ----------
    membrane : the discretised membrane (use `response.dynamic_membrane`).
    pressure, dc : static P and Φdc (normalised).
    damping : optional `Damping` (C = αM + βK₀ from the static state at (P, Φdc)).
    periods : k, the orbit period in excitation periods.
    omega_min : the lowest Ω this map will be used at; it fixes the number of steps per
        orbit so that dt ≤ cfl·2/ω_max and dt ≤ 2π/(N·Ω) there, N = `steps_per_period`
        (≥ 40, default `response.STEPS_PER_PERIOD`).  The step count is then held fixed, so
        the map is smooth in Ω, and at higher Ω the step is only finer.
    steps : the number of steps per orbit, overriding the above (at most `MAX_ORBIT_STEPS`).
    """

    def __init__(
        self,
        membrane: Membrane,
        pressure: float,
        dc: float,
        *,
        damping=None,
        periods: int = 1,
        omega_min: float = 1.0,
        steps: int | None = None,
        cfl: float = 0.5,
        steps_per_period: int = STEPS_PER_PERIOD,
    ):
        m = membrane
        if not (isinstance(periods, (int, np.integer)) and periods >= 1):
            raise InputError(f"periods must be an integer ≥ 1, got {periods!r}")
        omega_min = check_finite("omega", omega_min)
        if omega_min <= 0:
            raise InputError(f"omega must be > 0, got {omega_min:g}")
        cfl = check_cfl(cfl)
        if not (
            isinstance(steps_per_period, (int, np.integer))
            and not isinstance(steps_per_period, bool)
            and steps_per_period >= 40
        ):
            raise InputError(f"steps_per_period must be an integer ≥ 40, got {steps_per_period!r}")
        if steps is not None and not (
            isinstance(steps, (int, np.integer)) and not isinstance(steps, bool) and steps >= 1
        ):
            raise InputError(f"steps must be an integer ≥ 1, got {steps!r}")
        self.membrane = m
        self.pressure = check_finite("pressure", pressure)
        self.dc = check_finite("voltage", dc)
        self.periods = int(periods)
        self.static = solve_equilibrium(m, pressure, dc)
        xs = self.static.x
        dt_stable, self.omega_max = stable_time_step(m, xs, pressure, dc, cfl)
        self.check_omega(omega_min)
        # a whole number of steps per excitation period, so the map of one period is part of it
        Te = excitation_period(omega_min, self.dc)
        dt = time_step(dt_stable, omega_min, steps_per_period)
        per = float(np.ceil(Te / dt))
        if steps is None and self.periods * per > MAX_ORBIT_STEPS:
            raise InputError(
                f"an orbit at omega = {omega_min:g} needs {self.periods * per:.3g} time steps, "
                f"more than the {MAX_ORBIT_STEPS:.0e} allowed: raise the lowest omega"
            )
        self.steps = int(steps) if steps else self.periods * int(per)
        if self.steps > MAX_ORBIT_STEPS:
            raise InputError(f"steps must be at most {MAX_ORBIT_STEPS:.0e}, got {steps!r}")
        self.n = m.n_dof
        ub = m.bandwidth
        M = m.mass()
        self._M = banded.to_dense(M, ub)
        self.damping = damping if damping is not None and damping.ratio > 0 else None
        K0 = m.residual_and_tangent(xs, pressure, dc)[1]
        #: the tangent at the static state (dense), and its modes: natural frequencies ω_n
        #: and mass-normalised shapes ψ_n (columns)
        self.stiffness = banded.to_dense(K0, ub)
        w2, self.modes = eigh(self.stiffness, self._M)
        self.natural = np.sqrt(np.abs(w2))
        C = None
        if self.damping is not None:
            alpha, beta = self.damping.coefficients(self.natural)
            C = alpha * M + beta * K0
        self._integrator = Integrator(m, damping=C)

    @property
    def omega_limit(self) -> float:
        """The highest Ω this map takes: `OMEGA_MAX_FACTOR` · ω_max of the mesh."""
        return OMEGA_MAX_FACTOR * self.omega_max

    def check_omega(self, omega: float):
        """Refuse Ω above `omega_limit` (InputError naming omega and the range)."""
        if not omega <= self.omega_limit:
            raise quantity_error(
                "omega must be in (0, {limit}] ("
                f"{OMEGA_MAX_FACTOR:g} × the highest natural frequency of the mesh, "
                "{wmax}), got {omega}: far above the mesh's spectrum the orbit reflects "
                "its truncation, not the membrane",
                limit=(FREQUENCY, self.omega_limit),
                wmax=(FREQUENCY, self.omega_max),
                omega=(FREQUENCY, float(omega)),
            )

    @property
    def conservative(self) -> bool:
        """True without damping: the map is symplectic and nothing decays."""
        return self.damping is None

    def period(self, omega: float) -> float:
        return self.periods * excitation_period(omega, self.dc)

    def static_state(self) -> np.ndarray:
        """y = (x_s, 0): the static equilibrium at (P, Φdc), at rest."""
        return np.concatenate([self.static.x, np.zeros(self.n)])

    def __call__(
        self, y, omega, ac, tangent=True, t0=0.0, record=False, states=False, strict=False
    ):
        """Φ(y) after one orbit period, and the monodromy ∂Φ/∂y (None unless `tangent`).

        With `record`, also z(0) at every step (returns a third item); with `states` too,
        x at every step (a fourth item, steps + 1 rows).  A motion that becomes
        inadmissible raises NumericalError (so that Newton's line search can back off), or
        with `strict` the membrane's InadmissibleStateError if it left the material's domain.
        """
        self.check_omega(omega)
        n = self.n
        x = np.array(y[:n], float)
        v = np.array(y[n:], float)
        m = 2 * n if tangent else 0
        dX = np.zeros((m, n))
        dV = np.zeros((m, n))
        for j in range(min(m, n)):
            dX[j, j] = 1.0
            dV[n + j, j] = 1.0
        N = self.steps
        dt = self.period(omega) / N
        t = t0 + np.arange(N + 1) * dt
        P = np.full(N + 1, self.pressure)
        phi = self.dc + ac * np.sin(omega * t)  # as `Loads.sinusoidal` gives it to integrate
        done, rec = self._integrator.period_map(x, v, dX, dV, dt, P, phi, states=states)
        apex, xs = rec.apex, rec.samples
        if done < N:
            phi = self.dc + ac * np.sin(omega * (t0 + (done + 1) * dt))
            where = f"t = {t0 + (done + 1) * dt:.4g} of the period at Ω={omega:g}, φac={ac:g}"
            if strict:
                _check_admissible(self.membrane, x, abs(phi), where)
            raise NumericalError(
                f"the motion became inadmissible (a stretch reached 0 or the state left the "
                f"material's domain) at {where}: the membrane may snap dynamically; try smaller "
                "loads"
            )
        out = np.concatenate([x, v])
        mon = None
        if tangent:
            # row j of (dX, dV) is the image of unit vector j: the columns of ∂Φ/∂y
            mon = np.concatenate([dX, dV], axis=1).T
        if states:
            return out, mon, apex, xs
        return (out, mon, apex) if record else (out, mon)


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


def _orbit_from(
    pm, y, omega, ac, mon, iterations, residual, elapsed, notes=(), breakdown_field=None
):
    mu, vec = np.linalg.eig(mon)
    order = np.argsort(-np.abs(mu))
    mu, vec = mu[order], vec[:, order]
    stable, loss = classify_multipliers(mu)
    _, _, apex, xs = pm(y, omega, ac, tangent=False, states=True, strict=True)
    t = np.linspace(0.0, pm.period(omega), apex.size)
    pick = np.unique(np.linspace(0, apex.size - 1, min(apex.size, ORBIT_CHECKS)).astype(int))
    phis = np.abs(pm.dc + ac * np.sin(omega * t[pick]))
    for k, f in zip(pick, phis):
        _check_admissible(pm.membrane, xs[k], f, f"the orbit at Ω={omega:g}, φac={ac:g}")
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


def shoot(pm: PeriodMap, omega: float, ac: float, guess=None, tol: float = 1e-10, maxiter=25):
    """Newton on Φ(y) − y = 0 from `guess` (default: the static state).

    `tol` bounds ‖Φ(y) − y‖ relative to 1 + ‖y‖.  Returns (y, monodromy at y, iterations,
    residual); raises NumericalError if Newton does not converge.
    """
    y = pm.static_state() if guess is None else np.array(guess, float)
    I = np.eye(y.size)
    res = np.inf
    for it in range(maxiter + 1):
        yT, mon = pm(y, omega, ac)
        G = yT - y
        res = float(np.linalg.norm(G)) / (1.0 + float(np.linalg.norm(y)))
        if not np.isfinite(res):
            break
        if res <= tol:
            return y, mon, it, res
        dy = np.linalg.solve(mon - I, -G)
        # a damped step if the full one grows the residual (far from the orbit)
        s = 1.0
        for _ in range(6):
            try:
                y1T = pm(y + s * dy, omega, ac, tangent=False)[0]
            except NumericalError:
                s *= 0.5
                continue
            r1 = np.linalg.norm(y1T - y - s * dy) / (1.0 + np.linalg.norm(y + s * dy))
            if r1 < res or s < 0.1:
                break
            s *= 0.5
        y = y + s * dy
    raise NumericalError(
        f"shooting did not converge at Ω={omega:g}, φac={ac:g} (residual {res:.2e} after "
        f"{maxiter} Newton steps); start from a nearer orbit or continue from a smaller φac"
    )


def shoot_or_ramp(pm, omega, ac, guess=None, tol=1e-10, ramp=8):
    """`shoot` from `guess` (default the static state); if Newton fails there, the orbit is
    continued in φac from the static state in `ramp` steps.  Returns (y, monodromy,
    Newton iterations, residual)."""
    try:
        return shoot(pm, omega, ac, guess, tol)
    except NumericalError:
        y, it = pm.static_state(), 0
        for j, a in enumerate(np.linspace(0.0, ac, ramp + 1)[1:], 1):
            try:
                y, mon, k, res = shoot(pm, omega, a, y, tol)
            except NumericalError as exc:  # named with the φac asked for, not the step's
                raise NumericalError(
                    f"no periodic orbit found at Ω={omega:g}, φac={ac:g}: neither shooting "
                    f"from the static state nor the continuation in φac from 0 converged (it "
                    f"failed at step {j} of {ramp}, φac={a:.4g}: {exc})"
                ) from None
            it += k
        return y, mon, it, res


def periodic_orbit(
    membrane: Membrane,
    pressure: float,
    dc: float,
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
        raise InputError(f"ac must be ≥ 0, got {ac:g}")
    if omega <= 0:
        raise InputError(f"omega must be > 0, got {omega:g}")
    t0 = time.perf_counter()
    pm = PeriodMap(
        membrane, pressure, dc, damping=damping, periods=periods, omega_min=omega, steps=steps
    )
    if isinstance(guess, str):
        if guess != "integrate":
            raise InputError(f"guess must be a state or 'integrate', got {guess!r}")
        guess = _settled_state(pm, omega, ac, settle_periods)
    if guess is None:
        y, mon, it, res = shoot_or_ramp(pm, omega, ac, tol=tol)
    else:
        y, mon, it, res = shoot(pm, omega, ac, guess, tol)
    notes = ()
    if pm.periods > 1:
        one = PeriodMap(
            membrane, pressure, dc, damping=damping, omega_min=omega, steps=pm.steps // pm.periods
        )
        yT, mon1 = one(y, omega, ac)
        if np.linalg.norm(yT - y) <= 1e-6 * (1 + np.linalg.norm(y)):
            # the harmonic orbit: over k periods a period-doubling multiplier μ would read
            # μ^k, so it is returned with the multipliers of one excitation period
            pm, mon = one, mon1
            notes = (
                f"asked for period {periods}·T_e, found the harmonic orbit (period T_e); for a "
                "subharmonic one inside a period-doubling tongue start from a settled run "
                "(guess='integrate', or --settle-periods) with damping",
            )
    return _orbit_from(
        pm, y, omega, ac, mon, it, res, time.perf_counter() - t0, notes, breakdown_field
    )


def _settled_state(pm, omega, ac, settle_periods):
    """(x, v) after about `settle_periods` excitation periods from rest: the period map
    itself, iterated (the same discrete dynamics and step)."""
    if not (isinstance(settle_periods, (int, np.integer)) and settle_periods >= 1):
        raise InputError(f"settle_periods must be an integer ≥ 1, got {settle_periods!r}")
    maps = max(1, settle_periods // pm.periods)
    if maps * pm.steps > SETTLE_MAX_STEPS:  # sized before it runs, as every other run
        raise InputError(
            f"settle_periods = {settle_periods} needs {maps * pm.steps:.3g} time steps, more "
            f"than the {SETTLE_MAX_STEPS:.0e} allowed: lower settle_periods"
        )
    y = pm.static_state()
    for _ in range(maps):
        y = pm(y, omega, ac, tangent=False, strict=True)[0]
    return y
