"""Writing a command's results: JSON on stdout, numbers in text, --out files, --plot figures."""

from __future__ import annotations

import json
import logging

import click

from ..errors import InputError

#: The level of the messages a run prints by default and hides with -q: what it wrote
#: (e.g. "figure written to FILE"); between INFO (-v) and WARNING.
NOTICE = 25
logging.addLevelName(NOTICE, "NOTICE")
#: The logger of the command line (and of anything that logs under "demembrane").
log = logging.getLogger("demembrane")


class _EchoHandler(logging.Handler):
    """Log records on the current stderr (click's, so that a test runner captures them):
    a notice as its bare message, anything else as "LEVEL: message"."""

    def emit(self, record):
        message = record.getMessage()
        if record.levelno != NOTICE:
            message = f"{record.levelname.lower()}: {message}"
        click.echo(message, err=True)


_HANDLER = _EchoHandler()


def configure_logging(verbose: int = 0, quiet: bool = False) -> int:
    """Set the `demembrane` logger's level from -v (INFO), -vv (DEBUG) and -q (WARNING);
    by default NOTICE.  Returns the level."""
    if quiet:
        level = logging.WARNING
    else:
        level = {0: NOTICE, 1: logging.INFO}.get(verbose, logging.DEBUG)
    log.setLevel(level)
    log.propagate = False
    if _HANDLER not in log.handlers:
        log.addHandler(_HANDLER)
    return level


def echo_json(obj):
    from ..io import jsonable

    click.echo(json.dumps(jsonable(obj), indent=2, allow_nan=False))


def fmt(value: float, spec: str = ".6g") -> str:
    """`value` formatted by `spec`, never as a negative zero ("-0", "-0.0000000")."""
    text = format(value, spec)
    try:
        if "-" in text and float(text) == 0:
            return format(abs(value), spec)
    except ValueError:
        pass
    return text


def command_line() -> str:
    """The words of this run, ``demembrane …`` (quoted where needed)."""
    import shlex

    ctx = click.get_current_context(silent=True)
    obj = ctx.find_root().obj if ctx is not None else None
    args = obj.get("arguments", []) if isinstance(obj, dict) else []
    return shlex.join(["demembrane", *map(str, args)])


def emit(result, as_json: bool = False, out_path=None):
    """A command's `output.Result`: --out in the format of its extension (the files
    noted on stderr when a .csv has several tables), and with --json its JSON object
    on stdout.  Both carry the command line."""
    result.command_line = command_line()
    if out_path:
        from ..output import write

        files = write(result, out_path)
        if len(files) > 1:
            log.log(NOTICE, "tables written to %s", ", ".join(map(str, files)))
    if as_json:
        click.echo(json.dumps(result.to_json(), indent=2, allow_nan=False))


def check_out(out):
    if out:
        from ..io import check_out_path

        check_out_path(out)


def check_plot(path, option: str = "--plot"):
    """A figure path, checked before any computing: a format matplotlib writes (.png,
    .pdf, .svg), in an existing writable folder, and matplotlib installed."""
    if not path:
        return
    import os
    from pathlib import Path

    if not str(path).lower().endswith((".png", ".pdf", ".svg")):
        raise click.BadParameter("must end in .png, .pdf or .svg", param_hint=option)
    p = Path(path)
    folder = p.parent
    if p.is_dir():
        raise InputError(f"{option} {path}: is a folder; name a figure file")
    if not folder.is_dir():
        raise InputError(f"{option} {path}: the folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"{option} {path}: cannot write in the folder {str(folder)!r}")
    from ..plotting import require_matplotlib

    require_matplotlib(option)


def check_out_dir(path, option: str = "--out"):
    """A folder output (reproduce, analyze), checked before any computing."""
    from ..io import check_out_dir as check

    check(path, option)


def write_out(path: str, dataset=None, record: dict | None = None):
    """Write a result to .nc (netCDF via h5netcdf), .csv or .json by extension."""
    from ..io import write_result

    try:
        write_result(path, dataset, record)
    except OSError as exc:
        raise InputError(f"--out {path}: cannot write ({exc.strerror or exc})") from None


def save_figure(path: str, draw, dpi: int = 130):
    """Draw with `draw()` (returning an Axes) on the non-interactive backend and write the
    figure to `path`."""
    import matplotlib

    matplotlib.use("Agg")  # the CLI draws to files only
    import matplotlib.pyplot as plt

    fig = draw().figure
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def write_figure(path, draw, dpi: int = 130):
    """--plot: write the figure of `draw()` (an Axes, or an array of Axes of one figure) to
    `path` (checked before the work by `check_plot`), and note it on stderr ("figure
    written to PATH"; hidden by demembrane -q)."""
    if not path:
        return

    def first():
        axes = draw()
        if hasattr(axes, "figure"):
            return axes
        import numpy as np

        return np.ravel(axes)[0]

    try:
        save_figure(path, first, dpi=dpi)
    except OSError as exc:
        raise InputError(f"--plot {path}: cannot write ({exc.strerror or exc})") from None
    log.log(NOTICE, "figure written to %s", path)
