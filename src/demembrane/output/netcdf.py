"""A `Result` as a CF-style xarray Dataset, for .nc files that other tools read.

* Every numeric variable has ``units`` that pint and cf-xarray parse ("Pa", "m^3",
  "rad/s", "Hz"; "1" for a pure or a normalised number) and a ``long_name``.
* With scales, a variable is in SI and its normalised value stands beside it as
  ``<name>_normalised`` (``units = "1"``, ``normalised_by`` naming its scale, e.g.
  "mu*H/A"); without scales only the normalised one, under the plain name.
* Each table is a dimension (its `Table.dim`); a column whose name another table or a
  value also uses is prefixed by its table's name.  Scalar numbers are 0-d variables;
  words and flags global attributes.
* Global attributes: Conventions, schema, command, command_line, demembrane_version,
  units_system, case, the scales ``scale_radius`` … ``scale_density`` (SI, with
  ``scale_units``) and ``electrode_mass_ratio`` mₑ.
"""

from __future__ import annotations

import json

import numpy as np

from .fields import field as field_of
from .fields import is_word

SUFFIX = "_normalised"


def dataset(result):
    import xarray as xr

    ds = xr.Dataset()
    taken = _names_in_use(result)
    for tname, table in result.tables.items():
        dim = table.dim
        if dim not in table.columns:
            ds = ds.assign_coords({dim: (dim, np.arange(len(table)), {"long_name": dim})})
        for name, values in table.columns.items():
            if name == dim:  # the table's own numbering is its coordinate
                ds = ds.assign_coords({dim: (dim, np.asarray(values), _coord_attrs(name))})
                continue
            var = f"{tname}_{name}" if taken[name] > 1 else name
            ds = _put(ds, result, var, name, values, (dim,))
    for name, value in result.values.items():
        if is_word(name):
            ds.attrs[name] = _attr(value)
        else:
            var = f"value_{name}" if taken[name] > 1 else name
            ds = _put(ds, result, var, name, value, ())
    if result.extra is not None:
        ds = ds.merge(_extra(result))
    ds.attrs |= _globals(result)
    return ds


def _coord_attrs(name) -> dict:
    return {"units": "1", "long_name": field_of(name).long_name}


def _names_in_use(result) -> dict:
    """How many places (values, tables) use each field name."""
    from collections import Counter

    count = Counter(list(result.values))
    for t in result.tables.values():
        count.update(list(t.columns))
    return count


def _put(ds, result, var, name, values, dims):
    """Variable `var` of field `name` (SI and normalised, or normalised alone)."""
    if is_word(name):
        arr = np.asarray(["; ".join(v) if isinstance(v, (list, tuple)) else v for v in values])
        if arr.dtype.kind in "OU" or arr.size == 0:  # an empty column stays text
            arr = arr.astype(str)
        return ds.assign({var: (dims, arr, {"long_name": name.replace("_", " ")})})
    f = field_of(name)
    for out_name, v in result.expanded(name, values):
        attrs = {"units": result.unit(out_name), "long_name": field_of(out_name).long_name}
        key = var if out_name == name else var.replace(name, out_name, 1)
        if result.scales is None and result.normalised_by(out_name):
            attrs["normalised_by"] = result.normalised_by(out_name)
        ds = ds.assign({key: (dims, _array(v), attrs)})
    by = result.normalised_by(name)
    if result.scales is not None and by is not None:
        attrs = {"units": "1", "long_name": f"{f.long_name} (normalised)", "normalised_by": by}
        ds = ds.assign({var + SUFFIX: (dims, _array(_floats(values)), attrs)})
    return ds


def _floats(values):
    if isinstance(values, (list, tuple)):
        return [np.nan if v is None else v for v in values]
    return np.nan if values is None else values


def _array(v):
    arr = np.asarray(v)
    if arr.dtype == object:
        arr = np.asarray(_floats(list(arr.ravel())), dtype=float).reshape(arr.shape)
    return arr


def _extra(result):
    """The nc-only dataset, its declared normalised units made CF (SI with scales)."""
    from .. import present
    from ..scaling import si_unit

    ds = result.extra() if callable(result.extra) else result.extra
    if result.scales is not None:
        ds = present.to_si(ds, result.scales)
        for var in ds.variables.values():  # one attribute name in the whole file
            if present.NORMALISED in var.attrs:
                var.attrs["normalised_by"] = var.attrs.pop(present.NORMALISED)
    else:
        ds = ds.copy()
        for var in ds.variables.values():
            unit = var.attrs.get("units")
            if unit is not None and si_unit(unit) != unit:
                var.attrs |= {"units": "1", "normalised_by": unit}
    for name, var in ds.variables.items():
        var.attrs.setdefault("long_name", str(name).replace("_", " "))
    return ds


def _attr(value):
    """A netCDF attribute: a number or a string (a list or a truth value as JSON)."""
    if isinstance(value, (bool, np.bool_)) or value is None:
        return json.dumps(None if value is None else bool(value))
    if isinstance(value, (list, tuple, dict)):
        from ..io import jsonable

        return json.dumps(jsonable(value))
    return value


def _globals(result) -> dict:
    head = result.header()
    out = {
        "Conventions": "CF-1.10",
        "title": f"demembrane {result.command}",
        "schema": head["schema"],
        "command": head["command"],
        "command_line": head["command_line"] or "",
        "demembrane_version": head["version"],
        "units_system": head["units_system"],
        "case": head["case"] or "",
        "flags": "; ".join(result.flags),
        "notes": "; ".join(result.notes),
    }
    if result.scales is not None:
        from .. import present

        out |= present.scale_attrs(result.scales)
    if "electrode_mass" in result.values:
        out["electrode_mass_ratio"] = float(result.values["electrode_mass"])
    for key, value in result.stats.items():
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            out[f"stats_{key}"] = value
    return out
