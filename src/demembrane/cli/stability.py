"""Commands for stability and tuning (paper §3, §5): critical, critical-curve, tune,
snap-through.  (The equilibrium path is in `cli.path`.)"""

from __future__ import annotations

import time

import click

from .. import present
from ..errors import InputError, NoEquilibriumError
from ..reports.progress import StagedProgress
from .app import main, warm_up
from .inputs import given_on_command_line, inputs
from .options import (
    group_quiet,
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
from .outputs import check_plot, emit, fmt, write_figure
from .results import membrane_values, new_result
from .tune_output import (
    curve_result,
    curve_text,
    snap_result,
    snap_text,
    state_flags,
    tune_result,
    tune_table,
)

MEMBRANE_KEYS = ("prestretch", "material", "electrode_mass")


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


def _fixed_load(given, find):
    """(voltage, pressure) of `critical`, the one to find None: the load flag given (with
    a case it overrides the case's), else with a case the case's load that --find keeps,
    else φ = 0."""
    has_v, has_p = given_on_command_line("voltage"), given_on_command_line("pressure")
    if has_v and has_p:
        raise click.UsageError(
            "give --voltage (for the critical pressure) or --pressure "
            "(for the critical voltage), not both"
        )
    if find is not None and given.case is None:
        raise click.UsageError("--find needs --case; without it use --voltage or --pressure")
    if find is not None and (has_v if find == "voltage" else has_p):
        other = "pressure" if find == "voltage" else "voltage"
        raise click.UsageError(f"--find {find} solves for the {find}: give --{other}, not --{find}")
    if has_p:
        return None, given.value("pressure")
    if has_v:
        return given.value("voltage"), None
    if given.case is not None:
        loads = given.case_setup().loads
        return (None, loads.pressure) if find == "voltage" else (loads.voltage, None)
    return 0.0, None


@main.command()
@inputs("static", *MEMBRANE_KEYS)
@prestretch_option()
@load_option(
    "voltage",
    "Fixed voltage (e.g. 1kV, or a bare normalised φ): the critical pressure at it.",
    None,
)
@load_option(
    "pressure",
    "Fixed pressure (e.g. 80Pa, or a bare normalised P): the critical voltage at it (0: the "
    "pure-voltage case).",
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
    try:
        if pressure is not None:
            c = critical_voltage(mem, pressure, harmonics=ns)
        else:
            c = critical_pressure(mem, voltage, harmonics=ns)
    except InputError as exc:
        raise _with_loads(exc, mem, voltage, pressure) from None
    elapsed = time.perf_counter() - t0
    result = _critical_result(inputs, mem, c, ns)
    result.flags = state_flags(mem, c.x, c.pressure, c.voltage, inputs.case, stable=False)
    result.stats = {"elapsed_s": elapsed, "unknowns": mem.n_dof}
    emit(result, as_json, out_path)
    if not as_json:
        _critical_text(c, result, inputs)


def _with_loads(exc, mem, voltage, pressure):
    """`exc` carrying the fixed load (and the flat membrane's critical voltage where it
    is the reason), so that an SI run restates it in Pa and V (`messages.in_case_units`)."""
    from ..analyses.flat import flat_critical_voltage

    if getattr(exc, "voltage", None) is None and getattr(exc, "pressure", None) is None:
        exc.voltage, exc.pressure = voltage, pressure
        if voltage is not None and "critical voltage" in str(exc):
            exc.critical_voltage = float(flat_critical_voltage(mem))
    return exc


def _critical_result(inputs, mem, c, ns):
    """The `Result` of `critical`: the membrane and the critical state (values only)."""
    result = new_result("critical", inputs)
    control = c.control  # the load found: fold_<control>, tension_lost_<control>
    result.values = membrane_values(mem) | {
        "control": control,
        "critical": c.to_dict()["critical"],
        "kind": c.kind,
        "harmonic": None if c.harmonic is None else int(c.harmonic),
        "family": c.family,
        "pressure": float(c.pressure),
        "voltage_dc": float(c.voltage),
        f"fold_{control}": None if c.fold is None else float(c.fold),
        "volume": float(c.volume),
        "apex_height": float(c.apex_height),
        "stretch1": float(c.stretch1),
        "stretch2": float(c.stretch2),
        "tension_lost": c.tension_lost is not None,
        f"tension_lost_{control}": None if c.tension_lost is None else float(c.tension_lost),
        "stability_harmonics": [int(n) for n in ns],
        "note": c.note,
    }
    return result


def _si(result, name, value=None):
    """Field `name` of `result` (or `value` of it) in the run's units, a float."""
    value = result.values[name] if value is None else value
    return float(result.convert(name, value))


def _critical_text(c, result, given):
    case, s = given.case, given.scales
    key = "pressure" if c.control == "pressure" else "voltage_dc"
    unit = ("Pa" if c.control == "pressure" else "V") if case is not None else ""
    click.echo(
        f"critical {c.control} at prestretch {given.value('prestretch'):g}: "
        f"{fmt(_si(result, key), '.8g')} {unit}".rstrip()
    )
    if case is not None:
        click.echo(
            f"  pressure {fmt(_si(result, 'pressure'))} Pa, "
            f"voltage {fmt(_si(result, 'voltage_dc'))} V"
        )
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
    fold = None if c.fold is None else _si(result, f"fold_{c.control}")
    checked = f"(harmonics {span(result.values['stability_harmonics'])} checked)"
    click.echo(f"  first instability: {_instability_words(c, fold, unit, checked)}")
    if c.note:
        click.echo(f"  note: {c.note}")
    for flag in result.flags:
        click.echo(f"warning: {flag}")


def _instability_words(c, fold, unit, checked) -> str:
    """What goes unstable at a critical state, with the harmonics checked."""
    if c.kind == "bifurcation":
        what = "the n = 0 torsional family" if c.harmonic == 0 else f"harmonic n = {c.harmonic}"
        fold = (
            f"before the fold at {c.control} {fmt(fold, '.8g')} {unit}".rstrip()
            if fold is not None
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
    harmonic; fold_pressure keeps the fold's).  With scales, in Pa and V: one curve
    for the case's prestretch, or one per --prestretch (A stays the case's).
    """
    from ..analyses.critical_curve import critical_curve

    ns = checked_harmonics(harmonics)
    check_plot(plot_path)
    lams = inputs.values("prestretch")
    _check_points(lams, points)
    mems = [inputs.membrane(lam).build() for lam in lams]
    warm_up()

    def curves(bar):  # a bar over the curves (on a terminal only)
        out = []
        for mem in mems:
            out.append(critical_curve(mem, points=points, harmonics=ns))
            bar("curves", len(out), len(mems))
        return out

    results = _with_bar("critical-curve", curves)
    result = curve_result(inputs, mems[0], lams, results, ns)
    emit(result, as_json, out_path)
    if plot_path:
        from ..plotting import plot_critical_curves

        write_figure(plot_path, lambda: plot_critical_curves(results))
    if not as_json:
        curve_text(result, lams, results, inputs.case is not None)


_VALUES = "A value, a comma list or start:stop:count."


def _with_bar(desc: str, run):
    """`run(bar)` with a progress bar of its stages (`StagedProgress`; on a terminal only,
    hidden by demembrane -q), closed when it returns."""
    bar = StagedProgress(desc, show=not group_quiet())
    try:
        return run(bar)
    finally:
        bar.close()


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
    tension; with --case, a true field above the breakdown field).  The output is one
    table `points`, a row per point (prestretch, ring_radius, pressure, voltage_dc,
    omega_1…omega_K, stable, unstable_harmonics, branch, point_flags, error); with a case
    (or the scale flags) in SI, frequency_hz_1…K beside omega.  With --case the case's
    point unless a flag overrides it (--prestretch 2:5:4, --voltage 0kV:2kV:5); A
    stays the case's, so the ring radius a = λ0·A changes with λ0.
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
    res = _with_bar("tune", lambda bar: run_tune(
        mems[0],
        Ps,
        phis,
        prestretches=lams,
        count=count,
        breakdown_field=inputs.breakdown_field,
        harmonic=harmonic,
        harmonics=ns,
        progress=bar,
    ))  # fmt: skip
    result = tune_result(inputs, mems[0], res, count, harmonic, ns)
    emit(result, as_json, out_path)
    x = "pressure" if len(lams) == 1 and len(Ps) > 1 else "prestretch"
    write_figure(plot_path, lambda: res.plot(x=x))
    if not as_json:
        tune_table(result)
    if res.points and all(p.omega is None for p in res.points):
        first = res.points[0]
        raise NoEquilibriumError(
            f"no point of the grid has an equilibrium, e.g. {first.error}",
            pressure=first.pressure,
            voltage=first.voltage,
        )


@main.command("snap-through")
@inputs("static", "prestretch", "voltage", "material")
@prestretch_option(1.2)
@load_option("voltage", "Fixed voltage, e.g. 1kV, or a bare normalised φ.")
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
    result = snap_result(inputs, mem, st)
    emit(result, as_json, out_path)
    write_figure(plot_path, st.plot)
    if not as_json:
        snap_text(result)
