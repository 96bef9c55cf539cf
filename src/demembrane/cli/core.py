"""Commands for equilibrium and natural modes (paper §3–4): modes, equilibrium, demo."""

from __future__ import annotations

import time

import click

from .app import (
    check_out,
    echo_json,
    fmt,
    json_flag,
    main,
    make_membrane,
    membrane_options,
    out_option,
    warm_up,
    with_case,
    write_out,
)

# The paper's §4 case and its seven frequencies (Zhu, Cai & Suo 2010, §4).
PAPER_S4 = {
    "prestretch": 3.0,
    "pressure": 0.1,
    "voltage": 0.1,
    "omega": [2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2],
}

CASE_KEYS = ("prestretch", "pressure", "voltage", "material", "electrode_mass")


def _header(eq, case=None) -> str:
    if case is not None:
        s = case.scales
        return (
            f"case {case.name}: prestretch {eq.prestretch:g}, pressure "
            f"{float(s.from_pressure(eq.pressure)):.6g} Pa, voltage "
            f"{float(s.from_voltage(eq.voltage)):.6g} V, {eq.membrane.material!r}\n"
            f"apex height {fmt(eq.apex_height * s.length * 1e3)} mm, volume "
            f"{fmt(eq.volume * s.volume * 1e6)} ml, apex stretch {eq.apex_stretch:.6g}, "
            f"{'stable' if eq.stable else 'UNSTABLE'}"
        )
    return (
        f"prestretch {eq.prestretch:g}, pressure {fmt(eq.pressure, 'g')}, "
        f"voltage {fmt(eq.voltage, 'g')}, "
        f"{eq.membrane.material!r}\napex height {fmt(eq.apex_height)} A, "
        f"volume {fmt(eq.volume)} A^3, apex stretch {eq.apex_stretch:.6g}, "
        f"{'stable' if eq.stable else 'UNSTABLE'}"
    )


def _flags(eq, case):
    from ..cases import state_flags

    return state_flags(eq, case)


def _equilibrium(prestretch, pressure, voltage, material, electrode_mass, elements, order):
    from ..analyses import solve_equilibrium

    mem = make_membrane(prestretch, material, electrode_mass, elements, order)
    return solve_equilibrium(mem, pressure, voltage)


@main.command()
@with_case(*CASE_KEYS)
@membrane_options
@click.option("--count", type=int, default=7, show_default=True, help="Number of modes.")
@json_flag
@out_option
def modes(
    prestretch,
    pressure,
    voltage,
    material,
    electrode_mass,
    elements,
    order,
    count,
    as_json,
    out_path,
    case,
):
    """Natural frequencies and modes about the equilibrium (eq 23).

    Each mode is marked out-of-plane or in-plane by its larger share of
    kinetic energy.  With --case the frequencies are also given in Hz.
    """
    from ..analyses import natural_modes

    check_out(out_path)
    warm_up()
    t0 = time.perf_counter()
    eq = _equilibrium(prestretch, pressure, voltage, material, electrode_mass, elements, order)
    md = natural_modes(eq, count)
    elapsed = time.perf_counter() - t0
    flags = _flags(eq, case)
    stats = {
        "elapsed_s": elapsed,
        "unknowns": eq.membrane.n_dof,
        "elements": eq.membrane.elements,
        "order": eq.membrane.order,
        "newton_iterations": eq.stats["newton_iterations"],
    }
    if case is not None:
        s = case.scales
        out = {
            "case": case.name,
            "prestretch": eq.prestretch,
            "pressure": float(s.from_pressure(eq.pressure)),
            "voltage": float(s.from_voltage(eq.voltage)),
            "material": case.material_spec(),
            "omega": (md.omega * s.omega).tolist(),
            "frequency_hz": s.to_hz(md.omega).tolist(),
            "kind": md.kind,
            "out_of_plane_share": md.out_of_plane_share.tolist(),
            "apex_height": eq.apex_height * s.length,
            "volume": eq.volume * s.volume,
            "stable": eq.stable,
            "flags": flags,
            "normalised": {
                "omega": md.omega.tolist(),
                "pressure": eq.pressure,
                "voltage": eq.voltage,
            },
            "units": {
                "omega": "rad/s",
                "frequency_hz": "Hz",
                "pressure": "Pa",
                "voltage": "V",
                "apex_height": "m",
                "volume": "m^3",
            },
            "stats": stats,
        }
    else:
        out = {
            "prestretch": eq.prestretch,
            "pressure": eq.pressure,
            "voltage": eq.voltage,
            "material": eq.membrane.material.name,
            "omega": md.omega.tolist(),
            "kind": md.kind,
            "out_of_plane_share": md.out_of_plane_share.tolist(),
            "apex_height": eq.apex_height,
            "volume": eq.volume,
            "stable": eq.stable,
            "flags": flags,
            "stats": stats,
        }
    if out_path:
        ds = md.to_xarray()
        ds.attrs["flags"] = flags
        if case is not None:
            ds = ds.assign(frequency_hz=("mode", out["frequency_hz"], {"units": "Hz"}))
        write_out(out_path, ds, out)
    if as_json:
        echo_json(out)
        return
    click.echo(_header(eq, case))
    for flag in flags:
        click.echo(f"warning: {flag}")
    if case is not None:
        click.echo(f"{'mode':>4}  {'omega':>12}  {'f (Hz)':>10}  kind")
        for i, (w, f, k) in enumerate(zip(md.omega, out["frequency_hz"], md.kind), 1):
            click.echo(f"{i:>4}  {fmt(w, '>12.7f')}  {fmt(f, '>10.4f')}  {k}")
    else:
        click.echo(f"{'mode':>4}  {'omega':>12}  kind")
        for i, (w, k) in enumerate(zip(md.omega, md.kind), 1):
            click.echo(f"{i:>4}  {fmt(w, '>12.7f')}  {k}")
    click.echo(
        f"({eq.membrane.n_dof} unknowns, {elapsed * 1e3:.1f} ms; omega in units of sqrt(mu/rho)/A)"
    )


@main.command()
@with_case(*CASE_KEYS)
@membrane_options
@json_flag
@click.option("--csv", "as_csv", is_flag=True, help="Print the nodal table as CSV.")
@out_option
def equilibrium(
    prestretch,
    pressure,
    voltage,
    material,
    electrode_mass,
    elements,
    order,
    as_json,
    as_csv,
    out_path,
    case,
):
    """Equilibrium shape and stretches at the nodes (paper §3, Figs 2–3).

    Columns: R, r, z, the stretches λ1 and λ2, the true field, and the nominal
    (s1, s2) and true (σ1, σ2) stresses.  With --case, in m, V/m and Pa.
    """
    if as_json and as_csv:
        raise click.UsageError("give at most one of --json and --csv")
    check_out(out_path)
    warm_up()
    t0 = time.perf_counter()
    eq = _equilibrium(prestretch, pressure, voltage, material, electrode_mass, elements, order)
    elapsed = time.perf_counter() - t0
    table = eq.table()
    flags = _flags(eq, case)
    summary = dict(eq.summary())
    summary["material"] = eq.membrane.material.name
    summary["flags"] = flags
    if case is not None:
        s = case.scales
        scale = {
            "R": s.length,
            "r": s.length,
            "z": s.length,
            "true_field": s.field,
            "s1": s.stress,
            "s2": s.stress,
            "sigma1": s.stress,
            "sigma2": s.stress,
        }
        table = {k: v * scale.get(k, 1.0) for k, v in table.items()}
        summary.update(
            case=case.name,
            pressure=float(s.from_pressure(eq.pressure)),
            voltage=float(s.from_voltage(eq.voltage)),
            apex_height=eq.apex_height * s.length,
            volume=eq.volume * s.volume,
            units={
                "R": "m",
                "r": "m",
                "z": "m",
                "true_field": "V/m",
                "s1": "Pa",
                "s2": "Pa",
                "sigma1": "Pa",
                "sigma2": "Pa",
                "pressure": "Pa",
                "voltage": "V",
                "apex_height": "m",
                "volume": "m^3",
            },
        )
    cols = list(table)
    record = summary | {k: v.tolist() for k, v in table.items()}
    record["stats"] = {"elapsed_s": elapsed, "unknowns": eq.membrane.n_dof}
    if out_path:
        import xarray as xr

        ds = xr.Dataset(
            {k: ("R", v) for k, v in table.items() if k != "R"}, coords={"R": ("R", table["R"])}
        )
        units = summary.get("units", {})
        for k in ds.variables:
            ds[k].attrs["units"] = units.get(k, eq.to_xarray()[k].attrs.get("units", ""))
        ds.attrs["flags"] = flags
        write_out(out_path, ds, record)
    if as_json:
        echo_json(record)
        return
    if as_csv:
        click.echo(",".join(cols))
        for row in zip(*table.values()):
            click.echo(",".join(fmt(v, ".12g") for v in row))
        return
    click.echo(_header(eq, case))
    for flag in flags:
        click.echo(f"warning: {flag}")
    click.echo("  ".join(f"{c:>10}" for c in cols))
    for row in zip(*table.values()):
        click.echo("  ".join(fmt(v, ">10.6g") for v in row))


@main.command()
def demo():
    """Print the paper's §4 table: ω1…ω7 at λ0 = 3, P = 0.1, φ² = 0.01."""
    from ..analyses import natural_modes, solve_equilibrium
    from ..membrane import Membrane

    c = PAPER_S4
    warm_up()
    t0 = time.perf_counter()
    eq = solve_equilibrium(Membrane(c["prestretch"]), c["pressure"], c["voltage"])
    md = natural_modes(eq, len(c["omega"]))
    elapsed = time.perf_counter() - t0
    click.echo("Zhu, Cai & Suo (2010) §4: λ0 = 3, pA/(μH) = 0.1, εΦ²/(μH²) = 0.01")
    click.echo(f"{'mode':>4}  {'paper':>6}  {'demembrane':>11}  {'difference':>10}  kind")
    for i, (p, w, k) in enumerate(zip(c["omega"], md.omega, md.kind), 1):
        click.echo(f"{i:>4}  {p:>6.1f}  {w:>11.5f}  {w - p:>+10.4f}  {k}")
    click.echo(
        f"apex height {eq.apex_height:.5f} A, volume {eq.volume:.5f} A^3 "
        f"({eq.membrane.n_dof} unknowns, solved in {elapsed * 1e3:.1f} ms)"
    )
