"""Commands for stability and tuning (paper §3, §5): critical, critical-curve, tune,
snap-through, path."""

from __future__ import annotations

import time

import click
from click.core import ParameterSource

from ..errors import NoEquilibriumError
from .app import (
    echo_json,
    fmt,
    json_flag,
    main,
    make_membrane,
    mesh_options,
    out_option,
    parse_values,
    warm_up,
    with_case,
    write_out,
)

MEMBRANE_KEYS = ("prestretch", "material", "electrode_mass")


def _state_flags(membrane, x, pressure, voltage, case, stable=None):
    """`cases.state_flags` of the state vector `x` (loss of tension, breakdown)."""
    from ..analyses.equilibrium import build_equilibrium
    from ..cases import state_flags

    return state_flags(build_equilibrium(membrane, x, pressure, voltage, stable=stable), case)


def _si(case):
    """(pressure, voltage, volume, length) scale factors; all 1 without a case."""
    if case is None:
        return 1.0, 1.0, 1.0, 1.0
    s = case.scales
    return s.pressure, s.voltage, s.volume, s.length


def _units(case, **extra):
    if case is None:
        return {}
    return {
        "units": {"pressure": "Pa", "voltage": "V", "volume": "m^3", "apex_height": "m", **extra}
    }


@main.command()
@with_case(*MEMBRANE_KEYS)
@click.option("--prestretch", type=float, default=3.0, show_default=True, help="λ0 = a/A (≥ 1).")
@click.option(
    "--voltage",
    type=float,
    default=None,
    help="Fixed φ: gives the critical pressure at this voltage.",
)
@click.option(
    "--pressure",
    type=float,
    default=None,
    help="Fixed P: gives the critical voltage at this pressure (P = 0: the pure-voltage case).",
)
@click.option(
    "--find",
    type=click.Choice(["pressure", "voltage"]),
    default=None,
    help="With --case: the critical pressure at the case's voltage (default) or "
    "the critical voltage at the case's pressure.",
)
@mesh_options
@json_flag
@out_option
def critical(
    prestretch,
    voltage,
    pressure,
    find,
    material,
    electrode_mass,
    elements,
    order,
    as_json,
    out_path,
    case,
):
    """Critical state: the peak of the p–v curve, where ω1 → 0 (Figs 4–5).

    With --voltage (default 0) it gives the critical pressure at that voltage;
    with --pressure it gives the critical voltage at that pressure.  The
    output says which (`control`).
    """
    from ..analyses.critical import critical_pressure, critical_voltage

    if voltage is not None and pressure is not None:
        raise click.UsageError(
            "give --voltage (for the critical pressure) or --pressure "
            "(for the critical voltage), not both"
        )
    if case is not None:
        if voltage is not None or pressure is not None:
            raise click.UsageError(
                "with --case the fixed load comes from the case; use --find and --set"
            )
        norm = case.normalised()
        if find == "voltage":
            pressure = norm["pressure"]
        else:
            voltage = norm["voltage"]
    elif find is not None:
        raise click.UsageError("--find needs --case; without it use --voltage or --pressure")
    mem = make_membrane(prestretch, material, electrode_mass, elements, order)
    warm_up()
    t0 = time.perf_counter()
    if pressure is not None:
        c = critical_voltage(mem, pressure)
    else:
        c = critical_pressure(mem, voltage or 0.0)
    elapsed = time.perf_counter() - t0
    d = c.to_dict()
    sp, sv, svol, sl = _si(case)
    if case is not None:
        d.update(
            case=case.name,
            pressure=c.pressure * sp,
            voltage=c.voltage * sv,
            volume=c.volume * svol,
            apex_height=c.apex_height * sl,
            normalised={"pressure": c.pressure, "voltage": c.voltage},
            **_units(case),
        )
    d["flags"] = _state_flags(mem, c.x, c.pressure, c.voltage, case, stable=False)
    d["stats"] = {"elapsed_s": elapsed, "unknowns": mem.n_dof}
    if out_path:
        write_out(out_path, None, d)
    if as_json:
        echo_json(d)
        return
    unit = ("Pa" if c.control == "pressure" else "V") if case is not None else ""
    value = d["pressure"] if c.control == "pressure" else d["voltage"]
    click.echo(
        f"critical {c.control} at prestretch {prestretch:g}: {fmt(value, '.8g')} {unit}".rstrip()
    )
    if case is not None:
        click.echo(f"  pressure {fmt(d['pressure'])} Pa, voltage {fmt(d['voltage'])} V")
        click.echo(
            f"  volume {fmt(d['volume'] * 1e6)} ml, apex height "
            f"{fmt(d['apex_height'] * 1e3)} mm, apex stretches {c.stretch1:.6g}, "
            f"{c.stretch2:.6g}"
        )
    else:
        click.echo(f"  pressure {fmt(c.pressure, '.8g')}, voltage {fmt(c.voltage, '.8g')}")
        click.echo(
            f"  volume {fmt(c.volume)} A^3, apex height {fmt(c.apex_height)} A, "
            f"apex stretches {c.stretch1:.6g}, {c.stretch2:.6g}"
        )
    for flag in d["flags"]:
        click.echo(f"warning: {flag}")


@main.command("critical-curve")
@with_case("prestretch", "material", "electrode_mass", text=("prestretch",))
@click.option(
    "--prestretch",
    default="1.5,2,3,4",
    show_default=True,
    help="Prestretches: a value, a comma list or start:stop:count.",
)
@click.option("--points", type=int, default=40, show_default=True, help="Points per curve.")
@mesh_options
@json_flag
@out_option
def critical_curve_cmd(
    prestretch, points, material, electrode_mass, elements, order, as_json, out_path, case
):
    """Critical curves in the (P, φ) plane by fold continuation (Fig. 5).

    Each curve runs from the pure-pressure end (φ = 0) to the pure-voltage
    end (P = 0).  With --case, one curve for the case's membrane, in Pa and V.
    """
    from ..analyses.critical import MAX_CURVE_POINTS, critical_curve

    lams = parse_values("prestretch", prestretch)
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
    mems = [make_membrane(lam, material, electrode_mass, elements, order) for lam in lams]
    warm_up()
    sp, sv, _, _ = _si(case)
    curves = []
    for lam, mem in zip(lams, mems):
        cc = critical_curve(mem, points)
        curves.append(
            {
                "prestretch": lam,
                "pressure": (cc.pressure * sp).tolist(),
                "voltage": (cc.voltage * sv).tolist(),
                "elapsed_s": cc.stats["elapsed_s"],
            }
        )
    if out_path:
        # .nc/.csv: the curves one after another over `point`, each point with its prestretch
        from ..io import dataset_from_record

        table = {
            "prestretch": [c["prestretch"] for c in curves for _ in c["pressure"]],
            "pressure": [v for c in curves for v in c["pressure"]],
            "voltage": [v for c in curves for v in c["voltage"]],
        }
        write_out(
            out_path,
            dataset_from_record(table | _units(case)),
            {"curves": curves} | _units(case),
        )
    if as_json:
        echo_json({"curves": curves} | _units(case))
        return
    for c in curves:
        click.echo(
            f"prestretch {c['prestretch']:g} ({len(c['pressure'])} points, {c['elapsed_s']:.2f} s)"
        )
        units = " (Pa, V)" if case is not None else ""
        click.echo(f"  {'pressure':>10}  {'voltage':>10}{units}")
        for P, f in zip(c["pressure"], c["voltage"]):
            click.echo(f"  {fmt(P, '>10.6g')}  {fmt(f, '>10.6g')}")


@main.command()
@with_case(
    "prestretch",
    "pressure",
    "voltage",
    "material",
    "electrode_mass",
    text=("prestretch", "pressure", "voltage"),
)
@click.option(
    "--prestretch",
    default="3",
    show_default=True,
    help="A value, a comma list or start:stop:count.",
)
@click.option(
    "--pressure", default="0", show_default=True, help="A value, a comma list or start:stop:count."
)
@click.option(
    "--voltage", default="0", show_default=True, help="A value, a comma list or start:stop:count."
)
@click.option(
    "--count", type=int, default=1, show_default=True, help="Number of frequencies per point."
)
@mesh_options
@json_flag
@out_option
def tune(
    prestretch,
    pressure,
    voltage,
    count,
    material,
    electrode_mass,
    elements,
    order,
    as_json,
    out_path,
    case,
):
    """Natural frequencies over a grid of prestretch, pressure and voltage (Figs 8–9).

    The points are the Cartesian product of the three flags; every value is checked
    before any work.  A point beyond the critical state gets omega null and an error
    message.  Each point carries its flags (loss of tension; with --case, a true
    field above the breakdown field).  --out keeps every point: .nc/.csv have
    omega1…omegaK (and frequency_hz1…K with --case), stable, flags (joined by '; ')
    and error per point; .json the same record as --json.  With --case, the case's
    point (vary it with --set), in Hz.
    """
    from ..analyses.tuning import MAX_POINTS as MAX_TUNE_POINTS
    from ..analyses.tuning import tune as run_tune
    from ..io import dataset_from_record
    from ..membrane import check_loads

    lams = parse_values("prestretch", prestretch)
    Ps = parse_values("pressure", pressure)
    phis = parse_values("voltage", voltage)
    if not (isinstance(count, int) and count >= 1):
        raise click.BadParameter(f"must be ≥ 1, got {count}", param_hint="--count")
    n_points = len(lams) * len(Ps) * len(phis)
    if n_points > MAX_TUNE_POINTS:
        raise click.UsageError(
            f"--prestretch × --pressure × --voltage gives {n_points} points; "
            f"at most {MAX_TUNE_POINTS} are allowed"
        )
    mems = [make_membrane(lam, material, electrode_mass, elements, order) for lam in lams]
    for P in Ps:
        check_loads(P, 0.0)
    for phi in phis:
        check_loads(0.0, phi)
    warm_up()
    m0 = mems[0]
    res = run_tune(
        lams,
        Ps,
        phis,
        count,
        material=m0.material,
        electrode_mass=m0.electrode_mass,
        elements=m0.elements,
        order=m0.order,
        breakdown_field=None if case is None else case.breakdown_normalised(),
    )
    points = [p.to_dict() for p in res.points]
    if case is not None:
        s = case.scales
        for p in points:
            p["pressure"] *= s.pressure
            p["voltage"] *= s.voltage
            if p["omega"] is not None:
                p["frequency_hz"] = [float(s.to_hz(w)) for w in p["omega"]]
            if p.get("error"):  # the solver's words are in normalised loads: say so
                p["error"] = f"in normalised loads P = pA/(μH), φ = Φ/(H√(μ/ε)): {p['error']}"
    record = {"points": points, "stats": res.stats} | _units(
        case, frequency_hz="Hz", omega="sqrt(mu/rho)/A"
    )
    if out_path:
        table = {k: [p[k] for p in points] for k in ("prestretch", "pressure", "voltage")}
        table["stable"] = [p["stable"] for p in points]
        for i in range(count):
            table[f"omega{i + 1}"] = [p["omega"][i] if p["omega"] else None for p in points]
            if case is not None:
                table[f"frequency_hz{i + 1}"] = [
                    p["frequency_hz"][i] if p["omega"] else None for p in points
                ]
        table["flags"] = [p["flags"] for p in points]
        table["error"] = [p.get("error", "") for p in points]
        units = _units(case).get("units", {})
        if case is not None:
            units |= {f"frequency_hz{i + 1}": "Hz" for i in range(count)}
        write_out(out_path, dataset_from_record(table | {"units": units}), record)
    if as_json:
        echo_json(record)
    else:
        _tune_table(points, hz=case is not None)
    if points and all(p["omega"] is None for p in points):
        raise NoEquilibriumError(
            f"no point of the grid has an equilibrium, e.g. {points[0]['error']}"
        )


def _tune_table(points, hz=False):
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


@main.command("snap-through")
@with_case("prestretch", "voltage", "material")
@click.option("--prestretch", type=float, default=1.2, show_default=True, help="λ0 = a/A (≥ 1).")
@click.option("--voltage", type=float, default=0.0, show_default=True, help="Fixed φ.")
@click.option(
    "--material",
    default="gent:jm=97.2",
    show_default=True,
    help="A strain-stiffening material, e.g. gent:jm=97.2.",
)
@click.option("--elements", type=int, default=None, help="Number of finite elements.")
@click.option("--order", type=int, default=None, help="Polynomial order of the elements.")
@json_flag
@out_option
def snap_through_cmd(prestretch, voltage, material, elements, order, as_json, out_path, case):
    """Snap-through of a strain-stiffening membrane: both limit points and the jumps."""
    from ..analyses.critical import snap_through
    from ..errors import NumericalError

    mem = make_membrane(prestretch, material, 0.0, elements, order)
    warm_up()
    try:
        st = snap_through(mem, voltage)
    except NumericalError as exc:
        # the library's hint names its keyword stop_pressure, not an option of this command
        exc.args = (str(exc).split("; trace further")[0],)
        raise
    d = st.to_dict()
    sp, sv, svol, sl = _si(case)
    for key in ("maximum", "minimum"):
        p = d[key]
        lp = getattr(st, key)
        p["flags"] = _state_flags(mem, lp.x, lp.pressure, lp.voltage, case, stable=False)
        p.update(
            pressure=p["pressure"] * sp,
            voltage=p["voltage"] * sv,
            volume=p["volume"] * svol,
            apex_height=p["apex_height"] * sl,
        )
    for key in ("jump_up", "jump_down"):
        j = d[key]
        j.update(
            pressure=j["pressure"] * sp,
            volume_before=j["volume_before"] * svol,
            volume_after=j["volume_after"] * svol,
            apex_height_before=j["apex_height_before"] * sl,
            apex_height_after=j["apex_height_after"] * sl,
        )
    d |= _units(case)
    if out_path:
        write_out(out_path, None, d)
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


@main.command()
@with_case("prestretch", "pressure", "voltage", "material", "electrode_mass")
@click.option(
    "--parameter",
    type=click.Choice(["pressure", "voltage", "prestretch", "volume"]),
    default="pressure",
    show_default=True,
    help="The load traced along the path.",
)
@click.option(
    "--prestretch",
    type=float,
    default=3.0,
    show_default=True,
    help="λ0 (start value when tracing the prestretch).",
)
@click.option(
    "--pressure", type=float, default=0.0, show_default=True, help="Fixed P (unless traced)."
)
@click.option(
    "--voltage", type=float, default=0.0, show_default=True, help="Fixed φ (unless traced)."
)
@click.option(
    "--volume", default=None, help="For --parameter volume: volumes as start:stop:count (units A³)."
)
@click.option("--steps", type=int, default=200, show_default=True, help="Most continuation steps.")
@click.option(
    "--step-size", type=float, default=0.02, show_default=True, help="Initial arclength step."
)
@click.option(
    "--stretch-limit",
    type=float,
    default=None,
    help="Stop when the apex stretch exceeds this (default max(10, 3·prestretch)).",
)
@click.option(
    "--count", type=int, default=1, show_default=True, help="Natural frequencies per point."
)
@mesh_options
@json_flag
@out_option
def path(
    parameter,
    prestretch,
    pressure,
    voltage,
    volume,
    steps,
    step_size,
    stretch_limit,
    count,
    material,
    electrode_mass,
    elements,
    order,
    as_json,
    out_path,
    case,
):
    """Equilibrium path by pseudo-arclength continuation, through limit points (Fig. 4).

    Each point has the loads, volume, apex height and stretch, the lowest
    frequencies under pressure control, its stability and its flags (loss of
    tension; with --case, a true field above the breakdown field); limit points
    are refined with the extended system.  A traced load starts from 0 (the
    prestretch from --prestretch).  The path stops after --steps steps, past
    --stretch-limit (default max(10, 3·prestretch)), above an apex height of 50 A,
    or where the material's limit is reached; the note says which.  An option that
    does not apply to the traced parameter is refused (--volume, --steps,
    --step-size and --stretch-limit belong to one kind of path; --pressure is the
    unknown under volume control).

    --out: .json holds the --json record; .nc has the points over `point`
    (omega over `point` × `mode`) and the limit points over a second dimension
    `limit_point` (limit_kind, limit_pressure, …); .csv has one row per point with
    omega1…omegaK, and the refined limit points as extra rows, placed beside the
    nearest path point and marked in the column `limit_point` ("maximum" or
    "minimum"; empty on ordinary points).
    """
    from ..analyses.path import trace_path, volume_path

    ctx = click.get_current_context()

    def given(name):
        return ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE

    if parameter == "volume":
        misplaced = [n for n in ("steps", "step_size", "stretch_limit", "pressure") if given(n)]
        if volume is None:
            raise click.UsageError("--parameter volume needs --volume start:stop:count")
    else:
        misplaced = ["volume"] if volume is not None else []
    if misplaced:
        flags = ", ".join("--" + n.replace("_", "-") for n in misplaced)
        raise click.UsageError(f"{flags} does not apply to --parameter {parameter}")
    _check_path_options(steps, step_size, stretch_limit)
    mem = make_membrane(prestretch, material, electrode_mass, elements, order)
    volumes = parse_values("volume", volume) if parameter == "volume" else None
    warm_up()
    if parameter == "volume":
        p = volume_path(mem, volumes, voltage, count, stop_on_failure=True)
    else:
        fixed = {"pressure": voltage, "voltage": pressure, "prestretch": (pressure, voltage)}[
            parameter
        ]
        start = {
            "pressure": 0.0 if case else pressure,
            "voltage": 0.0 if case else voltage,
            "prestretch": prestretch,
        }[parameter]
        p = trace_path(
            mem,
            parameter,
            fixed=fixed,
            start=start,
            max_steps=steps,
            ds=step_size,
            count=count,
            apex_limit=PATH_APEX_LIMIT,
            stretch_limit=stretch_limit,
        )
    p_note = _cli_note(p.note, steps)
    sp, sv, svol, sl = _si(case)
    limits = [
        {
            "kind": lp.kind,
            "parameter": lp.parameter,
            "pressure": lp.pressure * sp,
            "voltage": lp.voltage * sv,
            "volume": lp.volume * svol,
            "apex_height": lp.apex_height * sl,
            "apex_stretch": lp.apex_stretch,
            "prestretch": (lp.value if lp.parameter == "prestretch" else prestretch),
        }
        for lp in p.limit_points
    ]
    flags = [
        _state_flags(
            mem.with_prestretch(float(p.prestretch[i])) if parameter == "prestretch" else mem,
            x,
            float(p.pressure[i]),
            float(p.voltage[i]),
            case,
            stable=bool(p.stable[i]),
        )
        for i, x in enumerate(p.states)
    ]
    out = {
        "parameter": parameter,
        "prestretch": p.prestretch.tolist(),
        "pressure": (p.pressure * sp).tolist(),
        "voltage": (p.voltage * sv).tolist(),
        "volume": (p.volume * svol).tolist(),
        "apex_height": (p.apex_height * sl).tolist(),
        "apex_stretch": p.apex_stretch.tolist(),
        "omega": p.omega.tolist(),
        "stable": [bool(s) for s in p.stable],
        "flags": flags,
        "limit_points": limits,
        "note": p_note,
    }
    if case is not None:
        out["frequency_hz"] = case.scales.to_hz(p.omega).tolist()
        out |= _units(case, frequency_hz="Hz", omega="sqrt(mu/rho)/A")
    if out_path:
        write_out(out_path, _path_dataset(out, out_path), out)
    if as_json:
        echo_json(out)
        return
    click.echo(
        f"{'prestretch':>10} {'pressure':>10} {'voltage':>10} {'volume':>10} "
        f"{'apex':>8} {'stretch':>8} {'omega1':>9}  stable"
    )
    for i in range(len(p.pressure)):
        click.echo(
            f"{p.prestretch[i]:>10.5f} {fmt(out['pressure'][i], '>10.6g')} "
            f"{fmt(out['voltage'][i], '>10.6g')} {fmt(out['volume'][i], '>10.4g')} "
            f"{fmt(out['apex_height'][i], '>8.4g')} {p.apex_stretch[i]:>8.4f} "
            f"{fmt(p.omega[i, 0], '>9.5f')}  {'yes' if p.stable[i] else 'no'}"
            + "".join(f"  warning: {f}" for f in flags[i])
        )
    for lp in limits:
        value = lp[lp["parameter"]] if lp["parameter"] in lp else None
        click.echo(f"limit point ({lp['kind']} of {lp['parameter']}): {fmt(value, '.10g')}")
    if p_note:
        click.echo(f"note: {p_note}")


#: Apex height (units A) at which `path` ends a pressure, voltage or prestretch path.
PATH_APEX_LIMIT = 50.0


def _check_path_options(steps, step_size, stretch_limit):
    """Refuse --steps, --step-size and --stretch-limit out of range (exit 2, naming them)."""
    import math

    from ..analyses.path import MAX_STEPS

    if not 1 <= steps <= MAX_STEPS:
        raise click.BadParameter(
            f"must be an integer from 1 to {MAX_STEPS}, got {steps}", param_hint="--steps"
        )
    if not (math.isfinite(step_size) and step_size > 0):
        raise click.BadParameter(
            f"must be a finite number > 0, got {step_size:g}", param_hint="--step-size"
        )
    if stretch_limit is not None and not (math.isfinite(stretch_limit) and stretch_limit > 1):
        raise click.BadParameter(
            f"must be a finite number > 1, got {stretch_limit:g}", param_hint="--stretch-limit"
        )


def _cli_note(note: str, steps: int) -> str:
    """`Path.note` restated with this command's options instead of `trace_path`'s keywords."""
    import re

    note = note.replace(
        f"stopped after max_steps = {steps} steps",
        f"stopped after --steps {steps} continuation steps; pass a larger --steps to go further",
    )
    note = note.replace("stretch_limit = ", "--stretch-limit ")
    note = note.replace("pass a larger stretch_limit", "pass a larger --stretch-limit")
    note = re.sub(
        r"> apex_limit = (\S+) \(A\)", r"> \1 A, where the path command ends a path", note
    )
    return note.replace("start = ", "its start, ")


_PATH_COLUMNS = ("prestretch", "pressure", "voltage", "volume", "apex_height", "apex_stretch")


def _path_dataset(out: dict, out_path):
    """The path as a Dataset for --out .nc (limit points over `limit_point`) or .csv
    (limit points as marked rows beside the nearest point); see `path`."""
    import numpy as np
    import xarray as xr

    from ..io import dataset_from_record

    n = len(out["pressure"])
    omega = np.array(out["omega"], float).reshape(n, -1)
    units = out.get("units", {})
    rows = [
        {k: out[k][i] for k in _PATH_COLUMNS}
        | {f"omega{j + 1}": omega[i, j] for j in range(omega.shape[1])}
        | {"stable": out["stable"][i], "flags": out["flags"][i], "limit_point": ""}
        for i in range(n)
    ]
    if str(out_path).lower().endswith(".csv"):
        vol = np.array(out["volume"])
        for lp in sorted(out["limit_points"], key=lambda q: -q["volume"]):
            i = int(np.argmin(np.abs(vol - lp["volume"]))) if n else 0
            at = i + 1 if n and lp["volume"] > vol[i] else i
            rows.insert(
                at,
                {k: lp[k] for k in _PATH_COLUMNS}
                | {f"omega{j + 1}": None for j in range(omega.shape[1])}
                | {"stable": None, "flags": [], "limit_point": lp["kind"]},
            )
            vol = np.insert(vol, at, lp["volume"])
        table = {k: [r[k] for r in rows] for k in rows[0]} if rows else {}
        return dataset_from_record(
            table | {"parameter": out["parameter"], "note": out["note"], "units": units}
        )
    ds = xr.Dataset(
        {k: ("point", np.asarray(out[k], float)) for k in _PATH_COLUMNS}
        | {
            "omega": (("point", "mode"), omega),
            "stable": ("point", np.asarray(out["stable"], bool)),
            "flags": ("point", np.array(["; ".join(f) for f in out["flags"]], dtype=str)),
        }
        | {
            f"limit_{k}": (
                "limit_point",
                np.array(
                    [lp[k] for lp in out["limit_points"]], dtype=str if k == "kind" else float
                ),
            )
            for k in ("kind",) + _PATH_COLUMNS
        },
        coords={
            "point": np.arange(n),
            "mode": np.arange(1, omega.shape[1] + 1),
            "limit_point": np.arange(len(out["limit_points"])),
        },
    )
    for k in _PATH_COLUMNS:
        if k in units:
            ds[k].attrs["units"] = units[k]
            ds[f"limit_{k}"].attrs["units"] = units[k]
    ds["omega"].attrs["units"] = "sqrt(mu/rho)/A"
    ds.attrs.update(parameter=out["parameter"], note=out["note"])
    return ds
