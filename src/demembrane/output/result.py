"""One command's output: its scalar values and tables, in one layout for every command.

A `Result` holds normalised numbers (docs/model.md) named by `output.fields`, and the
run's `Scales` when it has them (a case, a preset or the scale flags).  From it come

* `to_json` — the ``"schema": "demembrane/1"`` object (``output/schema.json``): the
  values, each table as columns of arrays, the ``units`` of every field, the scales;
* `to_xarray` — a CF-style dataset (``units`` that pint and cf-xarray read, ``long_name``,
  the scales, version and command line as global attributes, SI variables beside their
  normalised ones);
* `csv_tables` — one tidy table per file, headers ``name [unit]``.

With scales every number is in SI (an angular frequency also in Hz); without, it stays
normalised (``units`` "1", and ``normalised_by`` names its scale).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..scaling import NORMALISED_UNITS, Scales, si_unit
from .fields import SCALES, SCHEMA_ID, hz_name, is_word
from .fields import field as field_of


@dataclass
class Table:
    """Rows of one kind: `dim` names a row (the netCDF dimension: "mode", "node",
    "point", …); `columns` are equal-length sequences of numbers (normalised) or words."""

    dim: str
    columns: dict

    def __post_init__(self):
        lengths = {k: len(v) for k, v in self.columns.items()}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"table over {self.dim!r}: columns of unequal length {lengths}")

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()), ()))


@dataclass
class Result:
    """command : the command's name ("modes").  scales : the run's `Scales` (None:
    normalised).  case : the case's name (None without).  values : scalars and short
    lists of words by field name.  tables : `Table` by name, the first the main one.
    flags : sentences on the trust of the result (loss of tension, breakdown, …).
    notes : other sentences.  stats : timings and sizes (``elapsed_s`` …).
    extra : an xarray Dataset written to .nc only (e.g. mode shapes; normalised units
    declared in ``attrs["units"]``), or a function that makes it (called only for .nc,
    so a run without one never imports xarray).  command_line : the words of the command."""

    command: str
    scales: Scales | None = None
    case: str | None = None
    values: dict = field(default_factory=dict)
    tables: dict = field(default_factory=dict)
    flags: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    stats: dict = field(default_factory=dict)
    extra: object = None
    command_line: str | None = None

    # -- one number in the run's units --------------------------------------
    def convert(self, name: str, value):
        """`value` of field `name` in this run's units: SI with scales (a normalised unit
        times its scale), else as it is."""
        unit = field_of(name).unit
        if self.scales is None or unit not in NORMALISED_UNITS:
            return value
        arr = np.asarray(value, dtype=float)
        return self.scales.to_si(arr, unit)

    def unit(self, name: str) -> str:
        """The units string of field `name` in this run: SI with scales; "1" for a
        normalised quantity without (see `normalised_by`)."""
        unit = field_of(name).unit
        if unit not in NORMALISED_UNITS:
            return unit  # SI in every run (Hz, rad)
        return si_unit(unit) if self.scales is not None else "1"

    def normalised_by(self, name: str) -> str | None:
        """The scale a normalised field is measured in (e.g. "mu*H/A"); None for a pure
        number or an SI field."""
        unit = field_of(name).unit
        return unit if unit in NORMALISED_UNITS and unit != "1" else None

    def expanded(self, name: str, value):
        """[(name, value in this run's units)] of one field, with its value in Hz beside
        an angular frequency when the run has scales."""
        if is_word(name):
            return [(name, value)]
        unit = field_of(name).unit
        if self.scales is not None and unit in NORMALISED_UNITS and unit != "1":
            out = [(name, _none_to_nan(self.convert(name, _as_float(value))))]
        else:
            out = [(name, _plain(value))]
        hz = hz_name(name)
        if hz is not None and self.scales is not None:
            out.append((hz, _none_to_nan(np.asarray(out[0][1]) / (2 * np.pi))))
        return out

    def field_names(self) -> list[str]:
        """Every numeric field of the output, in its order (values, then tables)."""
        names = []
        for name, v in self.values.items():
            names += [n for n, _ in self.expanded(name, v) if not is_word(n)]
        for t in self.tables.values():
            for name, v in t.columns.items():
                names += [n for n, _ in self.expanded(name, v) if not is_word(n)]
        return list(dict.fromkeys(names))

    def scales_record(self) -> dict | None:
        if self.scales is None:
            return None
        out = {k: float(getattr(self.scales, a)) for k, (a, _) in SCALES.items()}
        return out | {"units": {k: u for k, (_, u) in SCALES.items()}}

    def header(self) -> dict:
        from .. import __version__

        return {
            "schema": SCHEMA_ID,
            "command": self.command,
            "version": __version__,
            "command_line": self.command_line,
            "units_system": "SI" if self.scales is not None else "normalised",
            "case": self.case,
            "scales": self.scales_record(),
        }

    # -- the formats -----------------------------------------------------------
    def to_json(self) -> dict:
        """The JSON object of the schema ``demembrane/1`` (JSON-ready: `io.jsonable`)."""
        from ..io import jsonable

        out = self.header()
        for name, v in self.values.items():
            out |= dict(self.expanded(name, v))
        for tname, t in self.tables.items():
            cols = {}
            for name, v in t.columns.items():
                cols |= dict(self.expanded(name, v))
            out[tname] = cols
        names = self.field_names()
        out["units"] = {n: self.unit(n) for n in names}
        if self.scales is None:
            by = {n: self.normalised_by(n) for n in names}
            out["normalised_by"] = {n: u for n, u in by.items() if u is not None}
        out |= {"flags": list(self.flags), "notes": list(self.notes), "stats": dict(self.stats)}
        return jsonable(out)

    def to_xarray(self):
        """The CF-style dataset (see `output.netcdf`)."""
        from .netcdf import dataset

        return dataset(self)

    def csv_tables(self) -> dict:
        """{table name: pandas DataFrame}, the main table first (see `output.tables`)."""
        from .tables import csv_tables

        return csv_tables(self)


def _as_float(value):
    if isinstance(value, (list, tuple)):
        return np.array([np.nan if v is None else v for v in value], dtype=float)
    return np.nan if value is None else value


def _none_to_nan(value):
    arr = np.asarray(value, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


def _plain(value):
    """A number as it is (None stays None); a list as an array (integers stay integers,
    None becomes NaN)."""
    if isinstance(value, (list, tuple, np.ndarray)):
        arr = np.asarray(value)
        if arr.dtype == object:
            arr = np.array([np.nan if v is None else v for v in value], dtype=float)
        return arr
    return value
