"""Quantities with units, read by pint: ``"0.5 mm"`` → 5e-4 (m), checked against a dimension.

pint is imported on first use only.  Every error is an `InputError` naming the key.
"""

from __future__ import annotations

import re

from ..errors import InputError

_UREG = None


def _ureg():
    """pint's unit registry, built once per process.  The registry parses its
    definitions file (≈ 0.3 s of a case-reading command's start), which pint caches in
    the user's cache folder (``cache_folder=":auto:"``: 0.04 s once cached); where that
    folder cannot be used the registry is parsed as before.  (pint's import also probes
    for dask, ≈ 0.25 s where dask is installed; hiding dask from it would switch off
    pint's dask support for the whole process, so it is left alone.)"""
    global _UREG
    if _UREG is None:
        import pint

        try:
            _UREG = pint.UnitRegistry(cache_folder=":auto:")
        except Exception:  # an unwritable or unreadable cache: parse the definitions
            _UREG = pint.UnitRegistry()
    return _UREG


#: an integer literal: not part of a name, a decimal or an exponent (1e-300, 2.5E+3)
_INT_LITERAL = re.compile(r"(?<![\w.])(?<![eE][+-])(\d+)(?![\w.])")


def _float_literals(text: str) -> str:
    """`text` with its integer literals written as floats ("10**10**10" -> "10.0**10.0**10.0").

    pint evaluates powers of integers exactly: "10**10**10 Pa" would compute a number of ten
    billion digits (a hang) and "2**99999999" one that no float holds.  In floats the same
    text overflows at once, which is refused as an unreadable quantity.
    """
    return _INT_LITERAL.sub(r"\1.0", text)


#: a unit name followed by a power written without "^" ("m3", "cm2")
_BARE_POWER = re.compile(r"([A-Za-zµμ]+)(\d+)(?![\d.])")


def _powers(text: str) -> str:
    """`text` with powers written as engineers do ("960 kg/m3", "20 g/m2") in pint's
    form ("m^3"); an exponent of a number ("1.5e3") is left alone."""

    def fix(m):
        before = m.string[m.start() - 1] if m.start() else ""
        if m.group(1) in ("e", "E") and (before.isdigit() or before == "."):
            return m.group(0)
        return f"{m.group(1)}^{m.group(2)}"

    return _BARE_POWER.sub(fix, text)


#: One quantity as written: a plain number (ASCII digits), then an optional unit.
_FORM = re.compile(
    r"\s*(?P<number>[-+]?(?:(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"
    r"|(?i:inf|infinity|nan)))\s*(?P<unit>.*?)\s*$",  # inf, nan: refused as not finite
    re.DOTALL,
)
#: A unit: names (letters, µ, Ω, °, _), each with an optional power ("m^3", "m^-3",
#: "m3", "m²"), joined by "*", "/", "·" or spaces, with parentheses.
_UNIT = re.compile(r"(?:1\s*/)?(?:[A-Za-zµμΩ°_]+(?:\^[-+]?[0-9]+|[0-9]+|[²³])?|[*/·()\s])*")

#: The dimension strings of the case schema, in words (for the errors).
_DIM_WORDS = {
    "[length]": "a length",
    "[length] ** 3": "a volume",
    "[time]": "a time",
    "1 / [time]": "a frequency",
    "[mass] / [length] / [time] ** 2": "a pressure",
    "[mass] / [length] ** 3": "a density",
    "[mass] / [length] ** 2": "a mass per area",
    "[mass] * [length] ** 2 / [current] / [time] ** 3": "a voltage",
    "[mass] * [length] / [current] / [time] ** 3": "an electric field",
}


def dimension_words(dim: str) -> str:
    """A pint dimension (or words already) in words: "[length]" → "a length"."""
    return _DIM_WORDS.get(dim, dim) or "dimensionless"


def _checked_form(key: str, value: str, dim: str, unit: str) -> str:
    """`value` if it is one number and a unit, the minus sign as ASCII; else an
    `InputError`.  pint alone would read "1.5.0 kV" as 0, "80 Pa 2" as 160 Pa, "1 5 mm"
    as 5 mm and "160 Pa/2" as 80 Pa (it multiplies what stands side by side): one
    number, then a unit with digits only in its powers, is all that is accepted."""
    text = value.replace("\u2212", "-").replace("\u2013", "-")  # − (minus) and – read as -
    m = _FORM.fullmatch(text)
    if m is None or not _UNIT.fullmatch(m["unit"]):
        if not unit:
            raise InputError(f"{key}: cannot read {value!r} as one number")
        raise InputError(
            f"{key}: cannot read {value!r} as one quantity; expected one number and then a "
            f"unit, in {unit} ({dimension_words(dim)}), e.g. '1.5 {unit}'"
        )
    return text


def quantity(key: str, value, dim: str, unit: str) -> float:
    """The value of `key` in `unit`, checked against the pint dimension `dim`.

    `value` is a number (taken as in `unit`) or a string with a unit, e.g. ``"1.75 in"``;
    `dim` is a pint dimensionality such as ``"[length]"`` (``""``: dimensionless) and `unit`
    the unit of the number returned (``""``: none).  A value of another dimension, an
    unreadable one or a non-finite one is an `InputError` naming `key`.
    """
    ureg = _ureg()
    import pint

    if isinstance(value, bool):
        raise InputError(f"{key} must be a number or a quantity string, got {value!r}")
    if isinstance(value, str) and "," in value:
        # pint would read "1,000 Pa" as 0 Pa and "1,5 mm" as a tuple: refuse, never misread
        expected = f"{unit} ({dimension_words(dim)})" if unit else "a number"
        raise InputError(
            f"{key} = {value!r}: a comma is not accepted inside one value; expected one "
            f"value in {expected} (write 1000 Pa, not 1,000 Pa; 1.5 mm, not 1,5 mm; several "
            "values go in a command's list flag, e.g. --prestretch 2,3,4)"
        )
    if isinstance(value, str):
        value = _checked_form(key, value, dim, unit)
    try:
        q = (
            ureg.Quantity(_float_literals(_powers(value)))
            if isinstance(value, str)
            else ureg.Quantity(float(value))
        )
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as exc:
        raise InputError(f"{key}: cannot read {value!r} as a quantity ({exc})") from None
    except Exception as exc:  # pint's parser raises assorted errors on junk
        raise InputError(f"{key}: cannot read {value!r} as a quantity ({exc})") from None
    want = ureg.Quantity(1, unit or "dimensionless")
    if q.dimensionality != want.dimensionality:
        expected = unit or "no unit"
        raise InputError(
            f"{key} = {value!r} has the wrong dimension; expected {expected} "
            f"({dimension_words(dim)})"
        )
    v = float(q.to(unit or "dimensionless").magnitude)
    if v != v or v in (float("inf"), float("-inf")):
        raise InputError(f"{key} must be finite, got {value!r}")
    return v


def unit_words(value: str) -> str:
    """The unit of a quantity string as pint names it (e.g. ``"50 Hz"`` → ``"hertz"``);
    call after `quantity` has accepted `value`."""
    return str(_ureg().Quantity(_float_literals(_powers(value))).units)
