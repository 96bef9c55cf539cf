"""Presentation: a result in SI units, or left normalised, driven by its declared units.

Every result's ``to_xarray()`` declares the unit of each variable and coordinate in
``attrs["units"]`` — a normalised unit such as ``"A"``, ``"mu*H/A"`` or
``"sqrt(mu/rho)/A"`` (docs/model.md), or an SI unit for measured data.  `to_si` rescales
each of them with a case's `Scales` (the unit table and all arithmetic are in
`demembrane.scaling`); `to_normalised` undoes it.  `si` converts one number or array the
same way, for text output, optionally into a display unit (mm, ml, kV, Hz), and
`record_to_si` the named numbers of a result's record (``to_dict()``) by `QUANTITY_UNITS`.

Variables without a ``units`` attribute (flags, counts, classes) and the dataset's own
attributes are left as they are.
"""

from __future__ import annotations

from .scaling import SCALES, Scales, si_unit

#: The normalised unit of the quantities that results' records (``to_dict()``) name.
QUANTITY_UNITS = {
    "pressure": "mu*H/A",
    "voltage": "H*sqrt(mu/epsilon)",
    "ac": "H*sqrt(mu/epsilon)",
    "volume": "A^3",
    "apex_height": "A",
    "amplitude": "A",
    "omega": "sqrt(mu/rho)/A",
    "t": "A*sqrt(rho/mu)",
    "dt": "A*sqrt(rho/mu)",
}

#: The attribute that keeps a converted variable's normalised unit (for `to_normalised`).
NORMALISED = "normalised_units"


def si(value, unit: str, scales: Scales, to: str | None = None):
    """`value` declared in the normalised `unit`, in SI or in the display unit `to`.

    A float for a scalar, an array for an array, e.g. ``si(eq.apex_height, "A", s, "mm")``.
    """
    out = scales.to_si(value, unit, to)
    return float(out) if out.ndim == 0 else out


def quantity(name: str, value, scales: Scales | None, to: str | None = None):
    """`si` of the quantity `name` of `QUANTITY_UNITS`, e.g. ``quantity("omega", w, s,
    "Hz")``; with `scales` None, `value` as it is (normalised)."""
    return value if scales is None else si(value, QUANTITY_UNITS[name], scales, to)


def normalised(value, unit: str, scales: Scales, given: str | None = None):
    """`value` in SI (or the display unit `given`) in the normalised `unit` (the inverse
    of `si`), e.g. ``normalised(60.0, "mu*H/A", s)`` is P of 60 Pa."""
    out = scales.from_si(value, unit, given)
    return float(out) if out.ndim == 0 else out


def record_to_si(record: dict, scales: Scales | None, keys=None, units=None) -> dict:
    """A copy of `record` with its entries `keys` (default: every entry that `units` names)
    in SI by `units` (name → normalised unit, default `QUANTITY_UNITS`): numbers and lists
    of them (None entries stay None).  With `scales` None the copy is left normalised."""
    units = QUANTITY_UNITS if units is None else units
    out = dict(record)
    if scales is None:
        return out
    for key in units if keys is None else keys:
        if key in out and out[key] is not None:
            out[key] = _convert(out[key], units[key], scales)
    return out


def _convert(value, unit, scales):
    if isinstance(value, (list, tuple)):
        return [None if v is None else _convert(v, unit, scales) for v in value]
    return si(value, unit, scales)


def si_units_of(keys, units: dict | None = None) -> dict[str, str]:
    """The SI unit of each of `keys` by `units` (default `QUANTITY_UNITS`), for the
    ``units`` map of a record."""
    units = QUANTITY_UNITS if units is None else units
    return {k: si_unit(units[k]) for k in keys}


def units_of(ds) -> dict[str, str]:
    """The declared unit of each variable and coordinate of `ds` that has one."""
    return {str(k): v.attrs["units"] for k, v in ds.variables.items() if "units" in v.attrs}


def si_units(ds) -> dict[str, str]:
    """The SI unit of each variable and coordinate of `ds` that declares a unit."""
    return {k: si_unit(u) for k, u in units_of(ds).items()}


def to_si(ds, scales: Scales):
    """A copy of the dataset `ds` with every variable and coordinate that declares a
    normalised unit in SI; its ``units`` attribute is then the SI unit and
    ``normalised_units`` the unit it had.  An unknown unit is a `KeyError`."""
    out = ds.copy()
    for name, unit in units_of(ds).items():
        var = ds.variables[name]
        attrs = dict(var.attrs, units=si_unit(unit))
        if si_unit(unit) != unit:
            attrs[NORMALISED] = unit
        out = _replace(out, name, scales.to_si(var.values, unit), attrs)
    return out


def to_normalised(ds, scales: Scales):
    """The inverse of `to_si`: variables with a ``normalised_units`` attribute back in it."""
    out = ds.copy()
    for name, var in ds.variables.items():
        unit = var.attrs.get(NORMALISED)
        if unit is None:
            continue
        attrs = {k: v for k, v in var.attrs.items() if k != NORMALISED} | {"units": unit}
        out = _replace(out, str(name), scales.from_si(var.values, unit), attrs)
    return out


def present(ds, scales: Scales | None = None):
    """`ds` in SI with `scales` (a case's), or as it is (normalised) without."""
    return ds if scales is None else to_si(ds, scales)


def _replace(ds, name: str, values, attrs: dict):
    var = ds.variables[name]
    new = var.copy(data=values)
    new.attrs = attrs
    if name in ds.coords:
        return ds.assign_coords({name: new})
    return ds.assign({name: new})


def scale_attrs(scales: Scales) -> dict:
    """The scales as netCDF global attributes: ``scale_radius`` … ``scale_density`` (SI)
    and ``scale_units`` naming their units."""
    out = {f"scale_{k}": float(getattr(scales, a)) for k, (a, _) in SCALES.items()}
    return out | {"scale_units": ", ".join(f"{k}: {u}" for k, (_, u) in SCALES.items())}


def with_normalised(ds, scales: Scales):
    """`ds` for a file of an SI run, as the commands write it: every variable and
    coordinate that declares a normalised unit in SI under its own name, and its
    normalised value beside it as ``<name>_normalised`` (``units = "1"``,
    ``normalised_by`` naming the unit); the scales as global attributes."""
    out = to_si(ds, scales)
    for name, unit in units_of(ds).items():
        if si_unit(unit) == unit:
            continue
        var = ds.variables[name]
        long_name = var.attrs.get("long_name", name.replace("_", " "))
        attrs = {k: v for k, v in var.attrs.items() if k != "units"}
        attrs |= {"units": "1", "normalised_by": unit, "long_name": f"{long_name} (normalised)"}
        beside = var.copy(data=var.values)
        beside.attrs = attrs
        if name in ds.coords:
            out = out.assign_coords({f"{name}_normalised": beside})
        else:
            out = out.assign({f"{name}_normalised": beside})
        out.variables[name].attrs.pop(NORMALISED, None)
    out.attrs |= scale_attrs(scales)
    return out
