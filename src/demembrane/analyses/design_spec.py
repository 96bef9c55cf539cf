"""The inputs of an inverse design (`design`): targets, free variables and margins.

Everything here is in SI numbers; the CLI reads the texts with units ("120 Hz",
"20Pa:150Pa") and hands the numbers over.  Names follow one small grammar, read by regular
expressions and never evaluated:

* a frequency: ``f<k>`` — the k-th axisymmetric (r–z) natural frequency, k ≥ 1 (eq 23) —
  or ``f(<n>,<k>)`` — out-of-plane mode k ≥ 1 of harmonic n ≥ 0 (n nodal diameters;
  `mode_spectrum`), as `sensitivities` names them;
* a target: a frequency (Hz) or a ratio of two frequencies ``f2/f1`` (dimensionless).

The free design variables are fields of the case (`VARIABLES`): the prestretch λ0, the
pressure p (Pa), the DC voltage Φdc (V), the thickness H (m) and the electrode mass ratio
mₑ (electrode mass per area over ρH).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ..errors import InputError

#: The highest mode index a target may name: the static mesh resolves the lowest tens of
#: modes of each harmonic (`mode_spectrum`); beyond that a target is not a trustworthy one.
MAX_MODE = 30
#: The highest harmonic n a target may name.
MAX_HARMONIC = 30


@dataclass(frozen=True)
class Variable:
    """A design variable: its case field, SI unit ("" dimensionless), pint dimension, the
    name the sensitivities use, the least value it may take and whether that is allowed."""

    name: str
    field: str
    unit: str
    dimension: str
    parameter: str
    least: float
    least_allowed: bool
    words: str


VARIABLES = {
    v.name: v
    for v in (
        Variable("prestretch", "prestretch", "", "", "prestretch", 1.0, False, "prestretch λ0"),
        Variable(
            "pressure",
            "pressure",
            "Pa",
            "[mass] / [length] / [time] ** 2",
            "pressure",
            0.0,
            True,
            "pressure p",
        ),
        Variable(
            "voltage",
            "voltage",
            "V",
            "[mass] * [length] ** 2 / [current] / [time] ** 3",
            "voltage",
            0.0,
            True,
            "DC voltage Φdc",
        ),
        Variable("thickness", "thickness", "m", "[length]", "thickness", 0.0, False, "thickness H"),
        Variable(
            "electrode_mass",
            "electrode_mass_ratio",
            "",
            "",
            "electrode_mass",
            0.0,
            True,
            "electrode mass ratio mₑ",
        ),
    )
}
#: Other spellings of the variables' names.
ALIASES = {
    "lambda0": "prestretch",
    "λ0": "prestretch",
    "dc_voltage": "voltage",
    "voltage_dc": "voltage",
    "phi_dc": "voltage",
    "Φdc": "voltage",
    "electrode_mass_ratio": "electrode_mass",
    "me": "electrode_mass",
}


def variable(name: str) -> Variable:
    """The `Variable` called `name` (or an alias); an `InputError` naming it otherwise."""
    key = ALIASES.get(str(name).strip(), str(name).strip())
    if key not in VARIABLES:
        raise InputError(
            f"free {name!r}: unknown design variable; the design variables are "
            f"{', '.join(VARIABLES)}",
            parameter="free",
        )
    return VARIABLES[key]


@dataclass(frozen=True)
class Free:
    """A free design variable with its bounds (SI), low < high."""

    variable: Variable
    low: float
    high: float

    @property
    def name(self) -> str:
        return self.variable.name

    def bound_text(self, upper: bool) -> str:
        """ "prestretch ≤ 4", "pressure ≥ 20 Pa": the bound as a sentence's words."""
        v = self.high if upper else self.low
        unit = f" {self.variable.unit}" if self.variable.unit else ""
        return f"{self.name} {'≤' if upper else '≥'} {v:.6g}{unit}"


def free_variable(name: str, low: float, high: float) -> Free:
    """A `Free` variable, its bounds checked: finite, inverted or empty refused, and at or
    above the variable's least value (λ0 > 1, H > 0, p, Φdc, mₑ ≥ 0)."""
    v = variable(name)
    for end, x in (("low", low), ("high", high)):
        if not isinstance(x, (int, float)) or not math.isfinite(x):
            raise InputError(
                f"free {v.name}: the {end} bound must be a finite number, got {x!r}",
                parameter="free",
            )
    low, high = float(low), float(high)
    if low >= high:
        what = "inverted" if low > high else "empty"
        raise InputError(
            f"free {v.name}={low:g}:{high:g}: the bounds are {what}; give low:high with low < high "
            "(to hold it fixed, leave it out and set it in the case)",
            parameter="free",
        )
    if low < v.least or (low == v.least and not v.least_allowed):
        op = "≥" if v.least_allowed else ">"
        raise InputError(
            f"free {v.name}: the low bound {low:g} is outside the accepted range ({v.name} {op} "
            f"{v.least:g})",
            parameter="free",
        )
    return Free(v, low, high)


_SINGLE = re.compile(r"f\s*(\d+)")
_PAIR = re.compile(r"f\s*\(\s*(\d+)\s*,\s*(\d+)\s*\)")


@dataclass(frozen=True)
class Frequency:
    """A natural frequency: the k-th r–z mode (`pair` false: "fk"), or out-of-plane mode
    k of harmonic n (`pair` true: "f(n,k)"), k ≥ 1 — the quantities of `sensitivities`."""

    n: int
    k: int
    pair: bool = False

    @property
    def name(self) -> str:
        """The sensitivities' quantity name: "f3" or "f(2,1)"."""
        return f"f({self.n},{self.k})" if self.pair else f"f{self.k}"


def frequency(text: str) -> Frequency:
    """The `Frequency` named by `text` ("f1", "f(2,1)"); an `InputError` naming it."""
    s = str(text).strip()
    m = _SINGLE.fullmatch(s)
    n, k, pair = (0, int(m[1]), False) if m else (None, None, True)
    if m is None:
        m = _PAIR.fullmatch(s)
        if m is None:
            raise InputError(
                f"target {text!r}: a frequency is f<k> (the k-th r–z mode, e.g. f1) or "
                "f(<n>,<k>) (mode k of harmonic n, e.g. f(2,1))",
                parameter="target",
            )
        n, k = int(m[1]), int(m[2])
    if not 1 <= k <= MAX_MODE or n > MAX_HARMONIC:
        raise InputError(
            f"target {text!r}: no such mode; modes count from k = 1 up to {MAX_MODE}, "
            f"harmonics n from 0 up to {MAX_HARMONIC}",
            parameter="target",
        )
    return Frequency(n, k, pair)


@dataclass(frozen=True)
class Target:
    """A target: `top` (Hz) alone, or the ratio `top`/`bottom` (dimensionless), = `value`."""

    top: Frequency
    value: float
    bottom: Frequency | None = None
    text: str = ""

    @property
    def name(self) -> str:
        return self.top.name if self.bottom is None else f"{self.top.name}/{self.bottom.name}"

    @property
    def unit(self) -> str:
        return "Hz" if self.bottom is None else ""

    def of(self, freqs: dict) -> float:
        """The target's quantity from the frequencies `freqs` (Hz, by name)."""
        f = freqs[self.top.name]
        return f if self.bottom is None else f / freqs[self.bottom.name]

    def describe(self, value: float | None = None) -> str:
        v = self.value if value is None else value
        return f"{self.name} = {v:.6g}{' Hz' if self.bottom is None else ''}"


def target(name: str, value: float) -> Target:
    """The `Target` `name` ("f1", "f(2,1)", "f2/f1") = `value` (Hz, or a ratio), checked."""
    parts = str(name).split("/")
    if len(parts) > 2:
        raise InputError(f"target {name!r}: at most one ratio, e.g. f2/f1", parameter="target")
    top = frequency(parts[0])
    bottom = frequency(parts[1]) if len(parts) == 2 else None
    if bottom == top:
        raise InputError(f"target {name!r}: a ratio of a mode to itself", parameter="target")
    if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise InputError(
            f"target {name!r}: the value must be a finite number > 0, got {value!r}",
            parameter="target",
        )
    return Target(top, float(value), bottom, f"{name} = {value:g}")


@dataclass(frozen=True)
class Margins:
    """The least margins a design must keep (fractions).

    critical : to the critical pressure at the peak voltage Φdc + Φac, and to the critical
        voltage (for the peak Φdc + Φac) at the design's pressure: 1 − p/p_c and
        1 − (Φdc + Φac)/Φ_c.
    field : of the largest true field at the peak voltage below the breakdown field,
        1 − E/E_b (where the case gives E_b).
    band : of the signal frequencies that drive ω1/2, 2ω1 and each principal tongue at the
        operating AC amplitude, outside the band, relative to the band's nearer edge.
    """

    critical: float = 0.1
    field: float = 0.1
    band: float = 0.0

    def __post_init__(self):
        for key in ("critical", "field", "band"):
            v = getattr(self, key)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or not 0 <= v < 1:
                raise InputError(
                    f"margin {key} must be a fraction in [0, 1), got {v!r}", parameter="margins"
                )
