"""Writing results as data: netCDF (xarray + h5netcdf), CSV or JSON, by extension."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import stat
import tempfile
from pathlib import Path

import numpy as np

from .errors import InputError

FORMATS = (".nc", ".csv", ".json")


def jsonable(obj):
    """A JSON-ready copy: arrays to lists, non-finite floats to None, −0.0 to 0.0."""
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        return float(obj) + 0.0 if np.isfinite(obj) else None  # + 0.0: no "-0.0" printed
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def _atomic_write(path: Path, write):
    """Write through a temporary file in the same folder, then rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def check_out_path(path) -> Path:
    """The --out path, if its extension is one we write (checked before any work)."""
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise InputError(f"--out must end in {', '.join(FORMATS)}, got {str(path)!r}")
    if path.is_dir():
        raise InputError(f"--out {path}: is a folder; name a file")
    if path.exists() and not path.is_file():
        raise InputError(f"--out {path}: not a regular file")
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"--out {path}: cannot write in {parent}")
    return path


#: The largest text input (case file, CSV data) read, in bytes.
MAX_INPUT_BYTES = 1_000_000


def read_text_input(path, what: str, limit: int = MAX_INPUT_BYTES) -> str:
    """The text of a small input file: a regular file of at most `limit` bytes, UTF-8
    (a byte-order mark is accepted).  `what` names the input in errors (e.g. "--case
    x.toml").  The file is checked with os.stat before it is opened, so a FIFO or a
    device (/dev/zero) is refused without blocking, and read with a size cap."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise InputError(f"{what}: cannot read ({exc.strerror or exc})") from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError(f"{what}: is a folder, not a file")
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{what}: not a regular file (a pipe or device is not accepted)")
    if st.st_size > limit:
        raise InputError(f"{what}: {st.st_size} bytes; inputs up to {limit} bytes are accepted")
    try:
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise InputError(f"{what}: cannot read ({exc.strerror or exc})") from None
    if len(data) > limit:
        raise InputError(f"{what}: more than {limit} bytes; inputs up to {limit} are accepted")
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise InputError(f"{what}: UTF-16 text; save it as UTF-8")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{what}: not UTF-8 text (byte {exc.start}); save it as UTF-8") from None
    if "\x00" in text:
        raise InputError(f"{what}: a binary file (NUL bytes), not text")
    return text


def check_out_dir(path, option: str = "--out") -> Path:
    """A folder output: a folder or a new name, whose nearest existing parent is a
    writable folder, and not the current folder or one that contains it (the folder
    is replaced as a whole when the run completes, see `atomic_folder`)."""
    path = Path(path)
    if str(path).strip() == "":
        raise InputError(f"{option} must name a folder")
    if path.exists() and not path.is_dir():
        raise InputError(f"{option} {path}: exists and is not a folder")
    here, target = Path.cwd().resolve(), path.resolve()
    if target == here or target in here.parents:
        raise InputError(
            f"{option} {path}: contains the current folder; name a new or a results folder"
        )
    parent = target.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{option} {path}: cannot write in {parent}")
    return path


@contextlib.contextmanager
def atomic_folder(path, option: str = "--out"):
    """Write a folder output as a whole: yields a temporary sibling folder; when the
    block completes, it is renamed to `path`.  A previous folder at `path` stays in
    place until then; the files in it that the new run did not write are carried
    over, then it is removed.  On any error (or a kill) the previous folder is left
    as it was, and the temporary one is removed (or, after a kill, left as a hidden
    ``.name.tmp-*`` sibling)."""
    path = check_out_dir(path, option)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.tmp-"))
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    os.chmod(tmp, 0o777 & ~_umask())
    if not path.exists():
        os.replace(tmp, path)
        return
    old = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.old-"))
    os.replace(path, old / path.name)
    os.replace(tmp, path)
    for entry in (old / path.name).iterdir():
        if not (path / entry.name).exists():
            os.replace(entry, path / entry.name)
    shutil.rmtree(old, ignore_errors=True)


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def dataset_from_record(record: dict):
    """An xarray Dataset from a flat result record: equal-length lists become variables
    over one dimension `point`, scalars and strings become attributes."""
    import xarray as xr

    record = _flatten(record)
    lists = {
        k: v
        for k, v in record.items()
        if isinstance(v, (list, tuple, np.ndarray))
        and len(v)
        and not isinstance(v[0], (dict, list, tuple))
    }
    n = max((len(v) for v in lists.values()), default=0)
    data = {}
    for k, v in lists.items():
        if len(v) == n:
            arr = np.array([np.nan if x is None else x for x in v])
            data[k] = ("point", arr.astype(str) if arr.dtype.kind in "OU" else arr)
    units = record.get("units", {}) if isinstance(record.get("units"), dict) else {}
    ds = xr.Dataset(data, coords={"point": np.arange(n)} if n else {})
    for k in ds.data_vars:
        if k in units:
            ds[k].attrs["units"] = units[k]
    for k, v in record.items():
        if k not in data and isinstance(v, (int, float, str, bool, np.number)):
            ds.attrs[k] = v
    return ds


def _flatten(record: dict, prefix: str = "") -> dict:
    """Nested tables become prefixed keys ("maximum" → "maximum_pressure", …), so that
    nothing is dropped.  Flags (a key "flags" or "*_flags"): one state's list of
    sentences becomes one string joined by '; '; a list of such lists (one per point)
    becomes one string per point."""
    out = {}
    for k, v in record.items():
        key = f"{prefix}{k}"
        if k == "units" and not prefix:
            out[k] = v
        elif isinstance(v, dict):
            out |= _flatten(v, f"{key}_")
        elif (k == "flags" or k.endswith("_flags")) and isinstance(v, (list, tuple)):
            if all(isinstance(f, str) for f in v):
                out[key] = "; ".join(v)
            else:
                out[key] = ["; ".join(f) if isinstance(f, (list, tuple)) else f for f in v]
        else:
            out[key] = v
    return out


def write_result(path, dataset=None, record: dict | None = None):
    """Write a result by the file's extension.

    .json: the record (or the dataset as a dict); .nc: the dataset with units in
    attributes (netCDF4 via h5netcdf); .csv: the dataset's variables as a table.
    Without a dataset, one is made from the record (`dataset_from_record`).  The
    file is written to a temporary name and renamed, so it is never half written.
    """
    path = check_out_path(path)
    ext = path.suffix.lower()
    if ext == ".json":
        rec = record if record is not None else dataset.to_dict()

        def w(tmp):
            Path(tmp).write_text(json.dumps(jsonable(rec), indent=2))

        _atomic_write(path, w)
        return
    ds = dataset if dataset is not None else dataset_from_record(record or {})
    if ext == ".nc":
        ds = cf_units(_clean_attrs(ds))
        _atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf"))
    else:
        df = _table(ds)
        floats = df.select_dtypes("float").columns
        df[floats] = df[floats] + 0.0  # no "-0.0" in the table
        _atomic_write(path, lambda tmp: df.to_csv(tmp, index=bool(ds.sizes)))


def _table(ds):
    """The CSV table of a dataset: its variables over its dimension(s); a dataset of
    attributes only (one state, e.g. a critical point) is one row of them.  The state
    flags (attribute `flags`, a list of sentences) become a column `flags`, joined
    by '; ' (empty when none), on every row."""
    import pandas as pd

    if ds.sizes:
        df = ds.to_dataframe()
    else:
        df = pd.DataFrame([{k: _cell(v) for k, v in ds.attrs.items() if k != "flags"}])
    flags = ds.attrs.get("flags")
    if flags is not None and "flags" not in df.columns:
        df["flags"] = flags if isinstance(flags, str) else "; ".join(map(str, flags))
    return df


def _cell(v):
    return json.dumps(jsonable(v)) if isinstance(v, (dict, list, tuple)) else v


def cf_units(ds):
    """`ds` with units that pint and CF tools read: a normalised unit ("A", "mu*H/A" …,
    which pint would take for amperes) becomes ``units = "1"`` with ``normalised_by``
    naming it; every variable gets a ``long_name`` (its name in words) if it has none."""
    from .scaling import NORMALISED_UNITS, si_unit

    ds = ds.copy()
    for name, var in ds.variables.items():
        unit = var.attrs.get("units")
        if unit in NORMALISED_UNITS and si_unit(unit) != unit:
            var.attrs["units"] = "1"
            var.attrs["normalised_by"] = unit
        var.attrs.setdefault("long_name", str(name).replace("_", " "))
    return ds


def _clean_attrs(ds):
    """netCDF attributes must be numbers or strings."""
    ds = ds.copy()
    for obj in [ds, *ds.variables.values()]:
        for k, v in list(obj.attrs.items()):
            if isinstance(v, (bool, np.bool_)) or v is None:
                obj.attrs[k] = str(v)
            elif isinstance(v, (dict, list, tuple)):
                obj.attrs[k] = json.dumps(jsonable(v))
    return ds
