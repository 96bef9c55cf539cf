"""Spreads of a case's values: ``shear_modulus = "25.1 kPa ± 4%"`` or an ``[uncertainty]`` table.

A value may carry a spread in two ways (docs/uncertainty.md):

* inline, ``"25.1 kPa ± 4%"``, ``"25.1 kPa ± 1 kPa"`` or ``"25.1 kPa +/- 1 kPa"``: a normal
  distribution with mean the value and standard deviation σ the spread;
* a table ``[uncertainty.<key>]`` (the key alone where it is unique, or
  ``"section.key"``) with ``distribution = "normal" | "uniform" | "lognormal"`` and
  ``spread`` (or ``sd``), or, for a uniform one, ``low`` and ``high``:

  - normal: mean x0 (the value), σ = spread;
  - uniform: on [x0 − spread, x0 + spread], or on [low, high];
  - lognormal: ln X normal with median x0 and σ_ln = spread / x0 ("4%" gives σ_ln = 0.04).

A spread is a percentage of the value or a quantity of the key's dimension (a plain number
is in the key's schema unit, `cases.schema`).  Everything is read by the case's whitelist
(`cases.quantities.quantity`), never evaluated.  A case without spreads loads as before.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .quantities import quantity
from .schema import SCHEMA, did_you_mean

#: The keys that may carry a spread: the inputs of the static problem and its scales.
SPREAD_KEYS = (
    "membrane.ring_radius",
    "membrane.undeformed_radius",
    "membrane.thickness",
    "membrane.prestretch",
    "membrane.density",
    "membrane.electrode_mass_ratio",
    "membrane.electrode_mass_per_area",
    "material.shear_modulus",
    "material.relative_permittivity",
    "material.jm",
    "material.stretch_limit",
    "material.alpha",
    "loads.pressure",
    "loads.voltage",
)
DISTRIBUTIONS = ("normal", "uniform", "lognormal")
#: At most this many uncertain values (a Saltelli sample costs N·(d + 2) solves).
MAX_SPREADS = 12
_FIELDS = ("distribution", "spread", "sd", "low", "high")
_INF = float("inf")
#: The range each key accepts, as the loader checks it (`cases.load`, the material
#: models): (low, high, low included, high included); a spread's support must keep to it.
RANGES = {
    "membrane.ring_radius": (0.0, _INF, False, False),
    "membrane.undeformed_radius": (0.0, _INF, False, False),
    "membrane.thickness": (0.0, _INF, False, False),
    "membrane.prestretch": (1.0, _INF, True, False),
    "membrane.density": (0.0, _INF, False, False),
    "membrane.electrode_mass_ratio": (0.0, _INF, True, False),
    "membrane.electrode_mass_per_area": (0.0, _INF, True, False),
    "material.shear_modulus": (0.0, _INF, False, False),
    "material.relative_permittivity": (1.0, _INF, True, False),
    "material.jm": (0.0, _INF, False, False),
    "material.stretch_limit": (1.0, _INF, False, False),
    "material.alpha": (0.0, 1.0, True, False),
    "loads.pressure": (0.0, _INF, True, False),
    "loads.voltage": (0.0, _INF, True, False),
}
#: The most probability a normal or lognormal spread may put outside its key's range.
MAX_OUTSIDE = 1e-3
_PLUS_MINUS = re.compile(r"^(?P<value>.*?)\s*(?:±|\+/-|\+-)\s*(?P<spread>.*?)\s*$", re.DOTALL)
_PERCENT = re.compile(r"^\s*(?P<number>[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+))\s*%\s*$")


@dataclass(frozen=True)
class Spread:
    """The distribution of one value of a case, in its schema unit (`cases.schema`).

    Attributes
    ----------
    key : "section.key", e.g. "material.shear_modulus".
    distribution : "normal", "uniform" or "lognormal".
    nominal : x0, the value the case gives (its schema unit, e.g. Pa).
    unit : that unit ("" for a dimensionless value).
    scale : normal: σ (unit); lognormal: σ_ln (dimensionless); uniform: None.
    low, high : the uniform distribution's bounds (unit); None otherwise.
    """

    key: str
    distribution: str
    nominal: float
    unit: str
    scale: float | None = None
    low: float | None = None
    high: float | None = None

    @property
    def name(self) -> str:
        """The key without its section ("shear_modulus")."""
        return self.key.split(".", 1)[1]

    def ppf(self, u) -> np.ndarray:
        """The values at the probabilities `u` ∈ (0, 1): the inverse distribution function."""
        from scipy.special import ndtri  # the standard normal's inverse distribution function

        u = np.asarray(u, float)
        if self.distribution == "normal":
            return self.nominal + self.scale * ndtri(u)
        if self.distribution == "lognormal":
            return self.nominal * np.exp(self.scale * ndtri(u))
        return self.low + (self.high - self.low) * u

    @property
    def mean(self) -> float:
        """The mean of the distribution (unit): x0; (low + high)/2; x0·exp(σ_ln²/2)."""
        if self.distribution == "normal":
            return self.nominal
        if self.distribution == "lognormal":
            return float(self.nominal * np.exp(0.5 * self.scale**2))
        return 0.5 * (self.low + self.high)

    def outside(self, low: float, high: float) -> float:
        """The probability that a value falls below `low` or above `high` (unit)."""
        if self.distribution == "uniform":
            w = self.high - self.low
            return float(
                (np.clip(low, self.low, self.high) - self.low) / w
                + (self.high - np.clip(high, self.low, self.high)) / w
            )
        if self.distribution == "normal":
            z = (np.array([low, high]) - self.nominal) / self.scale
        else:
            with np.errstate(divide="ignore"):
                z = np.log(np.maximum([low, high], 0.0) / self.nominal) / self.scale
        # P(Z < z0) + P(Z > z1) by erfc (the standard library's: no scipy import, ≈ 0.2 s,
        # for a case with spreads, and no cancellation in 1 − Φ(z1) far in the tail)
        return 0.5 * math.erfc(-z[0] / math.sqrt(2.0)) + 0.5 * math.erfc(z[1] / math.sqrt(2.0))

    @property
    def sd(self) -> float:
        """The standard deviation of the distribution (unit)."""
        if self.distribution == "normal":
            return self.scale
        if self.distribution == "lognormal":
            s2 = self.scale**2
            return float(self.nominal * np.sqrt(np.exp(s2) * (np.exp(s2) - 1.0)))
        return (self.high - self.low) / np.sqrt(12.0)

    def describe(self) -> str:
        """One line, e.g. "material.shear_modulus: normal, σ = 1004 Pa"."""
        u = f" {self.unit}" if self.unit else ""
        if self.distribution == "normal":
            return f"{self.key}: normal, mean {self.nominal:.6g}{u}, σ = {self.scale:.4g}{u}"
        if self.distribution == "lognormal":
            return f"{self.key}: lognormal, median {self.nominal:.6g}{u}, σ_ln = {self.scale:.4g}"
        return f"{self.key}: uniform on [{self.low:.6g}, {self.high:.6g}]{u}"


def split_spreads(data: dict) -> tuple[dict, list]:
    """(`data` with every inline spread removed and without its [uncertainty] table, the
    raw spreads as [(key, {field: value}, the name errors give)]) — the first loads as a
    case without spreads."""
    data = {s: (dict(b) if isinstance(b, dict) else b) for s, b in data.items()}
    raw = []
    for section, body in data.items():
        if not isinstance(body, dict):
            continue
        for key, value in list(body.items()):
            m = _PLUS_MINUS.fullmatch(value) if isinstance(value, str) else None
            if m is None:
                continue
            full = f"{section}.{key}"
            if not m["spread"]:
                raise InputError(f"{full} = {value!r}: the spread after ± is missing")
            body[key] = m["value"]
            raw.append((full, {"distribution": "normal", "spread": m["spread"]}, full))
    table = data.pop("uncertainty", None)
    if table is None:
        return data, raw
    if not isinstance(table, dict):
        raise InputError("[uncertainty] must be a table of [uncertainty.<key>] tables")
    inline = {k for k, _, _ in raw}
    for name, fields in table.items():
        full = _full_key(name)
        if full in inline:
            raise InputError(f"{full} carries a spread twice: inline (±) and in [uncertainty]")
        if not isinstance(fields, dict):
            raise InputError(
                f"uncertainty.{name} must be a table, e.g. "
                f'[uncertainty.{name}] distribution = "normal", spread = "4%"'
            )
        raw.append((full, dict(fields), f"uncertainty.{name}"))
    return data, raw


def _full_key(name: str) -> str:
    """ "section.key" of an [uncertainty] entry named by its key alone or in full."""
    if "." in name:
        section, _, key = name.partition(".")
        if section in SCHEMA and key in SCHEMA[section]:
            return name
    else:
        owners = [s for s, keys in SCHEMA.items() if name in keys]
        if len(owners) == 1:
            return f"{owners[0]}.{name}"
    keys = [k.split(".")[1] for k in SPREAD_KEYS]
    raise InputError(
        f"uncertainty.{name}: unknown key{did_you_mean(name, keys)}; keys that can carry a "
        f"spread: {', '.join(keys)}"
    )


def parse_spreads(raw: list, values: dict) -> tuple[Spread, ...]:
    """The `Spread` of each raw spread of `split_spreads`, checked; `values` holds the
    case's nominal values by key (its schema unit), as `load` reads them."""
    if len(raw) > MAX_SPREADS:
        raise InputError(
            f"[uncertainty]: {len(raw)} values carry a spread; at most {MAX_SPREADS} can"
        )
    out = []
    for full, fields, label in raw:
        if full not in SPREAD_KEYS:
            raise InputError(
                f"{full} cannot carry a spread; keys that can: "
                f"{', '.join(k.split('.')[1] for k in SPREAD_KEYS)}"
            )
        section, _, key = full.partition(".")
        if key not in values:
            raise InputError(f"{full} carries a spread but the case gives no value for it")
        sp = _spread(full, label, fields, values[key], *SCHEMA[section][key][:2])
        out.append(_check_support(sp, label))
    return tuple(out)


def _range_text(full: str) -> str:
    low, high, lo_in, hi_in = RANGES[full]
    if high == _INF:
        return f"{'≥' if lo_in else '>'} {low:g}"
    return f"in {'[' if lo_in else '('}{low:g}, {high:g}{']' if hi_in else ')'}"


def _check_support(sp: Spread, label: str) -> Spread:
    """`sp` if its values keep to its key's range (`RANGES`): a uniform support inside it,
    a normal or lognormal one outside it with probability ≤ `MAX_OUTSIDE`; else an error."""
    low, high, lo_in, hi_in = RANGES[sp.key]
    u = f" {sp.unit}" if sp.unit else ""
    accepted = f"{sp.key} must be {_range_text(sp.key)}"
    if sp.distribution == "uniform":
        below = sp.low < low if lo_in else sp.low <= low
        above = sp.high > high if hi_in else sp.high >= high
        if below or above:
            raise InputError(
                f"{label}: uniform on [{sp.low:g}, {sp.high:g}]{u} leaves the accepted range "
                f"({accepted}); narrow the spread or move low/high"
            )
        return sp
    p = sp.outside(low, high)
    if p > MAX_OUTSIDE:
        hint = (
            "lognormal or a smaller spread" if sp.distribution == "normal" else "a smaller spread"
        )
        raise InputError(
            f"{label}: a {sp.distribution} spread ({sp.describe().split(': ', 1)[1]}) puts "
            f"{100 * p:.3g}% of its values outside the accepted range ({accepted}; at most "
            f"{100 * MAX_OUTSIDE:g}%); use {hint}"
        )
    return sp


def _spread(full: str, name: str, fields: dict, x0: float, dim: str, unit: str) -> Spread:
    """One `Spread` from its fields (see the module's docstring); errors name `name`."""
    for f in fields:
        if f not in _FIELDS:
            raise InputError(
                f"{name}.{f} is not a field of a spread{did_you_mean(f, list(_FIELDS))}; "
                f"fields: {', '.join(_FIELDS)}"
            )
    dist = fields.get("distribution")
    if dist is None:
        raise InputError(
            f"{name}: a spread needs its distribution, one of {', '.join(DISTRIBUTIONS)} "
            '(e.g. distribution = "normal")'
        )
    dist = str(dist).strip().lower()
    if dist not in DISTRIBUTIONS:
        raise InputError(
            f"{name}.distribution = {fields['distribution']!r} is unknown; choose "
            f"{', '.join(DISTRIBUTIONS)}{did_you_mean(dist, list(DISTRIBUTIONS))}"
        )
    if "spread" in fields and "sd" in fields:
        raise InputError(f"{name}: give spread or sd, not both")
    given = fields.get("spread", fields.get("sd"))
    bounds = [k for k in ("low", "high") if k in fields]
    if dist == "uniform" and bounds:
        return _uniform_bounds(name, full, fields, bounds, given, x0, dim, unit)
    if bounds:
        raise InputError(f"{name}.{bounds[0]} applies to a uniform distribution only")
    if given is None:
        raise InputError(f'{name}: give the spread, e.g. spread = "4%" or spread = "1 {unit}"')
    s = _amount(f"{name}.spread", given, x0, dim, unit)
    if dist == "normal":
        return Spread(full, dist, x0, unit, scale=s)
    if dist == "lognormal":
        if not x0 > 0:
            raise InputError(f"{name}: a lognormal spread needs a value > 0, got {x0:g}")
        return Spread(full, dist, x0, unit, scale=s / x0)
    return Spread(full, dist, x0, unit, low=x0 - s, high=x0 + s)


def _uniform_bounds(name, full, fields, bounds, given, x0, dim, unit) -> Spread:
    if given is not None:
        raise InputError(f"{name}: give either spread or low and high, not both")
    if len(bounds) != 2:
        raise InputError(f"{name}: a uniform distribution needs both low and high")
    low = quantity(f"{name}.low", fields["low"], dim, unit)
    high = quantity(f"{name}.high", fields["high"], dim, unit)
    if not high > low:
        raise InputError(f"{name}: high must exceed low, got [{low:g}, {high:g}] {unit}")
    return Spread(full, "uniform", x0, unit, low=low, high=high)


def _amount(name: str, given, x0: float, dim: str, unit: str) -> float:
    """A spread: "4%" of |x0|, or a quantity in `unit`; > 0."""
    m = _PERCENT.fullmatch(given) if isinstance(given, str) else None
    if m is not None:
        pct = float(m["number"])
        if x0 == 0:
            raise InputError(f"{name} = {given!r}: a percentage of a value of 0 is 0")
        s = pct / 100.0 * abs(x0)
    else:
        s = quantity(name, given, dim, unit)
    if not s > 0:
        raise InputError(f"{name} must be > 0, got {given!r}")
    return s


def _in_range(full: str, v: float) -> float:
    """`v` if it lies in the range of `full` (`RANGES`), else an `InputError`."""
    low, high, lo_in, hi_in = RANGES[full]
    if not ((v >= low if lo_in else v > low) and (v <= high if hi_in else v < high)):
        raise InputError(f"{full} = {v:g} is out of range (must be {_range_text(full)})")
    return v


def apply_values(case, values: dict):
    """`case` with the values {"section.key": value in its schema unit} of one sample, each
    checked against its range, and what depends on them rederived as `load` derives it:
    A = a/λ0 where the case gives its ring radius a, mₑ = m λ0²/(ρH) where it gives an
    electrode mass m per mounted area (`cases.load._membrane`)."""
    from dataclasses import replace

    membrane = case.source.get("membrane", {}) or {}
    lam = _in_range("membrane.prestretch", values.get("membrane.prestretch", case.prestretch))
    kw = {"prestretch": lam}
    if "membrane.undeformed_radius" in values:
        kw["radius"] = _in_range("membrane.undeformed_radius", values["membrane.undeformed_radius"])
    elif "ring_radius" in membrane:
        a = values.get("membrane.ring_radius", case.ring_radius)
        kw["radius"] = _in_range("membrane.ring_radius", a) / lam
    simple = {
        "membrane.thickness": "thickness",
        "membrane.density": "density",
        "material.shear_modulus": "shear_modulus",
        "material.relative_permittivity": "relative_permittivity",
        "material.jm": "model_parameter",
        "material.stretch_limit": "model_parameter",
        "material.alpha": "model_parameter",
    }
    for key, name in simple.items():
        if key in values:
            kw[name] = _in_range(key, values[key])
    for key, name in (("loads.pressure", "pressure"), ("loads.voltage", "voltage")):
        if key in values:
            kw[name] = _in_range(key, values[key])
    if kw.get("relative_permittivity", 1.0) < 1.0:
        raise InputError(f"material.relative_permittivity = {kw['relative_permittivity']:g} < 1")
    rho, H = kw.get("density", case.density), kw.get("thickness", case.thickness)
    if "membrane.electrode_mass_ratio" in values:
        kw["electrode_mass_ratio"] = _in_range(
            "membrane.electrode_mass_ratio", values["membrane.electrode_mass_ratio"]
        )
    elif "electrode_mass_per_area" in membrane:
        nominal = case.electrode_mass_ratio * case.density * case.thickness / case.prestretch**2
        per_area = values.get("membrane.electrode_mass_per_area", nominal)
        _in_range("membrane.electrode_mass_per_area", per_area)
        kw["electrode_mass_ratio"] = per_area * lam**2 / (rho * H)
    if not H < kw.get("radius", case.radius):
        raise InputError("membrane.thickness exceeds the radius: no thin membrane")
    return replace(case, **kw)
