"""Commands for equilibrium and natural modes (paper §3–4): modes (the whole spectrum),
equilibrium, demo."""

from __future__ import annotations

import time

import click
import numpy as np

from .. import present
from ..errors import InputError
from ..materials.point import compiled_kernels
from ..output import Table
from .app import main, one_off, warm_up
from .inputs import inputs
from .options import json_flag, out_option, plot_option, static_options
from .outputs import check_out, check_plot, emit, fmt, write_figure
from .results import membrane_values, new_result, state_values
from .spectrum import check_animation, modes_out_option, shown, span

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


def _header(eq, case=None, spectrum=None) -> str:
    if case is not None:
        s = case.scales
        radii = f" (A {fmt(s.radius * 1e3)} mm, ring {fmt(s.radius * eq.prestretch * 1e3)} mm)"
        return (
            f"case {case.name}: prestretch {eq.prestretch:g}{radii}, pressure "
            f"{present.quantity('pressure', eq.pressure, s):.6g} Pa, voltage "
            f"{present.quantity('voltage', eq.voltage, s):.6g} V, "
            f"{eq.membrane.material!r}\n"
            f"apex height {fmt(present.quantity('apex_height', eq.apex_height, s, 'mm'))} mm, "
            f"volume {fmt(present.quantity('volume', eq.volume, s, 'ml'))} ml, apex stretch "
            f"{eq.apex_stretch:.6g}, {_stability(eq, spectrum)}"
        )
    return (
        f"prestretch {eq.prestretch:g}, pressure {fmt(eq.pressure, 'g')}, "
        f"voltage {fmt(eq.voltage, 'g')}, "
        f"{eq.membrane.material!r}\napex height {fmt(eq.apex_height)} A, "
        f"volume {fmt(eq.volume)} A^3, apex stretch {eq.apex_stretch:.6g}, "
        f"{_stability(eq, spectrum)}"
    )


def _stability(eq, spectrum=None) -> str:
    """The stability over the harmonics checked, e.g. "stable (n = 0…8)" or "UNSTABLE
    against n = 1, 2 (of n = 0…8)"; with a spectrum, also its harmonics (ω² < 0)."""
    ns = set(eq.harmonics)
    bad = set(eq.unstable_harmonics)
    if spectrum is not None:
        ns |= set(spectrum.harmonics)
        bad |= set(spectrum.harmonic[spectrum.omega_squared < 0].tolist())
    ns = sorted(ns)
    span = f"n = {ns[0]}…{ns[-1]}" if ns == list(range(ns[0], ns[-1] + 1)) else f"n in {ns}"
    lost = bool(eq.tension_lost.any())
    caveat = "; tension lost: harmonics beyond these may be unstable" if lost else ""
    if eq.stable and not bad:
        return f"stable ({span}{caveat})"
    listed = ", ".join(map(str, sorted(bad)))
    return f"UNSTABLE against n = {listed} (of {span}{caveat})" if listed else "UNSTABLE"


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
@click.option(
    "--harmonics",
    default="0:8",
    show_default=True,
    metavar="N|A:B",
    help="Harmonics n (nodal diameters) to compute, 0 ≤ n ≤ 200.  0 alone gives the "
    "paper's axisymmetric list (eq 23, r–z modes only).",
)
@click.option(
    "--count",
    type=int,
    default=None,
    help="Modes per harmonic family (n = 0 has two: r–z and torsional); default 10, "
    "or the paper's 7 with --harmonics 0 alone.",
)
@json_flag
@modes_out_option
@click.option(
    "--animate",
    "animate_path",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write an animation of --mode about the inflated shape (.gif, or .mp4 with ffmpeg).",
)
@click.option(
    "--mode",
    "mode_text",
    default=None,
    metavar="N,K[,KIND]",
    help="The mode to animate: harmonic n and index k within its kind; KIND out "
    "(out-of-plane, the default), in (in-plane) or torsion (n = 0 torsional).",
)
@plot_option(
    "Write the frequency ladder, ω of every mode against n (normalised), to .png, .pdf or .svg."
)
@one_off
def modes(inputs, harmonics, count, as_json, out_path, animate_path, mode_text, plot_path):
    """Natural frequencies of every harmonic n about the equilibrium, sorted by ω.

    A mode with n nodal diameters moves as (u_r cos nθ, u_θ sin nθ, u_z cos nθ);
    n ≥ 1 modes come in pairs (multiplicity 2).  Kinds, by the kinetic energy along
    the surface's normal and tangents: out-of-plane, radial, torsional or mixed; k
    counts the modes of each n within its kind (out-of-plane, in-plane, torsional).
    The list is complete below the ω it states: above it, modes of harmonics
    beyond --harmonics or beyond --count may be missing.  --harmonics 0 alone
    lists the paper's axisymmetric (r–z) modes; the n = 0 torsional modes (u_θ
    alone) come with any range, e.g. --harmonics 0:1.  With scales (--case or the
    scale flags), in rad/s and Hz.
    """
    from ..analyses import harmonic_numbers, mode_spectrum
    from ..analyses.mode_spectrum import DEFAULT_COUNT
    from ..cases import state_flags

    ns = harmonic_numbers(harmonics, name="harmonics")
    if count is None:
        count = len(PAPER_S4["omega"]) if ns == (0,) else DEFAULT_COUNT
    mode = check_animation(animate_path, mode_text, ns, count)
    check_plot(plot_path)
    warm_up()
    _warm_spectrum()
    t0 = time.perf_counter()
    eq = _equilibrium(inputs)
    sp, left_out = shown(mode_spectrum(eq, harmonics=ns, count=count), ns)
    elapsed = time.perf_counter() - t0
    case = inputs.case
    flags = state_flags(eq, case)
    result = _modes_result(inputs, eq, sp, flags, _modes_stats(eq, sp, elapsed), left_out)
    if out_path and out_path.lower().endswith(".vtu"):
        _write_vtu(out_path, sp, result)
    if mode is not None:
        sp.animate(animate_path, mode)
    write_figure(plot_path, sp.plot)
    vtu = out_path is not None and out_path.lower().endswith(".vtu")
    emit(result, as_json, None if vtu else out_path)
    if as_json:
        return
    _modes_table(eq, sp, case, flags, elapsed, left_out)


def _modes_stats(eq, sp, elapsed) -> dict:
    """The `stats` of the modes record: time, unknowns, mesh and Newton iterations."""
    return {
        "elapsed_s": elapsed,
        "unknowns": eq.membrane.n_dof,
        "unknowns_per_harmonic": sp.stats.get("unknowns"),
        "elements": eq.membrane.elements,
        "order": eq.membrane.order,
        "newton_iterations": eq.stats.newton_iterations,
    }


def _warm_spectrum():
    """Load the compiled harmonic kernels on a tiny problem (timings exclude start-up)."""
    if not compiled_kernels():
        return
    from ..analyses import mode_spectrum, solve_equilibrium
    from ..membrane import Membrane

    eq = solve_equilibrium(Membrane(2.0, elements=4, order=6), 0.01, 0.01)
    mode_spectrum(eq, harmonics=(0, 1), count=2)


def _modes_result(inputs, eq, sp, flags, stats, left_out):
    """The `Result` of `modes`: the membrane, the state, and the table `modes` (one row
    per mode: n, k, family, kind, multiplicity, ω and the kinetic-energy shares); the
    mode shapes go to .nc only."""
    from ..analyses.mode_spectrum import CYLINDRICAL_SHARES, SURFACE_SHARES

    result = new_result("modes", inputs)
    result.values = membrane_values(eq.membrane) | state_values(eq)
    result.values |= {
        "harmonics": [int(n) for n in sp.harmonics],
        "count": int(sp.count),
        "complete_below": float(sp.complete_below),
        "torsion_left_out": bool(left_out),
    }
    columns = {"mode": list(range(1, len(sp) + 1))}
    columns |= {k: getattr(sp, k) for k in ("harmonic", "index", "family", "kind")}
    columns |= {"multiplicity": sp.multiplicity, "omega": sp.omega}
    for j, name in enumerate(SURFACE_SHARES):
        columns[f"share_{name}"] = sp.surface_shares[:, j]
    for j, name in enumerate(CYLINDRICAL_SHARES):
        columns[f"share_{name}"] = sp.cylindrical_shares[:, j]
    result.tables["modes"] = Table("mode", {k: list(v) for k, v in columns.items()})
    result.flags = list(flags)
    result.notes = [sp.note] if sp.note else []
    result.stats = stats
    result.extra = lambda: sp.to_xarray()[["shape"]]  # for .nc only (xarray is slow to load)
    return result


def _write_vtu(path, sp, result):
    """--out .vtu: the revolved surface with every mode (ParaView), with the Hz of each
    mode and `complete_below` in its field data when the run has scales."""
    from ..plotting.vtu import write_vtu

    extra = {}
    if result.scales is not None:
        record = result.to_json()
        extra = {"frequency_hz": record["modes"]["frequency_hz"]}
        extra["complete_below_hz"] = record["complete_below_hz"]
    try:
        write_vtu(sp, path, field_data=extra)
    except OSError as exc:
        raise InputError(f"--out {path}: cannot write ({exc.strerror or exc})") from None


def _modes_table(eq, sp, case, flags, elapsed, left_out):
    """The text table of `modes`: ω normalised, or with a case in rad/s and Hz."""
    click.echo(_header(eq, case, sp))
    for flag in flags:
        click.echo(f"warning: {flag}")
    s = None if case is None else case.scales
    w = sp.omega if s is None else present.quantity("omega", sp.omega, s)
    hz = None if s is None else present.quantity("omega", sp.omega, s, "Hz")
    click.echo(_scope(sp, case, left_out))
    head = f"{'n':>3} {'k':>3}  {'kind':<12}  {'mult':>4}  "
    head += f"{'omega':>12}" if s is None else f"{'ω (rad/s)':>12}  {'f (Hz)':>10}"
    click.echo(head)
    line_drawn = left_out  # the paper's list: its scope line says where it is complete
    for i in range(len(sp)):
        if not line_drawn and sp.omega[i] >= sp.complete_below:
            click.echo(
                f"  --- complete below {_below(sp, s)}; above, modes may be missing between "
                "these ---"
            )
            line_drawn = True
        row = (
            f"{sp.harmonic[i]:>3} {sp.index[i]:>3}  {sp.kind[i]:<12}  "
            f"{sp.multiplicity[i]:>4}  {fmt(w[i], '>12.7f' if s is None else '>12.4f')}"
        )
        click.echo(row + (f"  {fmt(hz[i], '>10.4f')}" if hz is not None else ""))
    if sp.note:
        click.echo(f"note: {sp.note}")
    unit = "omega in units of sqrt(mu/rho)/A" if s is None else "ω = 2π f"
    click.echo(
        f"({sp.stats.get('unknowns')} nodal values per harmonic, {elapsed * 1e3:.1f} ms; "
        f"{unit}; mult 2: a pair, cos n theta and sin n theta)"
    )


def _below(sp, s) -> str:
    """`complete_below` in words: normalised, or in rad/s and Hz with the scales `s`."""
    if s is None:
        return f"omega = {fmt(sp.complete_below)}"
    w = present.quantity("omega", sp.complete_below, s)
    hz = present.quantity("omega", sp.complete_below, s, "Hz")
    return f"omega = {fmt(w)} rad/s ({fmt(hz)} Hz)"


def _scope(sp, case, left_out) -> str:
    """The line that says what the list holds and below which ω it is complete."""
    below = _below(sp, None if case is None else case.scales)
    if left_out:
        return (
            f"the paper's axisymmetric r–z modes (n = 0), {sp.count} lowest; the spectrum "
            f"of every n is complete only below {below} (n ≥ 1 and n = 0 torsional modes "
            "lie between these: --harmonics 0:8 lists them)"
        )
    head = f"harmonics {span(sp.harmonics)}, {sp.count} modes per family, sorted by omega; "
    if not sp.complete_below > 0:
        return head + "NOT complete at any omega (see the note below the table)"
    return head + f"complete below {below}: every mode below it is listed"


@main.command()
@inputs("static", *CASE_KEYS)
@static_options
@json_flag
@click.option("--csv", "as_csv", is_flag=True, help="Print the nodal table as CSV.")
@out_option
@plot_option("Write the shape z(r) (normalised by A) to .png, .pdf or .svg.")
@one_off
def equilibrium(inputs, as_json, as_csv, out_path, plot_path):
    """Equilibrium shape and stretches at the nodes (paper §3, Figs 2–3).

    Columns: R, r, z, the stretches λ1 and λ2, the true field, and the nominal
    (s1, s2) and true (σ1, σ2) stresses.  With scales (--case or the scale flags), in m,
    V/m and Pa.
    """
    from ..cases import state_flags

    if as_json and as_csv:
        raise click.UsageError("give at most one of --json and --csv")
    check_out(out_path)
    check_plot(plot_path)
    warm_up()
    t0 = time.perf_counter()
    eq = _equilibrium(inputs)
    elapsed = time.perf_counter() - t0
    write_figure(plot_path, eq.plot)
    case = inputs.case
    flags = state_flags(eq, case)
    result = new_result("equilibrium", inputs)
    result.values = membrane_values(eq.membrane) | state_values(eq)
    result.values |= {"branch": eq.branch, "note": eq.note}
    result.tables["nodes"] = Table("node", {k: list(v) for k, v in eq.table().items()})
    result.flags = flags
    result.stats = {"elapsed_s": elapsed, "unknowns": eq.membrane.n_dof}
    emit(result, as_json, out_path)
    if as_json:
        return
    # the nodal table in the run's units (SI with scales), without loading xarray
    table = {k: np.asarray(result.convert(k, v)) for k, v in eq.table().items()}
    if as_csv:
        from ..output.tables import header

        nodal = [header(result, k) for k in eq.table()]  # the nodal columns alone
        text = result.csv_tables()["nodes"][nodal].to_csv(index=False, float_format="%.12g")
        click.echo(text, nl=False)
        return
    click.echo(_header(eq, case))
    for flag in flags:
        click.echo(f"warning: {flag}")
    click.echo("  ".join(f"{c:>10}" for c in table))
    if case is not None:  # the units of the columns (m, V/m, Pa)
        click.echo(
            "  ".join(f"{result.unit(c) if result.unit(c) != '1' else '':>10}" for c in table)
        )
    for row in zip(*table.values()):
        click.echo("  ".join(fmt(v, ">10.6g") for v in row))


@main.command()
@json_flag
@out_option
@one_off
def demo(as_json, out_path):
    """Print the paper's §4 table: ω1…ω7 at λ0 = 3, P = 0.1, φ² = 0.01."""
    from ..analyses import natural_modes, solve_equilibrium
    from ..membrane import Membrane
    from ..output import Result

    c = PAPER_S4
    warm_up()
    t0 = time.perf_counter()
    eq = solve_equilibrium(Membrane(c["prestretch"]), c["pressure"], c["voltage"])
    md = natural_modes(eq, count=len(c["omega"]))
    elapsed = time.perf_counter() - t0
    result = Result("demo", values=membrane_values(eq.membrane) | state_values(eq))
    columns = {"mode": list(range(1, len(md.omega) + 1)), "paper_omega": c["omega"]}
    columns |= {"omega": list(md.omega), "kind": list(md.kind)}
    result.tables["modes"] = Table("mode", columns)
    result.notes = ["Zhu, Cai & Suo (2010) §4; the paper gives ω to one decimal"]
    result.stats = {"elapsed_s": elapsed, "unknowns": eq.membrane.n_dof}
    emit(result, as_json, out_path)
    if as_json:
        return
    click.echo("Zhu, Cai & Suo (2010) §4: λ0 = 3, pA/(μH) = 0.1, εΦ²/(μH²) = 0.01")
    click.echo(f"{'mode':>4}  {'paper':>6}  {'demembrane':>11}  {'difference':>10}  kind")
    for i, (p, w, k) in enumerate(zip(c["omega"], md.omega, md.kind), 1):
        click.echo(f"{i:>4}  {p:>6.1f}  {w:>11.5f}  {w - p:>+10.4f}  {k}")
    click.echo(
        f"apex height {eq.apex_height:.5f} A, volume {eq.volume:.5f} A^3 "
        f"({eq.membrane.n_dof} unknowns, solved in {elapsed * 1e3:.1f} ms)"
    )
