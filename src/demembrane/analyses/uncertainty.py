"""`uncertainty`: the spread of a case's frequencies, critical margins and apex height when
its values carry spreads, with Sobol indices (issue 18, item 2; docs/uncertainty.md).

The spreads come from the case (`cases.uncertainty`: ``"25.1 kPa ± 4%"`` or an
``[uncertainty]`` table).  Saltelli's design (`solvers.sobol.saltelli_design`: a
scrambled Sobol sample, matrices A, B and AB_i) is mapped to the distributions by their
inverse distribution functions, every point is solved on the local process pool or Dask
(`parallel.map_points`, one forward solve per point: `uncertainty_forward`), and

* the statistics — mean, standard deviation and the 5/50/95 % quantiles — come from the
  2N points of A and B (a sample of the joint distribution; the AB_i serve the indices);
* the first-order and total Sobol indices with bootstrap intervals from all N(d + 2)
  points (`solvers.sobol.sobol_indices`);
* the first-order (linearised) estimate beside them: mean q(x0), σ_q² = Σ_i (∂q/∂x_i σ_i)²
  with ∂q/∂x_i from `sensitivities` (the chain rule from the case's key to the parameter).

A point that fails (beyond a critical load, no equilibrium, an inadmissible value) is
counted with its reason.  Beyond a critical load it still has that load, so its critical
loads and (negative) margins enter every statistic and index, and the probability of
exceeding each critical load is the share of negative margins; what it lacks (the
frequencies and the apex of an equilibrium that does not exist) is NaN, never passed as a
number, and the statistics of those quantities say over how many points they are.
Margins: the critical pressure minus the operating pressure p (Pa), the critical
voltage minus the peak of the applied voltage Φdc + Φac (V).
"""

from __future__ import annotations

import os
import time
from collections import Counter

import numpy as np

from ..errors import InputError
from ..parallel import map_points
from ..solvers.sobol import saltelli_design, sobol_indices
from .uncertainty_forward import quantity_names, reference, solve_sample
from .uncertainty_result import Uncertainty

#: The most forward solves one call may ask for.
MAX_SAMPLES = 2**20
#: The fewest rows N of Saltelli's design (samples ≥ this × (d + 2)).
MIN_ROWS = 8
#: Fewer rows than this, or an index or interval outside `SOBOL_RANGE`, is warned about.
WARN_ROWS = 64
SOBOL_RANGE = (-0.1, 1.1)
#: The most modes a frequency limit may take in.
MAX_MODES = 20
#: The SI unit of each non-frequency quantity.
UNITS = {
    "critical_pressure": "Pa",
    "critical_voltage": "V",
    "pressure_margin": "Pa",
    "voltage_margin": "V",
    "apex": "m",
}


def uncertainty(
    case,
    samples: int = 1024,
    *,
    quantities=None,
    modes: int | None = None,
    frequency_limit: float | None = None,
    seed: int = 0,
    workers: int | None = None,
    scheduler=None,
    progress: bool = True,
    level: float = 0.95,
    linearised: bool = True,
) -> Uncertainty:
    """The distribution of the case's quantities under the spreads of its values.

    Parameters
    ----------
    case : Case
        A case whose values carry spreads (`load_case`; `Case.uncertainty`).
    samples : int
        The forward solves: N(d + 2) for N rows of Saltelli's design and d spreads
        (rounded down to a multiple of d + 2; at least 8(d + 2), at most 2²⁰).
    quantities : sequence of str, optional
        Those to report, of "f1" … "f<modes>", "critical_pressure", "critical_voltage",
        "pressure_margin", "voltage_margin", "apex" (default: all).
    modes : int, optional
        The axisymmetric modes whose frequencies are reported (default 3).
    frequency_limit : float, optional
        Hz: report every axisymmetric mode whose nominal frequency lies below it (up to
        20) instead of `modes`.
    seed : int
        The scrambling of the Sobol sample and the bootstrap's resampling.
    workers, scheduler, progress : as `parallel.map_points` (local processes, default
        every core; a Dask scheduler; a progress bar on a terminal).
    level : the confidence level of the Sobol indices' bootstrap intervals.
    linearised : compute the first-order estimate from `sensitivities`.
    """
    t0 = time.perf_counter()
    spreads = _spreads(case)
    d = len(spreads)
    n_rows = _rows(samples, d)
    _check_options(seed, level)
    count = _mode_count(case, modes, frequency_limit)
    names = quantity_names(count)
    ref = reference(case, count)
    t_ref = time.perf_counter()
    chosen = _chosen(quantities, names, ref)
    u = saltelli_design(n_rows, d, seed)
    x = np.stack([s.ppf(u[..., i]) for i, s in enumerate(spreads)], axis=-1)  # (d+2, N, d)
    points = [dict(zip((s.key for s in spreads), map(float, row))) for row in x.reshape(-1, d)]
    out = _solve_all(case, points, ref, workers, scheduler, progress)
    t_solve = time.perf_counter()
    values, status = _collect(out, names, chosen, d + 2, n_rows)
    sobol = {q: sobol_indices(values[..., j], level=level, seed=seed) for j, q in enumerate(chosen)}
    nominal = dict(zip(names, solve_sample((case, {}, ref))["values"]))
    linear, notes = _linearised(case, spreads, chosen) if linearised else ({}, [])
    notes = [f"no critical {c}: {why}" for c, why in ref.absent.items()] + list(notes)
    notes += _failure_notes(status, values, chosen)
    warnings = _sobol_warnings(sobol, n_rows)
    return Uncertainty(
        case=case.name,
        spreads=spreads,
        quantities=tuple(chosen),
        units={q: UNITS.get(q, "Hz") for q in chosen},
        inputs=x,
        values=values,
        status=status,
        nominal={q: nominal[q] for q in chosen},
        sobol=sobol,
        linear=linear,
        failures=dict(Counter(s.split(":")[0] for s in status.ravel() if s != "ok")),
        failure_examples=tuple(dict.fromkeys(s for s in status.ravel() if s != "ok"))[:5],
        notes=tuple(warnings + notes),
        warnings=tuple(warnings),
        stats=_stats(t0, t_ref, t_solve, n_rows, len(points), workers, seed, level),
    )


def _sobol_warnings(sobol: dict, n_rows: int) -> list[str]:
    """Sentences warning that the Sobol indices are unreliable: fewer than `WARN_ROWS`
    rows, or an index outside `SOBOL_RANGE` (the estimator's error, not the model: an
    index lies in [0, 1]).  An interval reaching past the range is not warned of: a
    bootstrap interval about an index of 1 (a quantity that one input alone decides, as
    the critical loads by μ) reaches past 1 at any sample size, and says itself how
    wide it is."""
    lo, hi = SOBOL_RANGE
    out = []
    if n_rows < WARN_ROWS:
        out.append(
            f"only {n_rows} rows of Saltelli's design (< {WARN_ROWS}): the Sobol indices "
            "are rough; raise --samples"
        )
    bad = []
    for q, s in sobol.items():
        arrays = (s.first, s.total)
        if any(np.any((np.asarray(a) < lo) | (np.asarray(a) > hi)) for a in arrays):
            bad.append(q)
    if bad:
        out.append(
            f"Sobol indices outside [{lo:g}, {hi:g}] for {', '.join(bad)}: the "
            "estimator has not converged (or too few rows without a failure); raise --samples"
        )
    return out


def _failure_notes(status, values, chosen) -> list[str]:
    """What the failed points leave out (module doc), in sentences."""
    if not (status != "ok").any():
        return []
    ab = values[:2].reshape(-1, values.shape[-1])
    lacking = [
        f"{q} (n = {np.isfinite(ab[:, j]).sum()} of {ab.shape[0]})"
        for j, q in enumerate(chosen)
        if not np.isfinite(ab[:, j]).all()
    ]
    out = [
        "a point beyond a critical load keeps its critical loads and its negative margin in "
        "every statistic, Sobol index and exceedance probability"
    ]
    if lacking:
        out.append(
            "quantities that do not exist at a failed point (no equilibrium: frequencies, "
            "apex) are over the points that have them only, their Sobol indices over the "
            "rows without such a point: " + ", ".join(lacking)
        )
    return out


def _collect(out, names, chosen, blocks: int, n_rows: int):
    """(values (blocks, N, q) with NaN where a point lacks the quantity, status (blocks, N))."""
    values = np.full((len(out), len(names)), np.nan)
    status = []
    for k, r in enumerate(out):
        status.append(r["status"])
        if r["values"] is not None:  # a failed point may keep its critical loads
            values[k] = r["values"]
    cols = [names.index(q) for q in chosen]
    values = values[:, cols].reshape(blocks, n_rows, len(chosen))
    return values, np.array(status, dtype=object).reshape(blocks, n_rows)


def _stats(t0, t_ref, t_solve, rows, solves, workers, seed, level) -> dict:
    """The run's figures: seconds in all, in the nominal's full searches and the samples."""
    return {
        "elapsed_s": time.perf_counter() - t0,
        "nominal_s": t_ref - t0,
        "samples_s": t_solve - t_ref,
        "rows": rows,
        "solves": solves,
        "workers": workers or os.cpu_count() or 1,
        "seed": int(seed),
        "level": level,
    }


def _check_options(seed, level) -> None:
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0):
        raise InputError(f"seed must be an integer ≥ 0, got {seed!r}", parameter="seed")
    if not (isinstance(level, float) and 0.5 <= level < 1.0):
        raise InputError(f"level must be a number in [0.5, 1), got {level!r}", parameter="level")


def _spreads(case) -> tuple:
    spreads = tuple(getattr(case, "uncertainty", ()) or ())
    if not hasattr(case, "with_spread_values"):
        raise InputError(
            f"case must be a demembrane.Case (load_case), got {case!r}", parameter="case"
        )
    if not spreads:
        raise InputError(
            f"case {case.name!r} carries no spreads: give a value one, e.g. "
            'shear_modulus = "25.1 kPa ± 4%", or an [uncertainty] table (docs/uncertainty.md)',
            parameter="case",
        )
    return spreads


def _rows(samples, d: int) -> int:
    lo = MIN_ROWS * (d + 2)
    if not (
        isinstance(samples, (int, np.integer))
        and not isinstance(samples, bool)
        and lo <= samples <= MAX_SAMPLES
    ):
        raise InputError(
            f"samples must be an integer in [{lo}, {MAX_SAMPLES}] (8(d + 2) for d = {d} "
            f"spreads), got {samples!r}",
            parameter="samples",
        )
    return int(samples) // (d + 2)


def _mode_count(case, modes, frequency_limit) -> int:
    """How many axisymmetric modes to report (see `uncertainty`)."""
    if frequency_limit is not None:
        if modes is not None:
            raise InputError("give modes or frequency_limit, not both", parameter="modes")
        f = float(frequency_limit) if isinstance(frequency_limit, (int, float)) else np.nan
        if not (np.isfinite(f) and f > 0):
            raise InputError(
                f"frequency_limit must be a frequency > 0 (Hz), got {frequency_limit!r}",
                parameter="frequency_limit",
            )
        ref = reference(case, MAX_MODES)
        freqs = solve_sample((case, {}, ref))["values"][:MAX_MODES]
        n = int(np.sum(np.asarray(freqs) < f))
        if n == 0:
            raise InputError(
                f"frequency_limit = {f:g} Hz lies below the nominal f1 = {freqs[0]:.6g} Hz",
                parameter="frequency_limit",
            )
        return n
    modes = 3 if modes is None else modes
    if not (isinstance(modes, (int, np.integer)) and 1 <= modes <= MAX_MODES):
        raise InputError(
            f"modes must be an integer in [1, {MAX_MODES}], got {modes!r}", parameter="modes"
        )
    return int(modes)


def _chosen(quantities, names, ref) -> list[str]:
    """The quantities asked for; those the nominal case lacks (no critical load) are left
    out by default and refused when asked for."""
    for control, why in ref.absent.items():
        if quantities is not None and f"critical_{control}" in list(quantities):
            raise InputError(
                f"quantity critical_{control}: the nominal case has none ({why})",
                parameter="quantities",
            )
    names = [q for q in names if q not in ref.missing()]
    if quantities is None:
        return list(names)
    given = [quantities] if isinstance(quantities, str) else list(quantities)
    bad = [q for q in given if q not in names]
    if bad or not given:
        raise InputError(
            f"unknown quantity {bad[0] if bad else None!r}; accepted: {', '.join(names)}",
            parameter="quantities",
        )
    return list(dict.fromkeys(given))


def _solve_all(case, points, ref, workers, scheduler, progress) -> list[dict]:
    """Every point's `solve_sample`, in chunks (fewer round trips to the workers)."""
    n = workers or os.cpu_count() or 1
    size = max(1, min(32, len(points) // (8 * n) if isinstance(n, int) else 1))
    chunks = [points[k : k + size] for k in range(0, len(points), size)]
    items = [(case, chunk, ref) for chunk in chunks]
    res = map_points(
        _solve_chunk,
        items,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        desc="uncertainty",
    )
    return [r for chunk in res for r in chunk]


def _solve_chunk(item) -> list[dict]:
    case, chunk, ref = item
    return [solve_sample((case, values, ref)) for values in chunk]


def _linearised(case, spreads, chosen) -> tuple[dict, list]:
    """{q: (mean, sd)} of the first-order estimate, linearised about the spreads' means
    (the case with every spread key at its distribution's mean), and notes."""
    from .sensitivity import sensitivities

    means = {s.key: s.mean for s in spreads}
    moved = [s for s in spreads if not np.isclose(s.mean, s.nominal, rtol=1e-12, atol=0)]
    try:
        centre = case.with_spread_values(means)
    except InputError as exc:
        return {}, [f"no first-order estimate: {str(exc).splitlines()[0]}"]

    base = [
        q
        for q in chosen
        if q.startswith("f") or q in ("critical_pressure", "critical_voltage", "apex")
    ]
    needs = {"pressure_margin": "critical_pressure", "voltage_margin": "critical_voltage"}
    sens_q = list(dict.fromkeys(base + [needs[q] for q in chosen if q in needs]))
    names = (
        "prestretch",
        "pressure",
        "voltage",
        "shear_modulus",
        "permittivity",
        "density",
        "thickness",
        "radius",
        "electrode_mass",
        "model_parameter",
    )
    J = _jacobian(case, spreads, names, means)
    params = [p for p in names[:-1] if any(p in j for j in J)]
    try:
        if any("model_parameter" in j for j in J):  # a material constant: by its own name
            res = sensitivities(centre, quantities=tuple(sens_q))
            const = [p for p in res.parameters if p not in names]
            J = [{(const[0] if k == "model_parameter" else k): v for k, v in j.items()} for j in J]
        else:
            res = sensitivities(centre, quantities=tuple(sens_q), parameters=tuple(params))
    except Exception as exc:  # a sensitivity the model cannot give: say so, sample anyway
        return {}, [f"no first-order estimate: {str(exc).splitlines()[0]}"]
    sd = np.array([s.sd for s in spreads])
    out = {}
    for q in chosen:
        src = needs.get(q, q)
        grad = np.array(
            [
                sum(res.si[src][p] * J[i].get(p, 0.0) for p in res.parameters)
                for i in range(len(spreads))
            ]
        )
        if q in needs:  # margin = critical − operating load: its own derivative
            load = "pressure" if q == "pressure_margin" else "voltage"
            grad = grad - np.array([J[i].get(load, 0.0) for i in range(len(spreads))])
        mean = res.values[src] - _operating(centre, q)
        out[q] = (float(mean), float(np.sqrt(np.sum((grad * sd) ** 2))))
    notes = (
        [
            "the first-order estimate is linearised about the spreads' means, which differ from "
            "the case values of the nominal column: "
            + ", ".join(
                f"{s.key} mean {s.mean:.6g} (case {s.nominal:.6g}) {s.unit}".rstrip() for s in moved
            )
        ]
        if moved
        else []
    )
    return out, notes + list(res.notes)


def _operating(case, q: str) -> float:
    if q == "pressure_margin":
        return case.pressure
    if q == "voltage_margin":
        return case.voltage + case.ac_voltage
    return 0.0


def _parameters(case, names) -> dict:
    """The case's value of each sensitivity parameter (SI; εr·ε0 for the permittivity)."""
    fields = {
        "prestretch": case.prestretch,
        "pressure": case.pressure,
        "voltage": case.voltage,
        "shear_modulus": case.shear_modulus,
        "permittivity": case.scales.permittivity,
        "density": case.density,
        "thickness": case.thickness,
        "radius": case.radius,
        "electrode_mass": case.electrode_mass_ratio,
    }
    fields["model_parameter"] = case.model_parameter
    return {p: fields[p] for p in names}


def _jacobian(case, spreads, names, means: dict) -> list[dict]:
    """[{p: ∂p/∂x_i}] for each spread value x_i at the point `means` (every spread key at
    its mean): central differences of the case's own mapping (`Case.with_spread_values`)
    — exact for the linear ones, O(h²) for A = a/λ0."""
    out = []
    for s in spreads:
        x = means[s.key]
        h = 1e-6 * max(abs(x), s.sd)
        hi = _parameters(case.with_spread_values(means | {s.key: x + h}), names)
        try:
            lo, step = _parameters(case.with_spread_values(means | {s.key: x - h}), names), 2 * h
        except InputError:  # a value at its bound (a load of 0, λ0 = 1): one-sided
            lo, step = _parameters(case.with_spread_values(means), names), h
        out.append({p: (hi[p] - lo[p]) / step for p in names if hi[p] != lo[p]})
    return out
