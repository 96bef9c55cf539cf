"""Frequency sweeps of the forced response (paper §6, Fig. 10).

Each excitation frequency Ω is an independent run of `respond` from the same static
state, spread over processes or a Dask cluster by `parallel.map_points`; the workers
receive the sweep's `SweepSettings` (the `MembraneSpec`, loads and dissipation objects)
and build the membrane themselves (`sweep_points.run_point`).  A `parallel.Journal`
keeps every finished point, so an interrupted sweep resumes.  All values are normalised
(docs/model.md).
"""

from __future__ import annotations

import os
import time
from functools import partial

import numpy as np

from ..errors import InputError, NumericalError, check_finite
from ..membrane import Damping, Membrane, MembraneSpec, Viscoelastic, as_membrane, as_spec
from ..parallel import Journal, map_points
from .modes import natural_modes
from .response import check_measured_time
from .solve import solve_equilibrium
from .sweep_points import SweepPoint, SweepSettings, run_point
from .sweep_result import Sweep
from .time_steps import (
    DEFAULT_MEMORY_LIMIT,
    MAX_STEPS,
    STEPS_PER_PERIOD,
    check_cfl,
    check_memory_limit,
    format_bytes,
    run_bytes,
    stable_time_step,
)

#: The most excitation frequencies one sweep may have.
MAX_POINTS = 1_000_000

#: The most time steps of a whole sweep (all points; about 3 h of CPU at 1 µs per step).
MAX_SWEEP_STEPS = 10**10

#: Memory per point of the sweep's bookkeeping in the main process (its settings, future
#: and result row), bytes; measured ≈ 2–3 kB.
BYTES_PER_POINT = 4096


def sweep(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float,
    ac: float,
    omegas,
    duration: float,
    *,
    damping: Damping | None = None,
    viscoelastic: Viscoelastic | None = None,
    cfl: float = 0.5,
    workers: int | None = None,
    scheduler=None,
    progress: bool = True,
    modes: int = 7,
    journal=None,
    resume: bool = False,
    breakdown_field: float | None = None,
    settle: float | None = None,
    steps_per_period: int = STEPS_PER_PERIOD,
    memory_limit: float = DEFAULT_MEMORY_LIMIT,
) -> Sweep:
    """Forced response to P and φ = φdc + φac sin Ωt (eq 24) at every Ω in `omegas`.

    `membrane` is a `Membrane` or a `MembraneSpec` (use the ``"dynamics"`` mesh,
    `MembraneSpec(λ0, mesh="dynamics")`, for ~10⁷ time steps); `pressure` P, `voltage` φdc,
    `ac` φac, `omegas` Ω and `duration` (of each run) are normalised (docs/model.md).
    Every input is checked before any work (InputError naming the parameter).  The run is
    sized first: at most `MAX_POINTS` points and `MAX_SWEEP_STEPS` time steps in all, and
    the recorded histories of the points running at once (one per worker) within
    `memory_limit` bytes.  With `journal` (a path), each finished point is appended to that
    file at once (`parallel.Journal`); with `resume`, points already in it are not computed
    again, so an interrupted sweep continues where it stopped and gives the same numbers.
    `breakdown_field` (normalised true field) flags points whose field exceeds it; every
    point is also flagged where the membrane loses tension during the motion.
    `damping` and `viscoelastic` add dissipation; `settle` is the time discarded before
    measuring (default: chosen from the dissipation, see `response.auto_settle`).  Every
    point's measured part (duration − settle) must span `response.MIN_MEASURED_PERIODS`
    excitation periods (checked at the lowest Ω, before any point runs); a point too short
    to resolve its dominant frequency is flagged (`response.spectrum_flag`).  A point that
    fails (e.g. the motion leaves the admissible states) keeps its reason in
    `Sweep.errors`; if every point fails, NumericalError is raised with the first reason.
    """
    s = _settings(
        membrane,
        (pressure, voltage, ac, duration),
        cfl=cfl,
        breakdown_field=breakdown_field,
        damping=damping,
        viscoelastic=viscoelastic,
        settle=settle,
        steps_per_period=steps_per_period,
        memory_limit=memory_limit,
    )
    workers = _check_int("workers", workers, 1, allow_none=True)
    modes = _check_int("modes", modes, 1)
    omegas = _check_omegas(omegas)
    # the longest excitation period (the lowest Ω) must fit the measured part of every point
    check_measured_time(
        s.duration, s.settle or 0.0, (1.0 if s.voltage else 2.0) * float(omegas.min())
    )
    concurrent = 1 if workers == 1 or scheduler is not None else workers or os.cpu_count() or 1
    md = _check_run(as_membrane(membrane), s, omegas, modes, min(concurrent, omegas.size))
    jr, done = _open_journal(journal, resume, s, omegas)
    return _run(s, omegas, md, jr, done, workers=workers, scheduler=scheduler, progress=progress)


def _run(s: SweepSettings, omegas, md, jr, done, **pool) -> Sweep:
    """Every point not in `done`, by `map_points` (`pool`: workers, scheduler, progress),
    each finished one appended to the journal `jr` (if any).  If every point failed, the
    journal is removed and NumericalError raised with the first reason."""
    t0 = time.perf_counter()
    points = map_points(
        partial(run_point, s),
        [float(w) for w in omegas],
        on_result=None if jr is None else (lambda k, p: jr.append(k, p.to_record())),
        done=done,
        **pool,
    )
    stats = {"elapsed_s": time.perf_counter() - t0, "points": len(points), "resumed": len(done)}
    result = Sweep.of(s, omegas, points, md, stats)
    if result.failed == len(points):
        if jr is not None:
            jr.remove()  # the failures follow from the inputs: nothing to resume
        raise NumericalError(
            f"every point of the sweep failed ({len(points)} of {len(points)}); the first at "
            f"omega = {omegas[0]:g}: {result.errors[0]}"
        )
    return result


def _settings(membrane, loads, **options) -> SweepSettings:
    """The checked `SweepSettings` of a sweep: the membrane's description, the loads
    (P, φdc, φac, duration) and the run's options, each checked (InputError naming it)."""
    spec = as_spec(membrane)
    check_finite("prestretch", spec.prestretch)
    pressure, voltage, ac, duration = (
        check_finite(k, v) for k, v in zip(("pressure", "voltage", "ac", "duration"), loads)
    )
    if ac < 0:
        raise InputError(f"ac must be ≥ 0, got {ac:g}", parameter="ac")
    if duration <= 0:
        raise InputError(f"duration must be > 0, got {duration:g}", parameter="duration")
    o = options
    cfl = check_cfl(o["cfl"])
    memory_limit = check_memory_limit(o["memory_limit"])
    steps_per_period = _check_int("steps_per_period", o["steps_per_period"], 40)
    settle = o["settle"]
    if settle is not None:
        settle = check_finite("settle", settle)
        if not 0 <= settle < duration:
            raise InputError(
                f"settle must be in [0, duration) = [0, {duration:g}), got {settle:g}",
                parameter="settle",
            )
    breakdown = o["breakdown_field"]
    if breakdown is not None and not check_finite("breakdown_field", breakdown) > 0:
        raise InputError(
            f"breakdown_field must be > 0, got {breakdown!r}", parameter="breakdown_field"
        )
    _check_type("damping", o["damping"], Damping)
    _check_type("viscoelastic", o["viscoelastic"], Viscoelastic)
    return SweepSettings(
        spec,
        pressure,
        voltage,
        ac,
        duration,
        cfl,
        breakdown,
        o["damping"],
        o["viscoelastic"],
        settle,
        steps_per_period,
        memory_limit,
    )


def _check_type(name, value, kind):
    if value is not None and not isinstance(value, kind):
        raise InputError(f"{name} must be a {kind.__name__} or None, got {value!r}", parameter=name)


def _check_int(name, value, low, allow_none=False):
    if value is None and allow_none:
        return None
    if not (isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= low):
        raise InputError(f"{name} must be an integer ≥ {low}, got {value!r}", parameter=name)
    return int(value)


def _check_omegas(omegas) -> np.ndarray:
    """`omegas` as a 1-D float array of at most `MAX_POINTS` finite values > 0."""
    if np.size(omegas) > MAX_POINTS:
        raise InputError(
            f"omegas has {np.size(omegas)} points, more than {MAX_POINTS} allowed",
            parameter="omegas",
        )
    bad = InputError("omegas must be one or more finite values > 0", parameter="omegas")
    try:
        omegas = np.asarray(omegas, float)
    except (TypeError, ValueError):
        raise bad from None
    if omegas.ndim != 1 or omegas.size == 0 or np.any(~np.isfinite(omegas)) or np.any(omegas <= 0):
        raise bad
    return omegas


def _check_run(m: Membrane, s: SweepSettings, omegas, modes: int, concurrent: int):
    """Fail fast, before spawning workers: the static state exists, the damping's mode is
    one of the mesh's, and the steps and memory are within bounds.  Returns the `modes`
    lowest natural modes of the static state, on the static mesh (`MeshSpec.named`)."""
    eq = solve_equilibrium(m, s.pressure, s.voltage)
    if s.damping is not None:
        s.damping.coefficients(np.arange(1, m.n_dof + 1))  # the mode exists
    _check_size(m, eq.x, s, omegas, concurrent)
    static = s.membrane.on("static").build()
    return natural_modes(solve_equilibrium(static, s.pressure, s.voltage), count=modes)


def _open_journal(journal, resume: bool, s: SweepSettings, omegas):
    """(the `Journal` at path `journal` or None, {k: SweepPoint} of the points already in
    it when resuming).  Without `resume`, an existing journal is refused, not replaced."""
    if journal is None:
        if resume:
            raise InputError(
                "resume needs journal (the file that keeps the finished points)",
                parameter="resume",
            )
        return None, {}
    omegas = [float(w) for w in omegas]
    jr = Journal(journal, {"spec": s.record(), "omega": omegas})
    if not jr.exists():
        jr.start()
        return jr, {}
    if not resume:
        raise InputError(
            f"an unfinished sweep journal exists at {jr.path}: add resume=True to "
            "continue it, or delete it to start again",
            parameter="resume",
        )
    done = {}
    for k, record in jr.load().items():
        if isinstance(k, int) and 0 <= k < len(omegas):
            point = SweepPoint.from_record(record, omegas[k])
            if point is not None:  # a damaged or edited entry is computed again
                done[k] = point
    return jr, done


def _check_size(m, x, s: SweepSettings, omegas, concurrent):
    """Refuse, before any point runs, a sweep whose steps or memory exceed the bounds."""
    dt_stable, _ = stable_time_step(m, x, s.pressure, s.voltage, s.cfl)
    if s.viscoelastic is not None:
        dt_stable /= np.sqrt(max(s.viscoelastic.instantaneous_factor, 1.0))
    dt = np.minimum(dt_stable, 2 * np.pi / (s.steps_per_period * omegas))
    steps = np.ceil(s.duration / dt)
    total, worst = float(steps.sum()), float(steps.max())
    if worst > MAX_STEPS:
        raise InputError(
            f"a sweep point needs {worst:.3g} time steps, more than the {MAX_STEPS:.0e} allowed: "
            "shorten duration, or lower the largest of omegas",
            parameter="duration",
        )
    if total > MAX_SWEEP_STEPS:
        raise InputError(
            f"the sweep needs {total:.3g} time steps in all, more than the "
            f"{MAX_SWEEP_STEPS:.0e} allowed: use fewer points (omegas) or a shorter duration",
            parameter="omegas",
        )
    need = concurrent * run_bytes(int(worst), 1001, m.n_dof) + BYTES_PER_POINT * omegas.size
    if need > s.memory_limit:
        raise InputError(
            f"the sweep needs about {format_bytes(need)} ({omegas.size} points, up to "
            f"{worst:.3g} time steps each, {concurrent} at once), over memory_limit = "
            f"{format_bytes(s.memory_limit)}: use fewer points (omegas), a shorter duration, "
            "fewer workers, or raise memory_limit",
            parameter="memory_limit",
        )
