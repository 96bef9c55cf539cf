"""Command for the spread of a case's results under the spreads of its values: uncertainty."""

from __future__ import annotations

import click

from .app import main
from .options import compose, json_flag, plot_option, quiet_option, workers_option
from .outputs import check_out, check_plot, emit, write_figure

_SAMPLING = compose(
    click.option(
        "--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override one entry of the case."
    ),
    click.option(
        "--samples",
        type=int,
        default=1024,
        show_default=True,
        help="Forward solves: N(d + 2) for N rows of Saltelli's design and d spreads.",
    ),
    click.option("--seed", type=int, default=0, show_default=True, help="Sobol scrambling seed."),
    click.option(
        "--modes", type=int, default=None, help="Axisymmetric modes reported (default 3)."
    ),
    click.option(
        "--frequency-limit",
        "limit",
        default=None,
        metavar="FREQUENCY",
        help='Report every mode whose nominal frequency lies below it, e.g. "200 Hz".',
    ),
)


@main.command()
@click.argument("case_spec", metavar="CASE")
@_SAMPLING
@click.option(
    "--out",
    "out_path",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write the result: .json (statistics, indices), .csv (one row per quantity; the "
    "indices, spreads and failures beside it) or .nc (every sample too).",
)
@plot_option("Write violins of the spreads and the Sobol indices (.png, .pdf or .svg).")
@workers_option
@click.option(
    "--scheduler",
    default=None,
    metavar="ADDRESS",
    help="Dask scheduler address (tcp://host:port): run the samples on that cluster.",
)
@quiet_option
@json_flag
def uncertainty(
    case_spec,
    sets,
    samples,
    seed,
    modes,
    limit,
    out_path,
    plot_path,
    workers,
    scheduler,
    quiet,
    as_json,
):
    """Quantiles, Sobol indices and the first-order estimate under the case's spreads.

    CASE is a case file or preset whose values carry spreads, e.g.
    `shear_modulus = "25.1 kPa ± 4%"` (normal, σ = 4%) or an [uncertainty] table
    (docs/uncertainty.md).  Reports, in SI, the 5/50/95% quantiles, mean and standard
    deviation of the frequencies, the critical pressure and voltage, their margins
    (critical pressure − p; critical voltage − (Φdc + Φac)) and the apex height, beside
    the first-order estimate from the sensitivities; the first-order and total Sobol
    indices with 95% bootstrap intervals; and how many samples failed, and why.
    """
    from ..analyses.uncertainty import uncertainty as run
    from ..cases import load_case
    from ..cases.quantities import quantity

    check_out(out_path)
    check_plot(plot_path)
    case = load_case(case_spec, sets)
    f_limit = None if limit is None else quantity("--frequency-limit", limit, "1 / [time]", "Hz")
    res = run(
        case,
        samples,
        modes=modes,
        frequency_limit=f_limit,
        seed=seed,
        workers=workers,
        scheduler=scheduler,
        progress=not quiet,
    )
    for w in res.warnings:
        click.echo(f"warning: {w}", err=True)
    write_figure(plot_path, lambda: res.plot(), dpi=120)
    emit(_result(case, res), as_json, out_path)
    if as_json:
        return
    for line in text_lines(res):
        click.echo(line)


def _result(case, res):
    """The `Result` (schema demembrane/1): the nominal membrane's values; the tables
    `statistics` (a row per quantity), `sobol_indices` (a row per quantity and spread),
    `spreads` and `failures`; every sample in the .nc only (`Uncertainty.samples_xarray`).
    The numbers are SI already, each row naming its unit (as `sensitivity` does)."""
    from ..output import Result, Table

    result = Result("uncertainty", case.scales, case.name)
    st = res.stats
    result.values = {
        "prestretch": float(case.prestretch),
        "electrode_mass": float(case.electrode_mass_ratio),
        "material": case.material_spec(),
        "solves": st.get("solves"),
        "failed": res.failed,
        "confidence_level": st.get("level"),
    }
    rows = res.rows()
    stats = {"quantity": [r["quantity"] for r in rows]}
    stats["quantity_unit"] = [r["unit"] for r in rows]
    for name, key in _STATISTICS.items():
        stats[name] = [r[key] for r in rows]
    result.tables["statistics"] = Table("row", stats)
    sob = res.sobol_rows()
    cols = {"quantity": [r["quantity"] for r in sob], "parameter": [r["parameter"] for r in sob]}
    for k in ("first", "first_low", "first_high", "total", "total_low", "total_high"):
        cols[f"sobol_{k}"] = [r[k] for r in sob]
    cols["sobol_rows"] = [r["rows"] for r in sob]
    result.tables["sobol_indices"] = Table("sobol_row", cols)
    result.tables["spreads"] = Table(
        "spread",
        {
            "parameter": [s.key for s in res.spreads],
            "distribution": [s.describe() for s in res.spreads],
            "parameter_value": [float(s.nominal) for s in res.spreads],
            "parameter_sd": [float(s.sd) for s in res.spreads],
            "parameter_unit": [s.unit or "1" for s in res.spreads],
        },
    )
    result.tables["failures"] = Table(
        "failure", {"reason": list(res.failures), "count": list(res.failures.values())}
    )
    result.notes = [
        "statistics over the 2N points of Saltelli's A and B; Sobol indices over all "
        f"N(d + 2), with {100 * st.get('level', 0.95):.0f}% bootstrap intervals",
        *(f"failed, e.g.: {e}" for e in res.failure_examples[:3]),
        *res.notes,
    ]
    result.stats = dict(st)
    result.extra = res.samples_xarray
    return result


#: The columns of the table `statistics`: field name → key of `Uncertainty.rows`.
_STATISTICS = {
    "nominal": "nominal",
    "q05": "q05",
    "q50": "q50",
    "q95": "q95",
    "mean": "mean",
    "sd": "sd",
    "sem": "sem",
    "samples_used": "n",
    "p_exceed": "p_exceed",
    "p_exceed_se": "p_exceed_se",
    "first_order_mean": "linear_mean",
    "first_order_sd": "linear_sd",
}


def text_lines(res) -> list[str]:
    """The text report: spreads, one line per quantity, the Sobol indices, failures."""
    st = res.stats
    out = [f"case {res.case}: {st['solves']} solves ({st['rows']} rows of Saltelli's design)"]
    out += [f"  spread {s.describe()}" for s in res.spreads]
    out.append(
        f"{'quantity':<18} {'unit':<4} {'nominal':>10} {'q05':>10} {'median':>10} {'q95':>10}"
        f" {'mean':>10} {'sd':>9} {'1st-order mean':>14} {'sd':>9} {'n':>6}"
    )
    rows = res.rows()
    for r in rows:
        out.append(
            f"{r['quantity']:<18} {r['unit']:<4} {r['nominal']:>10.5g} {r['q05']:>10.5g} "
            f"{r['q50']:>10.5g} {r['q95']:>10.5g} {r['mean']:>10.5g} {r['sd']:>9.3g} "
            f"{r['linear_mean']:>14.5g} {r['linear_sd']:>9.3g} {r['n']:>6d}"
        )
    for r in rows:
        if r["quantity"].endswith("_margin") and r["n"]:
            load = r["quantity"].split("_")[0]
            out.append(
                f"P(beyond the critical {load}) = {100 * r['p_exceed']:.3g}% ± "
                f"{100 * r['p_exceed_se']:.2g}% (share of negative {r['quantity']}, n = {r['n']})"
            )
    level = 100 * st["level"]
    out.append(f"Sobol indices (first order S, total S_T; {level:.0f}% bootstrap intervals):")
    for r in res.sobol_rows():
        out.append(
            f"  {r['quantity']:<18} {r['parameter']:<32} S = {r['first']:6.3f} "
            f"[{r['first_low']:6.3f}, {r['first_high']:6.3f}]  S_T = {r['total']:6.3f} "
            f"[{r['total_low']:6.3f}, {r['total_high']:6.3f}]"
        )
    out.append(f"failed samples: {res.failed} of {st['solves']}")
    out += [f"  {why}: {n}" for why, n in res.failures.items()]
    out += [f"  e.g. {e}" for e in res.failure_examples[:3]]
    out += [f"note: {n}" for n in res.notes]
    out.append(f"elapsed {st['elapsed_s']:.1f} s on {st['workers']} workers")
    return out
