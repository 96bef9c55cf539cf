"""A `Result` as CSV: one tidy table per file, headers ``name [unit]``.

The main table (the result's first) carries the result's scalar values as constant
columns and its flags (joined by "; ") on every row (as ``run_flags`` when the table has
flags per row of its own), so the file stands alone; each
further table goes to a file of its own, ``<stem>.<table>.csv``.  A result of values
only is one row.  Headers give the run's unit: SI with scales, the normalised unit
without, marked so that no unit parser takes it for SI (``pressure [normalised: mu*H/A]``,
never ``[A]``, which reads as ampere); a pure number or a word has none.  `fit` reads
the same form (``volume [ml]``).
"""

from __future__ import annotations

from ..errors import InputError
from .fields import is_word


def header(result, name: str) -> str:
    """``name [unit]`` in this run's units (no bracket for a pure number or a word)."""
    if is_word(name):
        return name
    unit = result.unit(name)
    if result.scales is None and result.normalised_by(name):
        # not "[A]" (ampere to a unit parser) but a form no parser takes for SI
        unit = f"normalised: {result.normalised_by(name)}"
    return name if unit == "1" else f"{name} [{unit}]"


def _columns(result, columns: dict) -> dict:
    out = {}
    for name, values in columns.items():
        for out_name, v in result.expanded(name, values):
            if is_word(out_name):
                v = ["; ".join(x) if isinstance(x, (list, tuple)) else x for x in v]
            out[header(result, out_name)] = v
    return out


def csv_tables(result) -> dict:
    """{table name: DataFrame}, the main table first (see the module)."""
    import pandas as pd

    scalars = {}
    for name, value in result.values.items():
        for out_name, v in result.expanded(name, value):
            if isinstance(v, (list, tuple, dict)):
                import json

                from ..io import jsonable

                v = json.dumps(jsonable(v))
            scalars[header(result, out_name)] = v
    flags = "; ".join(result.flags)
    tables = {}
    if not result.tables:
        if not scalars:
            raise InputError(f"--out .csv: {result.command} has no table to write; use .json")
        tables["result"] = pd.DataFrame([scalars | {"flags": flags}])
    for i, (tname, table) in enumerate(result.tables.items()):
        df = pd.DataFrame(_columns(result, table.columns))
        if i == 0:
            for key, v in scalars.items():
                if key not in df.columns:
                    df[key] = [v] * len(df)
            # the run's flags on every row; a table with flags per row keeps them
            df["run_flags" if "flags" in df.columns else "flags"] = flags
        tables[tname] = df
    for df in tables.values():
        floats = df.select_dtypes("float").columns
        df[floats] = df[floats] + 0.0  # no "-0.0" in the table
    return tables


def csv_paths(path, names) -> dict:
    """{table name: file}: the main table at `path`, the others beside it."""
    from pathlib import Path

    path = Path(path)
    out = {}
    for i, name in enumerate(names):
        out[name] = path if i == 0 else path.with_name(f"{path.stem}.{name}{path.suffix}")
    return out
