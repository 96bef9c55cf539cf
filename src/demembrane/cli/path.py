"""The equilibrium path command (paper §3, Fig. 4): pseudo-arclength continuation in a load,
the prestretch or the volume, through limit points."""

from __future__ import annotations

import time

import click

from ..errors import InputError
from .app import main, warm_up
from .inputs import given_on_command_line, inputs
from .options import (
    harmonics_option,
    json_flag,
    load_option,
    membrane_options,
    out_option,
    plot_option,
    prestretch_option,
    quiet_option,
)
from .outputs import check_out, check_plot, emit, write_figure
from .path_output import cli_note, path_result, path_table
from .stability import checked_harmonics, span, state_flags

#: The help of --volume.
VOLUME_HELP = (
    "For --parameter volume: volumes as start:stop:count or a list, increasing from 0 or "
    "more (units A³; with --case a unit on each, e.g. '0 ml:10 ml:21')."
)


@main.command()
@inputs("static", "prestretch", "pressure", "voltage", "material", "electrode_mass")
@click.option(
    "--parameter",
    type=click.Choice(["pressure", "voltage", "prestretch", "volume"]),
    default="pressure",
    show_default=True,
    help="The load traced along the path.",
)
@prestretch_option(help="λ0 (start value when tracing the prestretch).")
@load_option("pressure", "Fixed pressure unless traced, e.g. 80Pa, or a bare normalised P.")
@load_option("voltage", "Fixed voltage unless traced, e.g. 1kV, or a bare normalised φ.")
@click.option("--volume", default=None, metavar="VALUES", help=VOLUME_HELP)
@click.option("--steps", type=int, default=200, show_default=True, help="Most continuation steps.")
@click.option(
    "--step-size",
    type=float,
    default=0.02,
    show_default=True,
    help="Initial arclength step (normalised, also with --case).",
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
@harmonics_option("Harmonics n (nodal diameters) whose stability each point checks, 0 ≤ n ≤ 200.")
@membrane_options("static")
@json_flag
@out_option
@plot_option(
    "Write the pressure and ω1 against the volume (normalised; dotted: unstable) to "
    ".png, .pdf or .svg."
)
@quiet_option
def path(inputs, parameter, volume, steps, step_size, stretch_limit, count, harmonics, **shown):
    """Equilibrium path by pseudo-arclength continuation, through limit points (Fig. 4).

    Each point has the loads, volume, apex height and stretch, the lowest
    frequencies under pressure control, its stability against every harmonic of
    --harmonics (and those it is unstable against) and its flags (loss of
    tension; with --case, a true field above the breakdown field); limit points
    are refined with the extended system.  A traced load starts from its flag or 0 (the
    prestretch from --prestretch).  The path stops after --steps steps, past
    --stretch-limit (default max(10, 3·prestretch)), above an apex height of 50 A,
    or where the material's limit is reached; the note says which.  An option that
    does not apply to the traced parameter is refused (--volume, --steps,
    --step-size and --stretch-limit belong to one kind of path; --pressure is the
    unknown under volume control).

    With --case or the scale flags loads and volumes take units (--voltage 2kV,
    --volume "0 ml:10 ml:21") and the output is SI (omega in rad/s and Hz).
    --json and --out (.json, .csv, .nc) hold the tables `points` (omega_1 …
    omega_K per point) and `limit_points`; a .csv writes the limit points to
    FILE.limit_points.csv.
    """
    out_path, plot_path = shown["out_path"], shown["plot_path"]
    _check_applies(parameter, volume)
    _check_path_options(steps, step_size, stretch_limit)
    check_out(out_path)
    check_plot(plot_path)
    ns = checked_harmonics(harmonics)
    volumes = _volumes(inputs, volume) if parameter == "volume" else None
    _check_loads(inputs)
    warm_up()
    options = (steps, step_size, stretch_limit, count, ns)
    p, result = _computed(inputs, parameter, volumes, options, shown["quiet"])
    write_figure(plot_path, lambda: _draw_path(p))
    emit(result, shown["as_json"], out_path)
    if shown["as_json"]:
        return
    path_table(result, span(p.harmonics))


def _computed(given, parameter, volumes, options, quiet):
    """The path of `parameter` and its `Result` (its points' flags, the note, stats)."""
    mem = given.membrane().build()
    t0 = time.perf_counter()
    p = _trace(given, mem, parameter, volumes, options, quiet)
    flags = _point_flags(p, mem, given.case)
    stats = {"elapsed_s": time.perf_counter() - t0, "unknowns": mem.n_dof}
    result = path_result(p, given, parameter, flags, "", stats)
    result.values["note"] = cli_note(p.note, options[0], result)
    return p, result


def _check_loads(given):
    """--pressure and --voltage ≥ 0, refused in the words (and units) they were given in."""
    for name in ("pressure", "voltage"):
        if given_on_command_line(name) and given.value(name) < 0:
            raise InputError(f"--{name} must be ≥ 0, got {given.flags[name]!r}")


def _volumes(given, text) -> list[float]:
    """--volume: normalised volumes, ≥ 0 and increasing (checked in the user's words)."""
    import numpy as np

    vols = given.quantities("--volume", text, "volume")
    if any(v < 0 for v in vols) or np.any(np.diff(vols) <= 0):
        raise InputError(f"--volume {text!r}: the volumes must be ≥ 0 and increasing")
    if vols[-1] <= 0:
        raise InputError(f"--volume {text!r}: give at least one volume above 0")
    return vols


def _point_flags(p, mem, case) -> list:
    """The flags of each path point (loss of tension; with a case, breakdown)."""
    return [
        state_flags(
            mem.with_prestretch(float(p.prestretch[i])) if p.parameter == "prestretch" else mem,
            x,
            float(p.pressure[i]),
            float(p.voltage[i]),
            case,
            stable=bool(p.stable[i]),
        )
        for i, x in enumerate(p.states)
    ]


def _check_applies(parameter, volume):
    """Refuse the options that do not apply to the traced `parameter`."""
    if parameter == "volume":
        misplaced = [
            n
            for n in ("steps", "step_size", "stretch_limit", "pressure")
            if given_on_command_line(n)
        ]
        if volume is None:
            raise click.UsageError("--parameter volume needs --volume start:stop:count")
    else:
        misplaced = ["volume"] if volume is not None else []
    if misplaced:
        flags = ", ".join("--" + n.replace("_", "-") for n in misplaced)
        raise click.UsageError(f"{flags} does not apply to --parameter {parameter}")


def _trace(given, mem, parameter, volumes, options, quiet=False):
    """The path of `parameter` from the command's loads (with a case a traced load from 0);
    `options` are (steps, step size, stretch limit, count, harmonics).  A bar per stage on
    stderr (`reports.progress.StagedProgress`) unless `quiet`."""
    from ..reports.progress import StagedProgress

    bars = StagedProgress("path", show=not quiet)
    try:
        return _traced(given, mem, parameter, volumes, options, bars)
    finally:
        bars.close()


def _traced(given, mem, parameter, volumes, options, progress):
    """`_trace`, its stages reported to `progress`."""
    from ..analyses.path import trace_path
    from ..analyses.volume import volume_path

    steps, step_size, stretch_limit, count, ns = options
    pressure, voltage = given.value("pressure"), given.value("voltage")
    if parameter == "volume":
        zero = volumes[0] == 0.0  # the flat state: solved apart (volume control needs v > 0)
        p = volume_path(
            mem,
            volumes[1:] if zero else volumes,
            voltage,
            count=count,
            stop_on_failure=True,
            harmonics=ns,
            progress=progress,
        )
        return _with_flat_start(p, voltage, count, ns) if zero else p
    if given.case and not given_on_command_line(parameter):
        # the case's traced load is replaced by 0 (the membrane at the prestretch)
        pressure = 0.0 if parameter == "pressure" else pressure
        voltage = 0.0 if parameter == "voltage" else voltage
    return trace_path(
        mem,
        pressure,
        voltage,
        parameter=parameter,
        max_steps=steps,
        ds=step_size,
        count=count,
        apex_limit=PATH_APEX_LIMIT,
        stretch_limit=stretch_limit,
        harmonics=ns,
        progress=progress,
    )


def _with_flat_start(p, voltage, count, ns):
    """The volume path `p` with the flat state (volume 0, pressure 0) as its first point."""
    import dataclasses

    import numpy as np

    from ..analyses import solve_equilibrium
    from ..analyses.path import path_point

    m = p.membrane
    x = solve_equilibrium(m, 0.0, voltage).x
    vol, h, lam, w, stable, unstable = path_point(m, x, 0.0, voltage, count, ns)
    return dataclasses.replace(
        p,
        prestretch=np.r_[m.prestretch, p.prestretch],
        pressure=np.r_[0.0, p.pressure],
        voltage=np.r_[voltage, p.voltage],
        volume=np.r_[vol, p.volume],
        apex_height=np.r_[h, p.apex_height],
        apex_stretch=np.r_[lam, p.apex_stretch],
        omega=np.vstack([np.reshape(w, (1, -1)), np.reshape(p.omega, (-1, len(w)))]),
        stable=np.r_[bool(stable), p.stable],
        unstable_harmonics=[tuple(unstable), *p.unstable_harmonics],
        states=[x, *p.states],
    )


#: The y-axis label of a --plot figure by the traced parameter (the one drawn against v).
_TRACED_LABEL = {
    "voltage": r"$\Phi/(H\sqrt{\mu/\varepsilon})$ (solid)",
    "prestretch": r"$\lambda_0$ (solid)",
}


def _draw_path(p):
    """--plot: `Path.plot` (pressure and ω1 against the volume, Fig. 4) for a pressure or
    volume path; for a voltage or prestretch path the same figure with the traced
    parameter in place of the (fixed) pressure, the fixed loads in the legend."""
    if p.parameter not in _TRACED_LABEL:
        return p.plot()
    from types import SimpleNamespace

    from ..plotting import plot_path

    traced = SimpleNamespace(
        volume=p.volume,
        pressure=getattr(p, p.parameter),
        voltage=p.voltage,
        stable=p.stable,
        omega=p.omega,
    )
    ax = plot_path([traced])
    ax.set_ylabel(_TRACED_LABEL[p.parameter])
    fixed = rf"$pA/\mu H$ = {p.pressure[0]:.3g}"
    if p.parameter == "prestretch":
        fixed += rf", $\phi$ = {p.voltage[0]:.3g}"
    ax.legend([ax.lines[0]], [fixed], fontsize="small", loc="lower center")
    return ax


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
