"""The outputs of `demembrane tune` (cli.stability): a point in SI, the --out table and
the text table, with the harmonic tuned and the harmonics each point's stability checks."""

from __future__ import annotations

import click

from .. import present
from .outputs import fmt


def tune_point(p: dict, s) -> dict:
    """A point of `tune` with a case: its loads in Pa and V, its frequencies in Hz too."""
    if s is None:
        return p
    p = present.record_to_si(p, s, ("pressure", "voltage"))
    if p["omega"] is not None:
        p["frequency_hz"] = [present.quantity("omega", w, s, "Hz") for w in p["omega"]]
    if p.get("error"):  # the solver's words are in normalised loads: say so
        p["error"] = f"in normalised loads P = pA/(μH), φ = Φ/(H√(μ/ε)): {p['error']}"
    return p


def tune_dataset(points, count, case, table_units: dict):
    """The points of `tune` as a table for --out .nc/.csv (see `tune`)."""
    from ..io import dataset_from_record

    table = {k: [p[k] for p in points] for k in ("prestretch", "pressure", "voltage")}
    table["stable"] = [p["stable"] for p in points]
    table["unstable_harmonics"] = [",".join(map(str, p["unstable_harmonics"])) for p in points]
    for i in range(count):
        table[f"omega{i + 1}"] = [p["omega"][i] if p["omega"] else None for p in points]
        if case is not None:
            table[f"frequency_hz{i + 1}"] = [
                p["frequency_hz"][i] if p["omega"] else None for p in points
            ]
    table["flags"] = [p["flags"] for p in points]
    table["error"] = [p.get("error", "") for p in points]
    table_units = dict(table_units)
    if case is not None:
        table_units |= {f"frequency_hz{i + 1}": "Hz" for i in range(count)}
    return dataset_from_record(table | {"units": table_units})


def tune_table(points, record: dict, hz=False):
    # with --case the loads are in Pa and V, so the frequencies are given in Hz as well
    click.echo(
        f"{'prestretch':>10} {'pressure':>10} {'voltage':>10}  omega"
        + ("  (f in Hz)" if hz else "")
    )
    for p in points:
        w = (
            ", ".join(fmt(v, ".6f") for v in p["omega"])
            + ("  (" + ", ".join(fmt(f, ".6g") for f in p["frequency_hz"]) + ")" if hz else "")
            if p["omega"] is not None
            else f"- ({p['error']})"
        )
        click.echo(
            f"{fmt(p['prestretch'], '>10g')} {fmt(p['pressure'], '>10g')} "
            f"{fmt(p['voltage'], '>10g')}  {w}"
        )
        for flag in p["flags"]:
            click.echo(f"{'':>10} warning: {flag}")
    from ..analyses.equilibrium import span

    click.echo(
        f"omega: harmonic n = {record['harmonic']}; stable: against harmonics {record['harmonics']}"
    )
    for p in points:
        if p["omega"] is not None and not p["stable"]:
            click.echo(
                f"  unstable at prestretch {p['prestretch']:g}, pressure {p['pressure']:g}, "
                f"voltage {p['voltage']:g} (n = {span(p['unstable_harmonics'])})"
            )
