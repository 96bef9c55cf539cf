"""Nonlinear dynamics: time integration and forced response (paper §6, Figs 10–11).

The semi-discrete equations M ẍ + ∂Π/∂x(x; P(t), φ(t)) = 0 are integrated by
compiled velocity Verlet (`membrane.integrator`) from the static state under
the initial loads, at rest.  Loads are arbitrary: constant, sinusoidal
(eq 24), a step, or a user function, sampled at every step.

The response is read as the paper does: amplitude = max − min of the apex
height (and of the apex stretch) over the run, the dominant response
frequency from the spectrum, and its class relative to the excitation Ω.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh

from ..errors import InputError, NumericalError, check_finite
from ..membrane import Membrane
from ..membrane.integrator import Integrator
from ..membrane.spec import DYNAMIC_ELEMENTS, DYNAMIC_ORDER, DYNAMIC_QUADRATURE
from ..solvers import banded
from .display import SummaryHTML
from .solve import solve_equilibrium

#: Time steps per period 2π/Ω of a periodic excitation, at least.  The step must resolve
#: the forcing as well as keep velocity Verlet stable (dt < 2/ω_max): far above ω_max the
#: stability limit alone gives a few steps per period, and the amplitudes came out several
#: times too small (issue 13).  Verlet's error in a forced amplitude is about (Ωdt)²/12,
#: times the resonant gain ω_n²/|Ω² − ω_n²| of a nearby mode, and reading max − min from
#: the steps adds up to (π/N)²/2.  Accuracy study (λ0 = 3, P = 0.05–0.1, Φdc = 0 and 0.1,
#: Φac = 0.01–0.05, 2–20 time units; the larger relative difference of the amplitude and
#: the stretch amplitude from a 10× finer step): N = 40 gives 1.4e-2 (stretch 3.8e-2) at
#: Ω = 50, inside the mesh's spectrum (ω_max ≈ 96), and ≤ 1.7e-3 at Ω = 300 and 1000; the
#: difference falls as N⁻² (96: 5.6e-3, 192: 1.6e-3, 256: 1.2e-3, 320: 8.1e-4, 384:
#: 5.6e-4, 512: 3.1e-4, worst cases at Ω = 50).  N = 384 keeps every case within 1e-3 with
#: a margin of 2 (tests/reliability/test_forcing_resolution.py).  Below Ω ≈ 1.6 the
#: stability limit gives more steps than this anyway.
STEPS_PER_PERIOD = 384

#: The memory the recorded histories of one run may take (bytes) unless told otherwise.
DEFAULT_MEMORY_LIMIT = 2e9

#: Bytes per time step of a run, at its peak: the times, apex height and stretch kept
#: (3 × 8 B), the loads (2 × 8 B) while stepping, and the analysis of the history (the
#: spectrum zero-padded to 4–8 times the steps, the least-squares fit of the phase).
#: Measured peak (tracemalloc): 120–122 B per step with the padding at 5×; the worst
#: padding (8×) adds about 46 B.
BYTES_PER_STEP = 176

#: The most time steps one run may take (about 20 min at 1 µs per step): a sanity bound on
#: the CPU time, checked before the run.
MAX_STEPS = 10**9

#: The shortest measured part of a forced run (after `settle`), in excitation periods T_e
#: (the period of Φ², `excitation_period`): max − min over less than one cycle of the
#: forcing is not an amplitude, so a shorter run is refused (InputError).
MIN_MEASURED_PERIODS = 1

#: The measured part of a run must span this many periods of the response's lowest
#: frequency ω_low (the subharmonic Ω_exc/2 or the first natural frequency ω1, whichever is
#: lower) for the dominant frequency to be resolved; a shorter run is flagged (its amplitude
#: stands, its dominant frequency and class do not).  The Hann window's main lobe spans ±2
#: bins of 2π/T: with 4 periods of ω_low a bin is ω_low/4 wide, so peaks at ω_low and 2ω_low
#: (the subharmonic and the harmonic of one excitation) lie 4 bins apart, outside each
#: other's main lobe.
SPECTRUM_PERIODS = 4

HARMONIC = "harmonic"
SUPERHARMONIC = "superharmonic"
SUBHARMONIC = "subharmonic"
OTHER = "other"


@dataclass(frozen=True)
class Loads:
    """Time-dependent loads P(t), φ(t) (normalised), vectorised in t.

    Use `Loads.constant`, `Loads.sinusoidal` (eq 24), `Loads.step` or
    `Loads.function`.
    """

    pressure: Callable
    voltage: Callable
    description: str = ""
    omega: float | None = None  # excitation frequency Ω when periodic

    @staticmethod
    def constant(pressure: float, voltage: float) -> Loads:
        return Loads(
            lambda t: np.full_like(t, pressure, dtype=float),
            lambda t: np.full_like(t, voltage, dtype=float),
            f"constant P={pressure:g}, phi={voltage:g}",
        )

    @staticmethod
    def sinusoidal(pressure: float, dc: float, ac: float, omega: float) -> Loads:
        """Static P and Φ(t) = Φdc + Φac sin Ωt (eq 24), normalised."""
        if not omega > 0:
            raise InputError(f"omega must be > 0, got {omega!r}")
        return Loads(
            lambda t: np.full_like(t, pressure, dtype=float),
            lambda t: dc + ac * np.sin(omega * t),
            f"P={pressure:g}, phi={dc:g} + {ac:g} sin({omega:g} t)",
            float(omega),
        )

    @staticmethod
    def step(
        pressure: float,
        voltage: float,
        pressure_after: float,
        voltage_after: float,
        at: float = 0.0,
    ) -> Loads:
        """Loads that jump from (P, φ) to (P', φ') at t = `at` (> 0 for a rest start)."""
        return Loads(
            lambda t: np.where(t < at, pressure, pressure_after).astype(float),
            lambda t: np.where(t < at, voltage, voltage_after).astype(float),
            f"step at t={at:g}: ({pressure:g}, {voltage:g}) -> "
            f"({pressure_after:g}, {voltage_after:g})",
        )

    @staticmethod
    def function(pressure: Callable, voltage: Callable, omega: float | None = None) -> Loads:
        """User functions of t (arrays in, arrays out)."""
        return Loads(pressure, voltage, "user functions", omega)


def motion_flags(
    membrane: Membrane, states, times, voltages, breakdown_field: float | None = None
) -> list[str]:
    """Physical limits reached along a motion, as messages (empty if none).

    Loss of tension: a compressive principal stress (σ1 or σ2 < 0) at a Gauss point — the
    membrane would wrinkle.  Breakdown, if `breakdown_field` (the true field Ẽ at
    breakdown, normalised by √(μ/ε)) is given: Ẽ = φλ1λ2 (eq 2, incompressible) above it.
    `states` are state vectors x at `times`, under the voltages φ in `voltages`.
    """
    m = membrane
    slack_t, over_t = [], []
    for x, tk, fk in zip(states, times, voltages):
        g = m.gauss_state(x, abs(fk))
        if min((g.l1.ravel() * g.hat[:, 1]).min(), (g.l2.ravel() * g.hat[:, 2]).min()) < 0:
            slack_t.append(tk)
        if breakdown_field is not None and (g.l1 * g.l2).max() * abs(fk) > breakdown_field:
            over_t.append(tk)
    n = len(times)
    out = []
    if slack_t:
        out.append(
            f"loss of tension during the motion (first at t = {slack_t[0]:.4g}, in "
            f"{len(slack_t)} of {n} checked samples): the membrane would wrinkle"
        )
    if over_t:
        out.append(
            f"true field above the breakdown field during the motion (first at "
            f"t = {over_t[0]:.4g}, in {len(over_t)} of {n} checked samples)"
        )
    return out


@dataclass(frozen=True, eq=False)
class Trajectory(SummaryHTML):
    """A time history of the membrane.

    Attributes
    ----------
    t : times of every step (units A√(ρ/μ)).
    apex_height, apex_stretch : z(0) and λ1 = λ2 at the centre, every step.
    sample_t, samples : full state vectors every `sample_every` steps.
    dt : time step; stats: steps, elapsed_s, unknowns, omega_max.
    """

    membrane: Membrane
    loads: Loads
    t: np.ndarray = field(repr=False)
    apex_height: np.ndarray = field(repr=False)
    apex_stretch: np.ndarray = field(repr=False)
    sample_t: np.ndarray = field(repr=False)
    samples: np.ndarray = field(repr=False)
    velocities: np.ndarray = field(repr=False)
    dt: float = 0.0
    stats: dict = field(default_factory=dict, repr=False)

    def _summary_fields(self) -> dict:
        return {
            "loads": self.loads.description,
            "dt": self.dt,
            "steps": len(self.t) - 1,
            "apex height min": float(self.apex_height.min()),
            "apex height max": float(self.apex_height.max()),
        }

    def flags(self, breakdown_field: float | None = None, every: int = 5) -> list[str]:
        """Physical limits reached during the motion (`motion_flags` on every `every`-th
        sample): loss of tension and, if given, a true field above `breakdown_field`."""
        t = self.sample_t[::every]
        phi = np.broadcast_to(self.loads.voltage(t), t.shape)
        return motion_flags(self.membrane, self.samples[::every], t, phi, breakdown_field)

    def input_power(self, h: float = 1e-6) -> np.ndarray:
        """Power fed in by the loads, ∂Π/∂t at fixed x (units 2πμHA² per unit time), at the
        sample times.  Over a steady period its mean equals the dissipated power."""
        m = self.membrane
        out = np.empty(len(self.sample_t))
        for k, (x, tk) in enumerate(zip(self.samples, self.sample_t)):
            tp, tm = np.array([tk + h]), np.array([tk - h])
            Pp, Pm = float(self.loads.pressure(tp)[0]), float(self.loads.pressure(tm)[0])
            fp, fm = abs(float(self.loads.voltage(tp)[0])), abs(float(self.loads.voltage(tm)[0]))
            ep, em = m.energy(x, Pp, fp), m.energy(x, Pm, fm)
            out[k] = (ep - em) / (2 * h)
        return out

    def damping_power(self) -> np.ndarray:
        """Power dissipated by viscous damping, vᵀCv, at the sample times (0 if undamped)."""
        from ..solvers.banded import matvec

        C = getattr(self, "damping_band", None)
        if C is None:
            return np.zeros(len(self.sample_t))
        u = self.membrane.bandwidth
        return np.array([v @ matvec(C, u, np.ascontiguousarray(v)) for v in self.velocities])

    def energy(self) -> np.ndarray:
        """Total energy ½vᵀMv + Π(x; P(t), φ(t)) at the sample times (units 2πμHA²)."""
        from ..solvers.banded import matvec

        m = self.membrane
        M = m.mass()
        P = np.broadcast_to(self.loads.pressure(self.sample_t), self.sample_t.shape)
        phi = np.broadcast_to(self.loads.voltage(self.sample_t), self.sample_t.shape)
        return np.array(
            [
                0.5 * v @ matvec(M, m.bandwidth, np.ascontiguousarray(v)) + m.energy(x, Pk, fk)
                for x, v, Pk, fk in zip(self.samples, self.velocities, P, phi)
            ]
        )

    def to_xarray(self):
        import xarray as xr

        return xr.Dataset(
            {
                "apex_height": ("t", self.apex_height, {"units": "A"}),
                "apex_stretch": ("t", self.apex_stretch, {"units": "1"}),
            },
            coords={"t": ("t", self.t, {"units": "A*sqrt(rho/mu)"})},
            attrs={
                "loads": self.loads.description,
                "dt": self.dt,
                "prestretch": self.membrane.prestretch,
            },
        )


def stable_time_step(
    membrane: Membrane, x: np.ndarray, P: float, phi: float, cfl: float = 0.5
) -> tuple[float, float]:
    """(dt, ω_max): dt = cfl · 2/ω_max, ω_max the largest natural frequency at x."""
    m = membrane
    _, K = m.residual_and_tangent(x, P, phi)
    n = m.n_dof
    w2 = eigh(
        banded.to_dense(K, m.bandwidth),
        banded.to_dense(m.mass(), m.bandwidth),
        eigvals_only=True,
        subset_by_index=[n - 1, n - 1],
    )[0]
    wmax = float(np.sqrt(max(w2, 1e-300)))
    return cfl * 2.0 / wmax, wmax


def _gib(nbytes: float) -> str:
    """A size in bytes, in GB, MB or kB (decimal)."""
    for unit, scale in (("GB", 1e9), ("MB", 1e6)):
        if nbytes >= scale:
            return f"{nbytes / scale:.3g} {unit}"
    return f"{nbytes / 1e3:.3g} kB"


def check_memory_limit(memory_limit) -> float:
    """`memory_limit` (bytes) as a float, or raise InputError unless finite and > 0."""
    lim = check_finite("memory_limit", memory_limit)
    if not lim > 0:
        raise InputError(f"memory_limit must be > 0 bytes, got {memory_limit!r}")
    return lim


def check_cfl(cfl) -> float:
    """The Courant fraction `cfl` as a float, or raise InputError unless 0 < cfl < 1."""
    c = check_finite("cfl", cfl)
    if not 0 < c < 1:
        raise InputError(f"cfl must be in (0, 1), got {cfl!r}")
    return c


def time_step(
    dt_stable: float, omega: float | None, steps_per_period: int = STEPS_PER_PERIOD
) -> float:
    """The step that is both stable and resolves the forcing: min(dt_stable, 2π/(N·Ω)),
    N = `steps_per_period` (no forcing bound when `omega` is None)."""
    if omega is None or not omega > 0:
        return dt_stable
    return min(dt_stable, 2 * np.pi / (steps_per_period * omega))


def run_bytes(nsteps: int, n_samples: int, n_dof: int) -> float:
    """Peak memory (bytes) of one run of `nsteps` steps that keeps `n_samples` states
    (x and v, `n_dof` values each): `BYTES_PER_STEP` per step plus the samples."""
    return float(BYTES_PER_STEP) * (nsteps + 1) + 16.0 * n_samples * n_dof


#: The kinds of the quantities a `quantity_error` names, and their units in a case.
TIME, FREQUENCY = "time", "frequency"


def quantity_error(template: str, **values) -> InputError:
    """An InputError whose message names normalised quantities that a caller working in
    physical units can restate.

    `template` is a ``str.format`` template with one field per entry of `values`:
    ``name=(kind, value)``, kind `TIME` (units A√(ρ/μ)) or `FREQUENCY` (an angular
    frequency, units √(μ/ρ)/A).  The message shows the normalised values; the error keeps
    ``template`` and ``values`` as attributes, so that the CLI restates them in seconds and
    hertz for a case.
    """
    exc = InputError(template.format(**{k: f"{v:.6g}" for k, (_, v) in values.items()}))
    exc.template, exc.values = template, dict(values)
    return exc


def check_run_size(
    nsteps: int, n_samples: int, n_dof: int, memory_limit: float, what: str, **values
):
    """Refuse a run of more than `MAX_STEPS` steps, or one whose recorded histories would
    take more than `memory_limit` bytes, naming the parameters to change.  `what` describes
    the run: a `quantity_error` template with the fields in `values`."""
    if nsteps > MAX_STEPS:
        raise quantity_error(
            f"{what} needs {nsteps:.3g} time steps, more than the {MAX_STEPS:.0e} allowed: "
            "shorten duration, or raise cfl or lower steps_per_period (whichever sets the step)",
            **values,
        )
    need = run_bytes(nsteps, n_samples, n_dof)
    if need > memory_limit:
        fewer = "sample fewer states (sample_every), " if 32 * n_samples * n_dof > need else ""
        raise quantity_error(
            f"{what} needs {nsteps:.3g} time steps and about {_gib(need)} for its recorded "
            f"histories, over memory_limit = {_gib(memory_limit)}: shorten duration, raise "
            f"cfl or lower steps_per_period (whichever sets the step), {fewer}or raise "
            "memory_limit",
            **values,
        )


def _check_step_options(cfl, steps_per_period, memory_limit, sample_every=None):
    """(cfl, memory_limit) checked, with steps_per_period and sample_every (InputError)."""
    cfl = check_cfl(cfl)
    memory_limit = check_memory_limit(memory_limit)
    if not (
        isinstance(steps_per_period, (int, np.integer))
        and not isinstance(steps_per_period, bool)
        and steps_per_period >= 40
    ):
        raise InputError(f"steps_per_period must be an integer ≥ 40, got {steps_per_period!r}")
    if sample_every is not None and not (
        isinstance(sample_every, (int, np.integer))
        and not isinstance(sample_every, bool)
        and sample_every >= 1
    ):
        raise InputError(f"sample_every must be an integer ≥ 1, got {sample_every!r}")
    return cfl, memory_limit


def integrate(
    membrane: Membrane,
    loads: Loads,
    duration: float,
    *,
    dt: float | None = None,
    cfl: float = 0.5,
    sample_every: int | None = None,
    initial=None,
    initial_velocity=None,
    damping=None,
    viscoelastic=None,
    viscoelastic_start: str = "relaxed",
    steps_per_period: int = STEPS_PER_PERIOD,
    memory_limit: float = DEFAULT_MEMORY_LIMIT,
) -> Trajectory:
    """Integrate the equations of motion M ẍ + ∂Π/∂x = 0 (eqs 11–12) over [0, duration].

    Starts from the static equilibrium under the loads at t = 0, at rest, unless
    `initial` (and `initial_velocity`) are given.  `damping` (`Damping`) adds
    Rayleigh damping; `viscoelastic` (`Viscoelastic`) adds Maxwell branches, which
    start relaxed at the initial state (the long-term equilibrium of the equilibrium
    network) — or, with ``viscoelastic_start="unrelaxed"``, with ξ = 1 (the prestretch
    applied just now, so the branches relax from t = 0).  With neither, the undamped kernel
    runs as plain velocity Verlet (`membrane.integrator.Integrator`).  Any material works,
    a formula (`Material.from_expression`) included.

    The time step (units A√(ρ/μ)) is `dt` if given (it must be below the stability limit
    2/ω_max), else the smaller of cfl·2/ω_max and 2π/(N·Ω) for a periodic load of frequency
    Ω (`loads.omega`), N = `steps_per_period` (≥ 40; default `STEPS_PER_PERIOD`), fitted so
    that a whole number of steps spans `duration`.  A run of more than `MAX_STEPS` steps, or
    whose recorded histories would exceed `memory_limit` bytes, is refused before it starts.
    Every recorded state must lie in the material's domain (`Membrane.check_admissible`).
    """
    m = membrane
    T = check_finite("duration", duration)
    if T <= 0:
        raise InputError(f"duration must be > 0, got {T:g}")
    cfl, memory_limit = _check_step_options(cfl, steps_per_period, memory_limit, sample_every)
    if viscoelastic_start not in ("relaxed", "unrelaxed"):
        raise InputError("viscoelastic_start must be 'relaxed' or 'unrelaxed'")
    t0c = time.perf_counter()
    x, v, P0, phi0 = _initial_state(m, loads, initial, initial_velocity, viscoelastic)
    dt, wmax = _step_size(m, x, P0, phi0, dt, cfl, loads.omega, steps_per_period, viscoelastic)
    steps = float(np.ceil(T / dt))  # (as a float: the count of an absurd run is not an int)
    n_samples = steps // (sample_every or max(1, steps // 1000)) + 1
    check_run_size(
        steps, n_samples, m.n_dof, memory_limit, "a run of duration {duration}", duration=(TIME, T)
    )
    nsteps = int(steps)
    dt = T / nsteps
    t = np.arange(nsteps + 1) * dt
    P = np.ascontiguousarray(np.broadcast_to(loads.pressure(t), t.shape), dtype=float)
    phi = np.ascontiguousarray(np.broadcast_to(loads.voltage(t), t.shape), dtype=float)
    if not (np.all(np.isfinite(P)) and np.all(np.isfinite(phi))):
        raise InputError("loads must be finite at every time")
    sample_every = sample_every or max(1, nsteps // 1000)
    t1 = time.perf_counter()
    C, extra = _rayleigh(m, damping, x, P0, phi0)
    xi = _internal_start(m, x, viscoelastic, viscoelastic_start)
    stepper = Integrator(m, damping=C, viscoelastic=viscoelastic)
    done, rec = stepper.trajectory(x, v, dt, P, phi, sample_every=sample_every, xi=xi)
    if viscoelastic is not None:
        extra["internal_state"] = xi
    elapsed = time.perf_counter() - t1
    _check_motion(m, loads, done, dt, x, phi, t, rec)
    stats = {
        "steps": nsteps,
        "elapsed_s": elapsed,
        "unknowns": m.n_dof,
        "omega_max": wmax,
        "setup_s": t1 - t0c,
        "step_us": elapsed / max(nsteps, 1) * 1e6,
        **extra,
    }
    samples = (t[::sample_every], rec.samples, rec.vsamples)
    tr = Trajectory(m, loads, t, rec.apex, rec.stretch, *samples, dt, stats)
    object.__setattr__(tr, "damping_band", C)
    return tr


def _initial_state(m: Membrane, loads: Loads, initial, initial_velocity, viscoelastic):
    """(x, v, P0, φ0): the state the run starts from and the loads at t = 0.

    The static equilibrium under the loads at t = 0, carried by the equilibrium network
    alone (relaxed branches), unless `initial` is given; at rest unless `initial_velocity`.
    """
    P0 = float(np.asarray(loads.pressure(np.array([0.0])))[0])
    phi0 = float(np.asarray(loads.voltage(np.array([0.0])))[0])
    if not (np.isfinite(P0) and np.isfinite(phi0)):
        raise InputError("loads must be finite at every time")
    f_eq = viscoelastic.equilibrium_factor if viscoelastic is not None else 1.0
    if initial is None:
        # with modulus factor f the problem at (P, φ) is the unit-modulus one at (P/f, φ/√f)
        x = solve_equilibrium(m, P0 / f_eq, abs(phi0) / np.sqrt(f_eq)).x.copy()
    else:
        x = np.array(initial, float)
        if x.shape != (m.n_dof,) or not np.all(np.isfinite(x)):
            raise InputError(f"initial must be {m.n_dof} finite values (a state of this mesh)")
        _check_admissible(m, x, abs(phi0), "the initial state")
    v = np.zeros_like(x) if initial_velocity is None else np.array(initial_velocity, float)
    if v.shape != x.shape or not np.all(np.isfinite(v)):
        raise InputError(f"initial_velocity must be {m.n_dof} finite values")
    return x, v, P0, phi0


def _step_size(m, x, P0, phi0, dt, cfl, omega, steps_per_period, viscoelastic):
    """(dt, ω_max): the given `dt`, checked below the stability limit 2/ω_max, or
    `time_step` (stable and resolving the forcing Ω = `omega`); ω_max at x, raised by the
    instantaneous stiffening of the Maxwell branches."""
    dt_stable, wmax = stable_time_step(m, x, P0, abs(phi0), cfl)
    if viscoelastic is not None:  # the instantaneous response is stiffer
        inst = viscoelastic.instantaneous_factor
        dt_stable /= np.sqrt(max(inst, 1.0))
        wmax *= np.sqrt(max(inst, 1.0))
    if dt is None:
        return time_step(dt_stable, omega, steps_per_period), wmax
    dt = check_finite("dt", dt)
    if not 0 < dt < dt_stable / cfl:
        raise InputError(
            f"dt must be in (0, {dt_stable / cfl:.4g}) (the stability limit 2/ω_max of "
            f"velocity Verlet here), got {dt:g}"
        )
    return dt, wmax


def _rayleigh(m: Membrane, damping, x, P0: float, phi0: float):
    """(C, stats): the Rayleigh damping matrix C = αM + βK₀ in band form (K₀ the tangent at
    the initial state x, α and β from its modes), with {"alpha", "beta"}; (None, {})
    without damping."""
    if damping is None or not damping.ratio > 0:
        return None, {}
    ub = m.bandwidth
    M = m.mass()
    K0 = m.residual_and_tangent(x, P0, abs(phi0))[1]
    w2 = eigh(banded.to_dense(K0, ub), banded.to_dense(M, ub), eigvals_only=True)
    alpha, beta = damping.coefficients(np.sqrt(np.abs(w2)))
    return alpha * M + beta * K0, {"alpha": alpha, "beta": beta}


def _internal_start(m: Membrane, x, viscoelastic, start: str):
    """(ξ1, ξ2) of the Maxwell branches at the start (branches × elements × points):
    relaxed (ξ = λ of the initial state x) or unrelaxed (ξ = 1); none without branches."""
    nb = len(viscoelastic.moduli) if viscoelastic is not None else 0
    g = m.gauss_state(x, 0.0)
    if start == "relaxed":
        xi1 = np.ascontiguousarray(np.broadcast_to(g.l1, (nb, *g.l1.shape))).copy()
        xi2 = np.ascontiguousarray(np.broadcast_to(g.l2, (nb, *g.l2.shape))).copy()
        return xi1, xi2
    return np.ones((nb, *g.l1.shape)), np.ones((nb, *g.l2.shape))


def _check_motion(m: Membrane, loads: Loads, done: int, dt: float, x, phi, t, rec):
    """Refuse a run of steps dt at times t that stopped early, after `done` steps (the
    membrane's InadmissibleStateError where the state x left the material's domain, else
    NumericalError), or whose recorded states `rec` are not finite or not in the domain."""
    if done < t.size - 1:
        when = f"t = {(done + 1) * dt:.4g} of the motion under {loads.description}"
        _check_admissible(m, x, abs(phi[done + 1]), when, (done + 1) * dt)
        raise NumericalError(
            f"the motion became inadmissible (a stretch reached 0 or the state left the "
            f"material's domain) at {when}; the membrane may have lost stability (dynamic "
            "snap): try smaller loads"
        )
    every = rec.sample_every
    ns = done // every + 1
    if not (np.all(np.isfinite(rec.samples[:ns])) and np.all(np.isfinite(rec.apex))):
        raise NumericalError(f"the motion under {loads.description} is not finite")
    for k in range(0, ns, max(1, ns // 200)):  # the recorded states, in the domain
        tk = t[k * every]
        _check_admissible(m, rec.samples[k], abs(phi[k * every]), f"t = {tk:.4g} of the motion", tk)


def _check_admissible(m: Membrane, x, phi: float, where: str, t: float | None = None):
    """Raise the membrane's InadmissibleStateError (naming the material limit) if the state
    x at voltage φ lies outside the material's domain.  With the time `t` of a motion, the
    error is also a `quantity_error` template naming "t = {t} of the motion" (without the
    normalised loads), so that a caller in physical units restates it in seconds."""
    from ..errors import InadmissibleStateError

    try:
        m.check_admissible(x, phi, where)
    except InadmissibleStateError as exc:
        if t is not None:
            msg = str(exc).replace("{", "{{").replace("}", "}}")
            exc.template = msg.replace(
                where.replace("{", "{{").replace("}", "}}"), "t = {t} of the motion"
            )
            exc.values = {"t": (TIME, float(t))}
        raise


def dominant_frequency(t: np.ndarray, y: np.ndarray) -> float:
    """Angular frequency of the largest spectral peak of y(t) (mean removed).

    Hann window, zero-padded FFT and a parabolic fit of the log-magnitude
    around the peak: accurate to a small fraction of 2π/T.
    """
    y = np.asarray(y, float) - np.mean(y)
    n = y.size
    if n < 8 or not np.any(y):
        return 0.0
    dt = (t[-1] - t[0]) / (n - 1)
    nfft = 1 << int(np.ceil(np.log2(4 * n)))
    spec = np.abs(np.fft.rfft(y * np.hanning(n), nfft))
    k = int(np.argmax(spec[1:])) + 1
    if 1 <= k < spec.size - 1:
        a, b, c = np.log(spec[k - 1 : k + 2] + 1e-300)
        k = k + 0.5 * (a - c) / (a - 2 * b + c)
    return float(2 * np.pi * k / (nfft * dt))


def classify(dominant: float, omega: float, tol: float = 0.1) -> str:
    """harmonic (≈ Ω), superharmonic (≈ 2Ω), subharmonic (≈ Ω/2) or other.

    `tol` is the accepted relative deviation of dominant/Ω from 1, 2 or ½.
    """
    if omega <= 0 or dominant <= 0:
        return OTHER
    ratio = dominant / omega
    for target, name in ((1.0, HARMONIC), (2.0, SUPERHARMONIC), (0.5, SUBHARMONIC)):
        if abs(ratio / target - 1) <= tol:
            return name
    return OTHER


@dataclass(frozen=True, eq=False)
class Response(SummaryHTML):
    """The forced response at one excitation (paper §6).

    amplitude, stretch_amplitude : max − min of the apex height (units A) and
        of the apex stretch over the run.
    dominant_omega : frequency of the largest spectral peak of the apex height.
    response : its class relative to the excitation frequency (harmonic,
        superharmonic, subharmonic, other).
    excitation_omega : the frequency of the actual excitation Φ² (eq 25): Ω
        when Φdc ≠ 0 (the 2ΦdcΦac sin Ωt term dominates), 2Ω when Φdc = 0
        (Φ² = ½Φac²(1 − cos 2Ωt)).
    """

    omega: float
    amplitude: float
    stretch_amplitude: float
    dominant_omega: float
    response: str
    trajectory: Trajectory = field(repr=False, default=None)
    excitation_omega: float | None = None
    phase: float | None = None  # lag of z(0) behind the excitation at Ω_exc, radians
    harmonic_amplitude: float | None = None  # of z(0) at Ω_exc (single-sided), units A
    dissipated_per_cycle: float | None = None  # units 2πμHA², per excitation period
    settle: float = 0.0  # time discarded before measuring, units A√(ρ/μ)
    flags: tuple = ()  # physical limits reached during the motion (`motion_flags`)

    def _summary_fields(self) -> dict:
        return self.to_dict()

    def to_dict(self) -> dict:
        return {
            "omega": self.omega,
            "excitation_omega": self.excitation_omega,
            "phase": self.phase,
            "harmonic_amplitude": self.harmonic_amplitude,
            "dissipated_per_cycle": self.dissipated_per_cycle,
            "settle": self.settle,
            "amplitude": self.amplitude,
            "stretch_amplitude": self.stretch_amplitude,
            "dominant_omega": self.dominant_omega,
            "response": self.response,
            "flags": list(self.flags),
        }

    def to_xarray(self):
        ds = self.trajectory.to_xarray()
        d = self.to_dict()
        d["flags"] = "; ".join(d["flags"])
        ds.attrs.update(d)
        return ds

    def plot(self, axes=None):
        """Time history and spectrum of the apex height (Fig. 11 style)."""
        from ..plotting import plot_response

        return plot_response(self, axes=axes)


def analyse(
    traj: Trajectory,
    omega: float,
    excitation: float | None = None,
    settle: float = 0.0,
    breakdown_field: float | None = None,
) -> Response:
    """Amplitudes, dominant frequency, class, phase and dissipation of a trajectory.

    `omega` is the frequency Ω of the AC voltage; the class and phase are relative to
    `excitation` (default Ω), the frequency of the actual forcing.  Everything is measured
    on t ≥ `settle` (the transient discarded).  The flags (`Trajectory.flags`) cover the
    whole run, with breakdown checked if `breakdown_field` (normalised) is given; and where
    the measured part spans fewer than `SPECTRUM_PERIODS` periods of the response's lowest
    frequency (`spectrum_flag`), a flag says that the dominant frequency is not resolved.
    """
    sel = traj.t >= settle
    t, z, s = traj.t[sel], traj.apex_height[sel], traj.apex_stretch[sel]
    dom = dominant_frequency(t, z)
    exc = float(omega if excitation is None else excitation)
    # least squares z ≈ c + a cos Ωt + b sin Ωt = c + A sin(Ωt − δ): b = A cos δ, a = −A sin δ
    G = np.column_stack([np.ones_like(t), np.cos(exc * t), np.sin(exc * t)])
    (_, a, b), *_ = np.linalg.lstsq(G, z, rcond=None)
    phase = float(np.arctan2(-a, b))
    dissipated = None
    if getattr(traj, "damping_band", None) is not None:
        ss = traj.sample_t >= settle
        if ss.sum() > 8:
            dissipated = float(np.mean(traj.damping_power()[ss]) * 2 * np.pi / exc)
    return Response(
        float(omega),
        float(z.max() - z.min()),
        float(s.max() - s.min()),
        dom,
        classify(dom, exc),
        traj,
        exc,
        phase,
        float(np.hypot(a, b)),
        dissipated,
        float(settle),
        tuple(traj.flags(breakdown_field)) + spectrum_flag(traj, exc, float(t[-1] - t[0])),
    )


def first_natural_frequency(traj: Trajectory) -> float:
    """ω1 of the membrane about the initial state of `traj` (under the loads at t = 0)."""
    m = traj.membrane
    P0 = float(np.asarray(traj.loads.pressure(np.array([0.0])))[0])
    phi0 = abs(float(np.asarray(traj.loads.voltage(np.array([0.0])))[0]))
    _, K = m.residual_and_tangent(traj.samples[0], P0, phi0)
    w2 = eigh(
        banded.to_dense(K, m.bandwidth),
        banded.to_dense(m.mass(), m.bandwidth),
        eigvals_only=True,
        subset_by_index=[0, 0],
    )[0]
    return float(np.sqrt(abs(w2)))


def spectrum_flag(traj: Trajectory, excitation: float, measured: float) -> tuple:
    """A flag (one message, or none) when the `measured` time spans fewer than
    `SPECTRUM_PERIODS` periods of the response's lowest frequency: the subharmonic
    `excitation`/2, or ω1 (`first_natural_frequency`) if lower."""
    low = min(0.5 * excitation, first_natural_frequency(traj))
    if not low > 0:
        low = 0.5 * excitation
    periods = measured * low / (2 * np.pi)
    if periods >= SPECTRUM_PERIODS:
        return ()
    return (
        f"dominant frequency not resolved: the measured run spans {periods:.3g} periods of "
        f"the response's lowest frequency (the subharmonic or mode 1), fewer than "
        f"{SPECTRUM_PERIODS}; the amplitude stands, the dominant frequency and the response "
        "class do not: lengthen the run",
    )


def check_measured_time(duration: float, settle: float, excitation: float, what="duration"):
    """Refuse a run whose measured part (`duration` − `settle`) is shorter than
    `MIN_MEASURED_PERIODS` excitation periods 2π/`excitation`, naming `what` (the duration,
    or the settle time when that is what leaves too little) and the bound."""
    te = 2 * np.pi / excitation
    need = MIN_MEASURED_PERIODS * te
    if duration - settle >= need * (1 - 1e-12):  # (rounding of a duration given as k·T_e)
        return
    n = MIN_MEASURED_PERIODS
    span = f"{n} excitation period{'s' if n > 1 else ''}"
    if settle > 0:
        raise quantity_error(
            "duration − settle must be at least "
            f"{span} (2π/Ω_exc = {{te}}) for an amplitude, got duration {{duration}} with "
            "settle {settle}: lengthen duration or shorten settle",
            te=(TIME, te),
            duration=(TIME, duration),
            settle=(TIME, settle),
        )
    raise quantity_error(
        f"duration must be at least {{need}} ({span} 2π/Ω_exc) for an amplitude, got {{duration}}",
        need=(TIME, need),
        duration=(TIME, duration),
    )


def auto_settle(
    duration: float,
    damping=None,
    viscoelastic=None,
    omega1: float | None = None,
    coefficients: tuple | None = None,
    keep: float = 0.0,
):
    """Time to discard before measuring a steady state: five decay times of mode 1
    (1/(ζ1ω1)) under damping, five of the shortest branch time under viscoelasticity
    (the longer branches act quasi-statically), at most half the run and at most
    `duration` − `keep` (the measured time a run needs); 0 without either.  ζ1 is read from
    `coefficients` (α, β of C = αM + βK₀, as `integrate` used them) when given, else it is
    the damping's ratio (exact when that is given at mode 1, or for the Rayleigh kind)."""
    waits = []
    if damping is not None and damping.ratio > 0 and omega1:
        z1 = damping.ratio  # exact for mode 1 and for the Rayleigh kind
        if coefficients is not None:
            a, b = coefficients
            z1 = a / (2 * omega1) + b * omega1 / 2
        waits.append(5.0 / (max(float(z1), 1e-12) * omega1))
    if viscoelastic is not None:
        waits.append(5.0 * min(viscoelastic.times))
    if not waits:
        return 0.0
    return max(0.0, min(0.5 * duration, duration - keep, max(waits)))


def dynamic_membrane(
    prestretch: float,
    material=None,
    electrode_mass: float = 0.0,
    elements: int | None = None,
    order: int | None = None,
) -> Membrane:
    """A membrane on the dynamics mesh (coarser than the static default; see above)."""
    from ..materials import neo_hookean

    return Membrane(
        prestretch,
        material or neo_hookean(),
        electrode_mass,
        DYNAMIC_ELEMENTS if elements is None else elements,
        DYNAMIC_ORDER if order is None else order,
        DYNAMIC_QUADRATURE if order is None or order == DYNAMIC_ORDER else 0,
    )


def respond(
    membrane: Membrane,
    pressure: float,
    voltage: float,
    ac: float,
    omega: float,
    duration: float,
    *,
    breakdown_field: float | None = None,
    **kw,
) -> Response:
    """Response to static P and Φ = Φdc + Φac sin Ωt (eq 24), normalised.

    The response is classed against the actual excitation frequency: Ω, or
    2Ω when Φdc = 0 (eq 25).  Keywords go to `integrate` (damping, viscoelastic, dt,
    cfl, sample_every, steps_per_period, memory_limit), except `settle`: the time
    discarded before measuring (0 ≤ settle < duration; default `auto_settle`: none for the
    undamped model, as in the paper).  The result's flags name the physical limits reached
    during the motion: loss of tension, and with `breakdown_field` (the true field at
    breakdown, normalised by √(μ/ε)) a field above it.

    The measured part of the run (duration − settle) must span at least
    `MIN_MEASURED_PERIODS` excitation periods 2π/Ω_exc, or the run is refused before it
    starts (InputError naming duration and the minimum); the automatic settle time leaves
    that much.  Where it spans fewer than `SPECTRUM_PERIODS` periods of the response's
    lowest frequency (the subharmonic Ω_exc/2, or mode 1 if lower), the amplitude stands but
    the dominant frequency does not: the result carries a flag that says so.
    """
    pressure = check_finite("pressure", pressure)
    voltage = check_finite("voltage", voltage)
    ac = check_finite("ac", ac)
    omega = check_finite("omega", omega)
    duration = check_finite("duration", duration)
    if omega <= 0:
        raise InputError(f"omega must be > 0, got {omega:g}")
    if ac < 0:
        raise InputError(f"ac must be ≥ 0, got {ac:g}")
    if duration <= 0:
        raise InputError(f"duration must be > 0, got {duration:g}")
    if breakdown_field is not None and not check_finite("breakdown_field", breakdown_field) > 0:
        raise InputError(f"breakdown_field must be > 0, got {breakdown_field!r}")
    settle = kw.pop("settle", None)
    if settle is not None:
        settle = check_finite("settle", settle)
        if not 0 <= settle < duration:
            raise InputError(
                f"settle must be in [0, duration) = [0, {duration:g}), got {settle:g}: the "
                "time discarded before measuring must leave some of the run"
            )
    loads = Loads.sinusoidal(pressure, voltage, ac, omega)
    excitation = 2.0 * omega if voltage == 0.0 else omega
    _check_step_options(  # the run's own options first, then whether it is long enough
        kw.get("cfl", 0.5),
        kw.get("steps_per_period", STEPS_PER_PERIOD),
        kw.get("memory_limit", DEFAULT_MEMORY_LIMIT),
        kw.get("sample_every"),
    )
    check_measured_time(duration, settle or 0.0, excitation)
    traj = integrate(membrane, loads, duration, **kw)
    if settle is None:
        w1 = None
        if kw.get("damping") is not None:
            from .modes import natural_modes

            w1 = float(
                natural_modes(solve_equilibrium(membrane, pressure, voltage), count=1).omega[0]
            )
        st = traj.stats
        settle = auto_settle(
            duration,
            kw.get("damping"),
            kw.get("viscoelastic"),
            w1,
            (st["alpha"], st["beta"]) if "alpha" in st else None,
            keep=MIN_MEASURED_PERIODS * 2 * np.pi / excitation,
        )
    return analyse(traj, omega, excitation, settle, breakdown_field)
