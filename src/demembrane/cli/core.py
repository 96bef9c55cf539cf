"""Commands for equilibrium and natural modes (paper §3–4): modes, equilibrium, demo."""

from __future__ import annotations

import time

import click

from .. import present
from .app import main, warm_up
from .inputs import inputs
from .options import json_flag, out_option, static_options
from .outputs import check_out, echo_json, fmt, write_out

# The paper's §4 case and its seven frequencies (Zhu, Cai & Suo 2010, §4).
PAPER_S4 = {
    "prestretch": 3.0,
    "pressure": 0.1,
    "voltage": 0.1,
    "omega": [2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2],
}

CASE_KEYS = ("prestretch", "pressure", "voltage", "material", "electrode_mass")

#: The numbers of an equilibrium's summary that a case gives in SI.
_STATE_KEYS = ("pressure", "voltage", "apex_height", "volume")


def _header(eq, case=None) -> str:
    if case is not None:
        s = case.scales
        return (
            f"case {case.name}: prestretch {eq.prestretch:g}, pressure "
            f"{present.quantity('pressure', eq.pressure, s):.6g} Pa, voltage "
            f"{present.quantity('voltage', eq.voltage, s):.6g} V, "
            f"{eq.membrane.material!r}\n"
            f"apex height {fmt(present.quantity('apex_height', eq.apex_height, s, 'mm'))} mm, "
            f"volume {fmt(present.quantity('volume', eq.volume, s, 'ml'))} ml, apex stretch "
            f"{eq.apex_stretch:.6g}, {'stable' if eq.stable else 'UNSTABLE'}"
        )
    return (
        f"prestretch {eq.prestretch:g}, pressure {fmt(eq.pressure, 'g')}, "
        f"voltage {fmt(eq.voltage, 'g')}, "
        f"{eq.membrane.material!r}\napex height {fmt(eq.apex_height)} A, "
        f"volume {fmt(eq.volume)} A^3, apex stretch {eq.apex_stretch:.6g}, "
        f"{'stable' if eq.stable else 'UNSTABLE'}"
    )


def _equilibrium(given):
    """The equilibrium of a command's `Inputs`."""
    from ..analyses import solve_equilibrium

    setup = given.setup()
    return solve_equilibrium(setup.membrane.build(), setup.loads.pressure, setup.loads.voltage)


def _state(eq, case) -> dict:
    """The loads, apex height and volume of `eq`, in SI with a case."""
    d = {k: getattr(eq, k) for k in _STATE_KEYS}
    return d if case is None else present.record_to_si(d, case.scales)


@main.command()
@inputs("static", *CASE_KEYS)
@static_options
@click.option("--count", type=int, default=7, show_default=True, help="Number of modes.")
@json_flag
@out_option
def modes(inputs, count, as_json, out_path):
    """Natural frequencies and modes about the equilibrium (eq 23).

    Each mode is marked out-of-plane or in-plane by its larger share of
    kinetic energy.  With --case the frequencies are also given in Hz.
    """
    from ..analyses import natural_modes
    from ..cases import state_flags

    check_out(out_path)
    warm_up()
    t0 = time.perf_counter()
    eq = _equilibrium(inputs)
    md = natural_modes(eq, count=count)
    elapsed = time.perf_counter() - t0
    case = inputs.case
    flags = state_flags(eq, case)
    stats = {
        "elapsed_s": elapsed,
        "unknowns": eq.membrane.n_dof,
        "elements": eq.membrane.elements,
        "order": eq.membrane.order,
        "newton_iterations": eq.stats.newton_iterations,
    }
    out = _modes_record(eq, md, case, flags, stats)
    if out_path:
        ds = md.to_xarray()
        ds.attrs["flags"] = flags
        if case is not None:
            ds = ds.assign(frequency_hz=("mode", out["frequency_hz"], {"units": "Hz"}))
        write_out(out_path, ds, out)
    if as_json:
        echo_json(out)
        return
    _modes_table(eq, md, case, flags, elapsed)


def _modes_record(eq, md, case, flags, stats) -> dict:
    """The --json record of `modes`: normalised, or with a case in SI (and Hz)."""
    state = _state(eq, case)
    out = {"prestretch": eq.prestretch, "pressure": state["pressure"]}
    out["voltage"] = state["voltage"]
    if case is None:
        out |= {"material": eq.membrane.material.name, "omega": md.omega.tolist()}
    else:
        s = case.scales
        out = {"case": case.name} | out
        out["material"] = case.material_spec()
        out["omega"] = present.quantity("omega", md.omega, s).tolist()
        out["frequency_hz"] = present.quantity("omega", md.omega, s, "Hz").tolist()
    out |= {
        "kind": md.kind,
        "out_of_plane_share": md.out_of_plane_share.tolist(),
        "apex_height": state["apex_height"],
        "volume": state["volume"],
        "stable": eq.stable,
        "flags": flags,
    }
    if case is not None:
        out["normalised"] = {
            "omega": md.omega.tolist(),
            "pressure": eq.pressure,
            "voltage": eq.voltage,
        }
        out["units"] = {"omega": "rad/s", "frequency_hz": "Hz"} | present.si_units_of(_STATE_KEYS)
    return out | {"stats": stats}


def _modes_table(eq, md, case, flags, elapsed):
    click.echo(_header(eq, case))
    for flag in flags:
        click.echo(f"warning: {flag}")
    if case is not None:
        hz = present.quantity("omega", md.omega, case.scales, "Hz")
        click.echo(f"{'mode':>4}  {'omega':>12}  {'f (Hz)':>10}  kind")
        for i, (w, f, k) in enumerate(zip(md.omega, hz, md.kind), 1):
            click.echo(f"{i:>4}  {fmt(w, '>12.7f')}  {fmt(f, '>10.4f')}  {k}")
    else:
        click.echo(f"{'mode':>4}  {'omega':>12}  kind")
        for i, (w, k) in enumerate(zip(md.omega, md.kind), 1):
            click.echo(f"{i:>4}  {fmt(w, '>12.7f')}  {k}")
    click.echo(
        f"({eq.membrane.n_dof} unknowns, {elapsed * 1e3:.1f} ms; omega in units of sqrt(mu/rho)/A)"
    )


@main.command()
@inputs("static", *CASE_KEYS)
@static_options
@json_flag
@click.option("--csv", "as_csv", is_flag=True, help="Print the nodal table as CSV.")
@out_option
def equilibrium(inputs, as_json, as_csv, out_path):
    """Equilibrium shape and stretches at the nodes (paper §3, Figs 2–3).

    Columns: R, r, z, the stretches λ1 and λ2, the true field, and the nominal
    (s1, s2) and true (σ1, σ2) stresses.  With --case, in m, V/m and Pa.
    """
    from ..cases import state_flags

    if as_json and as_csv:
        raise click.UsageError("give at most one of --json and --csv")
    check_out(out_path)
    warm_up()
    t0 = time.perf_counter()
    eq = _equilibrium(inputs)
    elapsed = time.perf_counter() - t0
    case = inputs.case
    ds = eq.to_xarray()
    if case is not None:
        ds = present.to_si(ds, case.scales)
    table = {k: ds[k].values for k in eq.table()}
    flags = state_flags(eq, case)
    summary = dict(eq.summary())
    summary["material"] = eq.membrane.material.name
    summary["flags"] = flags
    if case is not None:
        units = {k: u for k, u in present.si_units(ds).items() if u != "1"}
        units = {k: units[k] for k in table if k in units} | present.si_units_of(_STATE_KEYS)
        summary.update(case=case.name, **_state(eq, case), units=units)
    record = summary | {k: v.tolist() for k, v in table.items()}
    record["stats"] = {"elapsed_s": elapsed, "unknowns": eq.membrane.n_dof}
    if out_path:
        write_out(out_path, _table_dataset(table, ds, flags), record)
    if as_json:
        echo_json(record)
        return
    if as_csv:
        click.echo(",".join(table))
        for row in zip(*table.values()):
            click.echo(",".join(fmt(v, ".12g") for v in row))
        return
    click.echo(_header(eq, case))
    for flag in flags:
        click.echo(f"warning: {flag}")
    click.echo("  ".join(f"{c:>10}" for c in table))
    for row in zip(*table.values()):
        click.echo("  ".join(fmt(v, ">10.6g") for v in row))


def _table_dataset(table, ds, flags):
    """The nodal table over R for --out, each column with its unit (SI with a case)."""
    import xarray as xr

    out = xr.Dataset(
        {k: ("R", v) for k, v in table.items() if k != "R"}, coords={"R": ("R", table["R"])}
    )
    for k in out.variables:
        out[k].attrs["units"] = ds[k].attrs.get("units", "")
    out.attrs["flags"] = flags
    return out


@main.command()
def demo():
    """Print the paper's §4 table: ω1…ω7 at λ0 = 3, P = 0.1, φ² = 0.01."""
    from ..analyses import natural_modes, solve_equilibrium
    from ..membrane import Membrane

    c = PAPER_S4
    warm_up()
    t0 = time.perf_counter()
    eq = solve_equilibrium(Membrane(c["prestretch"]), c["pressure"], c["voltage"])
    md = natural_modes(eq, count=len(c["omega"]))
    elapsed = time.perf_counter() - t0
    click.echo("Zhu, Cai & Suo (2010) §4: λ0 = 3, pA/(μH) = 0.1, εΦ²/(μH²) = 0.01")
    click.echo(f"{'mode':>4}  {'paper':>6}  {'demembrane':>11}  {'difference':>10}  kind")
    for i, (p, w, k) in enumerate(zip(c["omega"], md.omega, md.kind), 1):
        click.echo(f"{i:>4}  {p:>6.1f}  {w:>11.5f}  {w - p:>+10.4f}  {k}")
    click.echo(
        f"apex height {eq.apex_height:.5f} A, volume {eq.volume:.5f} A^3 "
        f"({eq.membrane.n_dof} unknowns, solved in {elapsed * 1e3:.1f} ms)"
    )
