"""Case files: a membrane, its material and its loads in physical units (TOML + pint).

A case names its quantities as strings with units, e.g. ``thickness = "0.5 mm"``::

    [membrane]
    ring_radius = "1.75 in"        # or undeformed_radius (one of the two)
    thickness = "0.5 mm"           # undeformed thickness H
    prestretch = 3
    density = "960 kg/m^3"
    electrode_mass_ratio = 4       # or electrode_mass_per_area (on the mounted membrane)
    breakdown_field = "100 MV/m"   # optional

    [material]
    model = "neo-hookean"          # or gent (jm), arruda-boyce (stretch_limit),
                                   # mooney-rivlin (alpha)
    shear_modulus = "25.1 kPa"
    relative_permittivity = 4.55

    [loads]
    pressure = "80 Pa"
    voltage = "0 kV"               # DC voltage Φdc
    ac_voltage = "1.5 kV"          # Φac
    frequency = "29 Hz"            # of the AC voltage
    duration = "0.5 s"

    [operation]                    # optional: the band of the input signal, for `analyze`
    band_low = "20 Hz"
    band_high = "200 Hz"

`Case.scales` converts to and from the normalised groups (`scaling`); every
other module works in normalised units.  Errors name the key.
"""

from __future__ import annotations

import difflib
import os
import re
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

import numpy as np
import tomllib

from .errors import InputError
from .scaling import EPSILON_0, Scales

#: section -> key -> (dimension, unit the number is stored in, required)
SCHEMA = {
    "membrane": {
        "ring_radius": ("[length]", "m", False),
        "undeformed_radius": ("[length]", "m", False),
        "thickness": ("[length]", "m", True),
        "prestretch": ("", "", True),
        "density": ("[mass] / [length] ** 3", "kg/m^3", True),
        "electrode_mass_ratio": ("", "", False),
        "electrode_mass_per_area": ("[mass] / [length] ** 2", "kg/m^2", False),
        "breakdown_field": ("[mass] * [length] / [current] / [time] ** 3", "V/m", False),
    },
    "material": {
        "model": (None, None, False),
        "shear_modulus": ("[mass] / [length] / [time] ** 2", "Pa", True),
        "relative_permittivity": ("", "", True),
        "jm": ("", "", False),
        "stretch_limit": ("", "", False),
        "alpha": ("", "", False),
    },
    "operation": {
        "band_low": ("1 / [time]", "Hz", False),
        "band_high": ("1 / [time]", "Hz", False),
    },
    "damping": {
        "ratio": ("", "", False),
        "mode": ("", "", False),
        "kind": (None, None, False),
    },
    "viscoelastic": {
        "preset": (None, None, False),
        "equilibrium_model": (None, None, False),
        "equilibrium_modulus": ("[mass] / [length] / [time] ** 2", "Pa", False),
        "branch_moduli": ("list:[mass] / [length] / [time] ** 2", "Pa", False),
        "branch_times": ("list:[time]", "s", False),
    },
    "loads": {
        "pressure": ("[mass] / [length] / [time] ** 2", "Pa", False),
        "voltage": ("[mass] * [length] ** 2 / [current] / [time] ** 3", "V", False),
        "ac_voltage": ("[mass] * [length] ** 2 / [current] / [time] ** 3", "V", False),
        "frequency": ("1 / [time]", "Hz", False),
        "duration": ("[time]", "s", False),
    },
}
MODELS = ("neo-hookean", "gent", "arruda-boyce", "mooney-rivlin")
MODEL_PARAMS = {"gent": "jm", "arruda-boyce": "stretch_limit", "mooney-rivlin": "alpha"}

_UREG = None


def _ureg():
    global _UREG
    if _UREG is None:
        import pint

        _UREG = pint.UnitRegistry()
    return _UREG


def _all_keys():
    return [f"{s}.{k}" for s, keys in SCHEMA.items() for k in keys]


def _did_you_mean(word, options):
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


#: an integer literal: not part of a name, a decimal or an exponent (1e-300, 2.5E+3)
_INT_LITERAL = re.compile(r"(?<![\w.])(?<![eE][+-])(\d+)(?![\w.])")


def _float_literals(text: str) -> str:
    """`text` with its integer literals written as floats ("10**10**10" -> "10.0**10.0**10.0").

    pint evaluates powers of integers exactly: "10**10**10 Pa" would compute a number of ten
    billion digits (a hang) and "2**99999999" one that no float holds.  In floats the same
    text overflows at once, which is refused as an unreadable quantity.
    """
    return _INT_LITERAL.sub(r"\1.0", text)


def _quantity(key: str, value, dim: str, unit: str) -> float:
    """The value of `key` in `unit`, checked against dimension `dim`."""
    ureg = _ureg()
    import pint

    if isinstance(value, bool):
        raise InputError(f"{key} must be a number or a quantity string, got {value!r}")
    try:
        q = (
            ureg.Quantity(_float_literals(value))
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
            f"({dim or 'dimensionless'})"
        )
    v = float(q.to(unit or "dimensionless").magnitude)
    if v != v or v in (float("inf"), float("-inf")):
        raise InputError(f"{key} must be finite, got {value!r}")
    return v


@dataclass(frozen=True)
class Case:
    """A membrane and its loads in SI units (m, Pa, V, Hz, s, kg).

    Build one with `load_case`.  `scales` converts to the normalised groups.
    """

    name: str
    radius: float  # undeformed radius A, m
    thickness: float  # H, m
    prestretch: float
    density: float  # kg/m³
    electrode_mass_ratio: float
    model: str
    shear_modulus: float  # Pa
    relative_permittivity: float
    model_parameter: float | None = None
    breakdown_field: float | None = None  # V/m
    pressure: float = 0.0  # Pa
    voltage: float = 0.0  # V (DC)
    ac_voltage: float = 0.0  # V
    frequency: float | None = None  # Hz, of the AC voltage
    duration: float | None = None  # s
    band: tuple | None = None  # (low, high) Hz, operating band of the input signal
    damping: dict | None = None  # ratio, mode, kind
    viscoelastic: dict | None = None  # SI: equilibrium_model, equilibrium_modulus, branches
    source: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def ring_radius(self) -> float:
        """a = λ0 A, m."""
        return self.radius * self.prestretch

    @property
    def scales(self) -> Scales:
        return Scales(
            self.radius,
            self.thickness,
            self.shear_modulus,
            self.relative_permittivity * EPSILON_0,
            self.density,
        )

    def breakdown_normalised(self) -> float | None:
        """The breakdown field in units of √(μ/ε), or None when the case gives none."""
        if self.breakdown_field is None:
            return None
        return self.breakdown_field / self.scales.field

    def material_spec(self) -> str:
        """The material as a `material_by_name` string."""
        if self.model in MODEL_PARAMS and self.model_parameter is not None:
            return f"{self.model}:{MODEL_PARAMS[self.model]}={self.model_parameter!r}"
        return self.model

    def normalised(self) -> dict:
        """The normalised flags of this case (DESIGN.md §1)."""
        s = self.scales
        out = {
            "prestretch": self.prestretch,
            "pressure": float(s.to_pressure(self.pressure)),
            "voltage": float(s.to_voltage(self.voltage)),
            "ac": float(s.to_voltage(self.ac_voltage)),
            "material": self.material_spec(),
            "electrode_mass": self.electrode_mass_ratio,
        }
        if self.frequency is not None:
            out["omega"] = float(s.to_omega_from_hz(self.frequency))
        if self.duration is not None:
            out["duration"] = float(s.to_time(self.duration))
        if self.damping is not None:
            out["damping"] = dict(self.damping)
        if self.viscoelastic is not None:
            ve = self.viscoelastic
            out["viscoelastic"] = {
                "equilibrium_factor": ve["equilibrium_modulus"] / self.shear_modulus,
                "moduli": [g / self.shear_modulus for g, _ in ve["branches"]],
                "times": [float(s.to_time(t)) for _, t in ve["branches"]],
            }
            out["material"] = ve["equilibrium_model"]  # the equilibrium network's law
        return out

    def to_setup(self, mesh="static"):
        """The normalised `Setup` of this case, its membrane on `mesh` (a name or `MeshSpec`).

        Loads in P = pA/(μH), φ = Φ/(H√(μ/ε)), Ω in √(μ/ρ)/A, t in A√(ρ/μ) (docs/model.md).
        With a viscoelastic section the membrane's material is the equilibrium network.
        """
        from .materials import material_by_name
        from .membrane.dissipation import Damping, Viscoelastic
        from .membrane.setup import Loads, Setup
        from .membrane.spec import MembraneSpec

        n = self.normalised()
        visco = None
        if "viscoelastic" in n:
            ve = n["viscoelastic"]
            visco = Viscoelastic(ve["equilibrium_factor"], tuple(ve["moduli"]), tuple(ve["times"]))
        spec = MembraneSpec(
            n["prestretch"], material_by_name(n["material"]), n["electrode_mass"], mesh
        )
        loads = Loads(n["pressure"], n["voltage"], n["ac"], n.get("omega"), n.get("duration"))
        damping = Damping(**n["damping"]) if n.get("damping") else None
        return Setup(spec, loads, damping, visco, self.breakdown_normalised())

    def with_values(self, **kw) -> Case:
        return replace(self, **kw)


def preset_names() -> list[str]:
    return sorted(
        p.stem for p in resources.files("demembrane.presets").iterdir() if p.name.endswith(".toml")
    )


def _read(spec: str) -> tuple[str, dict]:
    from .io import read_text_input

    path = Path(spec)
    if path.suffix == ".toml" or os.path.lexists(path):
        text = read_text_input(path, f"--case {spec}")
        name = path.stem
    else:
        names = preset_names()
        if spec not in names:
            raise InputError(
                f"--case {spec!r} is neither a file nor a preset; presets: "
                f"{', '.join(names)}{_did_you_mean(spec, names)}"
            )
        text = resources.files("demembrane.presets").joinpath(f"{spec}.toml").read_text()
        name = spec
    try:
        return name, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"--case {spec}: malformed TOML ({exc})") from None


def _apply_sets(data: dict, sets) -> dict:
    """--set key=value overrides: 'section.key=value' or an unambiguous 'key=value'."""
    data = {
        s: dict(data.get(s, {})) if isinstance(data.get(s, {}), dict) else data.get(s)
        for s in set(data) | set(SCHEMA)
    }
    for item in sets or ():
        key, eq, value = str(item).partition("=")
        key = key.strip()
        if not eq:
            raise InputError(f'--set {item!r} must be key=value, e.g. thickness="1 mm"')
        section, _, name = key.rpartition(".")
        if not section:
            owners = [s for s, keys in SCHEMA.items() if name in keys]
            if len(owners) != 1:
                raise InputError(
                    f"--set: unknown key {key!r}"
                    f"{_did_you_mean(key, [k.split('.')[1] for k in _all_keys()])}"
                )
            section = owners[0]
        if section not in SCHEMA or name not in SCHEMA[section]:
            raise InputError(f"--set: unknown key {key!r}{_did_you_mean(key, _all_keys())}")
        value = value.strip().strip('"').strip("'")
        data.setdefault(section, {})[name] = value
    return data


def load_case(spec: str, sets=None) -> Case:
    """A case from a TOML file or a preset name, with --set overrides."""
    name, raw = _read(spec)
    data = _apply_sets(raw, sets)
    for section, body in data.items():
        if section not in SCHEMA:
            if body:
                raise InputError(
                    f"unknown section [{section}]"
                    f"{_did_you_mean(section, list(SCHEMA))}; sections: "
                    f"{', '.join(SCHEMA)}"
                )
            continue
        if not isinstance(body, dict):
            raise InputError(f"[{section}] must be a table of key = value")
        for key in body:
            if key not in SCHEMA[section]:
                raise InputError(
                    f"unknown key {section}.{key}{_did_you_mean(key, list(SCHEMA[section]))}"
                )
    vals: dict = {}
    for section, keys in SCHEMA.items():
        body = data.get(section) or {}
        for key, (dim, unit, required) in keys.items():
            full = f"{section}.{key}"
            if key not in body:
                if required:
                    raise InputError(f"missing entry {full} in case {name!r}")
                continue
            if section in ("damping", "viscoelastic") and dim is None:
                vals[f"{section}.{key}"] = str(body[key]).strip().lower()
                continue
            if dim and dim.startswith("list:"):
                items = body[key]
                if isinstance(items, str):
                    items = [s for s in items.split(",") if s.strip()]
                if not isinstance(items, list) or not items:
                    raise InputError(
                        f'{full} must be a list of quantities, e.g. ["26 kPa", "10 kPa"]'
                    )
                vals[f"{section}.{key}"] = [
                    _quantity(f"{full}[{i}]", item, dim[5:], unit) for i, item in enumerate(items)
                ]
                continue
            if section in ("damping", "viscoelastic"):
                vals[f"{section}.{key}"] = _quantity(full, body[key], dim, unit)
                continue
            if key == "model":
                model = str(body[key]).strip().lower()
                if model not in MODELS:
                    raise InputError(
                        f"{full} = {body[key]!r} is not a built-in model; choose "
                        f"{', '.join(MODELS)}{_did_you_mean(model, list(MODELS))}"
                    )
                vals[key] = model
            else:
                vals[key] = _quantity(full, body[key], dim, unit)
    return _build(name, vals, data)


def _positive(key, v, low=0.0, inclusive=False):
    if (v < low) if inclusive else (v <= low):
        op = "≥" if inclusive else ">"
        raise InputError(f"{key} must be {op} {low:g}, got {v:g}")
    return v


def _build(name: str, v: dict, source: dict) -> Case:
    lam = v["prestretch"]
    if lam < 1:
        raise InputError(f"membrane.prestretch must be ≥ 1, got {lam:g}")
    if ("ring_radius" in v) == ("undeformed_radius" in v):
        raise InputError("give exactly one of membrane.ring_radius and membrane.undeformed_radius")
    A = v["undeformed_radius"] if "undeformed_radius" in v else v["ring_radius"] / lam
    _positive("membrane radius", A)
    H = _positive("membrane.thickness", v["thickness"])
    if not H < A:
        # the theory is of a thin membrane (H ≪ A); a thickness past the radius is no membrane
        raise InputError(
            f"membrane.thickness must be less than the reference (undeformed) radius A = {A:g} m "
            f"of a thin membrane, got {H:g} m"
        )
    rho = _positive("membrane.density", v["density"])
    if "electrode_mass_ratio" in v and "electrode_mass_per_area" in v:
        raise InputError(
            "give at most one of membrane.electrode_mass_ratio and membrane.electrode_mass_per_area"
        )
    if "electrode_mass_per_area" in v:
        # mass per area of the mounted (prestretched) membrane -> per reference area
        me = v["electrode_mass_per_area"] * lam**2 / (rho * H)
    else:
        me = v.get("electrode_mass_ratio", 0.0)
    _positive("membrane.electrode_mass", me, inclusive=True)
    model = v.get("model", "neo-hookean")
    par = None
    if model in MODEL_PARAMS:
        pname = MODEL_PARAMS[model]
        if pname not in v:
            raise InputError(f"missing entry material.{pname} for the {model} model")
        par = v[pname]
    for k in ("jm", "stretch_limit", "alpha"):
        if k in v and MODEL_PARAMS.get(model) != k:
            raise InputError(f"material.{k} does not apply to the {model} model")
    mu = _positive("material.shear_modulus", v["shear_modulus"])
    er = _positive("material.relative_permittivity", v["relative_permittivity"])
    for key in ("pressure", "voltage", "ac_voltage"):
        if key in v:
            _positive(f"loads.{key}", v[key], inclusive=True)
    if "frequency" in v:
        _positive("loads.frequency", v["frequency"])
    if "duration" in v:
        _positive("loads.duration", v["duration"])
    if "breakdown_field" in v:
        _positive("membrane.breakdown_field", v["breakdown_field"])
    band = None
    if ("band_low" in v) != ("band_high" in v):
        raise InputError("give both operation.band_low and operation.band_high")
    if "band_low" in v:
        band = (_positive("operation.band_low", v["band_low"]), v["band_high"])
        if band[1] <= band[0]:
            raise InputError("operation.band_high must exceed operation.band_low")
    _check_scales(name, A, H, mu, er, rho)
    return Case(
        name,
        A,
        H,
        lam,
        rho,
        me,
        model,
        mu,
        er,
        par,
        v.get("breakdown_field"),
        v.get("pressure", 0.0),
        v.get("voltage", 0.0),
        v.get("ac_voltage", 0.0),
        v.get("frequency"),
        v.get("duration"),
        band,
        _damping(v),
        _viscoelastic(v, model),
        source,
    )


def _check_scales(name, A, H, mu, er, rho) -> None:
    """Refuse a case whose reference scales (pressure, voltage, field, time) are not finite
    and positive in floating point: the normalised loads and every SI result would be
    inf, 0 or NaN (e.g. shear_modulus = "1e300 Pa" overflows √(μ/ε))."""
    s = Scales(A, H, mu, er * EPSILON_0, rho)
    with np.errstate(all="ignore"):
        scales = {
            "pressure μH/A": s.pressure,
            "voltage H√(μ/ε)": s.voltage,
            "field √(μ/ε)": s.field,
            "time A√(ρ/μ)": s.time,
            "volume A³": s.volume,
        }
    for what, value in scales.items():
        if not (np.isfinite(value) and value > 0):
            raise InputError(
                f"case {name!r}: the reference {what} = {value:g} is not a finite positive "
                "number; the case's radius, thickness, shear_modulus, relative_permittivity "
                "and density are out of the range floating point can hold"
            )


def _damping(v):
    if not any(k.startswith("damping.") for k in v):
        return None
    from .membrane.dissipation import Damping

    mode = v.get("damping.mode", 1)  # its upper bound is the modes of the dynamics mesh
    if not (mode == int(mode) and mode >= 1):
        raise InputError(f"damping.mode must be an integer ≥ 1, got {mode:g}")
    ratio = v.get("damping.ratio", 0.0)
    if not (isinstance(ratio, (int, float)) and 0.0 <= ratio < 1.0):  # NaN fails too
        raise InputError(f"damping.ratio must be a number in [0, 1), got {ratio!r}")
    d = {
        "ratio": ratio,
        "mode": int(mode),
        "kind": v.get("damping.kind", "stiffness"),
    }
    Damping(**d)  # validates, naming the accepted ranges
    return d


def _viscoelastic(v, model):
    keys = [k for k in v if k.startswith("viscoelastic.")]
    if not keys:
        return None
    from .membrane.dissipation import VHB_WANG_2016

    preset = v.get("viscoelastic.preset")
    if preset is not None:
        if preset != "vhb-wang2016":
            raise InputError(f"viscoelastic.preset {preset!r} is unknown; choose vhb-wang2016")
        if len(keys) > 1:
            raise InputError("give either viscoelastic.preset or the branch values, not both")
        return {
            "equilibrium_model": VHB_WANG_2016["equilibrium_model"],
            "equilibrium_modulus": VHB_WANG_2016["equilibrium_modulus"],
            "branches": list(VHB_WANG_2016["branches"]),
            "source": VHB_WANG_2016["source"],
        }
    for need in ("equilibrium_modulus", "branch_moduli", "branch_times"):
        if f"viscoelastic.{need}" not in v:
            raise InputError(f"missing entry viscoelastic.{need}")
    mods, times = v["viscoelastic.branch_moduli"], v["viscoelastic.branch_times"]
    if len(mods) != len(times):
        raise InputError("viscoelastic.branch_moduli and branch_times must have equal lengths")
    if min(mods + times + [v["viscoelastic.equilibrium_modulus"]]) <= 0:
        raise InputError("viscoelastic moduli and times must be > 0")
    return {
        "equilibrium_model": v.get("viscoelastic.equilibrium_model", model),
        "equilibrium_modulus": v["viscoelastic.equilibrium_modulus"],
        "branches": list(zip(mods, times)),
        "source": "case file",
    }


def state_flags(state, case: Case | None = None) -> list[str]:
    """The physical limits reached at an equilibrium `state`, as sentences: loss of
    tension (a compressive true stress, eqs 18–19), a true field E = λ1λ2φ above the
    case's breakdown field, and the state's branch note when it carries one (e.g. the
    upper branch reached after a snap-through).  Every command that reports states
    flags them with this one function, in every output format."""
    out = list(state.flags(None if case is None else case.breakdown_normalised()))
    for attr in ("branch_note", "note"):
        note = getattr(state, attr, None)
        if isinstance(note, str) and note and note not in out:
            out.append(note)
    return out
