"""The fast views of the explorer: one forward solve per change of a control (no Panel).

`take(explorer)` builds the case of the controls, solves its equilibrium at the DC loads
(`solve_equilibrium`, as ``demembrane modes`` does) and its whole spectrum (harmonics
0…8, `DEFAULT_COUNT` modes per family: the defaults of ``modes``), so the f1 shown is the
first row of ``demembrane modes --case … --json`` (`modes.frequency_hz[0]`).  A refused
input or a load beyond the critical state gives a `Snapshot` with the library's one-line
message (loads in the case's units) and the control it concerns; never an exception.
About 30–40 ms warm on the default mesh (benchmarks/explore_latency.py).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError, NoEquilibriumError
from .controls import Explorer, control_of

#: The harmonics and modes per family of the spectrum: the defaults of ``modes``.
HARMONICS = tuple(range(0, 9))


@dataclass
class Snapshot:
    """The state of the controls: the `case`, its equilibrium `eq` and spectrum `spectrum`
    (None when refused), the lowest frequency `f1_hz` (Hz) and `omega1` (√(μ/ρ)/A), the
    physical `flags` (loss of tension, breakdown; `cases.state_flags`) and other
    `warnings` (the operating band), or the `error` message and the control it names
    (`error_control`, None when it is no one control's)."""

    case: object = None
    eq: object = None
    spectrum: object = None
    f1_hz: float | None = None
    omega1: float | None = None
    flags: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    error: str | None = None
    error_control: str | None = None
    elapsed_ms: float = 0.0

    @property
    def ok(self) -> bool:
        return self.error is None


def take(explorer: Explorer) -> Snapshot:
    """The `Snapshot` of `explorer`'s current values."""
    return take_entries(explorer.name, explorer.entries())


def take_entries(name: str, entries: dict) -> Snapshot:
    """The `Snapshot` of a case's entries (``{section: {key: value}}``, as its file)."""
    from ..cases.load import case_from_entries

    t0 = time.perf_counter()
    try:
        case = case_from_entries(name, entries)
    except InputError as exc:
        return Snapshot(error=str(exc), error_control=control_of(str(exc)))
    try:
        shot = _solve(case)
    except NoEquilibriumError as exc:
        shot = Snapshot(case=case, error=_restated(exc, case), error_control=_load_of(exc))
    except DemembraneError as exc:  # a model parameter out of range, a solver's refusal
        control = control_of(str(exc)) if isinstance(exc, InputError) else None
        shot = Snapshot(case=case, error=_restated(exc, case), error_control=control)
    shot.elapsed_ms = 1e3 * (time.perf_counter() - t0)
    return shot


def _solve(case) -> Snapshot:
    from ..analyses import mode_spectrum, solve_equilibrium
    from ..analyses.mode_spectrum import DEFAULT_COUNT
    from ..cases import state_flags
    from ..present import quantity

    setup = case.to_setup()
    eq = solve_equilibrium(setup.membrane.build(), setup.loads.pressure, setup.loads.voltage)
    sp = mode_spectrum(eq, harmonics=HARMONICS, count=DEFAULT_COUNT)
    omega1 = float(sp.omega[0])
    f1 = float(quantity("omega", omega1, case.scales, "Hz"))
    shot = Snapshot(case=case, eq=eq, spectrum=sp, f1_hz=f1, omega1=omega1)
    shot.flags = list(state_flags(eq, case))
    if np.any(sp.omega_squared < 0):
        shot.flags.append("unstable: a mode has ω² < 0 (the state is past a critical point)")
    shot.warnings = _band_warnings(case, sp)
    return shot


def _band_warnings(case, sp) -> list[str]:
    """A natural frequency inside the case's operating band ([operation] band_low/high)."""
    if case.band is None:
        return []
    from ..present import quantity

    lo, hi = case.band
    hz = np.asarray(quantity("omega", sp.omega, case.scales, "Hz"), float)
    inside = hz[(hz >= lo) & (hz <= hi)]
    if inside.size == 0:
        return []
    return [
        f"{inside.size} natural frequenc{'y' if inside.size == 1 else 'ies'} inside the "
        f"operating band {lo:g}–{hi:g} Hz (lowest {inside.min():.4g} Hz): resonance in band"
    ]


def _restated(exc, case) -> str:
    """The library's message as the command line prints it for this case (loads in Pa
    and V, the normalised message in brackets)."""
    from ..cli.messages import mark, restate

    return restate(mark(exc, case=case))


def _load_of(exc) -> str | None:
    """The control to mark for a load beyond the critical state: the pressure when the
    message gives a critical pressure, the voltage when it gives a critical voltage."""
    if getattr(exc, "critical_pressure", None) is not None:
        return "pressure"
    if getattr(exc, "critical_voltage", None) is not None:
        return "voltage"
    return None
