"""Commands for the forced response (paper §6): respond, sweep."""

from __future__ import annotations

import click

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
    if ratio is not None:
        from ..analyses.dissipation import Damping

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
    from ..analyses.dissipation import Damping, Viscoelastic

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
    if omega is None:
        raise click.UsageError("give --omega (or a case with loads.frequency)")
    mem = dynamic_membrane(prestretch, material_by_name(material), electrode_mass, elements, order)
    extra = _dissipation_objects(
        *_dissipation(case, damping_ratio, damping_mode, damping_kind, settle)
    )
    r = run(mem, pressure, voltage, ac, omega, duration, cfl=cfl, **extra)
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

        write_out(out_path, ds, d)
    if as_json:
        echo_json(d)
        return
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
@with_case(*DYN_KEYS, "omega_range")
@dynamics_options
@click.option(
    "--omega",
    "omega_range",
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
    damping_ratio,
    damping_mode,
    damping_kind,
    settle,
    omega_range,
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
    if workers is not None and workers < 1:
        raise click.BadParameter(f"must be ≥ 1, got {workers}", param_hint="--workers")
    if case is not None:
        if frequency_range is None:
            raise click.UsageError("with --case give the AC frequencies with --frequency (Hz)")
        omegas = case.scales.to_omega_from_hz(np.array(parse_values("frequency", frequency_range)))
    else:
        if frequency_range is not None:
            raise click.UsageError("--frequency (Hz) needs --case; without it use --omega")
        if omega_range is None:
            raise click.UsageError("give --omega start:stop:count")
        omegas = parse_values("omega", omega_range)
    dis = _dissipation(case, damping_ratio, damping_mode, damping_kind, settle)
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
        workers=workers,
        scheduler=scheduler,
        progress=not quiet,
        journal=(out_path + ".journal") if out_path else None,
        resume=resume,
        breakdown=(
            case.breakdown_field / case.scales.field
            if case is not None and case.breakdown_field
            else None
        ),
        damping=dis[0],
        viscoelastic=dis[1],
        settle=dis[2],
    )
    d = s.to_dict()
    d["stats"] = s.stats
    keys = (
        "omega",
        "amplitude",
        "stretch_amplitude",
        "dominant_omega",
        "response",
        "natural_frequencies",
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
                f"{s.response[i]}"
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
                f"{s.response[i]}"
            )
        click.echo("natural frequencies: " + ", ".join(f"{w:.4f}" for w in s.natural_frequencies))
    click.echo(f"({len(s.omega)} points in {s.stats['elapsed_s']:.2f} s)")
