"""Command for fitting material parameters to measured p–v data (paper §7): fit."""

from __future__ import annotations

import click

from .app import main
from .options import json_flag, plot_option
from .outputs import check_plot, echo_json, save_figure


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
@json_flag
def fit(data, case_spec, sets, fit, plot_path, as_json):
    """Fit material parameters to measured pressure–volume points (Fig. 12).

    DATA is a CSV file with columns `volume [unit]`, `pressure [unit]` and
    optionally `voltage [unit]`, e.g. `volume [ml],pressure [Pa],voltage [kV]`.
    Least squares on the relative pressure error; prints the fitted values
    with 95% confidence intervals and the average error.
    """
    from ..analyses.fitting import fit_pv
    from ..cases import load_case
    from ..cases.measurements import read_pv_csv

    check_plot(plot_path)
    case = load_case(case_spec, sets)
    res = fit_pv(case, read_pv_csv(data), fit=fit)
    d = res.to_dict() | {"case": case.name}
    if plot_path:

        def draw():
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
            res.plot(ax=ax)
            return ax

        save_figure(plot_path, draw, dpi=120)
        d["plot"] = plot_path
    if as_json:
        echo_json(d)
        return
    for name, p in d["parameters"].items():
        click.echo(f"{name} = {p['value']:.6g} ± {p['ci95']:.2g} {p['unit']} (95%)")
    click.echo(f"average error {100 * res.average_error:.2f}% over {d['points']} points")
