"""The acoustic command: SPL, harmonics and THD of a case's loudspeaker output (paper §6)."""

from __future__ import annotations

import click
import numpy as np

from ..errors import InputError
from .app import main
from .options import json_flag, quiet_option
from .outputs import check_plot, echo_json, write_out

#: The most frequencies of --frequency.
MAX_COUNT = 20000


def parse_frequencies(text: str) -> np.ndarray:
    """--frequency: one value, a comma list, or start:stop:count (log-spaced), each a
    quantity of frequency (a bare number is Hz); every value must be > 0."""
    from ..cases.quantities import quantity

    text = str(text).strip()

    def hz(part):
        v = quantity("--frequency", part.strip(), "1 / [time]", "Hz")
        if not v > 0:
            raise InputError(f"--frequency must be > 0 Hz, got {part.strip()!r}")
        return v

    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise InputError(f"--frequency takes start:stop:count, got {text!r}")
        lo, hi = hz(parts[0]), hz(parts[1])
        try:
            n = int(parts[2])
        except ValueError:
            raise InputError(f"--frequency count must be an integer, got {parts[2]!r}") from None
        if not 1 <= n <= MAX_COUNT:
            raise InputError(f"--frequency count must be in 1…{MAX_COUNT}, got {n}")
        if not hi > lo and n > 1:
            raise InputError(f"--frequency stop must exceed start, got {text!r}")
        return np.geomspace(lo, hi, n)
    return np.array([hz(p) for p in text.split(",") if p.strip()] or [hz(text)])


def _distance(text):
    from ..cases.quantities import quantity

    if text is None:
        return None
    d = quantity("--distance", text, "[length]", "m")
    if not d > 0:
        raise InputError(f"--distance must be > 0 m, got {text!r}")
    return d


@main.command()
@click.argument("case_spec", metavar="CASE")
@click.option(
    "--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override one entry of the case."
)
@click.option(
    "--frequency",
    "frequency_text",
    required=True,
    help="Signal (AC) frequencies: one value, a list a,b,c or start:stop:count, log-spaced "
    "(e.g. 20Hz:5kHz:200; a bare number is Hz).",
)
@click.option(
    "--distance", default=None, help="Listening distance on the axis (default the case's, or 1 m)."
)
@click.option(
    "--model",
    default="infinite_baffle",
    show_default=True,
    help="Radiation model: infinite_baffle (Rayleigh integral) or monopole.",
)
@click.option("--harmonics", type=int, default=10, show_default=True, help="Harmonics k = 1…K.")
@click.option("--workers", type=int, default=None, help="Local processes (default every core).")
@click.option(
    "--out",
    "out_path",
    default=None,
    help="A file (.nc, .csv, .json) for the dataset, or a folder for the report "
    "(report.md/.html, acoustic.png, acoustic.nc, summary.json).",
)
@click.option("--plot", "plot_path", default=None, help="Write the SPL/THD/harmonics figure.")
@json_flag
@quiet_option
def acoustic(case_spec, sets, frequency_text, distance, model, harmonics, workers, out_path,
             plot_path, as_json, quiet):  # fmt: skip
    """Loudspeaker output of CASE (a case file or a preset): on-axis SPL, THD and harmonics.

    At each signal frequency the periodic steady state (shooting with viscous damping,
    settled time integration with viscoelastic branches) gives the volume velocity and the
    on-axis pressure at the listening distance, harmonic by harmonic.  With no DC voltage
    the excitation is at twice the signal frequency (eq 25): the report says so.
    """
    from ..analyses.acoustic import RADIATION_MODELS
    from ..analyses.acoustic_response import acoustic_response
    from ..cases import load_case

    if model not in RADIATION_MODELS:
        raise InputError(f"--model must be one of {', '.join(RADIATION_MODELS)}, got {model!r}")
    freqs = parse_frequencies(frequency_text)
    d = _distance(distance)
    if plot_path:
        check_plot(plot_path)
    folder = _out_kind(out_path)
    case = load_case(case_spec, sets)
    res = acoustic_response(
        case, freqs, d, model, harmonics, workers=workers, progress=not quiet and not as_json
    )
    _outputs(res, case, out_path, folder, plot_path)
    if as_json:
        echo_json(res.to_dict())
        return
    _echo(res)


def _out_kind(out_path) -> bool:
    """True when --out is a folder (no .nc/.csv/.json suffix), checked before the work."""
    from pathlib import Path

    from ..io import check_out_dir, check_out_path

    if not out_path:
        return False
    if Path(out_path).suffix.lower() in (".nc", ".csv", ".json"):
        check_out_path(out_path)
        return False
    check_out_dir(out_path, "--out")
    return True


def _outputs(res, case, out_path, folder, plot_path):
    from ..case_analysis.acoustic import dataset, write_acoustic_report, write_figure

    if plot_path:
        from pathlib import Path

        p = Path(plot_path)
        write_figure(res, p.parent, p.stem, fmt=p.suffix.lstrip(".").lower() or "png")
    if not out_path:
        return
    if folder:
        from ..io import atomic_folder

        with atomic_folder(out_path, "--out") as tmp:
            write_acoustic_report(res, tmp, case.name)
        return
    write_out(out_path, dataset(res), res.to_dict() if out_path.endswith(".json") else None)


def _echo(res):
    hz, spl = res.frequency_hz, res.spl()
    click.echo(f"{'f (Hz)':>10} {'SPL (dB)':>9} {'THD (%)':>9}  method")
    for i, p in enumerate(res.points):
        if not p.converged:
            click.echo(f"{hz[i]:>10.4g} {'—':>9} {'—':>9}  no steady state: {p.message}")
            continue
        mark = "  (in a tongue)" if p.in_tongue else ""
        click.echo(f"{hz[i]:>10.4g} {spl[i, 0]:>9.2f} {100 * p.thd:>9.3g}  {p.method}{mark}")
        if p.message:
            click.echo(f"{'':>10} note: {p.message}")
    for note in res.notes:
        click.echo("note: " + note)
    click.echo(f"({len(res.points)} frequencies in {res.stats['elapsed_s']:.2f} s)")
