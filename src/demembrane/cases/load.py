"""Reading a case: a TOML file or a preset, with ``section.key=value`` overrides, checked
key by key against the schema (`cases.schema`) and built into a `Case` in SI units."""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

import numpy as np
import tomllib

from ..errors import InputError
from ..membrane.dissipation import VHB_WANG_2016, Damping
from ..scaling import EPSILON_0, Scales
from .case import Case, CaseViscoelastic
from .quantities import quantity
from .schema import MODEL_PARAMS, MODELS, SCHEMA, all_keys, did_you_mean
from .uncertainty import parse_spreads, split_spreads


def preset_names() -> list[str]:
    """The names of the bundled case presets (e.g. ``"vhb4905"``), for `load_case`."""
    return sorted(
        p.stem for p in resources.files("demembrane.presets").iterdir() if p.name.endswith(".toml")
    )


def _read(spec: str) -> tuple[str, dict]:
    from ..io import read_text_input

    path = Path(spec)
    if path.suffix == ".toml" or os.path.lexists(path):
        text = read_text_input(path, f"--case {spec}")
        name = path.stem
    else:
        names = preset_names()
        if spec not in names:
            raise InputError(
                f"--case {spec!r} is neither a file nor a preset; presets: "
                f"{', '.join(names)}{did_you_mean(spec, names)}"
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
                    f"{did_you_mean(key, [k.split('.')[1] for k in all_keys()])}"
                )
            section = owners[0]
        if section not in SCHEMA or name not in SCHEMA[section]:
            raise InputError(f"--set: unknown key {key!r}{did_you_mean(key, all_keys())}")
        value = value.strip().strip('"').strip("'")
        data.setdefault(section, {})[name] = value
    return data


def load_case(spec: str, sets=None) -> Case:
    """A case from a TOML file or a preset name, with ``section.key=value`` overrides
    (`sets`, as ``--set`` gives them)."""
    name, raw = _read(spec)
    return case_from_entries(name, _apply_sets(raw, sets))


def case_from_entries(name: str, data: dict) -> Case:
    """A case from its entries, ``{section: {key: value}}`` as a case file holds them
    (numbers in the schema's units, or quantity strings), checked as a file is.  A value's
    spread (``"25.1 kPa ± 4%"``, an [uncertainty] table) goes to `Case.uncertainty`
    (`cases.uncertainty`); without one the case is what it always was."""
    data, spreads = split_spreads(data)
    data = {
        s: dict(data.get(s) or {}) if isinstance(data.get(s) or {}, dict) else data.get(s)
        for s in set(data) | set(SCHEMA)
    }  # a section that is not a table stays as it is, for _check_keys to refuse
    _check_keys(data)
    vals: dict = {}
    for section, keys in SCHEMA.items():
        body = data.get(section) or {}
        for key, (dim, unit, required) in keys.items():
            if key in body:
                vals.update(_value(section, key, body[key], dim, unit))
            elif required:
                raise InputError(f"missing entry {section}.{key} in case {name!r}")
    case = _build(name, vals, data)
    return case.with_values(uncertainty=parse_spreads(spreads, vals)) if spreads else case


def _check_keys(data: dict) -> None:
    """Refuse an unknown section or key, naming the closest known one."""
    for section, body in data.items():
        if section not in SCHEMA:
            if body:
                raise InputError(
                    f"unknown section [{section}]"
                    f"{did_you_mean(section, list(SCHEMA))}; sections: "
                    f"{', '.join(SCHEMA)}"
                )
            continue
        if not isinstance(body, dict):
            raise InputError(f"[{section}] must be a table of key = value")
        for key in body:
            if key not in SCHEMA[section]:
                raise InputError(
                    f"unknown key {section}.{key}{did_you_mean(key, list(SCHEMA[section]))}"
                )


def _value(section: str, key: str, value, dim, unit) -> dict:
    """{name: value} of one entry, read by its schema: a word, a list of quantities or a
    quantity in `unit`.  The keys of [damping] and [viscoelastic] keep their section's
    name (``damping.ratio``); the others are named by their key alone."""
    full = f"{section}.{key}"
    if section in ("damping", "viscoelastic"):
        if dim is None:
            return {full: str(value).strip().lower()}
        if dim.startswith("list:"):
            return {full: _quantities(full, value, dim[5:], unit)}
        return {full: quantity(full, value, dim, unit)}
    if key == "model":
        model = str(value).strip().lower()
        if model not in MODELS:
            raise InputError(
                f"{full} = {value!r} is not a built-in model; choose "
                f"{', '.join(MODELS)}{did_you_mean(model, list(MODELS))}"
            )
        return {key: model}
    return {key: quantity(full, value, dim, unit)}


def _quantities(full: str, items, dim: str, unit: str) -> list[float]:
    """A list of quantities: a TOML list, or one string of comma-separated quantities."""
    if isinstance(items, str):
        items = [s for s in items.split(",") if s.strip()]
    if not isinstance(items, list) or not items:
        raise InputError(f'{full} must be a list of quantities, e.g. ["26 kPa", "10 kPa"]')
    return [quantity(f"{full}[{i}]", item, dim, unit) for i, item in enumerate(items)]


def _positive(key, v, low=0.0, inclusive=False):
    if (v < low) if inclusive else (v <= low):
        op = "≥" if inclusive else ">"
        raise InputError(f"{key} must be {op} {low:g}, got {v:g}")
    return v


def _build(name: str, v: dict, source: dict) -> Case:
    """The `Case` of the values `v` read from the file, each checked against its range."""
    lam, A, H, rho, me = _membrane(v)
    model, par = _model(v)
    mu = _positive("material.shear_modulus", v["shear_modulus"])
    er = v["relative_permittivity"]
    if not er >= 1:  # ε ≥ ε0 for every material: a smaller number is not εr (ε in F/m?)
        raise InputError(
            f"material.relative_permittivity must be ≥ 1 (εr = ε/ε0), got {er:g}; an "
            "absolute permittivity goes with its unit, e.g. '4.03e-11 F/m'"
        )
    _check_loads(v)
    band = _band(v)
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
        **_acoustic(v),
    )


def _acoustic(v: dict) -> dict:
    """The air (defaults 1.2 kg/m³, 343 m/s) and the listening distance, each > 0."""
    out = {}
    for key, name in (
        ("air_density", "acoustic.air_density"),
        ("sound_speed", "acoustic.sound_speed"),
        ("listening_distance", "operation.listening_distance"),
    ):
        if key in v:
            out[key] = _positive(name, v[key])
    return out


def _membrane(v: dict) -> tuple[float, float, float, float, float]:
    """λ0, the undeformed radius A (m), thickness H (m), density ρ (kg/m³) and the
    electrode mass ratio mₑ of the [membrane] section."""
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
    return lam, A, H, rho, me


def _model(v: dict) -> tuple[str, float | None]:
    """The material model and its parameter (None for neo-Hookean)."""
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
    return model, par


def _check_loads(v: dict) -> None:
    """Loads ≥ 0; frequency, duration and breakdown field > 0."""
    for key in ("pressure", "voltage", "ac_voltage"):
        if key in v:
            _positive(f"loads.{key}", v[key], inclusive=True)
    if "frequency" in v:
        _positive("loads.frequency", v["frequency"])
    if "duration" in v:
        _positive("loads.duration", v["duration"])
    if "breakdown_field" in v:
        _positive("membrane.breakdown_field", v["breakdown_field"])


def _band(v: dict) -> tuple[float, float] | None:
    """The operating band (Hz) of the [operation] section, or None."""
    if ("band_low" in v) != ("band_high" in v):
        raise InputError("give both operation.band_low and operation.band_high")
    if "band_low" not in v:
        return None
    band = (_positive("operation.band_low", v["band_low"]), v["band_high"])
    if band[1] <= band[0]:
        raise InputError("operation.band_high must exceed operation.band_low")
    return band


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
    mode = v.get("damping.mode", 1)  # its upper bound is the modes of the dynamics mesh
    if not (mode == int(mode) and mode >= 1):
        raise InputError(f"damping.mode must be an integer ≥ 1, got {mode:g}")
    ratio = v.get("damping.ratio", 0.0)
    if not (isinstance(ratio, (int, float)) and 0.0 <= ratio < 1.0):  # NaN fails too
        raise InputError(f"damping.ratio must be a number in [0, 1), got {ratio!r}")
    return Damping(ratio, int(mode), v.get("damping.kind", "stiffness"))  # validates its kind


def _viscoelastic(v, model):
    keys = [k for k in v if k.startswith("viscoelastic.")]
    if not keys:
        return None
    preset = v.get("viscoelastic.preset")
    if preset is not None:
        if preset != "vhb-wang2016":
            raise InputError(f"viscoelastic.preset {preset!r} is unknown; choose vhb-wang2016")
        if len(keys) > 1:
            raise InputError("give either viscoelastic.preset or the branch values, not both")
        return CaseViscoelastic(
            VHB_WANG_2016["equilibrium_model"],
            VHB_WANG_2016["equilibrium_modulus"],
            tuple(VHB_WANG_2016["branches"]),
            VHB_WANG_2016["source"],
        )
    for need in ("equilibrium_modulus", "branch_moduli", "branch_times"):
        if f"viscoelastic.{need}" not in v:
            raise InputError(f"missing entry viscoelastic.{need}")
    mods, times = v["viscoelastic.branch_moduli"], v["viscoelastic.branch_times"]
    if len(mods) != len(times):
        raise InputError("viscoelastic.branch_moduli and branch_times must have equal lengths")
    if min(mods + times + [v["viscoelastic.equilibrium_modulus"]]) <= 0:
        raise InputError("viscoelastic moduli and times must be > 0")
    return CaseViscoelastic(
        v.get("viscoelastic.equilibrium_model", model),
        v["viscoelastic.equilibrium_modulus"],
        tuple(zip(mods, times)),
        "case file",
    )
