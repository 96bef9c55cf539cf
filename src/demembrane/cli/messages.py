"""Library errors restated in the words of the command line.

The library names Python parameters (``InputError.parameter``, e.g. ``"elements"``) and
normalised quantities.  A command marks an error with the names its options give those
parameters (`option_names`) and with its case (`mark`); `restate` then writes the one-line
message that `cli.app` prints with exit status 2 (or 1): parameters as their flags
(``--elements``), and with a case the loads and times in the case's units.
"""

from __future__ import annotations

import contextlib
import re

from ..errors import InputError, NoEquilibriumError
from .values import flag_name

#: Library parameter names in messages → the options that set them.
FLAG_NAMES = {
    "memory_limit": "--memory-limit",
    "steps_per_period": "--steps-per-period",
    "omegas": "--omega",
    "omega_start": "--omega start",
    "omega_stop": "--omega stop",
    "duration": "--duration",
    "cfl": "--cfl",
    "settle": "--settle",
    "ac": "--ac",
    "workers": "--workers",
    "damping mode": "--damping-mode",
    "damping ratio": "--damping-ratio",
    "count": "--omega count",
    "max_amplitude": "--max-amplitude",
    "settle_periods": "--settle-periods",
    "periods": "--periods",
}

#: Library phrases in the notes of a result → the command line's words for them.
NOTE_NAMES = {"guess='integrate', settle_periods": "guess='integrate', or --settle-periods"}


def restate_note(note: str) -> str:
    """A note of a library result as the command line says it (`NOTE_NAMES`)."""
    for phrase, words in NOTE_NAMES.items():
        note = note.replace(phrase, words)
    return note


#: With --case: the library parameters set by the case's keys (SI units), and the options
#: that stay (--settle is in seconds there).
CASE_NAMES = {
    "duration": "loads.duration",
    "omega": "loads.frequency",
    "ac": "loads.ac_voltage",
    "settle": "--settle",
}

#: With --case and the case's [damping] (no --damping-ratio): its keys.
CASE_DAMPING_NAMES = {"damping mode": "damping.mode", "damping ratio": "damping.ratio"}

#: The normalised unit of each quantity kind of a `response.quantity_error`, and the
#: unit it is shown in with a case.
_QUANTITY_UNITS = {
    "time": ("A*sqrt(rho/mu)", None, "s"),
    "frequency": ("sqrt(mu/rho)/A", "Hz", "Hz"),
}


def case_names(case, names=None, case_damping=False) -> dict:
    """The names a library message is restated with: `names` (default `FLAG_NAMES`), with a
    case its keys (`CASE_NAMES`, and `CASE_DAMPING_NAMES` when its [damping] is used)."""
    out = dict(FLAG_NAMES if names is None else names)
    if case is not None:  # the case's key, unless the flag itself was given
        out |= {k: v for k, v in CASE_NAMES.items() if k not in (names or {}) and not _given(k)}
        if case_damping:
            out |= CASE_DAMPING_NAMES
    return out


def _given(name: str) -> bool:
    """Whether the flag of parameter `name` was given on the command line."""
    import click
    from click.core import ParameterSource

    ctx = click.get_current_context(silent=True)
    try:
        return ctx is not None and ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE
    except (KeyError, TypeError):
        return False


def mark(exc, names: dict | None = None, case=None):
    """`exc` marked with the option `names` of its parameters and the `case` of the run
    (the first mark of each kind stands); returned for ``raise mark(exc, …)``."""
    if names is not None and getattr(exc, "cli_names", None) is None:
        exc.cli_names = dict(names)
    if case is not None and getattr(exc, "cli_case", None) is None:
        exc.cli_case = case
    return exc


@contextlib.contextmanager
def option_names(names=None, case=None):
    """Mark an InputError of the library raised in this block with the options that set
    its parameters (`names`, default `FLAG_NAMES`) and the run's `case` (then the
    quantities of a `response.quantity_error` are restated in seconds and hertz)."""
    try:
        yield
    except InputError as exc:
        mark(exc, FLAG_NAMES if names is None else names, case)
        raise


def _replace_name(msg: str, name: str, flag: str) -> str:
    return re.sub(rf"(?<![\w\-.]){re.escape(name)}(?![\w\-])", flag, msg)


def _in_units(kind, value, case) -> str:
    """A normalised quantity of a `response.quantity_error`, in the case's units."""
    from .. import present

    if kind not in _QUANTITY_UNITS:
        return f"{value:.6g}"
    unit, to, shown = _QUANTITY_UNITS[kind]
    return f"{present.si(value, unit, case.scales, to):.6g} {shown}"


def _names_restated(exc, msg: str) -> str:
    names = getattr(exc, "cli_names", None)
    if names is None:
        return msg
    case = getattr(exc, "cli_case", None)
    values = getattr(exc, "values", None)
    if case is not None and values:
        msg = exc.template.format(
            **{k: _in_units(kind, v, case) for k, (kind, v) in values.items()}
        )
    for name, flag in names.items():
        msg = _replace_name(msg, name, flag)
    return msg


def restate(exc) -> str:
    """The message of a library error as the command line says it (see the module)."""
    msg = _names_restated(exc, str(exc))
    param = getattr(exc, "parameter", None)
    if (
        isinstance(exc, InputError)
        and param
        and param not in (getattr(exc, "cli_names", None) or {})
    ):
        msg = _replace_name(msg, param, flag_name(param))
    case = getattr(exc, "cli_case", None)
    return msg if case is None else in_case_units(exc, case, msg)


#: A normalised load written into a library message: "voltage=0.080126".
_LOAD = re.compile(r"\b(pressure|voltage)=([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)(?![\w.])")


def _loads_in_si(msg: str, case) -> str:
    """`msg` with the normalised loads it writes as ``pressure=…``/``voltage=…`` in Pa
    and V of the case."""
    from .. import present
    from .outputs import fmt

    units = {"pressure": ("mu*H/A", "Pa"), "voltage": ("H*sqrt(mu/epsilon)", "V")}

    def si(m):
        unit, shown = units[m.group(1)]
        return f"{m.group(1)} {fmt(present.si(float(m.group(2)), unit, case.scales))} {shown}"

    return _LOAD.sub(si, msg)


def in_case_units(exc, case, msg: str) -> str:
    """`msg` with the loads of `exc` restated in the case's units (Pa, V) when it carries
    them as normalised attributes (`pressure`, `voltage`, `critical_pressure`,
    `critical_voltage`); the original message follows in brackets.  Without those
    attributes `msg` is returned as it is."""
    got = {
        k: getattr(exc, k, None)
        for k in ("pressure", "voltage", "critical_pressure", "critical_voltage")
    }
    got = {k: float(v) for k, v in got.items() if isinstance(v, (int, float)) and v == v}
    if not got:
        return _loads_in_si(msg, case)
    from .. import present
    from .outputs import fmt

    s = case.scales

    def pa(key):
        return f"{fmt(present.si(got[key], 'mu*H/A', s))} Pa"

    def volts(key):
        return f"{fmt(present.si(got[key], 'H*sqrt(mu/epsilon)', s))} V"

    parts = [f"pressure {pa('pressure')}"] if "pressure" in got else []
    parts += [f"voltage {volts('voltage')}"] if "voltage" in got else []
    crit = [f"critical pressure {pa('critical_pressure')}"] if "critical_pressure" in got else []
    if "critical_voltage" in got:
        # at a pressure > 0 the library's voltage is the flat membrane's loss of tension
        # (past it no pressure is held), not the critical voltage at that pressure
        flat = got.get("pressure", 0.0) > 0
        label = "the flat membrane loses tension at" if flat else "critical voltage"
        crit.append(f"{label} {volts('critical_voltage')}")
    head = "no stable equilibrium" if isinstance(exc, NoEquilibriumError) else "refused"
    where = f" at {', '.join(parts)}" if parts else ""
    message = f"case {case.name}: {head}{where}" + (f"; {', '.join(crit)}" if crit else "")
    return f"{message} [normalised: {msg}]"
