"""The membrane's scales from flags: --modulus, --thickness, --radius (or --ring-radius),
--density and --permittivity, in place of a --case.

Given together they make a case of their own (named "command line"): the same entries
a case file holds, built and checked by `cases.case_from_entries`, with the command's
--prestretch, --material and --electrode-mass.  Then a load flag takes a quantity with
a unit (``--pressure "80 Pa"``) and the outputs are in SI, exactly as with ``--case``.
"""

from __future__ import annotations

import click

from ..errors import InputError

#: flag parameter → (case entry it sets, help).
SCALE_FLAGS = {
    "modulus": ("material.shear_modulus", "Shear modulus μ, e.g. 25.1kPa."),
    "thickness": ("membrane.thickness", "Undeformed thickness H, e.g. 0.5mm."),
    "radius": ("membrane.undeformed_radius", "Undeformed radius A, e.g. 14.8mm."),
    "ring_radius": ("membrane.ring_radius", "Ring radius a = λ0·A (in place of --radius)."),
    "density": ("membrane.density", "Density ρ of the elastomer, e.g. 960kg/m3."),
    "permittivity": (
        "material.relative_permittivity",
        "Relative permittivity εr (e.g. 4.55), or ε with a unit (e.g. 4.03e-11 F/m).",
    ),
}

#: The scale flags a case from flags needs (one of the radii).
REQUIRED = ("modulus", "thickness", "radius", "density", "permittivity")

#: The name of the case the scale flags make.
NAME = "command line"


def scale_options(f):
    """Add the scale flags (text values: quantities; read by `case_from_flags`)."""
    for name in reversed(list(SCALE_FLAGS)):
        flag = "--" + name.replace("_", "-")
        f = click.option(flag, name, default=None, metavar="QUANTITY", help=SCALE_FLAGS[name][1])(f)
    return f


def given_scales(kw: dict) -> dict:
    """The scale flags given, popped from the command's keywords `kw`."""
    out = {}
    for name in SCALE_FLAGS:
        value = kw.pop(name, None)
        if value is not None:
            out[name] = value
    return out


def check_with_case(scales: dict):
    """Scale flags beside a --case: refused (the case gives them; --set changes them)."""
    if scales:
        name = next(iter(scales))
        entry = SCALE_FLAGS[name][0]
        raise click.UsageError(
            f"--{name.replace('_', '-')} cannot be combined with --case (the case gives "
            f"the scales); use --set {entry}=VALUE"
        )


def case_from_flags(scales: dict, prestretch, material, electrode_mass):
    """The case the scale flags make, or None when none is given; a one-line error
    names the missing ones."""
    if not scales:
        return None
    have = set(scales) | ({"radius"} if "ring_radius" in scales else set())
    missing = [n for n in REQUIRED if n not in have]
    if missing:
        listed = ", ".join("--" + m for m in missing)
        raise InputError(
            f"the scale flags need all of --modulus, --thickness, --radius (or "
            f"--ring-radius), --density and --permittivity; missing {listed} (or give --case)"
        )
    if "radius" in scales and "ring_radius" in scales:
        raise InputError("give one of --radius (undeformed, A) and --ring-radius (a = λ0·A)")
    entries = {"membrane": {}, "material": {}}
    for name, value in scales.items():
        section, key = SCALE_FLAGS[name][0].split(".")
        entries[section][key] = _permittivity(value) if name == "permittivity" else value
    entries["membrane"]["prestretch"] = _prestretch(prestretch, "ring_radius" in scales)
    entries["membrane"] |= _electrode_mass(electrode_mass)
    entries["material"] |= _material(material)
    from ..cases import case_from_entries

    try:
        return case_from_entries(NAME, entries)
    except InputError as exc:
        raise InputError(_in_flags(str(exc))) from None


def _permittivity(value):
    """εr: a bare number, or ε with a unit (F/m) divided by ε0."""
    from ..cases.quantities import quantity
    from ..scaling import EPSILON_0
    from .quantities import has_unit

    if not has_unit(value):
        return value
    return quantity("--permittivity", value, "a permittivity", "F/m") / EPSILON_0


def _prestretch(value, ring: bool) -> float:
    """The case's λ0: the command's --prestretch, one value (a list of them needs the
    undeformed radius, which the list leaves fixed)."""
    from .values import parse_values

    values = parse_values("prestretch", value)
    if len(values) > 1 and ring:
        raise InputError(
            "--ring-radius with a list of --prestretch values: give --radius (the undeformed "
            "radius A, held fixed while λ0 varies) instead"
        )
    return values[0]


def _electrode_mass(value) -> dict:
    """mₑ as a ratio (a bare number), or a mass per area with a unit (e.g. 20 g/m^2)."""
    from .quantities import has_unit

    if value is None:
        return {}
    if has_unit(value):
        return {"electrode_mass_per_area": value}
    return {"electrode_mass_ratio": float(value)}


def _material(text) -> dict:
    """[material] entries of a built-in --material name[:key=value]."""
    from ..cases import MODEL_PARAMS, MODELS

    name, _, params = str(text or "neo-hookean").partition(":")
    name = name.strip().lower()
    if name not in MODELS:
        raise InputError(
            f"--material {text!r}: with scale flags a built-in model is needed "
            f"({', '.join(MODELS)}, e.g. gent:jm=97.2)"
        )
    out = {"model": name}
    for item in filter(None, (p.strip() for p in params.split(","))):
        key, eq, value = item.partition("=")
        if not eq or key.strip() != MODEL_PARAMS.get(name):
            raise InputError(
                f"--material {text!r}: {name} takes {MODEL_PARAMS.get(name, 'no parameters')}"
            )
        out[key.strip()] = value.strip()
    return out


def _in_flags(message: str) -> str:
    """A case builder's message in the words of the flags (material.shear_modulus →
    --modulus)."""
    for name, (entry, _) in SCALE_FLAGS.items():
        message = message.replace(entry, "--" + name.replace("_", "-"))
    for entry, flag in (
        ("membrane.prestretch", "--prestretch"),
        ("membrane.electrode_mass_per_area", "--electrode-mass"),
        ("membrane.electrode_mass_ratio", "--electrode-mass"),
        ("membrane.electrode_mass", "--electrode-mass"),
        ("membrane radius", "--radius (or --ring-radius)"),
        ("an absolute permittivity goes with its unit", "--permittivity takes ε with its unit"),
    ):
        message = message.replace(entry, flag)
    return message
