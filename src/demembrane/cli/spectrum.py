"""The options of `demembrane modes` for the whole spectrum, checked before any work:
--harmonics, --mode with --animate, and --out (.nc, .csv, .json or .vtu); and the list
a run shows (`shown`: `--harmonics 0` alone is the paper's axisymmetric r–z list)."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import click
import numpy as np

from ..errors import InputError
from .options import checked_out_option

#: The --out types of `modes`: the results' data formats and the ParaView surface.
MODES_FORMATS = (".nc", ".csv", ".json", ".vtu")
#: The name of the n = 0 torsional family in --mode (`membrane.harmonics.TORSION`).
TORSION = "torsion"


def check_modes_out(path):
    """The --out path of `modes`: .vtu (meshio installed, a writable folder) or one of
    `io.FORMATS` (checked by `io.check_out_path`)."""
    if not path:
        return path
    p = Path(path)
    if p.suffix.lower() != ".vtu":
        from ..io import FORMATS, check_out_path

        if p.suffix.lower() not in FORMATS:
            raise InputError(f"--out must end in {', '.join(MODES_FORMATS)}, got {str(path)!r}")
        check_out_path(path)
        return path
    if p.is_dir():
        raise InputError(f"--out {path}: is a folder; name a file")
    if p.exists() and not p.is_file():
        raise InputError(f"--out {path}: not a regular file")
    folder = p.absolute().parent
    if not folder.is_dir() or not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"--out {path}: cannot write in the folder {str(folder)!r}")
    from ..plotting.vtu import require_meshio

    require_meshio()
    return path


def _valid_out(ctx, param, value):
    return check_modes_out(value)


#: --out of `modes`: the data formats and the ParaView surface.
modes_out_option = checked_out_option(
    _valid_out,
    "Write the result to .nc, .csv or .json (by extension), or .vtu: the revolved "
    "equilibrium surface with every mode as point data, for ParaView (needs meshio).",
)


def parse_mode(text, harmonics, count) -> tuple:
    """--mode "n,k" or "n,k,kind" as (n, k, kind), checked against the harmonics and the
    count asked for (one-line `InputError` naming --mode).  kind: out (out-of-plane, the
    default), in (in-plane) or torsion (the n = 0 torsional family)."""
    from ..analyses.mode_spectrum import GROUP_ALIASES, OUT_OF_PLANE, TORSIONAL

    parts = [p.strip() for p in str(text).split(",")]
    bad = InputError(
        "--mode must be n,k or n,k,kind with kind out (out-of-plane, the default), in "
        f"(in-plane) or torsion (n = 0), got {text!r}",
        parameter="mode",
    )
    if len(parts) not in (2, 3) or not all(p.isdigit() for p in parts[:2]):
        raise bad
    n, k = int(parts[0]), int(parts[1])
    family = GROUP_ALIASES.get(parts[2].lower()) if len(parts) == 3 else OUT_OF_PLANE
    if family is None or (family == TORSIONAL and n != 0):
        raise bad
    if n not in harmonics:
        raise InputError(
            f"--mode {text}: harmonic n = {n} is not in --harmonics ({span(harmonics)})",
            parameter="mode",
        )
    if not 1 <= k <= count:
        raise InputError(f"--mode {text}: k must be from 1 to --count ({count})", parameter="mode")
    return n, k, family


def span(ns) -> str:
    """Harmonic numbers as the text --harmonics takes ("a:b"), or a list."""
    ns = list(ns)
    if len(ns) == 1:
        return str(ns[0])
    return f"{ns[0]}:{ns[-1]}" if ns == list(range(ns[0], ns[-1] + 1)) else str(ns)


def check_animation(animate_path, mode_text, harmonics, count):
    """--animate and --mode, before any work: the file type and folder, and the mode
    (each needs the other).  Returns (n, k, family) or None."""
    if animate_path is None:
        if mode_text is not None:
            raise click.UsageError("--mode names the mode of --animate; give --animate FILE too")
        return None
    from ..plotting.animation import check_animation_path

    check_animation_path(animate_path, name="--animate")
    if mode_text is None:
        raise click.UsageError("--animate needs --mode n,k (e.g. --mode 1,1)")
    mode = parse_mode(mode_text, harmonics, count)
    if harmonics == (0,) and mode[2] == "torsional":
        raise InputError(
            "--mode 0,k,torsion: --harmonics 0 alone lists the paper's r–z modes; give a "
            "range (e.g. --harmonics 0:1) for the torsional ones",
            parameter="mode",
        )
    return mode


def shown(spectrum, harmonics):
    """The list a run shows, and whether the torsional modes were left out.

    `--harmonics 0` alone is the paper's axisymmetric list (eq 23): the n = 0 r–z modes,
    without the torsional ones (u_θ alone, absent from the paper's model).  Leaving them
    out, `complete_below` becomes at most the lowest of them, so that it stays true of
    the list shown."""
    if tuple(harmonics) != (0,):
        return spectrum, False
    keep = spectrum.family != TORSION
    lowest = spectrum.omega[~keep].min() if (~keep).any() else np.inf
    per_mode = [
        f.name
        for f in dataclasses.fields(spectrum)
        if isinstance(getattr(spectrum, f.name), np.ndarray)
        and len(getattr(spectrum, f.name)) == len(keep)
    ]
    cut = {name: getattr(spectrum, name)[keep] for name in per_mode}
    below = float(min(spectrum.complete_below, lowest))
    return dataclasses.replace(spectrum, complete_below=below, **cut), True
