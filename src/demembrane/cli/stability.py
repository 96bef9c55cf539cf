"""Commands for stability and tuning (paper §3, §5): critical, critical-curve, tune,
snap-through.  (The equilibrium path is in `cli.path`.)"""

from __future__ import annotations

import time

import click

from .. import present
from ..errors import NoEquilibriumError
from .app import main, warm_up
from .inputs import inputs
from .options import (
    harmonics_option,
    json_flag,
    load_option,
    material_option,
    membrane_options,
    mesh_options,
    out_option,
    plot_option,
    prestretch_option,
)
from .outputs import check_plot, echo_json, fmt, write_figure, write_out
from .tune_output import tune_dataset, tune_point, tune_table

MEMBRANE_KEYS = ("prestretch", "material", "electrode_mass")

#: The numbers of a critical or limit point that a case gives in SI.
STATE_KEYS = ("pressure", "voltage", "volume", "apex_height")

#: The help of --harmonics where the first instability is looked for.
HARMONICS_HELP = (
    "Harmonics n (nodal diameters) whose stability is checked, 0 ≤ n ≤ 200: the first "
    "instability is the axisymmetric fold or a bifurcation into one of them."
)


def checked_harmonics(text) -> tuple:
    """--harmonics parsed (one-line error, exit 2, before any work)."""
    from ..analyses import harmonic_numbers

    return harmonic_numbers(text, name="harmonics")


def span(ns) -> str:
    """Harmonic numbers as text (`analyses.equilibrium.span`)."""
    from ..analyses.equilibrium import span as text

    return text(ns)


#: The numbers of a snap-through's jump, and their normalised units.
JUMP_UNITS = {
    "pressure": "mu*H/A",
    "volume_before": "A^3",
    "volume_after": "A^3",
    "apex_height_before": "A",
    "apex_height_after": "A",
}


def state_flags(membrane, x, pressure, voltage, case, stable=None):
    """`cases.state_flags` of the state vector `x` (loss of tension, breakdown)."""
    from ..analyses import build_equilibrium
    from ..cases import state_flags as flags

    return flags(build_equilibrium(membrane, x, pressure, voltage, stable=stable), case)


def units(case, **extra) -> dict:
    """The ``units`` entry of a record with a case (pressure, voltage, volume, apex height
    and `extra`); empty without a case."""
    if case is None:
        return {}
    return {"units": present.si_units_of(STATE_KEYS) | extra}


def _fixed_load(given, find):
    """(voltage, pressure) of `critical`: the flags, or the case's load that --find keeps."""
    voltage, pressure = given.value("voltage"), given.value("pressure")
    if voltage is not None and pressure is not None:
        raise click.UsageError(
            "give --voltage (for the critical pressure) or --pressure "
            "(for the critical voltage), not both"
        )
    if given.case is not None:
        if voltage is not None or pressure is not None:
            raise click.UsageError(
                "with --case the fixed load comes from the case; use --find and --set"
            )
        loads = given.case_setup().loads
        if find == "voltage":
            pressure = loads.pressure
        else:
            voltage = loads.voltage
    elif find is not None:
        raise click.UsageError("--find needs --case; without it use --voltage or --pressure")
    return voltage, pressure


@main.command()
@inputs("static", *MEMBRANE_KEYS)
@prestretch_option()
@load_option("voltage", "Fixed φ: gives the critical pressure at this voltage.", None)
@load_option(
    "pressure",
    "Fixed P: gives the critical voltage at this pressure (P = 0: the pure-voltage case).",
    None,
)
@click.option(
    "--find",
    type=click.Choice(["pressure", "voltage"]),
    default=None,
    help="With --case: the critical pressure at the case's voltage (default) or "
    "the critical voltage at the case's pressure.",
)
@harmonics_option(HARMONICS_HELP)
@membrane_options("static")
@json_flag
@out_option
def critical(inputs, find, harmonics, as_json, out_path):
    """Critical state: the first instability along the loading path (Figs 4–5).

    With --voltage (default 0) it gives the critical pressure at that voltage;
    with --pressure it gives the critical voltage at that pressure.  The
    output says which (`control`).  The first instability is the peak of the
    p–v curve, where ω1 → 0 (the axisymmetric fold), or a bifurcation before
    it, where the lowest ω² of a harmonic n of --harmonics crosses zero
    (`kind`, `harmonic`; `fold` keeps the fold's value).
    """
    from ..analyses import critical_pressure, critical_voltage

    ns = checked_harmonics(harmonics)
    voltage, pressure = _fixed_load(inputs, find)
    mem = inputs.membrane().build()
    warm_up()
    t0 = time.perf_counter()
    if pressure is not None:
        c = critical_voltage(mem, pressure, harmonics=ns)
    else:
        c = critical_pressure(mem, voltage or 0.0, harmonics=ns)
    elapsed = time.perf_counter() - t0
    case = inputs.case
    d = present.record_to_si(c.to_dict(), inputs.scales, STATE_KEYS)
    for key in ("fold", "tension_lost"):  # values of the controlled load
        if d[key] is not None:
            d[key] = present.quantity(c.control, d[key], inputs.scales)
    if case is not None:
        d.update(case=case.name, normalised={"pressure": c.pressure, "voltage": c.voltage})
        d |= units(case)
    d["flags"] = state_flags(mem, c.x, c.pressure, c.voltage, case, stable=False)
    d["stats"] = {"elapsed_s": elapsed, "unknowns": mem.n_dof}
    if out_path:
        write_out(out_path, None, d)
    if as_json:
        echo_json(d)
        return
    _critical_text(c, d, inputs)


def _critical_text(c, d, given):
    case, s = given.case, given.scales
    unit = ("Pa" if c.control == "pressure" else "V") if case is not None else ""
    value = d["pressure"] if c.control == "pressure" else d["voltage"]
    click.echo(
        f"critical {c.control} at prestretch {given.value('prestretch'):g}: "
        f"{fmt(value, '.8g')} {unit}".rstrip()
    )
    if case is not None:
        click.echo(f"  pressure {fmt(d['pressure'])} Pa, voltage {fmt(d['voltage'])} V")
        click.echo(
            f"  volume {fmt(present.quantity('volume', c.volume, s, 'ml'))} ml, apex height "
            f"{fmt(present.quantity('apex_height', c.apex_height, s, 'mm'))} mm, apex "
            f"stretches {c.stretch1:.6g}, {c.stretch2:.6g}"
        )
    else:
        click.echo(f"  pressure {fmt(c.pressure, '.8g')}, voltage {fmt(c.voltage, '.8g')}")
        click.echo(
            f"  volume {fmt(c.volume)} A^3, apex height {fmt(c.apex_height)} A, "
            f"apex stretches {c.stretch1:.6g}, {c.stretch2:.6g}"
        )
    click.echo(f"  first instability: {_instability_words(c, d, unit)}")
    if c.note:
        click.echo(f"  note: {c.note}")
    for flag in d["flags"]:
        click.echo(f"warning: {flag}")


def _instability_words(c, d, unit) -> str:
    """What goes unstable at a critical state, with the harmonics checked."""
    checked = f"(harmonics {d['harmonics']} checked)"
    if c.kind == "bifurcation":
        what = "the n = 0 torsional family" if c.harmonic == 0 else f"harmonic n = {c.harmonic}"
        fold = (
            f"before the fold at {c.control} {fmt(d['fold'], '.8g')} {unit}".rstrip()
            if d["fold"] is not None
            else "the path has no fold"
        )
        return f"bifurcation into {what}, {fold} {checked}"
    if c.kind == "loss of tension":
        return f"loss of tension of the flat membrane, every harmonic at once {checked}"
    return f"fold (axisymmetric, n = 0) {checked}"


def _check_harmonic(harmonic: int) -> None:
    """Refuse --harmonic outside 0 … 200 (exit 2)."""
    if not 0 <= harmonic <= 200:
        raise click.BadParameter(
            f"must be an integer from 0 to 200, got {harmonic}", param_hint="--harmonic"
        )


def _check_points(lams, points):
    from ..analyses.critical_curve import MAX_CURVE_POINTS

    if isinstance(points, int) and 3 <= points <= MAX_CURVE_POINTS:
        # ~5 ms a point: the curves together are kept to minutes (checked before any work)
        if len(lams) * points > 10 * MAX_CURVE_POINTS:
            raise click.UsageError(
                f"--prestretch × --points gives {len(lams) * points} points; at most "
                f"{10 * MAX_CURVE_POINTS} are allowed"
            )
    else:
        raise click.UsageError(
            f"--points must be an integer from 3 to {MAX_CURVE_POINTS}, got {points}"
        )


@main.command("critical-curve")
@inputs("static", *MEMBRANE_KEYS)
@prestretch_option(
    "1.5,2,3,4", "Prestretches: a value, a comma list or start:stop:count.", values=True
)
@click.option("--points", type=int, default=40, show_default=True, help="Points per curve.")
@harmonics_option(HARMONICS_HELP)
@membrane_options("static")
@json_flag
@out_option
@plot_option("Write the curves in the (P, φ) plane (normalised) to .png, .pdf or .svg.")
def critical_curve_cmd(inputs, points, harmonics, as_json, out_path, plot_path):
    """Critical curves in the (P, φ) plane by fold continuation (Fig. 5).

    Each curve runs from the pure-pressure end (φ = 0) to the pure-voltage
    end (P = 0).  At each voltage the pressure is the first instability: the
    fold, or a bifurcation into a harmonic n of --harmonics before it (kind,
    harmonic; fold_pressure keeps the fold's).  With --case, one curve for the
    case's membrane, in Pa and V.
    """
    from ..analyses.critical_curve import critical_curve

    ns = checked_harmonics(harmonics)
    check_plot(plot_path)
    lams = inputs.values("prestretch")
    _check_points(lams, points)
    mems = [inputs.membrane(lam).build() for lam in lams]
    warm_up()
    s, case = inputs.scales, inputs.case
    curves, results = [], []
    for lam, mem in zip(lams, mems):
        cc = critical_curve(mem, points=points, harmonics=ns)
        results.append(cc)
        curves.append(
            {
                "prestretch": lam,
                "pressure": present.quantity("pressure", cc.pressure, s).tolist(),
                "voltage": present.quantity("voltage", cc.voltage, s).tolist(),
                "kind": cc.kind.tolist(),
                "harmonic": [None if n < 0 else int(n) for n in cc.harmonic],
                "fold_pressure": present.quantity("pressure", cc.fold_pressure, s).tolist(),
                "harmonics": span(ns),
                "elapsed_s": cc.stats["elapsed_s"],
            }
        )
    if out_path:
        # .nc/.csv: the curves one after another over `point`, each point with its prestretch
        from ..io import dataset_from_record

        table = {"prestretch": [c["prestretch"] for c in curves for _ in c["pressure"]]}
        for key in ("pressure", "voltage", "kind", "harmonic", "fold_pressure"):
            table[key] = [-1 if v is None else v for c in curves for v in c[key]]
        record = {"curves": curves} | units(case)
        write_out(out_path, dataset_from_record(table | units(case)), record)
    if plot_path:
        from ..plotting import plot_critical_curves

        write_figure(plot_path, lambda: plot_critical_curves(results))
    if as_json:
        echo_json({"curves": curves} | units(case))
        return
    for c in curves:
        click.echo(
            f"prestretch {c['prestretch']:g} ({len(c['pressure'])} points, {c['elapsed_s']:.2f} s)"
        )
        unit = " (Pa, V)" if case is not None else ""
        click.echo(f"  {'pressure':>10}  {'voltage':>10}  first instability{unit}")
        for P, f, kind, n in zip(c["pressure"], c["voltage"], c["kind"], c["harmonic"]):
            what = f"{kind} (n = {n})" if kind == "bifurcation" else kind
            click.echo(f"  {fmt(P, '>10.6g')}  {fmt(f, '>10.6g')}  {what}")
        click.echo(f"  (harmonics {c['harmonics']} checked)")


_VALUES = "A value, a comma list or start:stop:count."


@main.command()
@inputs("static", *MEMBRANE_KEYS, "pressure", "voltage")
@prestretch_option("3", _VALUES, values=True)
@load_option("pressure", _VALUES, "0", values=True)
@load_option("voltage", _VALUES, "0", values=True)
@click.option(
    "--count", type=int, default=1, show_default=True, help="Number of frequencies per point."
)
@click.option(
    "--harmonic",
    type=int,
    default=0,
    show_default=True,
    help="The harmonic n (nodal diameters, 0 to 200) whose frequencies are tuned: 0 the "
    "axisymmetric r–z modes, n ≥ 1 the modes with n nodal diameters.",
)
@harmonics_option("Harmonics n whose stability each point checks, 0 ≤ n ≤ 200.")
@membrane_options("static")
@json_flag
@out_option
@plot_option("Write ω1 against the prestretch (or the pressure) to .png, .pdf or .svg.")
def tune(inputs, count, harmonic, harmonics, as_json, out_path, plot_path):
    """Natural frequencies over a grid of prestretch, pressure and voltage (Figs 8–9).

    The points are the Cartesian product of the three flags; every value is checked
    before any work.  The frequencies are those of --harmonic; stable means stable
    against every harmonic of --harmonics.  A point beyond the critical state gets
    omega null and an error message.  Each point carries its flags (loss of
    tension; with --case, a true field above the breakdown field).  --out keeps
    every point: .nc/.csv have omega1…omegaK (and frequency_hz1…K with --case),
    stable, unstable_harmonics, flags (joined by '; ') and error per point; .json
    the same record as --json.  With --case, the case's point (vary it with --set), in Hz.
    """
    from ..analyses import tune as run_tune
    from ..analyses.tuning import MAX_POINTS as MAX_TUNE_POINTS
    from ..membrane import check_loads

    lams, Ps, phis = (inputs.values(k) for k in ("prestretch", "pressure", "voltage"))
    if not (isinstance(count, int) and count >= 1):
        raise click.BadParameter(f"must be ≥ 1, got {count}", param_hint="--count")
    _check_harmonic(harmonic)
    ns = checked_harmonics(harmonics)
    check_plot(plot_path)
    n_points = len(lams) * len(Ps) * len(phis)
    if n_points > MAX_TUNE_POINTS:
        raise click.UsageError(
            f"--prestretch × --pressure × --voltage gives {n_points} points; "
            f"at most {MAX_TUNE_POINTS} are allowed"
        )
    mems = [inputs.membrane(lam).build() for lam in lams]
    for P, phi in [(P, 0.0) for P in Ps] + [(0.0, phi) for phi in phis]:
        check_loads(P, phi)  # every load before any work
    warm_up()
    m0 = mems[0]
    res = run_tune(
        m0,
        Ps,
        phis,
        prestretches=lams,
        count=count,
        breakdown_field=inputs.breakdown_field,
        harmonic=harmonic,
        harmonics=ns,
    )
    points = [tune_point(p.to_dict(), inputs.scales) for p in res.points]
    record = {"points": points, "harmonic": harmonic, "harmonics": span(ns), "stats": res.stats}
    record |= units(inputs.case, frequency_hz="Hz", omega="sqrt(mu/rho)/A")
    if out_path:
        table_units = units(inputs.case).get("units", {})
        write_out(out_path, tune_dataset(points, count, inputs.case, table_units), record)
    x = "pressure" if len(lams) == 1 and len(Ps) > 1 else "prestretch"
    write_figure(plot_path, lambda: res.plot(x=x))
    if as_json:
        echo_json(record)
    else:
        tune_table(points, record, hz=inputs.case is not None)
    if points and all(p["omega"] is None for p in points):
        raise NoEquilibriumError(
            f"no point of the grid has an equilibrium, e.g. {points[0]['error']}"
        )


@main.command("snap-through")
@inputs("static", "prestretch", "voltage", "material")
@prestretch_option(1.2)
@load_option("voltage", "Fixed φ.")
@material_option("gent:jm=97.2", "A strain-stiffening material, e.g. gent:jm=97.2.")
@mesh_options("Number of finite elements.", "Polynomial order of the elements.")
@json_flag
@out_option
@plot_option("Write the p–v curve with both limit points and the jumps to .png, .pdf or .svg.")
def snap_through_cmd(inputs, as_json, out_path, plot_path):
    """Snap-through of a strain-stiffening membrane: both limit points and the jumps."""
    from ..analyses.snap import snap_through
    from ..errors import NumericalError

    check_plot(plot_path)
    mem = inputs.membrane().build()
    warm_up()
    try:
        st = snap_through(mem, inputs.value("voltage"))
    except NumericalError as exc:
        # the library's hint names its keyword stop_pressure, not an option of this command
        exc.args = (str(exc).split("; trace further")[0],)
        raise
    case, s = inputs.case, inputs.scales
    d = st.to_dict()
    for key in ("maximum", "minimum"):
        lp = getattr(st, key)
        d[key]["flags"] = state_flags(mem, lp.x, lp.pressure, lp.voltage, case, stable=False)
        d[key] = present.record_to_si(d[key], s, STATE_KEYS)
    for key in ("jump_up", "jump_down"):
        d[key] = present.record_to_si(d[key], s, units=JUMP_UNITS)
    d |= units(case)
    if out_path:
        write_out(out_path, None, d)
    write_figure(plot_path, st.plot)
    if as_json:
        echo_json(d)
        return
    vu, lu = ("m^3", "m") if case is not None else ("A^3", "A")
    for key in ("maximum", "minimum"):
        p = d[key]
        click.echo(
            f"{key}: pressure {fmt(p['pressure'], '.8g')}, volume {fmt(p['volume'])} {vu}, "
            f"apex stretch {p['apex_stretch']:.6g}"
        )
        for flag in p["flags"]:
            click.echo(f"  warning: {flag}")
    for key in ("jump_up", "jump_down"):
        j = d[key]
        click.echo(
            f"{key.replace('_', ' ')} at pressure {j['pressure']:.8g}: volume "
            f"{j['volume_before']:.6g} -> {j['volume_after']:.6g} {vu}, apex height "
            f"{j['apex_height_before']:.6g} -> {j['apex_height_after']:.6g} {lu}"
        )
