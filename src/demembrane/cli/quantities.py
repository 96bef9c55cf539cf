"""The values of load, length, frequency and time flags: a bare (normalised) number or a
quantity with a unit (``--pressure "80 Pa"``, ``--voltage 2kV``, ``--omega "50 Hz"``).

A flag's *kind* (`KINDS`) fixes its SI unit and its normalised unit (docs/model.md): a
quantity is read by pint (`cases.quantities.quantity`, which also refuses a comma inside
one value), checked against the kind's dimension and divided by the membrane's scale
(`Scales`, through `present.normalised`; no arithmetic of units here).  A unit needs the
scales (a case, a preset or the scale flags); with scales, a bare number other than 0 is
refused, so "80" is never taken as 80 normalised units when 80 Pa was meant.  Lists
(``1kV,2kV``) and ranges (``20Hz:80Hz:61``) take a unit on every value.
"""

from __future__ import annotations

from ..errors import InputError, check_finite
from .values import flag_name, parse_values

#: kind → (SI unit a quantity is read in, normalised unit, what the bare number means).
KINDS = {
    "pressure": ("Pa", "mu*H/A", "P = pA/(μH)"),
    "voltage": ("V", "H*sqrt(mu/epsilon)", "φ = Φ/(H√(μ/ε))"),
    "omega": ("rad/s", "sqrt(mu/rho)/A", "Ω in units of √(μ/ρ)/A"),
    "frequency": ("Hz", "sqrt(mu/rho)/A", "f in Hz"),
    "time": ("s", "A*sqrt(rho/mu)", "t in units of A√(ρ/μ)"),
    "length": ("m", "A", "a length in units of A"),
    "volume": ("m^3", "A^3", "a volume in units of A³"),
}

#: The dimension each kind's unit has, in words, for the errors.
DIMENSION_WORDS = {
    "pressure": "a pressure",
    "voltage": "a voltage",
    "omega": "a frequency",
    "frequency": "a frequency",
    "time": "a time",
    "length": "a length",
    "volume": "a volume",
}


def has_unit(text) -> bool:
    """Whether `text` is more than a bare number (a quantity with a unit); "inf" and
    "nan" are bare numbers (refused as not finite)."""
    if isinstance(text, (int, float)):
        return False
    try:
        float(str(text))
    except ValueError:
        return True
    return False


def is_zero(text) -> bool:
    try:
        return float(text) == 0.0
    except (TypeError, ValueError):
        return False


def si_value(flag: str, text, kind: str) -> float:
    """The SI value of one quantity `text` of `kind` (Hz for "frequency", rad/s for
    "omega": "50 Hz" is 2π·50 rad/s there)."""
    from ..cases.quantities import quantity

    si, _, _ = KINDS[kind]
    if kind in ("omega", "frequency"):
        return _angular(flag, text, kind)
    return quantity(flag, text, DIMENSION_WORDS[kind], si)


def _angular(flag: str, text, kind: str) -> float:
    """A frequency in rad/s ("omega") or Hz ("frequency"): a value in Hz (kHz, …) and
    one in rad/s are told apart by their unit; 1/s alone is ambiguous and refused."""
    import math

    from ..cases.quantities import quantity, unit_words

    hz = quantity(flag, text, DIMENSION_WORDS[kind], "Hz")  # refuses another dimension
    low = unit_words(text).lower()
    if "hz" in low or "hertz" in low:
        return hz if kind == "frequency" else 2 * math.pi * hz
    if "rad" in low:
        return hz / (2 * math.pi) if kind == "frequency" else hz
    raise InputError(
        f"{flag} {text!r}: say whether it is a frequency in Hz or an angular frequency "
        "in rad/s (e.g. '50 Hz' or '314 rad/s')"
    )


def normalised(flag: str, text, kind: str, scales=None) -> float:
    """The normalised value of `flag`'s `text` of `kind`.

    A bare number is taken as normalised (as in docs/model.md) where the run has no
    `scales`; with scales it must carry a unit (0 excepted).  A unit without scales is an
    error saying what gives them.  "frequency" (Hz) flags take a bare number in Hz.
    """
    flag = flag_name(flag)
    si_unit, unit, meaning = KINDS[kind]
    if not has_unit(text):
        value = check_finite(flag, float(text))
        if kind == "frequency":
            if scales is None:
                raise InputError(f"{flag} is in Hz and needs the membrane's scales: {_HOW}")
            return _to_normalised(value, unit, scales, "Hz")
        if scales is not None and value != 0.0:
            raise InputError(
                f"{flag} {text}: give a unit (e.g. '{text} {si_unit}'); a bare number is "
                f"normalised ({meaning}) and is accepted only without --case or scale flags"
            )
        return value
    if scales is None:
        raise InputError(f"{flag} {text!r} has a unit and needs the membrane's scales: {_HOW}")
    value = si_value(flag, text, kind)
    # every quantity flag is a magnitude (a frequency > 0): refused in the user's words
    if value < 0 or (value == 0 and kind in ("omega", "frequency")):
        op = "> 0" if kind in ("omega", "frequency") else "≥ 0"
        raise InputError(f"{flag} must be {op}, got {text!r}")
    given = "Hz" if kind == "frequency" else None
    return _to_normalised(value, unit, scales, given)


_HOW = (
    "give --case FILE|PRESET, or all of --modulus, --thickness, --radius (or "
    "--ring-radius), --density and --permittivity"
)


def _to_normalised(value, unit, scales, given=None) -> float:
    from .. import present

    return float(present.normalised(value, unit, scales, given))


def normalised_values(flag: str, text, kind: str, scales=None) -> list[float]:
    """A value, a comma list or start:stop:count of `kind` (`values.parse_values`), each
    normalised by `normalised` (a unit on every value: ``20Hz:80Hz:61``, ``"1 kV,2 kV"``)."""
    flag = flag_name(flag)
    return parse_values(
        flag, text, lambda t: normalised(flag, t, kind, scales), together=_same_units
    )


def _same_units(flag, items, text):
    """Every value of a list or range with a unit, or none (0 may go bare)."""
    marked = [has_unit(i) for i in items if not is_zero(i)]
    if any(marked) and not all(marked):
        raise InputError(f"{flag} {text!r}: give the unit on every value (e.g. 20Hz:80Hz:61)")
