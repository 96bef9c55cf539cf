"""The equilibrium path command (paper §3, Fig. 4): pseudo-arclength continuation in a load,
the prestretch or the volume, through limit points."""

from __future__ import annotations

import click

from .. import present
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
from .outputs import check_plot, echo_json, fmt, write_figure, write_out
from .stability import STATE_KEYS, checked_harmonics, state_flags, units
from .values import parse_values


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
@load_option("pressure", "Fixed P (unless traced).")
@load_option("voltage", "Fixed φ (unless traced).")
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
    out_path, plot_path = shown["out_path"], shown["plot_path"]
    _check_applies(parameter, volume)
    _check_path_options(steps, step_size, stretch_limit)
    check_plot(plot_path)
    ns = checked_harmonics(harmonics)
    mem = inputs.membrane().build()
    volumes = parse_values("volume", volume) if parameter == "volume" else None
    warm_up()
    options = (steps, step_size, stretch_limit, count, ns)
    p = _trace(inputs, mem, parameter, volumes, options, shown["quiet"])
    out = _path_record(p, mem, inputs, parameter, steps)
    if out_path:
        write_out(out_path, _path_dataset(out, out_path), out)
    write_figure(plot_path, lambda: _draw_path(p))
    if shown["as_json"]:
        echo_json(out)
        return
    _path_table(p, out)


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
        return volume_path(
            mem,
            volumes,
            voltage,
            count=count,
            stop_on_failure=True,
            harmonics=ns,
            progress=progress,
        )
    if given.case:  # the traced load starts from 0 (the membrane is at the prestretch)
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


def _path_record(p, mem, given, parameter, steps) -> dict:
    """The --json record of a path: its points and limit points (loads, volume and apex
    height in SI with a case), their flags and the path's note."""
    from ..analyses.equilibrium import span

    case, s = given.case, given.scales
    lam = given.value("prestretch")
    limits = [
        present.record_to_si(
            {
                "kind": lp.kind,
                "parameter": lp.parameter,
                "pressure": lp.pressure,
                "voltage": lp.voltage,
                "volume": lp.volume,
                "apex_height": lp.apex_height,
                "apex_stretch": lp.apex_stretch,
                "prestretch": (lp.value if lp.parameter == "prestretch" else lam),
            },
            s,
            STATE_KEYS,
        )
        for lp in p.limit_points
    ]
    flags = [
        state_flags(
            mem.with_prestretch(float(p.prestretch[i])) if parameter == "prestretch" else mem,
            x,
            float(p.pressure[i]),
            float(p.voltage[i]),
            case,
            stable=bool(p.stable[i]),
        )
        for i, x in enumerate(p.states)
    ]
    out = {"parameter": parameter, "prestretch": p.prestretch.tolist()}
    out |= {k: present.quantity(k, getattr(p, k), s).tolist() for k in STATE_KEYS}
    out |= {
        "apex_stretch": p.apex_stretch.tolist(),
        "omega": p.omega.tolist(),
        "stable": [bool(v) for v in p.stable],
        "unstable_harmonics": [list(u) for u in p.unstable_harmonics],
        "harmonics": span(p.harmonics),
        "flags": flags,
        "limit_points": limits,
        "note": _cli_note(p.note, steps),
    }
    if case is not None:
        out["frequency_hz"] = present.quantity("omega", p.omega, s, "Hz").tolist()
        out |= units(case, frequency_hz="Hz", omega="sqrt(mu/rho)/A")
    return out


def _path_table(p, out):
    click.echo(
        f"{'prestretch':>10} {'pressure':>10} {'voltage':>10} {'volume':>10} "
        f"{'apex':>8} {'stretch':>8} {'omega1':>9}  stable"
    )
    for i in range(len(p.pressure)):
        click.echo(
            f"{p.prestretch[i]:>10.5f} {fmt(out['pressure'][i], '>10.6g')} "
            f"{fmt(out['voltage'][i], '>10.6g')} {fmt(out['volume'][i], '>10.4g')} "
            f"{fmt(out['apex_height'][i], '>8.4g')} {p.apex_stretch[i]:>8.4f} "
            f"{fmt(p.omega[i, 0], '>9.5f')}  {_stable_words(p, i)}"
            + "".join(f"  warning: {f}" for f in out["flags"][i])
        )
    for lp in out["limit_points"]:
        value = lp[lp["parameter"]] if lp["parameter"] in lp else None
        click.echo(f"limit point ({lp['kind']} of {lp['parameter']}): {fmt(value, '.10g')}")
    if out["note"]:
        click.echo(f"note: {out['note']}")
    click.echo(f"stable: against every harmonic n in {out['harmonics']} (pressure control)")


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


def _stable_words(p, i) -> str:
    """'yes', or 'no' with the harmonics the point is unstable against."""
    if p.stable[i]:
        return "yes"
    from ..analyses.equilibrium import span

    u = p.unstable_harmonics[i]
    return "no" + (f" (n = {span(u)})" if u and tuple(u) != (0,) else "")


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


def _point_columns(out: dict, i: int) -> dict:
    """Stability, flags and limit-point mark of the path point i, as table columns."""
    return {
        "stable": out["stable"][i],
        "unstable_harmonics": ",".join(map(str, out["unstable_harmonics"][i])),
        "flags": out["flags"][i],
        "limit_point": "",
    }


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
        | _point_columns(out, i)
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
                | {"stable": None, "unstable_harmonics": "", "flags": []}
                | {"limit_point": lp["kind"]},
            )
            vol = np.insert(vol, at, lp["volume"])
        table = {k: [r[k] for r in rows] for k in rows[0]} if rows else {}
        return dataset_from_record(
            table
            | {
                "parameter": out["parameter"],
                "note": out["note"],
                "harmonics": out["harmonics"],
                "units": units,
            }
        )
    ds = xr.Dataset(
        {k: ("point", np.asarray(out[k], float)) for k in _PATH_COLUMNS}
        | {
            "omega": (("point", "mode"), omega),
            "stable": ("point", np.asarray(out["stable"], bool)),
            "unstable_harmonics": (
                "point",
                np.array([",".join(map(str, u)) for u in out["unstable_harmonics"]], dtype=str),
            ),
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
    ds.attrs.update(parameter=out["parameter"], note=out["note"], harmonics=out["harmonics"])
    return ds
