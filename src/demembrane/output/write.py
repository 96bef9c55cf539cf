"""Writing a `Result` by the file's extension: .json, .csv (one file per table) or .nc."""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import InputError


def write(result, path) -> list[Path]:
    """Write `result` to `path` (.json: `to_json`; .nc: `to_xarray` via h5netcdf; .csv:
    `csv_tables`, the main table at `path` and each other beside it).  Every file is
    written to a temporary name and renamed.  Returns the files written."""
    from ..io import _atomic_write, check_out_path

    path = check_out_path(path)
    ext = path.suffix.lower()
    try:
        if ext == ".json":
            text = json.dumps(result.to_json(), indent=2, allow_nan=False)
            _atomic_write(path, lambda tmp: Path(tmp).write_text(text))
            return [path]
        if ext == ".nc":
            ds = result.to_xarray()
            _atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf"))
            return [path]
        from .tables import csv_paths

        tables = result.csv_tables()
        paths = csv_paths(path, list(tables))
        for name, df in tables.items():
            _atomic_write(paths[name], lambda tmp, df=df: df.to_csv(tmp, index=False))
        return list(paths.values())
    except OSError as exc:
        raise InputError(f"--out {path}: cannot write ({exc.strerror or exc})") from None
