"""Measured pressure–volume data files (paper §7, Fig. 12): CSV with units.

`read_pv_csv` reads the points that `analyses.fitting.fit_pv` fits, in SI units; each
column names its unit in brackets, read by pint (`quantities.quantity`).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..analyses.fitting import PVData
from ..errors import InputError
from ..io import read_text_input
from .quantities import quantity

#: The dimension (pint) and SI unit of each column.
_DIMENSIONS = {
    "volume": ("[length] ** 3", "m^3"),
    "pressure": ("[mass] / [length] / [time] ** 2", "Pa"),
    "voltage": ("[mass] * [length] ** 2 / [current] / [time] ** 3", "V"),
}


def read_pv_csv(path) -> PVData:
    """Measured p–v points (SI) from a CSV file: columns named volume, pressure and
    optionally voltage (or voltage_dc, as demembrane writes it), each with its unit in
    brackets, e.g. ``volume [ml],pressure [Pa],voltage [kV]``; the other columns of a
    file demembrane wrote (its output fields) are passed over.

    The file must be UTF-8 text (a byte-order mark, as spreadsheets write, is
    accepted) of at most 1 MB, every row as long as the header, volumes and
    pressures > 0 (the fit is on the relative pressure error) and voltages ≥ 0;
    anything else is an `InputError` naming the file and line."""
    path = Path(path)
    try:
        rows = list(csv.reader(read_text_input(path, str(path)).splitlines()))
    except csv.Error as exc:
        raise InputError(f"{path}: not a CSV table ({exc})") from None
    if len(rows) < 2:
        raise InputError(f"{path}: needs a header and at least one data row")
    cols, units = _columns(path, [h.strip() for h in rows[0]])
    factor = {
        k: quantity(f"{path.name} column {k}", f"1 {units[k]}", *_DIMENSIONS[k]) for k in cols
    }
    vals = _values(path, rows, cols, factor)
    vol = np.array(vals["volume"])
    if len(vol) == 0:
        raise InputError(f"{path}: needs at least one data row")
    if np.any(vol <= 0):
        raise InputError(f"{path}: volumes must be > 0")
    if np.any(np.array(vals["pressure"]) <= 0):
        raise InputError(
            f"{path}: pressures must be > 0 (the fit is on the relative pressure error)"
        )
    volt = np.array(vals.get("voltage", np.zeros(len(vol))))
    if np.any(volt < 0):
        raise InputError(f"{path}: voltages must be ≥ 0")
    return PVData(vol, np.array(vals["pressure"]), volt)


def _columns(path, header: list) -> tuple[dict, dict]:
    """({column name: index}, {column name: unit}) of the header row."""
    cols, units = {}, {}
    if len(set(h.partition("[")[0].strip().lower() for h in header)) < len(header):
        raise InputError(f"{path}: a column is named twice in the header")
    for i, h in enumerate(header):
        name, _, unit = h.partition("[")
        name = name.strip().lower()
        name = {"voltage_dc": "voltage"}.get(name, name)  # demembrane's own output
        if name not in ("volume", "pressure", "voltage"):
            if _output_field(name):
                continue  # another column of a demembrane output (e.g. fit's own)
            raise InputError(
                f"{path}: unknown column {h!r}; use volume [unit], "
                "pressure [unit] and optionally voltage [unit] (or voltage_dc [unit])"
            )
        if not unit.endswith("]"):
            raise InputError(
                f"{path}: column {name!r} needs its unit in brackets, "
                f"e.g. '{name} [{ {'volume': 'ml'}.get(name, 'Pa') }]'"
            )
        cols[name] = i
        units[name] = unit[:-1].strip()
    for need in ("volume", "pressure"):
        if need not in cols:
            raise InputError(f"{path}: missing column {need!r}")
    return cols, units


def _output_field(name: str) -> bool:
    """Whether `name` is a field of demembrane's own outputs (`output.fields`): such a
    column of a file the tool wrote is passed over; any other unknown name is refused,
    so that a misspelt voltage column is never silently dropped."""
    from ..output.fields import field, is_word

    if is_word(name) or name == "run_flags":
        return True
    try:
        field(name)
    except KeyError:
        return False
    return True


def _values(path, rows: list, cols: dict, factor: dict) -> dict:
    """{column name: values in SI} of the data rows (blank rows skipped)."""
    width = len(rows[0])
    vals = {k: [] for k in cols}
    for n, row in enumerate(rows[1:], start=2):
        if not any(c.strip() for c in row):
            continue
        if len(row) != width:
            raise InputError(f"{path}: line {n} has {len(row)} values; the header has {width}")
        for k, i in cols.items():
            try:
                v = float(row[i])
            except (ValueError, IndexError):
                raise InputError(f"{path}: line {n}: {k} is not a number") from None
            if not np.isfinite(v):
                raise InputError(f"{path}: line {n}: {k} must be finite")
            vals[k].append(v * factor[k])
    return vals


def write_pv_csv(data: PVData, path) -> None:
    """`data` as a CSV file that `read_pv_csv` reads (volume in ml, pressure in Pa, voltage
    in kV)."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["volume [ml]", "pressure [Pa]", "voltage [kV]"])
        for v, p, u in zip(data.volume, data.pressure, data.voltage):
            w.writerow([f"{v * 1e6:.8g}", f"{p:.8g}", f"{u / 1e3:.8g}"])
