"""One error hierarchy for the whole package.

`InputError` covers everything the user can fix by changing an input: the CLI
turns it into a one-line message and exit status 2.  `NumericalError` covers
solver failures (exit status 1).  `NoEquilibriumError` is an input error: the
requested load lies beyond the critical state, so no equilibrium exists.
"""

from __future__ import annotations


class DemembraneError(Exception):
    """Base class of every error raised on purpose by demembrane."""

    exit_code = 1


class InputError(DemembraneError, ValueError):
    """An input outside its accepted range (exit status 2).

    Attributes
    ----------
    parameter : str or None
        The Python parameter at fault (e.g. ``"elements"``), when one is.  Messages of the
        library name Python parameters; the CLI maps `parameter` to its own flag
        (``--elements``) in the one-line error it prints.
    """

    exit_code = 2

    def __init__(self, message: str = "", *args, parameter: str | None = None):
        super().__init__(message, *args)
        self.parameter = parameter


class NoEquilibriumError(InputError):
    """The load is beyond the critical state: no equilibrium exists.

    Attributes
    ----------
    reached : dict
        The largest load fraction reached on the way, with its pressure and
        voltage (normalised), a lower bound of the critical state.
    pressure, voltage : float or None
        The requested loads P = pA/(μH) and φ = Φ/(H√(μ/ε)) (normalised).
    critical_pressure : float or None
        The critical (peak) pressure at the requested voltage, normalised, when
        known: the message can then be restated in SI units.
    critical_voltage : float or None
        The voltage at which the flat membrane loses tension, normalised, when
        that is the reason.
    """

    def __init__(
        self,
        message: str,
        reached: dict | None = None,
        *,
        pressure: float | None = None,
        voltage: float | None = None,
        critical_pressure: float | None = None,
        critical_voltage: float | None = None,
    ):
        super().__init__(message)
        self.reached = reached or {}
        self.pressure = pressure
        self.voltage = voltage
        self.critical_pressure = critical_pressure
        self.critical_voltage = critical_voltage


class InadmissibleStateError(InputError):
    """A state outside the material's admissible domain (exit status 2).

    Raised for a prestretch, an equilibrium, a time step or an orbit whose
    stretches leave the domain where the free energy is defined (e.g. beyond
    the Gent lock I1 − 3 < Jm, or the Arruda–Boyce locking stretch).

    Attributes
    ----------
    material : str
        The material's name.
    where : str
        Which state was refused ("prestretch", "equilibrium", "time step", …).
    """

    def __init__(self, message: str, material: str = "", where: str = ""):
        super().__init__(message)
        self.material = material
        self.where = where


class NumericalError(DemembraneError, RuntimeError):
    """A solver failed for a reason other than bad input (exit status 1)."""

    exit_code = 1


def check_finite(name: str, value: float) -> float:
    """Return `value` as float, or raise `InputError` if it is NaN or inf."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise InputError(f"{name} must be finite, got {value!r}")
    return v
