"""Commands for the forced response (paper §6): respond, sweep."""

from __future__ import annotations

import click

from .. import present
from ..errors import InputError
from .app import main
from .inputs import inputs
from .messages import case_names, option_names
from .options import (
    dynamics_options,
    json_flag,
    out_option,
    plot_option,
    quiet_option,
    workers_option,
)
from .outputs import check_out, check_plot, echo_json, write_figure, write_out
from .values import parse_memory, parse_values

DYN_KEYS = ("prestretch", "pressure", "voltage", "ac", "duration", "material", "electrode_mass")


def _steps_per_period(n):
    from ..analyses.time_steps import STEPS_PER_PERIOD

    if n is None:
        return STEPS_PER_PERIOD
    if n < 40:
        raise click.BadParameter(f"must be ≥ 40, got {n}", param_hint="--steps-per-period")
    return n


def _check_cfl(cfl):
    if not (0 < cfl < 1):
        raise click.BadParameter(f"must be in (0, 1), got {cfl:g}", param_hint="--cfl")


def _settle(settle, duration, case):
    """--settle normalised (given in s with a case); it must leave part of the run."""
    if settle is None:
        return None
    if settle < 0:
        raise click.BadParameter(f"must be ≥ 0, got {settle:g}", param_hint="--settle")
    s = None if case is None else case.scales
    if s is not None:
        settle = present.normalised(settle, "A*sqrt(rho/mu)", s)
    if not settle < duration:
        unit = " s" if s is not None else ""
        shown = [present.quantity("t", v, s) for v in (duration, settle)]
        raise click.BadParameter(
            f"must be less than the duration ({shown[0]:g}{unit}), got {shown[1]:g}{unit}",
            param_hint="--settle",
        )
    return settle


def _dissipation(given, names, settle):
    """(damping, viscoelastic, settle): the run's dissipation and --settle (normalised)."""
    with option_names(names, given.case):
        damping = given.damping()
    own = given.case_setup()
    settle = _settle(settle, given.value("duration"), given.case)
    return damping, None if own is None else own.viscoelastic, settle


@main.command()
@inputs("dynamics", *DYN_KEYS, "omega")
@dynamics_options
@click.option(
    "--omega",
    type=float,
    default=None,
    help="Excitation frequency Ω (> 0); with --case from loads.frequency (Hz).",
)
@json_flag
@out_option
@plot_option(
    "Write the apex height against time and its spectrum (normalised) to .png, .pdf or .svg."
)
def respond(inputs, cfl, steps_per_period, memory_limit, settle, as_json, out_path, plot_path):
    """Forced response to Φ = Φdc + Φac sin Ωt at static pressure (§6, Figs 11, 13).

    Amplitude is max − min of the apex height over the run, as in the paper;
    the response is classed harmonic, superharmonic (2×) or subharmonic (½×)
    by its dominant frequency against the actual excitation: Ω, or 2Ω when
    Φdc = 0 (eq 25).
    """
    from ..analyses.response import respond as run

    _check_cfl(cfl)
    check_out(out_path)
    check_plot(plot_path)
    stepping = {"cfl": cfl, "memory_limit": parse_memory(memory_limit)}
    stepping["steps_per_period"] = _steps_per_period(steps_per_period)
    omega = inputs.value("omega")
    if omega is None:
        raise click.UsageError("give --omega (or a case with loads.frequency)")
    if not (omega > 0 and omega != float("inf")):
        raise click.BadParameter(f"must be finite and > 0, got {omega:g}", param_hint="--omega")
    case = inputs.case
    names = case_names(case, case_damping=inputs.flags["damping_ratio"] is None)
    damping, viscoelastic, settle = _dissipation(inputs, names, settle)
    with option_names(names, case):
        setup = inputs.setup()
        loads = setup.loads
        r = run(
            setup.membrane.build(),
            loads.pressure,
            loads.voltage,
            loads.ac,
            loads.omega,
            loads.duration,
            breakdown_field=setup.breakdown_field,
            **stepping,
            **_dissipation_keywords(damping, viscoelastic, settle),
        )
    d, ds = _respond_record(r, omega, case)
    if out_path:
        if out_path.lower().endswith(".csv"):  # a table of the history: the results on
            # every row too, as in --json (the case's units with --case), not only the t
            n = ds.sizes["t"]
            for k, v in d.items():
                if isinstance(v, (int, float, str)) and not isinstance(v, bool) and k not in ds:
                    ds[k] = ("t", [v] * n)
        write_out(out_path, ds, d)
    write_figure(plot_path, r.plot)
    if as_json:
        echo_json(d)
        return
    _respond_text(r, d, omega, case)


def _dissipation_keywords(damping, viscoelastic, settle) -> dict:
    """The keywords `damping`, `viscoelastic` and `settle` of a run that are set."""
    values = {"damping": damping, "viscoelastic": viscoelastic, "settle": settle}
    return {k: v for k, v in values.items() if v is not None}


def _respond_record(r, omega, case):
    """The --json record and the --out dataset of a response (with a case in SI and Hz)."""
    d = r.to_dict()
    d["stats"] = {k: r.trajectory.stats[k] for k in ("steps", "elapsed_s", "unknowns")} | {
        "dt": r.trajectory.dt
    }
    ds = r.to_xarray()
    if case is None:
        return d, ds
    s = case.scales

    def hz(w):
        return present.quantity("omega", w, s, "Hz")

    record = {
        "case": case.name,
        "frequency_hz": hz(omega),
        "excitation_hz": hz(r.excitation_omega),
        "amplitude": present.quantity("amplitude", r.amplitude, s),
        "stretch_amplitude": r.stretch_amplitude,
        "dominant_frequency_hz": hz(r.dominant_omega),
        "response": r.response,
        "flags": list(r.flags),
        "normalised": r.to_dict(),
        "units": {
            "frequency_hz": "Hz",
            "excitation_hz": "Hz",
            "amplitude": "m",
            "dominant_frequency_hz": "Hz",
        },
        "stats": d["stats"] | {"dt_s": present.quantity("dt", r.trajectory.dt, s)},
    }
    t = r.trajectory
    ds = ds.assign_coords(time_s=("t", present.quantity("t", t.t, s), {"units": "s"}))
    ds["apex_height_m"] = ("t", present.quantity("apex_height", t.apex_height, s), {"units": "m"})
    return record, ds


def _respond_text(r, d, omega, case):
    for flag in r.flags:
        click.echo(f"warning: {flag}", err=True)
    steps = f"{d['stats']['steps']} steps in {d['stats']['elapsed_s']:.2f} s"
    if case is not None:
        mm = present.quantity("amplitude", r.amplitude, case.scales, "mm")
        click.echo(
            f"{d['frequency_hz']:g} Hz (excitation {d['excitation_hz']:g} Hz): "
            f"amplitude {mm:.4g} mm, stretch amplitude "
            f"{r.stretch_amplitude:.4g}, dominant {d['dominant_frequency_hz']:.4g} Hz "
            f"({r.response}); {steps}"
        )
        return
    click.echo(
        f"omega {omega:g}: amplitude {r.amplitude:.6g} A, stretch amplitude "
        f"{r.stretch_amplitude:.6g}, dominant omega {r.dominant_omega:.5g} "
        f"({r.response}); {steps}"
    )


def _sweep_omegas(given, omega, frequency_range, names):
    """The sweep's Ω (normalised): --omega, or with a case --frequency in Hz."""
    if given.case is not None:
        if omega is not None:
            raise click.UsageError(
                "--omega takes a normalised value and cannot be combined with --case; "
                "use --set KEY=VALUE"
            )
        if frequency_range is None:
            raise click.UsageError("with --case give the AC frequencies with --frequency (Hz)")
        hz = parse_values("frequency", frequency_range)
        names["omegas"] = names["omega"] = "--frequency"
        return present.normalised(hz, "sqrt(mu/rho)/A", given.scales, "Hz")
    if frequency_range is not None:
        raise click.UsageError("--frequency (Hz) needs --case; without it use --omega")
    if omega is None:
        raise click.UsageError("give --omega start:stop:count")
    return parse_values("omega", omega)


@main.command()
@inputs("dynamics", *DYN_KEYS)
@dynamics_options
@click.option(
    "--omega",
    "omega_text",
    default=None,
    help="Excitation frequencies Ω: start:stop:count, a comma list or one value.",
)
@click.option(
    "--frequency",
    "frequency_range",
    default=None,
    help="With --case: AC frequencies in Hz, start:stop:count or a list.",
)
@workers_option
@click.option(
    "--scheduler",
    default=None,
    help="Dask scheduler address (tcp://host:port): run on that cluster.",
)
@json_flag
@out_option
@plot_option(
    "Write the displacement and stretch amplitudes against Ω, the natural frequencies "
    "marked (normalised), to .png, .pdf or .svg."
)
@quiet_option
@click.option(
    "--resume", is_flag=True, help="Continue an interrupted sweep from the journal beside --out."
)
def sweep(inputs, cfl, steps_per_period, memory_limit, settle, omega_text, frequency_range, **run):
    """Frequency sweep of the forced response, in parallel (paper Figure 10).

    Each Ω is an independent run from the same static state: a local process
    pool by default, or a Dask distributed cluster with --scheduler.  The
    numbers do not depend on the number of workers.  With --out, every
    finished point goes at once into a journal beside the output (OUT.journal);
    if the sweep is interrupted, --resume continues it without recomputing.
    """
    from ..analyses.sweep import sweep as run_sweep

    out_path, workers = run["out_path"], run["workers"]
    _check_cfl(cfl)
    check_out(out_path)
    check_plot(run["plot_path"])
    stepping = {"cfl": cfl, "memory_limit": parse_memory(memory_limit)}
    stepping["steps_per_period"] = _steps_per_period(steps_per_period)
    if workers is not None and workers < 1:
        raise click.BadParameter(f"must be ≥ 1, got {workers}", param_hint="--workers")
    case = inputs.case
    names = case_names(case, case_damping=inputs.flags["damping_ratio"] is None)
    omegas = _sweep_omegas(inputs, omega_text, frequency_range, names)
    damping, viscoelastic, settle = _dissipation(inputs, names, settle)
    if run["resume"] and not out_path:
        raise InputError("--resume needs --out (the sweep's journal lives beside it)")
    names["resume=True"] = "--resume"
    with option_names(names, case):
        setup = inputs.setup()
        loads = setup.loads
        s = run_sweep(
            setup.membrane.build(),
            loads.pressure,
            loads.voltage,
            loads.ac,
            omegas,
            loads.duration,
            workers=workers,
            scheduler=run["scheduler"],
            progress=not run["quiet"],
            journal=(out_path + ".journal") if out_path else None,
            resume=run["resume"],
            breakdown_field=setup.breakdown_field,
            **stepping,
            **_dissipation_keywords(damping, viscoelastic, settle),
        )
    write_figure(run["plot_path"], s.plot)
    _report_sweep(s, case, run["as_json"], out_path)


#: The entries of a sweep's record (normalised).
_SWEEP_KEYS = (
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


def _sweep_record(s, case):
    """The --json record and the --out dataset of a sweep (with a case in SI and Hz)."""
    d = s.to_dict()
    d["stats"] = s.stats
    record = {k: d[k] for k in _SWEEP_KEYS}
    ds = s.to_xarray()
    if case is None:
        return record, ds
    sc = case.scales
    hz = present.quantity("omega", s.omega, sc, "Hz")
    record = {
        "case": case.name,
        "frequency_hz": hz.tolist(),
        "amplitude": present.record_to_si(d, sc, ("amplitude",))["amplitude"],
        "stretch_amplitude": d["stretch_amplitude"],
        "dominant_frequency_hz": [
            None if v is None else present.quantity("omega", v, sc, "Hz")
            for v in d["dominant_omega"]
        ],
        "response": d["response"],
        "natural_frequencies_hz": present.quantity(
            "omega", s.natural_frequencies, sc, "Hz"
        ).tolist(),
        "units": {
            "frequency_hz": "Hz",
            "amplitude": "m",
            "dominant_frequency_hz": "Hz",
            "natural_frequencies_hz": "Hz",
        },
        "errors": d["errors"],
        "failed": d["failed"],
        "flags": d["flags"],
        "normalised": {k: d[k] for k in _SWEEP_KEYS if k != "stats"},
        "stats": s.stats,
    }
    ds = ds.assign_coords(frequency_hz=("omega", hz, {"units": "Hz"}))
    ds["amplitude_m"] = ("omega", present.quantity("amplitude", s.amplitude, sc), {"units": "m"})
    return record, ds


def _report_sweep(s, case, as_json, out_path):
    """The sweep's outputs: --out, --json or the table, each with the failures and flags."""
    record, ds = _sweep_record(s, case)
    if out_path:
        from ..parallel import Journal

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
            a = s.amplitude[i] if record["amplitude"][i] else float("nan")  # failed (or 0)
            click.echo(
                f"{record['frequency_hz'][i]:>8.3f} "
                f"{present.quantity('amplitude', a, case.scales, 'mm'):>10.4f} "
                f"{s.stretch_amplitude[i]:>10.5f} "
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
