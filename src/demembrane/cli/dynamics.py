"""Commands for the forced response (paper §6): respond, sweep."""

from __future__ import annotations

import click

from .. import present
from ..errors import InputError
from ..output import Table
from .app import main, one_off
from .inputs import given_on_command_line, inputs
from .messages import case_names, option_names
from .options import (
    dynamics_options,
    json_flag,
    out_option,
    plot_option,
    quiet_option,
    workers_option,
)
from .outputs import check_out, check_plot, emit, write_figure
from .results import membrane_values, new_result
from .values import parse_memory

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


def _settle(given, text, duration):
    """--settle normalised (a time: a bare number normalised, or with scales a quantity
    such as "0.1 s"); it must leave part of the run (the limits in the user's units)."""
    if text is None:
        return None
    settle = given.quantity("settle", text, "time")
    s = given.scales
    shown = [present.quantity("t", v, s) for v in (duration, settle)]
    unit = " s" if s is not None else ""
    if settle < 0:
        raise click.BadParameter(f"must be ≥ 0, got {shown[1]:g}{unit}", param_hint="--settle")
    if not settle < duration:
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
    settle = _settle(given, settle, given.value("duration"))
    return damping, None if own is None else own.viscoelastic, settle


class _StepsBar:
    """A tqdm bar of the time steps (`integrate.reporting_steps`), on stderr where it is
    a terminal (``disable=None``) and only once the run has taken 2 s; none with --quiet."""

    def __init__(self, quiet: bool):
        self.quiet, self.bar = quiet, None

    def __call__(self, done: int, total: int):
        if self.quiet:
            return
        if self.bar is None:
            import sys

            from tqdm import tqdm

            self.bar = tqdm(
                total=total,
                desc="respond",
                unit="step",
                file=sys.stderr,
                leave=False,
                disable=None,
                delay=2.0,
            )
        self.bar.update(done - self.bar.n)

    def close(self):
        if self.bar is not None:
            self.bar.close()


@main.command()
@inputs("dynamics", *DYN_KEYS, "omega")
@dynamics_options
@click.option(
    "--omega",
    default=None,
    metavar="QUANTITY",
    help="Excitation frequency Ω (> 0): '50 Hz', '314 rad/s' (with --case or the scale "
    "flags) or a bare normalised number; with --case it replaces loads.frequency.",
)
@json_flag
@out_option
@plot_option(
    "Write the apex height against time and its spectrum (normalised) to .png, .pdf or .svg."
)
@quiet_option
@one_off
def respond(
    inputs, cfl, steps_per_period, memory_limit, settle, as_json, out_path, plot_path, quiet
):
    """Forced response to Φ = Φdc + Φac sin Ωt at static pressure (§6, Figs 11, 13).

    Amplitude is max − min of the apex height over the run, as in the paper;
    the response is classed harmonic, superharmonic (2×) or subharmonic (½×)
    by its dominant frequency against the actual excitation: Ω, or 2Ω when
    Φdc = 0 (eq 25).  The table `history` holds the apex height and stretch
    at about 1000 sampled times.  A progress bar shows on a terminal once the
    run takes over 2 s (none with --quiet or demembrane -q).
    """
    from ..analyses.integrate import reporting_steps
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
        shown = present.quantity("omega", omega, inputs.scales, "Hz")
        unit = " Hz" if inputs.scales is not None else ""
        raise click.BadParameter(
            f"must be finite and > 0, got {shown:g}{unit}", param_hint="--omega"
        )
    case = inputs.case
    names = case_names(case, case_damping=inputs.flags["damping_ratio"] is None)
    if given_on_command_line("omega"):
        names["omega"] = "--omega"
    damping, viscoelastic, settle = _dissipation(inputs, names, settle)
    bar = _StepsBar(quiet)
    with option_names(names, case), reporting_steps(bar):
        setup = inputs.setup()
        loads = setup.loads
        try:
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
        finally:
            bar.close()
    result = _respond_result(inputs, setup, r, damping)
    write_figure(plot_path, r.plot)
    emit(result, as_json, out_path)
    if as_json:
        return
    _respond_text(r, result, case)


def _dissipation_keywords(damping, viscoelastic, settle) -> dict:
    """The keywords `damping`, `viscoelastic` and `settle` of a run that are set."""
    values = {"damping": damping, "viscoelastic": viscoelastic, "settle": settle}
    return {k: v for k, v in values.items() if v is not None}


def _load_values(setup, damping) -> dict:
    """The membrane and the loads of a run (normalised), with the damping ratio if any."""
    loads = setup.loads
    out = membrane_values(setup.membrane) | {
        "pressure": float(loads.pressure),
        "voltage_dc": float(loads.voltage),
        "voltage_ac": float(loads.ac),
    }
    out["duration"] = float(loads.duration)
    if damping is not None:
        out["damping_ratio"] = float(damping.ratio)
    return out


def _respond_result(given, setup, r, damping):
    """The `Result` of `respond`: the loads, the measured response, and the table
    `history` (time, apex height and stretch at the trajectory's sampled times)."""
    t = r.trajectory
    result = new_result("respond", given)
    result.values = _load_values(setup, damping) | {"omega": float(r.omega)}
    for k in ("excitation_omega", "phase", "harmonic_amplitude", "dissipated_per_cycle"):
        result.values[k] = None if getattr(r, k) is None else float(getattr(r, k))
    result.values |= {
        "settle": float(r.settle),
        "amplitude": float(r.amplitude),
        "stretch_amplitude": float(r.stretch_amplitude),
        "dominant_omega": float(r.dominant_omega),
        "response": r.response,
        "dt": float(t.dt),
    }
    every = max(1, (t.t.size - 1) // max(1, t.sample_t.size - 1))
    columns = {"time": t.t[::every], "apex_height": t.apex_height[::every]}
    columns["apex_stretch"] = t.apex_stretch[::every]
    result.tables["history"] = Table("sample", {k: list(v) for k, v in columns.items()})
    result.flags = list(r.flags)
    result.stats = {k: t.stats[k] for k in ("steps", "elapsed_s", "unknowns")}
    return result


def _respond_text(r, result, case):
    for flag in r.flags:
        click.echo(f"warning: {flag}", err=True)
    steps = f"{result.stats['steps']} steps in {result.stats['elapsed_s']:.2f} s"
    if case is not None:
        s = case.scales

        def hz(w):
            return present.quantity("omega", w, s, "Hz")

        mm = present.quantity("amplitude", r.amplitude, s, "mm")
        click.echo(
            f"{hz(r.omega):g} Hz (excitation {hz(r.excitation_omega):g} Hz): "
            f"amplitude {mm:.4g} mm, stretch amplitude "
            f"{r.stretch_amplitude:.4g}, dominant {hz(r.dominant_omega):.4g} Hz "
            f"({r.response}); {steps}"
        )
        return
    click.echo(
        f"omega {r.omega:g}: amplitude {r.amplitude:.6g} A, stretch amplitude "
        f"{r.stretch_amplitude:.6g}, dominant omega {r.dominant_omega:.5g} "
        f"({r.response}); {steps}"
    )


def _sweep_omegas(given, omega, frequency_range, names):
    """The sweep's Ω (normalised): --omega (a bare number normalised, or with units such
    as "20Hz:80Hz:61"), or --frequency in Hz (a bare number is Hz; needs the scales)."""
    if omega is not None and frequency_range is not None:
        raise click.UsageError("give one of --omega and --frequency")
    if frequency_range is not None:
        names["omegas"] = names["omega"] = "--frequency"
        return given.quantities("--frequency", frequency_range, "frequency")
    if omega is None:
        raise click.UsageError("give --omega start:stop:count (or --frequency in Hz)")
    names["omegas"] = names["omega"] = "--omega"
    return given.quantities("--omega", omega, "omega")


@main.command()
@inputs("dynamics", *DYN_KEYS)
@dynamics_options
@click.option(
    "--omega",
    "omega_text",
    default=None,
    help="Excitation frequencies Ω: start:stop:count, a list or one value; bare (normalised) "
    "or with units, e.g. '20Hz:80Hz:61' (with --case or the scale flags).",
)
@click.option(
    "--frequency",
    "frequency_range",
    default=None,
    help="AC frequencies in Hz (a bare number is Hz; needs --case or the scale flags): "
    "start:stop:count or a list, e.g. '20 Hz:40 Hz:3'.",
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
    names = case_names(inputs.case, case_damping=inputs.flags["damping_ratio"] is None)
    omegas = _sweep_omegas(inputs, omega_text, frequency_range, names)
    damping, viscoelastic, settle = _dissipation(inputs, names, settle)
    if run["resume"] and not out_path:
        raise InputError("--resume needs --out (the sweep's journal lives beside it)")
    names["resume=True"] = "--resume"
    with option_names(names, inputs.case):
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
    _report_sweep(s, _sweep_result(inputs, setup, s, damping), run["as_json"], out_path)


def _sweep_result(given, setup, s, damping):
    """The `Result` of `sweep`: the loads and membrane, the count of failed points, the
    table `points` (one row per Ω) and the table `natural_modes` (ω of the static state)."""
    result = new_result("sweep", given)
    result.values = _load_values(setup, damping) | {"failed": int(s.failed)}
    d = s.to_dict()
    columns = {"point": list(range(1, len(s.omega) + 1))}
    columns |= {k: d[k] for k in ("omega", "amplitude", "stretch_amplitude", "dominant_omega")}
    errors = [e or "" for e in d["errors"]]  # "" where a point ran (one form in every file)
    columns |= {"response": d["response"], "error": errors, "flags": d["flags"]}
    result.tables["points"] = Table("point", columns)
    modes = {"mode": list(range(1, len(s.natural_frequencies) + 1))}
    modes |= {"natural_omega": d["natural_frequencies"], "kind": list(d["natural_kinds"])}
    result.tables["natural_modes"] = Table("mode", modes)
    result.flags = sorted({f for fs in s.flags for f in fs})
    summary = s.failure_summary()
    result.notes = [summary] if summary else []
    if summary:  # a partly failed sweep says so in every format, the CSV's flags too
        result.flags.append(summary)
    result.stats = dict(s.stats)
    return result


def _report_sweep(s, result, as_json, out_path):
    """The sweep's outputs: --out, --json or the table, each with the failures and flags."""
    emit(result, as_json, out_path)
    if out_path:
        from ..parallel import Journal

        Journal(out_path + ".journal", {}).remove()  # the output now holds every point
    summary = s.failure_summary()
    if summary:
        click.echo(f"warning: {summary}", err=True)
    if as_json:
        return
    sc = result.scales
    if sc is not None:
        hz = present.quantity("omega", s.omega, sc, "Hz")
        dom = present.quantity("omega", s.dominant_omega, sc, "Hz")
        mm = present.quantity("amplitude", s.amplitude, sc, "mm")
        click.echo(f"{'f (Hz)':>8} {'amp (mm)':>10} {'stretch':>10} {'dom (Hz)':>9}  response")
        for i in range(len(s.omega)):
            click.echo(
                f"{hz[i]:>8.3f} {mm[i]:>10.4f} {s.stretch_amplitude[i]:>10.5f} "
                f"{dom[i]:>9.3f}  {_status(s, i)}"
            )
        natural = present.quantity("omega", s.natural_frequencies, sc, "Hz")
        click.echo("natural frequencies (Hz): " + ", ".join(f"{w:.2f}" for w in natural))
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
