"""The periodic command: periodic steady states by shooting (one Ω), or the frequency
response by continuation of periodic orbits in Ω, with their Floquet stability."""

from __future__ import annotations

import re

import click

from .. import present
from .app import main
from .inputs import inputs
from .messages import FLAG_NAMES, case_names, option_names, restate_note
from .options import json_flag, memory_option, orbit_options, out_option
from .outputs import check_out, check_plot, echo_json, write_figure, write_out
from .values import parse_memory, parse_range

KEYS = ("prestretch", "pressure", "voltage", "ac", "material", "electrode_mass")


def orbit_setup(given):
    """The `Setup` and built membrane of an orbit command (dynamics mesh, viscous damping
    only: shooting carries no internal state of viscoelastic branches)."""
    mem = given.membrane().build()
    setup = given.setup()
    if setup.viscoelastic is not None:
        raise click.UsageError(
            "periodic orbits take viscous damping only; the case's [viscoelastic] branches "
            "add internal state that shooting does not carry (use respond or sweep)"
        )
    return setup, mem


def write_outputs(out_path, plot_path, dataset, record, draw):
    """Write --out (dataset and record) and --plot (the figure of `draw()`, an Axes)."""
    if out_path:
        write_out(out_path, dataset, record)
    write_figure(plot_path, draw)


def _frequency_text(given, omega_text, frequency_text):
    """(text, option): the AC frequency as given, --omega or with a case --frequency (Hz)."""
    case = given.case
    if case is not None and omega_text is not None:
        raise click.UsageError("with --case give --frequency in Hz")
    if case is None and frequency_text is not None:
        raise click.UsageError("--frequency (Hz) needs --case; without it use --omega")
    text = frequency_text if case is not None else omega_text
    if text is None:
        raise click.UsageError("give --omega (or --frequency with --case)")
    return text, "--frequency" if case is not None else "--omega"


def _check_range(option, text):
    lo, hi, count = parse_range(option, text, 3)
    if not hi > lo:
        raise click.BadParameter(f"stop must exceed start, got {text!r}", param_hint=option)
    if count < 2:
        raise click.BadParameter(f"count must be ≥ 2, got {text!r}", param_hint=option)


def _omega(given, value: float) -> float:
    """Ω of a value of --omega, or of --frequency (Hz) with a case."""
    if given.case is None:
        return float(value)
    return present.normalised(value, "sqrt(mu/rho)/A", given.scales, "Hz")


@main.command()
@inputs("dynamics", *KEYS)
@orbit_options
@click.option(
    "--ac",
    type=float,
    default=0.0,
    show_default=True,
    help="AC amplitude φac (eq 24), same unit as --voltage.",
)
@click.option(
    "--omega",
    "omega_text",
    default=None,
    help="AC frequency Ω: one value (one orbit) or start:stop:count (continuation).",
)
@click.option(
    "--frequency",
    "frequency_text",
    default=None,
    help="With --case: AC frequency in Hz, one value or start:stop:count.",
)
@click.option(
    "--periods",
    type=int,
    default=1,
    show_default=True,
    help="Orbit period in excitation periods (2: the subharmonic route).",
)
@click.option(
    "--settle-periods",
    type=int,
    default=None,
    help="One Ω: start Newton from the state after this many excitation periods of time "
    "integration from rest (to reach an attracting subharmonic orbit, with --periods 2).",
)
@click.option(
    "--max-amplitude",
    type=float,
    default=1.0,
    show_default=True,
    help="End a branch where the apex amplitude passes this (units A).",
)
@memory_option
@json_flag
@out_option
def periodic(inputs, plot_path, omega_text, frequency_text, memory_limit, **options):
    """Periodic response by shooting, with its Floquet multipliers.

    One Ω: the periodic orbit, its stability and multipliers.  start:stop:count: the
    frequency-response curve by continuation of periodic orbits in Ω (folds, period
    doubling, jumps of an up/down sweep), with amplitude, stability and the leading
    multipliers per point.  Without damping the system is conservative and stability is at
    best neutral (all multipliers on the unit circle).
    """
    check_out(options["out_path"])
    check_plot(plot_path)
    text, option = _frequency_text(inputs, omega_text, frequency_text)
    limit = parse_memory(memory_limit)
    names = case_names(
        inputs.case, FLAG_NAMES | {"omega": option}, inputs.flags["damping_ratio"] is None
    )
    names |= {"omega_start": f"{option} start", "omega_stop": f"{option} stop"}
    names |= {"count": f"{option} count"}
    if ":" in str(text):
        _check_range(option, text)
    with option_names(names, inputs.case):
        setup, mem = orbit_setup(inputs)
        if ":" not in str(text):
            _one_orbit(inputs, setup, mem, text, plot_path, **options)
        else:
            _continuation(inputs, setup, mem, text, plot_path, limit, **options)


def _one_orbit(given, setup, mem, text, plot_path, periods, settle_periods, as_json, out_path, **_):
    from ..analyses.periodic import periodic_orbit

    try:
        om = _omega(given, float(text))
    except ValueError:
        raise click.BadParameter(f"must be a number, got {text!r}", param_hint="--omega") from None
    if settle_periods is not None and settle_periods < 1:
        raise click.BadParameter(
            f"must be ≥ 1, got {settle_periods}", param_hint="--settle-periods"
        )
    kw = {"guess": "integrate", "settle_periods": settle_periods} if settle_periods else {}
    loads = setup.loads
    o = periodic_orbit(
        mem,
        loads.pressure,
        loads.voltage,
        loads.ac,
        om,
        periods=periods,
        damping=setup.damping,
        breakdown_field=setup.breakdown_field,
        **kw,
    )
    d = o.to_dict(multipliers=None if out_path else 8)
    d["notes"] = [restate_note(note) for note in o.notes]
    s = given.scales
    if s is not None:
        d["frequency_hz"] = present.quantity("omega", om, s, "Hz")
        d["amplitude_m"] = present.quantity("amplitude", o.amplitude, s)
    ds = o.to_xarray()
    ds.attrs["notes"] = d["notes"]
    if out_path and out_path.lower().endswith(".csv"):  # the results on every row too
        for k, v in d.items():
            if isinstance(v, (int, float, str)) and k not in ds:
                ds[k] = v
    write_outputs(out_path, plot_path, ds, d, lambda: o.plot()[0])
    if as_json:
        echo_json(d)
        return
    where = f"Ω {om:g}: amplitude {o.amplitude:.6g} A"
    if s is not None:  # the case's units, as its input
        mm = present.quantity("amplitude", o.amplitude, s, "mm")
        where = f"{d['frequency_hz']:g} Hz: amplitude {mm:.6g} mm"
    click.echo(
        f"{where}, {o.stability}, max |μ| "
        f"{o.max_modulus:.6f}; {o.iterations} Newton steps in {o.elapsed_s:.3f} s"
    )
    for note in d["notes"]:
        click.echo("note: " + note)
    for flag in o.flags:
        click.echo(f"warning: {flag}", err=True)


def _continuation(given, setup, mem, text, plot_path, limit, **options):
    from ..analyses.frequency_response import frequency_response

    lo, hi, count = parse_range("--omega", text, 3)
    loads = setup.loads
    fr = frequency_response(
        mem,
        loads.pressure,
        loads.voltage,
        loads.ac,
        _omega(given, lo),
        _omega(given, hi),
        count,
        damping=setup.damping,
        periods=options["periods"],
        max_amplitude=options["max_amplitude"],
        breakdown_field=setup.breakdown_field,
        memory_limit=limit,
    )
    d = fr.to_dict()
    s = given.scales
    if s is not None:
        for p in d["points"]:
            p["frequency_hz"] = present.quantity("omega", p["omega"], s, "Hz")
            p["amplitude_m"] = present.quantity("amplitude", p["amplitude"], s)
        d["case"] = given.case.name
    write_outputs(options["out_path"], plot_path, fr.to_xarray(), d, fr.plot)
    if options["as_json"]:
        echo_json(d)
        return
    _continuation_table(fr, s)
    _continuation_events(fr, s)


def _continuation_table(fr, s):
    if s is not None:
        click.echo(f"{'f (Hz)':>9} {'amp (mm)':>10} {'max|mu|':>9}  stability")
        for o in fr.orbits:
            click.echo(
                f"{present.quantity('omega', o.omega, s, 'Hz'):>9.4f} "
                f"{present.quantity('amplitude', o.amplitude, s, 'mm'):>10.4f} "
                f"{o.max_modulus:>9.5f}  {o.stability}"
            )
    else:
        click.echo(f"{'omega':>9} {'amplitude':>10} {'max|mu|':>9}  stability")
        for o in fr.orbits:
            click.echo(f"{o.omega:>9.5f} {o.amplitude:>10.5f} {o.max_modulus:>9.5f}  {o.stability}")


def _wording(s):
    """(at, amp, restate): a frequency, an amplitude and a library note in the words of
    the output — the case's units (Hz, mm) with `s`, else normalised."""
    if s is None:
        return (lambda w: f"Ω = {w:.5g}"), (lambda a: f"{a:.4g}"), (lambda note: note)

    def at(w):
        return f"{present.quantity('omega', w, s, 'Hz'):.5g} Hz"

    def amp(a):
        return f"{present.quantity('amplitude', a, s, 'mm'):.4g} mm"

    def restate(note):
        note = re.sub(r"Ω = ([-+0-9.eE]+)", lambda m: at(float(m.group(1))), note)
        return re.sub(
            r"max_amplitude = ([-+0-9.eE]+) A",
            lambda m: f"--max-amplitude = {m.group(1)} A ({amp(float(m.group(1)))})",
            note,
        )

    return at, amp, restate


def _continuation_events(fr, s):
    """The flags, events, peak, jumps and notes of a frequency response."""
    at, amp, restate = _wording(s)
    flagged = [o for o in fr.orbits if o.flags]
    if flagged:
        click.echo(
            f"warning: {len(flagged)} of {len(fr.orbits)} orbits reach a physical limit, "
            f"first at {at(flagged[0].omega)}: {flagged[0].flags[0]}",
            err=True,
        )
    for e in fr.events:
        click.echo(f"{e.kind.value} at {at(e.omega)} (amplitude {amp(e.amplitude)})")
    b = fr.bending()
    if b:
        shift = f", Δω/ω = {b.relative_shift:.2g} along it" if b.relative_shift is not None else ""
        where = (
            f"{present.quantity('amplitude', b.peak_amplitude, s, 'mm'):.4g} mm at "
            f"{present.quantity('omega', b.peak_omega, s, 'Hz'):.5g} Hz"
            if s is not None
            else f"{b.peak_amplitude:.4g} A at Ω = {b.peak_omega:.5g}"
        )
        click.echo(
            f"peak {where}: mode {b.mode} (order {b.order}), {b.kind} (from the {b.source}{shift})"
        )
    for j in fr.jumps.sweep_up:
        click.echo(f"sweeping up: jump at {at(j.omega)} from amplitude {amp(j.from_amplitude)}")
    for j in fr.jumps.sweep_down:
        click.echo(f"sweeping down: jump at {at(j.omega)} from amplitude {amp(j.from_amplitude)}")
    for note in fr.notes:
        click.echo("note: " + restate(note))
    click.echo(f"({len(fr.orbits)} orbits in {fr.stats['elapsed_s']:.2f} s)")
