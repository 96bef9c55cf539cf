"""The command for the designer's derivatives (issue 18, item 1): sensitivity."""

from __future__ import annotations

import click

from .app import main
from .options import json_flag, out_option, plot_option
from .outputs import check_plot, emit, fmt, write_figure


@main.command()
@click.argument("case_spec", metavar="CASE")
@click.option(
    "--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override one entry of the case."
)
@click.option(
    "--quantity",
    "quantities",
    multiple=True,
    metavar="Q",
    help="f1, f2, … (axisymmetric r–z mode k), 'f(n,k)' (harmonic n, out-of-plane mode k), "
    "critical_pressure, critical_voltage or apex (repeat for several; default f1, "
    "critical_pressure, critical_voltage, apex).",
)
@click.option(
    "--parameter",
    "parameters",
    multiple=True,
    metavar="P",
    help="prestretch, pressure, voltage, shear_modulus, a material constant by name (e.g. "
    "jm), permittivity, density, thickness, radius or electrode_mass (repeat for several; "
    "default all).",
)
@click.option("--elements", type=int, default=None, help="Number of finite elements (default 10).")
@click.option("--order", type=int, default=None, help="Element order, 1–12 (default 6).")
@json_flag
@out_option
@plot_option("Write a heat map of the elasticities to .png, .pdf or .svg.")
def sensitivity(case_spec, sets, quantities, parameters, elements, order, as_json, out_path,
                plot_path):  # fmt: skip
    """Sensitivities of the frequencies, critical loads and apex height of CASE.

    CASE is a case file or a preset (vhb4905, …).  For each quantity q and parameter p:
    the elasticity d ln q / d ln p and the derivative d q / d p in SI (frequencies in Hz,
    loads in Pa and V, the apex height in m).  The frequencies' derivatives are the exact
    eigenvalue derivatives with the equilibrium's own change; the critical loads' come
    from the fold (or the bifurcation) itself.  μ, ε, ρ, H and A are varied at fixed p, Φ
    and mₑ; the prestretch at fixed A.  The output is one table `sensitivities`, a row per
    (quantity, parameter), each row naming its units.
    """
    from ..analyses.sensitivity import DEFAULT_QUANTITIES, sensitivities
    from ..cases import load_case
    from ..membrane.spec import MeshSpec

    check_plot(plot_path)
    case = load_case(case_spec, sets)
    mesh = MeshSpec.named("static").refined(elements, order)
    res = sensitivities(case, quantities or DEFAULT_QUANTITIES, parameters or None, mesh=mesh)
    emit(_result(case, res), as_json, out_path)
    write_figure(plot_path, res.plot)
    if not as_json:
        _table(res)


def _result(case, res):
    """The `Result`: the membrane's values and the table `sensitivities` (one row per
    quantity and parameter, SI values with their units named in the row)."""
    from ..output import Result, Table

    result = Result("sensitivity", case.scales, case.name)
    result.values = {
        "prestretch": float(case.prestretch),
        "electrode_mass": float(case.electrode_mass_ratio),
        "material": case.material_spec(),
    }
    rows = res.rows()
    # the table's numbers are SI already (each row's own units): the Result's scales
    # convert only normalised fields, and these fields declare none
    result.tables["sensitivities"] = Table(
        "row",
        {
            "quantity": [r["quantity"] for r in rows],
            "parameter": [r["parameter"] for r in rows],
            "quantity_value": [r["value"] for r in rows],
            "quantity_unit": [r["unit"] for r in rows],
            "parameter_value": [r["parameter_value"] for r in rows],
            "parameter_unit": [r["parameter_unit"] for r in rows],
            "elasticity": [_none(r["elasticity"]) for r in rows],
            "derivative": [_none(r["derivative"]) for r in rows],
            "derivative_unit": [r["derivative_unit"] for r in rows],
        },
    )
    result.notes = [
        "elasticity = d ln q / d ln p (null where p or q is 0: then the derivative holds)",
        "μ, ε, ρ, H and A are varied at fixed pressure p (Pa), voltage Φ (V) and mass "
        "ratio mₑ; the prestretch at fixed undeformed radius A",
        *res.notes,
    ]
    result.stats = dict(res.stats)
    return result


def _none(v: float):
    """A NaN as None (JSON null)."""
    return None if v != v else float(v)


def _table(res) -> None:
    """The text table: each quantity × parameter, elasticity and SI derivative."""
    click.echo(f"sensitivities of {res.case} (elasticity = d ln q / d ln p; d q / d p in SI)")
    click.echo(f"{'quantity':<32} {'parameter':<16} {'elasticity':>12}  d q / d p")
    for q in res.quantities:
        head = f"{q} = {fmt(res.values[q])} {res.units[q]}"
        for p in res.parameters:
            e = res.elasticity[q][p]
            el = "—" if e != e else fmt(e, ".6g")
            d = f"{fmt(res.si[q][p], '.6g')} {res.derivative_units(q, p)}"
            click.echo(f"{head:<32} {p:<16} {el:>12}  {d}")
            head = ""
    for note in res.notes:
        click.echo(f"note: {note}")
