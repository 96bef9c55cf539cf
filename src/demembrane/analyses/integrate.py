"""Time integration of the semi-discrete equations of motion (paper §6, eqs 11–12).

M ẍ + ∂Π/∂x(x; P(t), φ(t)) = 0 is integrated by compiled velocity Verlet
(`membrane.integrator`) from the static state under the initial loads, at rest, with
optional Rayleigh damping and Maxwell branches.  LoadHistory are a `LoadHistory`, sampled at
every step.
"""

from __future__ import annotations

import contextlib
import contextvars
import time

import numpy as np
from scipy.linalg import eigh

from ..errors import InputError, NumericalError, check_finite
from ..materials.point import compiled_kernels, vectorised_kernels
from ..membrane import Membrane
from ..membrane.integrator import Integrator
from ..membrane.spec import MembraneSpec, as_membrane
from ..solvers import banded
from .load_history import LoadHistory
from .solve import solve_equilibrium
from .time_steps import (
    DEFAULT_MEMORY_LIMIT,
    STEPS_PER_PERIOD,
    TIME,
    check_run_size,
    check_step_options,
    stable_time_step,
    time_step,
)
from .trajectory import Trajectory


def integrate(
    membrane: Membrane | MembraneSpec,
    loads: LoadHistory,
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
    progress=None,
    chunk_steps: int | None = None,
) -> Trajectory:
    """Integrate the equations of motion M ẍ + ∂Π/∂x = 0 (eqs 11–12) over [0, duration].

    `membrane` is a `Membrane` or a `MembraneSpec` (built here); `loads` a `LoadHistory`.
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

    `progress(steps done, steps)` (or the one of `reporting_steps`) reports the run as it
    goes in calls of `chunk_steps` steps, bit-identical to one (`_steps`; `Integrator.vectorised`).
    """
    m = as_membrane(membrane, "dynamics")
    if (T := check_finite("duration", duration)) <= 0:
        raise InputError(f"duration must be > 0, got {T:g}", parameter="duration")
    cfl, memory_limit = check_step_options(cfl, steps_per_period, memory_limit, sample_every)
    if viscoelastic_start not in ("relaxed", "unrelaxed"):
        raise InputError(
            "viscoelastic_start must be 'relaxed' or 'unrelaxed'", parameter="viscoelastic_start"
        )
    t0c = time.perf_counter()
    one_off = not compiled_kernels()
    # the static set-up and checks in NumPy (a few assemblies): only the stepping compiles
    with vectorised_kernels():
        x, v, P0, phi0 = _initial_state(m, loads, initial, initial_velocity, viscoelastic)
        dt, wmax = _step_size(m, x, P0, phi0, dt, cfl, loads.omega, steps_per_period, viscoelastic)
        dt, t, P, phi, sample_every = _time_grid(m, loads, T, dt, sample_every, memory_limit)
        nsteps = t.size - 1
        t1 = time.perf_counter()
        C, extra = _rayleigh(m, damping, x, P0, phi0)
        xi = _internal_start(m, x, viscoelastic, viscoelastic_start)
        stepper = Integrator(m, damping=C, viscoelastic=viscoelastic)
    with vectorised_kernels() if one_off else contextlib.nullcontext():
        done, rec = _steps(stepper, (x, v, dt, P, phi), sample_every, xi, chunk_steps, progress)
    if viscoelastic is not None:
        extra["internal_state"] = xi
    elapsed = time.perf_counter() - t1
    with vectorised_kernels():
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


#: The progress callback of the runs within `reporting_steps` (None: no reporting).
_PROGRESS = contextvars.ContextVar("demembrane_integrate_progress", default=None)


@contextlib.contextmanager
def reporting_steps(progress):
    """Within this block every `integrate` reports ``progress(steps done, steps)`` (for a
    caller, e.g. the command line's progress bar, above an analysis that integrates)."""
    token = _PROGRESS.set(progress)
    try:
        yield
    finally:
        _PROGRESS.reset(token)


def _steps(stepper, state, sample_every, xi, chunk_steps, progress):
    """(steps done, `Recording`) of `stepper.trajectory` from `state` = (x, v, dt, P, φ).
    With `progress` (else the one `reporting_steps` set), ``progress(done, steps)`` is
    called as the run goes: an undamped elastic run is split into compiled calls of
    `chunk_steps` steps (default about 1 % of the run), its result bit-identical to one
    call (`Integrator.trajectory`); `chunk_steps` alone splits it without reporting."""
    progress = progress if progress is not None else _PROGRESS.get()
    if chunk_steps is None and progress is not None:
        chunk_steps = max(sample_every, (state[3].size - 1) // 100)
    return stepper.trajectory(
        *state, sample_every=sample_every, xi=xi, chunk=chunk_steps, progress=progress
    )


def _time_grid(m: Membrane, loads: LoadHistory, T: float, dt: float, sample_every, memory_limit):
    """(dt, t, P, φ, sample_every): the step `dt` fitted so that a whole number of steps
    spans [0, T], the times t, the loads sampled at them, and the sampling interval of the
    states (about 1000 samples unless given).  A run too large for `MAX_STEPS` or
    `memory_limit` is refused first (`check_run_size`)."""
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
        raise InputError("loads must be finite at every time", parameter="loads")
    return dt, t, P, phi, sample_every or max(1, nsteps // 1000)


def _initial_state(m: Membrane, loads: LoadHistory, initial, initial_velocity, viscoelastic):
    """(x, v, P0, φ0): the state the run starts from and the loads at t = 0.

    The static equilibrium under the loads at t = 0, carried by the equilibrium network
    alone (relaxed branches), unless `initial` is given; at rest unless `initial_velocity`.
    """
    P0 = float(np.asarray(loads.pressure(np.array([0.0])))[0])
    phi0 = float(np.asarray(loads.voltage(np.array([0.0])))[0])
    if not (np.isfinite(P0) and np.isfinite(phi0)):
        raise InputError("loads must be finite at every time", parameter="loads")
    f_eq = viscoelastic.equilibrium_factor if viscoelastic is not None else 1.0
    if initial is None:
        # with modulus factor f the problem at (P, φ) is the unit-modulus one at (P/f, φ/√f)
        x = solve_equilibrium(m, P0 / f_eq, abs(phi0) / np.sqrt(f_eq)).x.copy()
    else:
        x = np.array(initial, float)
        if x.shape != (m.n_dof,) or not np.all(np.isfinite(x)):
            raise InputError(
                f"initial must be {m.n_dof} finite values (a state of this mesh)",
                parameter="initial",
            )
        check_motion_state(m, x, abs(phi0), "the initial state")
    v = np.zeros_like(x) if initial_velocity is None else np.array(initial_velocity, float)
    if v.shape != x.shape or not np.all(np.isfinite(v)):
        raise InputError(
            f"initial_velocity must be {m.n_dof} finite values", parameter="initial_velocity"
        )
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
            f"velocity Verlet here), got {dt:g}",
            parameter="dt",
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


def _check_motion(m: Membrane, loads: LoadHistory, done: int, dt: float, x, phi, t, rec):
    """Refuse a run of steps dt at times t that stopped early, after `done` steps (the
    membrane's InadmissibleStateError where the state x left the material's domain, else
    NumericalError), or whose recorded states `rec` are not finite or not in the domain."""
    if done < t.size - 1:
        when = f"t = {(done + 1) * dt:.4g} of the motion under {loads.description}"
        check_motion_state(m, x, abs(phi[done + 1]), when, (done + 1) * dt)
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
        check_motion_state(
            m, rec.samples[k], abs(phi[k * every]), f"t = {tk:.4g} of the motion", tk
        )


def check_motion_state(m: Membrane, x, phi: float, where: str, t: float | None = None):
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
