"""Command for fitting material parameters to measured p–v data (paper §7): fit."""

from __future__ import annotations

import time

import click

from .app import main
from .options import json_flag, out_option, plot_option
from .outputs import check_plot, emit, write_figure

#: The SI unit of each fittable parameter, as the text output shows it.
_UNITS = {"shear_modulus": "Pa", "relative_permittivity": ""}


@main.command()
@click.argument("data", type=click.Path(dir_okay=False))
@click.option(
    "--case",
    "case_spec",
    required=True,
    metavar="FILE|PRESET",
    help="The membrane: a case file or preset; its values start the fit.",
)
@click.option(
    "--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override one entry of the case."
)
@click.option(
    "--fit",
    "fit",
    multiple=True,
    default=("shear_modulus",),
    show_default=True,
    type=click.Choice(["shear_modulus", "relative_permittivity"]),
    help="A parameter to fit (repeat for several).",
)
@plot_option("Write a figure of the data against the fit (.png or .pdf).")
@out_option
@json_flag
def fit(data, case_spec, sets, fit, plot_path, out_path, as_json):
    """Fit material parameters to measured pressure–volume points (Fig. 12).

    DATA is a CSV file with columns `volume [unit]`, `pressure [unit]` and
    optionally `voltage [unit]`, e.g. `volume [ml],pressure [Pa],voltage [kV]`.
    Least squares on the relative pressure error; prints the fitted values
    with 95% confidence intervals and the average error.  --out writes the
    fitted values and the table of the measured points with the fitted
    pressures (.json, .csv or .nc).
    """
    from ..analyses.fitting import fit_pv
    from ..cases import load_case
    from ..cases.measurements import read_pv_csv

    check_plot(plot_path)
    case = load_case(case_spec, sets)
    t0 = time.perf_counter()
    res = fit_pv(case, read_pv_csv(data), fit=fit)
    result = _fit_result(case, res, time.perf_counter() - t0)

    def draw():
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
        res.plot(ax=ax)
        return ax

    write_figure(plot_path, draw, dpi=120)
    emit(result, as_json, out_path)
    if as_json:
        return
    for name, v, c in zip(res.names, res.values, res.ci95):
        unit = f" {_UNITS[name]}" if _UNITS[name] else ""
        click.echo(f"{name} = {v:.6g} ± {c:.2g}{unit} (95%)")
    click.echo(f"average error {100 * res.average_error:.2f}% over {len(res.predicted)} points")


def _fit_result(case, res, elapsed):
    """The `Result` of `fit`: the membrane, each fitted parameter (SI) with the ends of
    its 95% interval, the average error, and the table `data` (one row per measured
    point: volume, pressure, voltage_dc, the fitted model's pressure and the relative
    error).  Its scales are those of the fitted case (μ and εr as fitted)."""
    from ..output import Result, Table

    best = res.case
    s = best.scales
    result = Result("fit", s, case.name)
    result.values = {
        "prestretch": float(best.prestretch),
        "electrode_mass": float(best.electrode_mass_ratio),
        "material": best.material_spec(),
        "parameter": list(res.names),
    }
    for name, v, c in zip(res.names, res.values, res.ci95):
        result.values |= {name: float(v), f"{name}_low": float(v - c), f"{name}_high": float(v + c)}
    result.values["average_error"] = float(res.average_error)
    d = res.data
    n = len(res.predicted)
    result.tables["data"] = Table(
        "point",
        {
            "point": list(range(1, n + 1)),
            "volume": list(d.volume / s.volume),
            "pressure": list(d.pressure / s.pressure),
            "voltage_dc": list(d.voltage / s.voltage),
            "fitted_pressure": list(res.predicted / s.pressure),
            "relative_error": list((res.predicted - d.pressure) / d.pressure),
        },
    )
    result.notes = ["the normalised values use the scales of the fitted case (μ and εr as fitted)"]
    result.stats = dict(res.stats) | {"elapsed_s": elapsed}
    return result
