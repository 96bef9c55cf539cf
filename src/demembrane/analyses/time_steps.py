"""The time step of a dynamic run and the bounds on its size (paper §6).

The step is both stable for velocity Verlet (dt < 2/ω_max, `stable_time_step`) and fine
enough to resolve a periodic forcing (`STEPS_PER_PERIOD` per period, `time_step`); a run
of more than `MAX_STEPS` steps, or whose recorded histories would take more than its
memory limit, is refused before it starts (`check_run_size`).  `quantity_error` makes
the InputErrors that name normalised times and frequencies, which a caller working in
physical units restates.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from ..errors import InputError, check_finite
from ..membrane import Membrane
from ..solvers import banded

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


def format_bytes(nbytes: float) -> str:
    """A size in bytes, in GB, MB or kB (decimal)."""
    for unit, scale in (("GB", 1e9), ("MB", 1e6)):
        if nbytes >= scale:
            return f"{nbytes / scale:.3g} {unit}"
    return f"{nbytes / 1e3:.3g} kB"


def check_memory_limit(memory_limit) -> float:
    """`memory_limit` (bytes) as a float, or raise InputError unless finite and > 0."""
    lim = check_finite("memory_limit", memory_limit)
    if not lim > 0:
        raise InputError(
            f"memory_limit must be > 0 bytes, got {memory_limit!r}", parameter="memory_limit"
        )
    return lim


def check_cfl(cfl) -> float:
    """The Courant fraction `cfl` as a float, or raise InputError unless 0 < cfl < 1."""
    c = check_finite("cfl", cfl)
    if not 0 < c < 1:
        raise InputError(f"cfl must be in (0, 1), got {cfl!r}", parameter="cfl")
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


def quantity_error(template: str, *, parameter: str | None = None, **values) -> InputError:
    """An InputError whose message names normalised quantities that a caller working in
    physical units can restate.

    `template` is a ``str.format`` template with one field per entry of `values`:
    ``name=(kind, value)``, kind `TIME` (units A√(ρ/μ)) or `FREQUENCY` (an angular
    frequency, units √(μ/ρ)/A).  The message shows the normalised values; the error keeps
    ``template`` and ``values`` as attributes, so that the CLI restates them in seconds and
    hertz for a case.  `parameter` is the Python parameter at fault, when one is.
    """
    text = template.format(**{k: f"{v:.6g}" for k, (_, v) in values.items()})
    exc = InputError(text, parameter=parameter)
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
            f"{what} needs {nsteps:.3g} time steps and about {format_bytes(need)} for its recorded "
            f"histories, over memory_limit = {format_bytes(memory_limit)}: shorten duration, raise "
            f"cfl or lower steps_per_period (whichever sets the step), {fewer}or raise "
            "memory_limit",
            **values,
        )


def check_steps_per_period(steps_per_period) -> int:
    """Time steps per AC period: an integer ≥ 40 (InputError naming steps_per_period)."""
    if not (
        isinstance(steps_per_period, (int, np.integer))
        and not isinstance(steps_per_period, bool)
        and steps_per_period >= 40
    ):
        raise InputError(
            f"steps_per_period must be an integer ≥ 40, got {steps_per_period!r}",
            parameter="steps_per_period",
        )
    return steps_per_period


def check_step_options(cfl, steps_per_period, memory_limit, sample_every=None):
    """(cfl, memory_limit) checked, with steps_per_period and sample_every (InputError)."""
    cfl = check_cfl(cfl)
    memory_limit = check_memory_limit(memory_limit)
    check_steps_per_period(steps_per_period)
    if sample_every is not None and not (
        isinstance(sample_every, (int, np.integer))
        and not isinstance(sample_every, bool)
        and sample_every >= 1
    ):
        raise InputError(
            f"sample_every must be an integer ≥ 1, got {sample_every!r}", parameter="sample_every"
        )
    return cfl, memory_limit
