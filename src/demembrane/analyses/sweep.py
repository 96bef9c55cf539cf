"""Frequency sweeps of the forced response (paper §6, Fig. 10).

Each excitation frequency Ω is an independent run of `respond` from the same
static state, spread over processes or a Dask cluster by `parallel`.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError, NumericalError, check_finite
from ..materials import material_by_name
from ..parallel import map_points
from .display import SummaryHTML
from .equilibrium import solve_equilibrium
from .modes import natural_modes
from .response import (
    DEFAULT_MEMORY_LIMIT,
    MAX_STEPS,
    STEPS_PER_PERIOD,
    _gib,
    check_cfl,
    check_measured_time,
    check_memory_limit,
    dynamic_membrane,
    respond,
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


def _point(spec: dict) -> dict:
    """One sweep point (top level, so that it pickles to worker processes)."""
    m = dynamic_membrane(
        spec["prestretch"],
        material_by_name(spec["material"]),
        spec["electrode_mass"],
        spec["elements"],
        spec["order"],
    )
    from ..membrane.dissipation import Damping, Viscoelastic

    extra = {}
    if spec.get("damping"):
        extra["damping"] = Damping(**spec["damping"])
    if spec.get("viscoelastic"):
        ve = spec["viscoelastic"]
        extra["viscoelastic"] = Viscoelastic(
            ve["equilibrium_factor"], tuple(ve["moduli"]), tuple(ve["times"])
        )
    if spec.get("settle") is not None:
        extra["settle"] = spec["settle"]
    try:
        r = respond(
            m,
            spec["pressure"],
            spec["voltage"],
            spec["ac"],
            spec["omega"],
            spec["duration"],
            cfl=spec["cfl"],
            breakdown_field=spec.get("breakdown"),
            steps_per_period=spec.get("steps_per_period", STEPS_PER_PERIOD),
            memory_limit=spec.get("memory_limit", DEFAULT_MEMORY_LIMIT),
            **extra,
        )
        return r.to_dict() | {"error": None}
    except DemembraneError as exc:
        return {
            "omega": spec["omega"],
            "amplitude": np.nan,
            "stretch_amplitude": np.nan,
            "dominant_omega": np.nan,
            "response": "failed",
            "error": str(exc),
            "flags": [],
        }


@dataclass(frozen=True, eq=False)
class Sweep(SummaryHTML):
    """Response amplitudes over excitation frequencies (Fig. 10)."""

    settings: dict
    omega: np.ndarray
    amplitude: np.ndarray
    stretch_amplitude: np.ndarray
    dominant_omega: np.ndarray
    response: list
    errors: list
    natural_frequencies: np.ndarray
    natural_kinds: list
    stats: dict = field(default_factory=dict, repr=False)
    flags: list = field(default_factory=list)  # per point: physical limits reached

    @property
    def failed(self) -> int:
        """The number of points that failed (their reasons are in `errors`)."""
        return sum(e is not None for e in self.errors)

    def failure_summary(self) -> str | None:
        """'k of n points failed (first at Ω = …: reason)', or None if none failed."""
        bad = [i for i, e in enumerate(self.errors) if e is not None]
        if not bad:
            return None
        i = bad[0]
        return (
            f"{len(bad)} of {len(self.errors)} sweep points failed (first at "
            f"omega = {self.omega[i]:g}: {self.errors[i]})"
        )

    def _summary_fields(self) -> dict:
        k = int(np.nanargmax(self.amplitude)) if np.any(np.isfinite(self.amplitude)) else 0
        return {
            "points": len(self.omega),
            "omega": self.omega,
            "largest amplitude": float(self.amplitude[k]),
            "at omega": float(self.omega[k]),
            "natural frequencies": self.natural_frequencies,
        }

    def to_dict(self) -> dict:
        return {
            "omega": self.omega.tolist(),
            "amplitude": _nan_none(self.amplitude),
            "stretch_amplitude": _nan_none(self.stretch_amplitude),
            "dominant_omega": _nan_none(self.dominant_omega),
            "response": self.response,
            "natural_frequencies": self.natural_frequencies.tolist(),
            "natural_kinds": self.natural_kinds,
            "settings": self.settings,
            "errors": self.errors,
            "failed": self.failed,
            "flags": self.flags,
        }

    def to_xarray(self):
        import xarray as xr

        ds = xr.Dataset(
            {
                "amplitude": ("omega", self.amplitude, {"units": "A"}),
                "stretch_amplitude": ("omega", self.stretch_amplitude, {"units": "1"}),
                "dominant_omega": ("omega", self.dominant_omega, {"units": "sqrt(mu/rho)/A"}),
                "response": ("omega", np.array(self.response, dtype=str)),
                "error": ("omega", np.array([e or "" for e in self.errors], dtype=str)),
                "flags": ("omega", np.array(["; ".join(f) for f in self.flags], dtype=str)),
                "natural_frequency": (
                    "mode",
                    self.natural_frequencies,
                    {"units": "sqrt(mu/rho)/A"},
                ),
            },
            coords={
                "omega": ("omega", self.omega, {"units": "sqrt(mu/rho)/A"}),
                "mode": np.arange(1, len(self.natural_frequencies) + 1),
            },
        )
        ds.attrs.update({k: v for k, v in self.settings.items() if v is not None})
        ds.attrs["failed"] = self.failed
        return ds

    def plot(self, axes=None):
        """Displacement and stretch amplitude against Ω, ω_n marked (Fig. 10)."""
        from ..plotting import plot_sweep

        return plot_sweep(self, axes=axes)


def _nan_none(a):
    return [None if not np.isfinite(v) else float(v) for v in a]


def _check_int(name, value, low, allow_none=False):
    if value is None and allow_none:
        return None
    if not (isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= low):
        raise InputError(f"{name} must be an integer ≥ {low}, got {value!r}")
    return int(value)


def sweep(
    prestretch: float,
    pressure: float,
    voltage: float,
    ac: float,
    omegas,
    duration: float,
    *,
    material: str = "neo-hookean",
    electrode_mass: float = 0.0,
    elements: int | None = None,
    order: int | None = None,
    cfl: float = 0.5,
    workers: int | None = None,
    scheduler=None,
    progress: bool = True,
    modes: int = 7,
    journal=None,
    resume: bool = False,
    breakdown: float | None = None,
    damping: dict | None = None,
    viscoelastic: dict | None = None,
    settle: float | None = None,
    steps_per_period: int = STEPS_PER_PERIOD,
    memory_limit: float = DEFAULT_MEMORY_LIMIT,
) -> Sweep:
    """Forced response at every Ω in `omegas` (normalised units, eq 24).

    Every input is checked before any work (InputError naming the parameter).  The run is
    sized first: at most `MAX_POINTS` points and `MAX_SWEEP_STEPS` time steps in all, and
    the recorded histories of the points running at once (one per worker) within
    `memory_limit` bytes.  With `journal` (a path), each finished point is appended to that
    file at once (`io.Journal`); with `resume`, points already in it are not computed again,
    so an interrupted sweep continues where it stopped and gives the same numbers.
    `breakdown` (normalised true field) flags points whose field exceeds it; every
    point is also flagged where the membrane loses tension during the motion.
    `damping` ({ratio, mode, kind}) and `viscoelastic` ({equilibrium_factor, moduli,
    times}, normalised) add dissipation; `settle` is the time discarded before measuring
    (default: chosen from the dissipation, see `response.auto_settle`).  Every point's
    measured part (duration − settle) must span `response.MIN_MEASURED_PERIODS` excitation
    periods (checked at the lowest Ω, before any point runs); a point too short to resolve
    its dominant frequency is flagged (`response.spectrum_flag`).  A point that fails
    (e.g. the motion leaves the admissible states) keeps its reason in `Sweep.errors`;
    if every point fails, NumericalError is raised with the first reason.
    """
    prestretch = check_finite("prestretch", prestretch)
    pressure = check_finite("pressure", pressure)
    voltage = check_finite("voltage", voltage)
    ac = check_finite("ac", ac)
    if ac < 0:
        raise InputError(f"ac must be ≥ 0, got {ac:g}")
    duration = check_finite("duration", duration)
    if duration <= 0:
        raise InputError(f"duration must be > 0, got {duration:g}")
    cfl = check_cfl(cfl)
    memory_limit = check_memory_limit(memory_limit)
    workers = _check_int("workers", workers, 1, allow_none=True)
    modes = _check_int("modes", modes, 1)
    steps_per_period = _check_int("steps_per_period", steps_per_period, 40)
    if settle is not None:
        settle = check_finite("settle", settle)
        if not 0 <= settle < duration:
            raise InputError(f"settle must be in [0, duration) = [0, {duration:g}), got {settle:g}")
    if breakdown is not None and not check_finite("breakdown", breakdown) > 0:
        raise InputError(f"breakdown must be > 0, got {breakdown!r}")
    if damping:
        from ..membrane.dissipation import Damping

        Damping(**damping)
    if viscoelastic:
        from ..membrane.dissipation import Viscoelastic

        Viscoelastic(
            viscoelastic["equilibrium_factor"],
            tuple(viscoelastic["moduli"]),
            tuple(viscoelastic["times"]),
        )
    if np.size(omegas) > MAX_POINTS:
        raise InputError(f"omegas has {np.size(omegas)} points, more than {MAX_POINTS} allowed")
    try:
        omegas = np.asarray(omegas, float)
    except (TypeError, ValueError):
        raise InputError("omegas must be one or more finite values > 0") from None
    if omegas.ndim != 1 or omegas.size == 0 or np.any(~np.isfinite(omegas)) or np.any(omegas <= 0):
        raise InputError("omegas must be one or more finite values > 0")
    # the longest excitation period (the lowest Ω) must fit the measured part of every point
    check_measured_time(duration, settle or 0.0, (1.0 if voltage else 2.0) * float(omegas.min()))
    m = dynamic_membrane(prestretch, material_by_name(material), electrode_mass, elements, order)
    eq = solve_equilibrium(m, pressure, voltage)  # fail fast, before spawning workers
    if damping:
        from ..membrane.dissipation import Damping

        Damping(**damping).coefficients(np.arange(1, m.n_dof + 1))  # the mode exists
    concurrent = 1 if workers == 1 or scheduler is not None else workers or os.cpu_count() or 1
    _check_size(
        m,
        eq.x,
        pressure,
        voltage,
        omegas,
        duration,
        cfl,
        steps_per_period,
        viscoelastic,
        memory_limit,
        min(concurrent, omegas.size),
    )
    md = natural_modes(
        solve_equilibrium(
            dynamic_membrane(prestretch, material_by_name(material), electrode_mass, 10, 6),
            pressure,
            voltage,
        ),
        modes,
    )
    spec = {
        "prestretch": prestretch,
        "pressure": pressure,
        "voltage": voltage,
        "ac": ac,
        "duration": duration,
        "material": material,
        "electrode_mass": electrode_mass,
        "elements": elements,
        "order": order,
        "cfl": cfl,
        "breakdown": breakdown,
        "damping": damping,
        "viscoelastic": viscoelastic,
        "settle": settle,
    }
    if steps_per_period != STEPS_PER_PERIOD:  # (the journal key of a default sweep unchanged)
        spec["steps_per_period"] = steps_per_period
    del eq
    items = [spec | {"omega": float(w), "memory_limit": memory_limit} for w in omegas]
    done, on_result, jr = {}, None, None
    if journal is not None:
        from ..io import Journal

        jr = Journal(journal, {"spec": spec, "omega": [it["omega"] for it in items]})
        if jr.exists() and resume:
            done = _valid_journal_points(jr.load(), [it["omega"] for it in items])
        elif jr.exists():
            raise InputError(
                f"an unfinished sweep journal exists at {jr.path}: add --resume to "
                "continue it, or delete it to start again"
            )
        else:
            jr.start()
        on_result = jr.append
    elif resume:
        raise InputError("--resume needs --out (the sweep's journal lives beside it)")
    t0 = time.perf_counter()
    rows = map_points(
        _point,
        items,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        on_result=on_result,
        done=done,
    )
    elapsed = time.perf_counter() - t0
    col = {
        k: np.array([r[k] for r in rows], float)
        for k in ("amplitude", "stretch_amplitude", "dominant_omega")
    }
    stats = {"elapsed_s": elapsed, "points": len(rows), "resumed": len(done)}
    result = Sweep(
        spec,
        omegas,
        col["amplitude"],
        col["stretch_amplitude"],
        col["dominant_omega"],
        [r["response"] for r in rows],
        [r["error"] for r in rows],
        md.omega,
        md.kind,
        stats,
        [r.get("flags", []) for r in rows],
    )
    if result.failed == len(rows):
        if jr is not None:
            jr.remove()  # the failures follow from the inputs: nothing to resume
        raise NumericalError(
            f"every point of the sweep failed ({len(rows)} of {len(rows)}); the first at "
            f"omega = {omegas[0]:g}: {result.errors[0]}"
        )
    return result


def _number(v, lo: float = -np.inf) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and lo <= v < np.inf


def _valid_journal_points(done: dict, omegas: list) -> dict:
    """The journal's points that can stand as results of this sweep: index in range,
    the same Ω, and the fields of a finished point (finite non-negative amplitudes) or of
    a failed one (an error message).  Any other entry (a damaged or edited journal) is
    dropped, and that point is computed again."""
    keep = {}
    for k, r in done.items():
        if not (isinstance(k, int) and 0 <= k < len(omegas) and isinstance(r, dict)):
            continue
        if r.get("omega") != omegas[k] or not isinstance(r.get("response"), str):
            continue
        flags = r.get("flags", [])
        if not (isinstance(flags, list) and all(isinstance(f, str) for f in flags)):
            continue
        err = r.get("error")
        if err is None:
            ok = (
                _number(r.get("amplitude"), 0.0)
                and _number(r.get("stretch_amplitude"), 0.0)
                and (r.get("dominant_omega") is None or _number(r["dominant_omega"], 0.0))
            )
        else:
            ok = isinstance(err, str) and r["response"] == "failed"
        if ok:
            keep[k] = r
    return keep


def _check_size(
    m,
    x,
    pressure,
    voltage,
    omegas,
    duration,
    cfl,
    steps_per_period,
    viscoelastic,
    memory_limit,
    concurrent,
):
    """Refuse, before any point runs, a sweep whose steps or memory exceed the bounds."""
    dt_stable, _ = stable_time_step(m, x, pressure, voltage, cfl)
    if viscoelastic:
        dt_stable /= np.sqrt(
            max(viscoelastic["equilibrium_factor"] + float(sum(viscoelastic["moduli"])), 1.0)
        )
    dt = np.minimum(dt_stable, 2 * np.pi / (steps_per_period * omegas))
    steps = np.ceil(duration / dt)
    total, worst = float(steps.sum()), float(steps.max())
    if worst > MAX_STEPS:
        raise InputError(
            f"a sweep point needs {worst:.3g} time steps, more than the {MAX_STEPS:.0e} allowed: "
            "shorten duration, or lower the largest of omegas"
        )
    if total > MAX_SWEEP_STEPS:
        raise InputError(
            f"the sweep needs {total:.3g} time steps in all, more than the "
            f"{MAX_SWEEP_STEPS:.0e} allowed: use fewer points (omegas) or a shorter duration"
        )
    need = concurrent * run_bytes(int(worst), 1001, m.n_dof) + BYTES_PER_POINT * omegas.size
    if need > memory_limit:
        raise InputError(
            f"the sweep needs about {_gib(need)} ({omegas.size} points, up to {worst:.3g} "
            f"time steps each, {concurrent} at once), over memory_limit = "
            f"{_gib(memory_limit)}: use fewer points (omegas), a shorter duration, fewer "
            "workers, or raise memory_limit"
        )
