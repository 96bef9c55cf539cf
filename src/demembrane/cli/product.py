"""Commands that write whole reports: reproduce (every figure of the paper) and analyze
(a user's own membrane)."""

from __future__ import annotations

import click

from .app import main
from .messages import mark
from .options import quiet_option
from .outputs import check_out_dir


def _check_outputs(out_dir, what):
    """matplotlib and the --out folder, before any computing."""
    from ..plotting import require_matplotlib

    require_matplotlib(what)
    check_out_dir(out_dir, "--out")


@main.command()
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default="reproduce",
    show_default=True,
    help="Folder for the figures, datasets and report.",
)
@click.option(
    "--quick",
    is_flag=True,
    help="Coarser sweeps and shorter runs, the same figures (about 3 min on 2 busy cores).",
)
@quiet_option
def reproduce(out_dir, quick, quiet):
    """Run every analysis of the paper and write its figures and a report.

    Writes fig02.png … fig14.png (each with a PDF), the dataset behind each figure
    (netCDF, units in attributes), and report.md / report.html with every number
    the paper states beside ours and the difference.
    """
    from ..reproduce import reproduce as run

    _check_outputs(out_dir, "reproduce")
    res = run(out_dir, quick=quick, progress=not quiet)
    bad = [r for r in res["rows"] if not r[4]]
    click.echo(
        f"wrote {len(res['numbers']) - 1} figures, their datasets and report.md / "
        f"report.html to {res['out']} in {res['elapsed_s']:.1f} s"
    )
    click.echo(
        f"{len(res['rows']) - len(bad)} of {len(res['rows'])} comparisons with the "
        "paper within tolerance" + (": see report.md" if bad else "")
    )
    for r in bad:
        click.echo(f"  outside tolerance: {r[0]}: paper {r[1]}, ours {r[2]}")


@main.command()
@click.argument("case_spec", metavar="CASE")
@click.option(
    "--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override one entry of the case."
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default="analysis",
    show_default=True,
    help="Folder for the figures, datasets and report.",
)
@click.option(
    "--modes",
    "count",
    type=int,
    default=6,
    show_default=True,
    help="Number of axisymmetric (r–z) natural modes; the modes table also lists every "
    "mode of every harmonic n (nodal diameters) and the torsional ones up to the highest.",
)
@click.option("--quick", is_flag=True, help="A coarser frequency response.")
@quiet_option
def analyze(case_spec, sets, out_dir, count, quick, quiet):
    """A full report on your own membrane: CASE is a case file (TOML) or a preset.

    Equilibrium shape and stretches, the distance to the critical state, natural
    frequencies and modes — the axisymmetric r–z ones and every harmonic n with n nodal
    diameters and the torsional ones, each marked driven by the loads or only by
    imperfections and parametric excitation — the frequency
    response around the lowest modes, and warnings when ω1/2 or 2ω1 lies in the
    case's operating band ([operation] band_low, band_high).
    """
    from ..case_analysis import analyze as run
    from ..cases import load_case
    from ..errors import DemembraneError

    if count < 1:
        raise click.BadParameter(f"must be ≥ 1, got {count}", param_hint="--modes")
    _check_outputs(out_dir, "analyze")
    case = load_case(case_spec, sets)
    try:
        s = run(case, out_dir, quick=quick, progress=not quiet, modes=count)
    except DemembraneError as exc:
        raise mark(exc, case=case) from None
    click.echo(
        f"wrote the analysis of {case.name} to {out_dir}/report.md (and .html), "
        f"with figures and datasets, in {s['elapsed_s']:.1f} s"
    )
    click.echo(
        "axisymmetric (r–z) natural frequencies (Hz): "
        + ", ".join(
            f"{f:.2f} ({'out' if k == 'out-of-plane' else 'in'})"
            for f, k in zip(s["frequencies_hz"], s["kinds"])
        )
    )
    modes = s.get("modes")
    if modes:
        others = sum(fam != "rz" for fam in modes["family"])
        click.echo(
            f"and {others} more modes up to {s['modes_listed_up_to_hz']:.4g} Hz (n ≥ 1 nodal "
            "diameters, each one of a pair, and torsional), listed in report.md"
        )
    if "critical_pressure_pa" in s:
        click.echo(f"critical pressure at this voltage: {s['critical_pressure_pa']:.4g} Pa")
    if "critical_voltage_v" in s:
        click.echo(f"critical voltage at this pressure: {s['critical_voltage_v']:.4g} V")
    for w in s["warnings"]:
        click.echo(f"warning: {w}")
