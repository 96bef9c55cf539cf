"""Commands for the forced response (paper §6): respond, sweep."""

from __future__ import annotations

import contextlib
import re

import click

from ..errors import InputError
from .app import (
    _apply,
    check_out,
    echo_json,
    json_flag,
    main,
    out_option,
    parse_values,
    with_case,
)

DYN_KEYS = ("prestretch", "pressure", "voltage", "ac", "duration", "material", "electrode_mass")


#: The membrane and static loads of the dynamics commands (respond, sweep, periodic, …).
MEMBRANE_OPTIONS = [
    click.option(
        "--prestretch", type=float, default=3.0, show_default=True, help="λ0 = a/A (≥ 1)."
    ),
    click.option(
        "--pressure", type=float, default=0.0, show_default=True, help="Static P = pA/(μH)."
    ),
    click.option(
        "--voltage",
        type=float,
        default=0.0,
        show_default=True,
        help="DC voltage φdc (normalised as --voltage everywhere).",
    ),
    click.option(
        "--material",
        default="neo-hookean",
        show_default=True,
        help="A built-in material, e.g. gent:jm=97.2.",
    ),
    click.option(
        "--electrode-mass",
        type=float,
        default=0.0,
        show_default=True,
        help="mₑ: electrode mass per reference area over ρH.",
    ),
    click.option(
        "--elements",
        type=int,
        default=None,
        help="Elements of the dynamics mesh (default 5).",
    ),
    click.option(
        "--order",
        type=int,
        default=None,
        help="Element order of the dynamics mesh (default 4).",
    ),
]

#: Viscous damping by the damping ratio of one mode.
DAMPING_OPTIONS = [
    click.option(
        "--damping-ratio",
        type=float,
        default=None,
        help="Viscous damping ratio ζ of --damping-mode (0 ≤ ζ < 1); or [damping] in a case.",
    ),
    click.option(
        "--damping-mode",
        type=int,
        default=1,
        show_default=True,
        help="The mode whose damping ratio is given.",
    ),
    click.option(
        "--damping-kind",
        type=click.Choice(["stiffness", "mass", "rayleigh"]),
        default="stiffness",
        show_default=True,
        help="C ∝ K₀, C ∝ M, or Rayleigh with ζ at mode 1 and --damping-mode.",
    ),
]


#: The memory budget of a run (its recorded histories, or a sweep's points at once).
MEMORY_OPTION = click.option(
    "--memory-limit",
    "memory_limit",
    default="2GB",
    show_default=True,
    help="Memory the run may take, e.g. 2GB or 500MB (a plain number is in GB); larger "
    "runs are refused before they start.",
)

#: Library parameter names in messages → the options that set them.
FLAG_NAMES = {
    "memory_limit": "--memory-limit",
    "steps_per_period": "--steps-per-period",
    "omegas": "--omega",
    "omega_start": "--omega start",
    "omega_stop": "--omega stop",
    "duration": "--duration",
    "cfl": "--cfl",
    "settle": "--settle",
    "ac": "--ac",
    "workers": "--workers",
    "damping mode": "--damping-mode",
    "damping ratio": "--damping-ratio",
    "count": "--omega count",
    "max_amplitude": "--max-amplitude",
    "settle_periods": "--settle-periods",
    "periods": "--periods",
}


#: With --case: the library parameters set by the case's keys (SI units), and the options
#: that stay (--settle is in seconds there).
CASE_NAMES = {
    "duration": "loads.duration",
    "omega": "loads.frequency",
    "ac": "loads.ac_voltage",
    "settle": "--settle",
}

#: With --case and the case's [damping] (no --damping-ratio): its keys.
CASE_DAMPING_NAMES = {"damping mode": "damping.mode", "damping ratio": "damping.ratio"}


def case_names(case, names=None, case_damping=False) -> dict:
    """The names a library message is restated with: `names` (default `FLAG_NAMES`), with a
    case its keys (`CASE_NAMES`, and `CASE_DAMPING_NAMES` when its [damping] is used)."""
    out = dict(FLAG_NAMES if names is None else names)
    if case is not None:
        out |= {k: v for k, v in CASE_NAMES.items() if k not in (names or {})}
        if case_damping:
            out |= CASE_DAMPING_NAMES
    return out


def _in_units(kind, value, case) -> str:
    """A normalised quantity of a `response.quantity_error`, in the case's units."""
    from ..analyses.response import FREQUENCY, TIME

    if kind == TIME:
        return f"{value * case.scales.time:.6g} s"
    if kind == FREQUENCY:
        return f"{float(case.scales.to_hz(value)):.6g} Hz"
    return f"{value:.6g}"


@contextlib.contextmanager
def option_names(names=None, case=None):
    """Re-raise an InputError of the library with its parameter names as the CLI's options
    (`names`, default `FLAG_NAMES`); with a `case`, the quantities a
    `response.quantity_error` names are restated in seconds and hertz."""
    try:
        yield
    except InputError as exc:
        msg = str(exc)
        values = getattr(exc, "values", None)
        if case is not None and values:
            msg = exc.template.format(
                **{k: _in_units(kind, v, case) for k, (kind, v) in values.items()}
            )
        for name, flag in (names or FLAG_NAMES).items():
            msg = re.sub(rf"(?<![\w\-.]){re.escape(name)}(?![\w\-])", flag, msg)
        exc.args = (msg,)
        raise


_UNITS = {"": 1e9, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12}
_UNITS |= {"kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40}


def parse_memory(text) -> float:
    """'2GB', '500 MB', '1.5GiB' or a plain number (GB) → bytes (> 0)."""
    m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*([a-zA-Z]*)\s*", str(text))
    unit = m.group(2).lower() if m else None
    try:
        value = float(m.group(1)) * _UNITS[unit] if m else float("nan")
    except (KeyError, ValueError):
        value = float("nan")
    if not (value > 0 and value != float("inf")):
        raise click.BadParameter(
            f"must be a positive size such as 2GB or 500MB, got {text!r}",
            param_hint="--memory-limit",
        )
    return value


def _steps_per_period(n):
    from ..analyses.response import STEPS_PER_PERIOD

    if n is None:
        return STEPS_PER_PERIOD
    if n < 40:
        raise click.BadParameter(f"must be ≥ 40, got {n}", param_hint="--steps-per-period")
    return n


def _breakdown(case):
    """The case's breakdown field, normalised by √(μ/ε), or None."""
    return case.breakdown_normalised() if case is not None else None


def _settle_within(settle, duration, case):
    """--settle must leave part of the run (both normalised here)."""
    if settle is not None and not settle < duration:
        unit = " s" if case is not None else ""
        scale = case.scales.time if case is not None else 1.0
        raise click.BadParameter(
            f"must be less than the duration ({duration * scale:g}{unit}), got "
            f"{settle * scale:g}{unit}",
            param_hint="--settle",
        )


def dynamics_options(f):
    return _apply(
        f,
        MEMBRANE_OPTIONS[:3]
        + [
            click.option(
                "--ac",
                type=float,
                default=0.0,
                show_default=True,
                help="AC amplitude φac, same unit as --voltage (eq 24).",
            ),
            click.option(
                "--duration",
                type=float,
                default=300.0,
                show_default=True,
                help="Simulated time, units A√(ρ/μ).",
            ),
        ]
        + MEMBRANE_OPTIONS[3:]
        + [
            click.option(
                "--cfl",
                type=float,
                default=0.5,
                show_default=True,
                help="Time step as a fraction of the stability limit 2/ω_max.",
            ),
            click.option(
                "--steps-per-period",
                type=int,
                default=None,
                help="Time steps per AC period 2π/Ω, at least (≥ 40; default 384, from an "
                "accuracy study: amplitudes within 1e-3 of a 10× finer step).",
            ),
            MEMORY_OPTION,
        ]
        + DAMPING_OPTIONS
        + [
            click.option(
                "--settle",
                type=float,
                default=None,
                help="Time discarded before measuring (units A√(ρ/μ), or s with "
                "--case); default from the dissipation (none without).",
            ),
        ],
    )


def _dissipation(case, ratio, mode, kind, settle):
    """(damping dict | None, viscoelastic dict | None, settle) from the flags and the case."""
    damping = None
    norm = case.normalised() if case is not None else {}
    ctx = click.get_current_context(silent=True)
    if ratio is None and ctx is not None:  # a mode or kind alone would be silently dropped
        from click.core import ParameterSource

        for name in ("damping_mode", "damping_kind"):
            if ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE:
                flag = "--" + name.replace("_", "-")
                where = " (the case's [damping] is set by --set damping.*)" if case else ""
                raise click.UsageError(f"{flag} needs --damping-ratio (0 ≤ ζ < 1){where}")
    if ratio is not None:
        from ..membrane.dissipation import Damping

        Damping(ratio, mode, kind)  # validate now, with a clear message
        damping = {"ratio": ratio, "mode": mode, "kind": kind}
    elif "damping" in norm:
        damping = norm["damping"]
    viscoelastic = norm.get("viscoelastic")
    if settle is not None:
        if settle < 0:
            raise click.BadParameter(f"must be ≥ 0, got {settle:g}", param_hint="--settle")
        if case is not None:
            settle = float(case.scales.to_time(settle))
    return damping, viscoelastic, settle


def _dissipation_objects(damping, viscoelastic, settle):
    from ..membrane.dissipation import Damping, Viscoelastic

    extra = {}
    if damping:
        extra["damping"] = Damping(**damping)
    if viscoelastic:
        extra["viscoelastic"] = Viscoelastic(
            viscoelastic["equilibrium_factor"],
            tuple(viscoelastic["moduli"]),
            tuple(viscoelastic["times"]),
        )
    if settle is not None:
        extra["settle"] = settle
    return extra


def _check_cfl(cfl):
    if not (0 < cfl < 1):
        raise click.BadParameter(f"must be in (0, 1), got {cfl:g}", param_hint="--cfl")


@main.command()
@with_case(*DYN_KEYS, "omega")
@dynamics_options
@click.option(
    "--omega",
    type=float,
    default=None,
    help="Excitation frequency Ω (> 0); with --case from loads.frequency (Hz).",
)
@json_flag
@out_option
def respond(
    prestretch,
    pressure,
    voltage,
    ac,
    duration,
    material,
    electrode_mass,
    elements,
    order,
    cfl,
    steps_per_period,
    memory_limit,
    damping_ratio,
    damping_mode,
    damping_kind,
    settle,
    omega,
    as_json,
    out_path,
    case,
):
    """Forced response to Φ = Φdc + Φac sin Ωt at static pressure (§6, Figs 11, 13).

    Amplitude is max − min of the apex height over the run, as in the paper;
    the response is classed harmonic, superharmonic (2×) or subharmonic (½×)
    by its dominant frequency against the actual excitation: Ω, or 2Ω when
    Φdc = 0 (eq 25).
    """
    from ..analyses.response import dynamic_membrane
    from ..analyses.response import respond as run
    from ..materials import material_by_name

    _check_cfl(cfl)
    check_out(out_path)
    limit = parse_memory(memory_limit)
    spp = _steps_per_period(steps_per_period)
    if omega is None:
        raise click.UsageError("give --omega (or a case with loads.frequency)")
    if not (omega > 0 and omega != float("inf")):
        raise click.BadParameter(f"must be finite and > 0, got {omega:g}", param_hint="--omega")
    names = case_names(case, case_damping=damping_ratio is None)
    with option_names(names, case):
        dis = _dissipation(case, damping_ratio, damping_mode, damping_kind, settle)
    _settle_within(dis[2], duration, case)
    with option_names(names, case):
        mem = dynamic_membrane(
            prestretch, material_by_name(material), electrode_mass, elements, order
        )
        r = run(
            mem,
            pressure,
            voltage,
            ac,
            omega,
            duration,
            cfl=cfl,
            steps_per_period=spp,
            memory_limit=limit,
            breakdown_field=_breakdown(case),
            **_dissipation_objects(*dis),
        )
    d = r.to_dict()
    d["stats"] = {k: r.trajectory.stats[k] for k in ("steps", "elapsed_s", "unknowns")} | {
        "dt": r.trajectory.dt
    }
    ds = r.to_xarray()
    if case is not None:
        s = case.scales
        d = {
            "case": case.name,
            "frequency_hz": float(s.to_hz(omega)),
            "excitation_hz": float(s.to_hz(r.excitation_omega)),
            "amplitude": r.amplitude * s.length,
            "stretch_amplitude": r.stretch_amplitude,
            "dominant_frequency_hz": float(s.to_hz(r.dominant_omega)),
            "response": r.response,
            "flags": list(r.flags),
            "normalised": r.to_dict(),
            "units": {
                "frequency_hz": "Hz",
                "excitation_hz": "Hz",
                "amplitude": "m",
                "dominant_frequency_hz": "Hz",
            },
            "stats": d["stats"] | {"dt_s": r.trajectory.dt * s.time},
        }
        ds = ds.assign_coords(time_s=("t", r.trajectory.t * s.time, {"units": "s"}))
        ds["apex_height_m"] = ("t", r.trajectory.apex_height * s.length, {"units": "m"})
    if out_path:
        from .app import write_out

        if out_path.lower().endswith(".csv"):  # a table of the history: the results on
            # every row too, as in --json (the case's units with --case), not only the t
            n = ds.sizes["t"]
            for k, v in d.items():
                if isinstance(v, (int, float, str)) and not isinstance(v, bool) and k not in ds:
                    ds[k] = ("t", [v] * n)
        write_out(out_path, ds, d)
    if as_json:
        echo_json(d)
        return
    for flag in r.flags:
        click.echo(f"warning: {flag}", err=True)
    if case is not None:
        click.echo(
            f"{d['frequency_hz']:g} Hz (excitation {d['excitation_hz']:g} Hz): "
            f"amplitude {d['amplitude'] * 1e3:.4g} mm, stretch amplitude "
            f"{r.stretch_amplitude:.4g}, dominant {d['dominant_frequency_hz']:.4g} Hz "
            f"({r.response}); {d['stats']['steps']} steps in "
            f"{d['stats']['elapsed_s']:.2f} s"
        )
        return
    click.echo(
        f"omega {omega:g}: amplitude {r.amplitude:.6g} A, stretch amplitude "
        f"{r.stretch_amplitude:.6g}, dominant omega {r.dominant_omega:.5g} "
        f"({r.response}); {d['stats']['steps']} steps in {d['stats']['elapsed_s']:.2f} s"
    )


@main.command()
@with_case(*DYN_KEYS, "omega", text=("omega",))
@dynamics_options
@click.option(
    "--omega",
    "omega",
    default=None,
    help="Excitation frequencies Ω: start:stop:count, a comma list or one value.",
)
@click.option(
    "--frequency",
    "frequency_range",
    default=None,
    help="With --case: AC frequencies in Hz, start:stop:count or a list.",
)
@click.option(
    "--workers", type=int, default=None, help="Local worker processes (default: every core)."
)
@click.option(
    "--scheduler",
    default=None,
    help="Dask scheduler address (tcp://host:port): run on that cluster.",
)
@json_flag
@out_option
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option(
    "--resume", is_flag=True, help="Continue an interrupted sweep from the journal beside --out."
)
def sweep(
    prestretch,
    pressure,
    voltage,
    ac,
    duration,
    material,
    electrode_mass,
    elements,
    order,
    cfl,
    steps_per_period,
    memory_limit,
    damping_ratio,
    damping_mode,
    damping_kind,
    settle,
    omega,
    frequency_range,
    workers,
    scheduler,
    as_json,
    out_path,
    quiet,
    resume,
    case,
):
    """Frequency sweep of the forced response, in parallel (paper Figure 10).

    Each Ω is an independent run from the same static state: a local process
    pool by default, or a Dask distributed cluster with --scheduler.  The
    numbers do not depend on the number of workers.  With --out, every
    finished point goes at once into a journal beside the output (OUT.journal);
    if the sweep is interrupted, --resume continues it without recomputing.
    """
    import numpy as np

    from ..analyses.sweep import sweep as run

    _check_cfl(cfl)
    check_out(out_path)
    limit = parse_memory(memory_limit)
    spp = _steps_per_period(steps_per_period)
    if workers is not None and workers < 1:
        raise click.BadParameter(f"must be ≥ 1, got {workers}", param_hint="--workers")
    names = case_names(case, case_damping=damping_ratio is None)
    if case is not None:
        if frequency_range is None:
            raise click.UsageError("with --case give the AC frequencies with --frequency (Hz)")
        omegas = case.scales.to_omega_from_hz(np.array(parse_values("frequency", frequency_range)))
        names["omegas"] = names["omega"] = "--frequency"
    else:
        if frequency_range is not None:
            raise click.UsageError("--frequency (Hz) needs --case; without it use --omega")
        if omega is None:
            raise click.UsageError("give --omega start:stop:count")
        omegas = parse_values("omega", omega)
    with option_names(names, case):
        dis = _dissipation(case, damping_ratio, damping_mode, damping_kind, settle)
    _settle_within(dis[2], duration, case)
    with option_names(names, case):
        s = run(
            prestretch,
            pressure,
            voltage,
            ac,
            omegas,
            duration,
            material=material,
            electrode_mass=electrode_mass,
            elements=elements,
            order=order,
            cfl=cfl,
            steps_per_period=spp,
            memory_limit=limit,
            workers=workers,
            scheduler=scheduler,
            progress=not quiet,
            journal=(out_path + ".journal") if out_path else None,
            resume=resume,
            breakdown=_breakdown(case),
            damping=dis[0],
            viscoelastic=dis[1],
            settle=dis[2],
        )
    _report_sweep(s, case, as_json, out_path)


def _report_sweep(s, case, as_json, out_path):
    """The sweep's outputs: --out, --json or the table, each with the failures and flags."""
    d = s.to_dict()
    d["stats"] = s.stats
    keys = (
        "omega",
        "amplitude",
        "stretch_amplitude",
        "dominant_omega",
        "response",
        "natural_frequencies",
        "errors",
        "failed",
        "flags",
        "stats",
    )
    record = {k: d[k] for k in keys}
    ds = s.to_xarray()
    if case is not None:
        sc = case.scales
        amp = [None if v is None else v * sc.length for v in d["amplitude"]]
        dom = [None if v is None else float(sc.to_hz(v)) for v in d["dominant_omega"]]
        record = {
            "case": case.name,
            "frequency_hz": sc.to_hz(s.omega).tolist(),
            "amplitude": amp,
            "stretch_amplitude": d["stretch_amplitude"],
            "dominant_frequency_hz": dom,
            "response": d["response"],
            "natural_frequencies_hz": sc.to_hz(s.natural_frequencies).tolist(),
            "units": {
                "frequency_hz": "Hz",
                "amplitude": "m",
                "dominant_frequency_hz": "Hz",
                "natural_frequencies_hz": "Hz",
            },
            "errors": d["errors"],
            "failed": d["failed"],
            "flags": d["flags"],
            "normalised": {k: d[k] for k in keys if k != "stats"},
            "stats": s.stats,
        }
        ds = ds.assign_coords(frequency_hz=("omega", sc.to_hz(s.omega), {"units": "Hz"}))
        ds["amplitude_m"] = ("omega", s.amplitude * sc.length, {"units": "m"})
    if out_path:
        from ..io import Journal
        from .app import write_out

        write_out(out_path, ds, record)
        Journal(out_path + ".journal", {}).remove()  # the output now holds every point
    summary = s.failure_summary()
    if summary:
        click.echo(f"warning: {summary}", err=True)
    if as_json:
        echo_json(record)
        return
    if case is not None:
        click.echo(f"{'f (Hz)':>8} {'amp (mm)':>10} {'stretch':>10} {'dom (Hz)':>9}  response")
        for i in range(len(s.omega)):
            a = record["amplitude"][i]
            click.echo(
                f"{record['frequency_hz'][i]:>8.3f} "
                f"{(a or float('nan')) * 1e3:>10.4f} {s.stretch_amplitude[i]:>10.5f} "
                f"{record['dominant_frequency_hz'][i] or float('nan'):>9.3f}  "
                f"{_status(s, i)}"
            )
        click.echo(
            "natural frequencies (Hz): "
            + ", ".join(f"{w:.2f}" for w in record["natural_frequencies_hz"])
        )
    else:
        click.echo(f"{'omega':>8} {'amplitude':>10} {'stretch':>10} {'dominant':>9}  response")
        for i in range(len(s.omega)):
            click.echo(
                f"{s.omega[i]:>8.4f} {s.amplitude[i]:>10.5f} "
                f"{s.stretch_amplitude[i]:>10.5f} {s.dominant_omega[i]:>9.4f}  "
                f"{_status(s, i)}"
            )
        click.echo("natural frequencies: " + ", ".join(f"{w:.4f}" for w in s.natural_frequencies))
    flagged = sum(bool(f) for f in s.flags)
    if flagged:
        click.echo(
            f"({flagged} of {len(s.omega)} points flagged: * marks a flag, printed after it)"
        )
    failed = f", {s.failed} failed" if s.failed else ""
    click.echo(f"({len(s.omega)} points{failed} in {s.stats['elapsed_s']:.2f} s)")


def _status(s, i) -> str:
    """The response class of point i, its failure reason, and its flags."""
    if s.errors[i] is not None:
        return f"failed: {s.errors[i]}"
    return s.response[i] + ("".join(f" * {f}" for f in s.flags[i]) if s.flags[i] else "")
