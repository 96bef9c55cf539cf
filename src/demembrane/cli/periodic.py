"""The periodic command: periodic steady states by shooting (one Ω), or the frequency
response by continuation of periodic orbits in Ω, with their Floquet stability."""

from __future__ import annotations

import re

import click
import numpy as np

from .. import present
from ..errors import InputError
from ..output import Table
from .app import main
from .inputs import given_on_command_line, inputs
from .messages import FLAG_NAMES, case_names, option_names, restate_note
from .options import (
    group_quiet,
    json_flag,
    load_option,
    memory_option,
    orbit_options,
    out_option,
)
from .outputs import check_out, check_plot, emit, write_figure
from .quantities import has_unit, is_zero
from .results import membrane_values, new_result
from .values import parse_memory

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


def frequency_flag(omega_text, frequency_text):
    """(flag, text, kind) of the AC frequency: --omega (a quantity, or normalised) or
    --frequency (Hz), not both."""
    if omega_text is not None and frequency_text is not None:
        raise click.UsageError("give one of --omega and --frequency (Hz), not both")
    if frequency_text is not None:
        return "--frequency", str(frequency_text).strip(), "frequency"
    if omega_text is None:
        return None
    return "--omega", str(omega_text).strip(), "omega"


def check_omega_units(given, flag, parts):
    """With scales, a bare --omega other than 0 asks for a unit (or --frequency in Hz)."""
    if flag != "--omega" or given.scales is None:
        return
    for p in parts:
        if not has_unit(p) and not is_zero(p):
            raise InputError(
                f"--omega {p}: give a unit (e.g. '{p} Hz' or '{p} rad/s'), or --frequency in "
                "Hz; a bare number is normalised (Ω in units of √(μ/ρ)/A) and is accepted "
                "only without --case or scale flags"
            )


def load_values(setup) -> dict:
    """The membrane and the loads of an orbit command's `Setup`: λ0, mₑ, the material,
    p, Φdc, Φac and the damping ratio (0: none)."""
    loads, damping = setup.loads, setup.damping
    return membrane_values(setup.membrane) | {
        "pressure": float(loads.pressure),
        "voltage_dc": float(loads.voltage),
        "voltage_ac": float(loads.ac),
        "damping_ratio": 0.0 if damping is None else float(damping.ratio),
    }


def _omegas(given, flag, text, kind):
    """(Ω, None) of one value, or (Ω start, Ω stop, count) of start:stop:count."""
    if ":" not in text:
        if "," in text:
            raise InputError(f"{flag} takes one value or start:stop:count, got {text!r}")
        check_omega_units(given, flag, [text])
        om = given.quantity(flag, text, kind)
        if not om > 0:
            raise InputError(f"{flag} must be > 0, got {text!r}")
        return (om,)
    check_omega_units(given, flag, text.split(":")[:2])
    values = given.quantities(flag, text, kind)
    if len(values) < 2:
        raise InputError(f"{flag} count must be ≥ 2, got {text!r}")
    if not values[0] > 0:
        raise InputError(f"{flag} start must be > 0, got {text!r}")
    return values[0], values[-1], len(values)


def _check_ac(given):
    """--ac ≥ 0, said in the user's words."""
    if given_on_command_line("ac") and given.value("ac") < 0:
        raise InputError(f"--ac must be ≥ 0, got {given.flags['ac']!r}")


@main.command()
@inputs("dynamics", *KEYS)
@orbit_options
@load_option("ac", "AC amplitude φac (eq 24), same unit as --voltage (with a case: e.g. 1.5kV).")
@click.option(
    "--omega",
    "omega_text",
    default=None,
    help="AC frequency Ω: one value (one orbit) or start:stop:count (continuation); a "
    "quantity ('29 Hz', '182 rad/s', 20Hz:30Hz:11) or, without a case, normalised.",
)
@click.option(
    "--frequency",
    "frequency_text",
    default=None,
    help="AC frequency in Hz (needs a case or the scale flags), one value or start:stop:count.",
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
    default="1",
    show_default=True,
    help="End a branch where the apex amplitude passes this: a length (e.g. 5mm, with a "
    "case or the scale flags) or a bare number in units of A.",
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
    best neutral (multipliers on the unit circle).  With scales every output is in SI.
    """
    check_out(options["out_path"])
    check_plot(plot_path)
    given = frequency_flag(omega_text, frequency_text)
    if given is None:
        raise click.UsageError(
            "give --omega (e.g. '29 Hz', or normalised without a case) or --frequency in Hz"
        )
    flag, text, kind = given
    limit = parse_memory(memory_limit)
    names = case_names(
        inputs.case, FLAG_NAMES | {"omega": flag}, inputs.flags["damping_ratio"] is None
    )
    names |= {"omega_start": f"{flag} start", "omega_stop": f"{flag} stop"}
    names |= {"count": f"{flag} count"}
    omegas = _omegas(inputs, flag, text, kind)
    amp, opt = options["max_amplitude"], "max_amplitude"  # the default, 1: normalised (A)
    options[opt] = inputs.quantity(opt, amp, "length") if given_on_command_line(opt) else float(amp)
    _check_ac(inputs)
    with option_names(names, inputs.case):
        setup, mem = orbit_setup(inputs)
        if len(omegas) == 1:
            _one_orbit(inputs, setup, mem, omegas[0], plot_path, **options)
        else:
            _continuation(inputs, setup, mem, omegas, plot_path, limit, **options)


def _one_orbit(given, setup, mem, om, plot_path, periods, settle_periods, as_json, out_path, **_):
    from ..analyses.periodic import periodic_orbit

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
    result = _orbit_result(given, setup, o)
    write_figure(plot_path, lambda: o.plot()[0])
    emit(result, as_json, out_path)
    if as_json:
        return
    s = given.scales
    where = f"Ω {om:g}: amplitude {o.amplitude:.6g} A"
    if s is not None:  # the case's units, as its input
        mm = present.quantity("amplitude", o.amplitude, s, "mm")
        where = f"{present.quantity('omega', om, s, 'Hz'):g} Hz: amplitude {mm:.6g} mm"
    click.echo(
        f"{where}, {o.stability}, max |μ| "
        f"{o.max_modulus:.6f}; {o.iterations} Newton steps in {o.elapsed_s:.3f} s"
    )
    for note in result.notes:
        click.echo("note: " + note)
    for flag in o.flags:
        click.echo(f"warning: {flag}", err=True)


#: The numbers and words of one orbit, by field name (`PeriodicOrbit` attribute).
_ORBIT_VALUES = (
    "omega",
    "periods",
    "amplitude",
    "mean_apex",
    "stable",
    "stability",
    "loss",
    "conservative",
    "max_modulus",
    "iterations",
    "residual",
)


def _orbit_values(o) -> dict:
    out = {k: getattr(o, k) for k in _ORBIT_VALUES}
    return out | {"stable": bool(o.stable), "conservative": bool(o.conservative)}


def _multipliers(mu) -> dict:
    mu = np.asarray(mu)
    return {
        "multiplier_real": mu.real.tolist(),
        "multiplier_imag": mu.imag.tolist(),
        "multiplier_modulus": np.abs(mu).tolist(),
    }


def _orbit_result(given, setup, o):
    """The `Result` of one orbit: the loads and the orbit's values, the table
    `multipliers` (every Floquet multiplier, largest modulus first) and the table `orbit`
    (the apex height at the orbit's time samples)."""
    result = new_result("periodic", given)
    result.values = load_values(setup) | _orbit_values(o)
    result.tables["multipliers"] = Table("multiplier", _multipliers(o.multipliers))
    if o.t is not None:
        cols = {"time": np.asarray(o.t).tolist(), "apex_height": np.asarray(o.apex).tolist()}
        result.tables["orbit"] = Table("sample", cols)
    result.flags = list(o.flags)
    result.notes = [restate_note(note) for note in o.notes]
    result.stats = {"elapsed_s": o.elapsed_s}
    return result


def _continuation(given, setup, mem, omegas, plot_path, limit, **options):
    from ..analyses.frequency_response import frequency_response
    from ..reports.progress import StagedProgress

    lo, hi, count = omegas
    loads = setup.loads
    bar = StagedProgress("periodic", show=not group_quiet())  # on a terminal only
    fr = frequency_response(
        mem,
        loads.pressure,
        loads.voltage,
        loads.ac,
        lo,
        hi,
        count,
        damping=setup.damping,
        periods=options["periods"],
        max_amplitude=options["max_amplitude"],
        breakdown_field=setup.breakdown_field,
        memory_limit=limit,
        progress=bar,
    )
    bar.close()
    s = given.scales
    result = _response_result(given, setup, fr, omegas, options)
    write_figure(plot_path, fr.plot)
    emit(result, options["as_json"], options["out_path"])
    if options["as_json"]:
        return
    _continuation_table(fr, s)
    _continuation_events(fr, s)


def _response_result(given, setup, fr, omegas, options):
    """The `Result` of a frequency response: the loads, the range and the peak (its mode
    and bending) as values; the tables `points` (one row per orbit), `multipliers` (every
    multiplier of every point), `events`, `jumps` and `natural_modes`."""
    result = new_result("periodic", given)
    result.values = load_values(setup) | {
        "omega_start": float(omegas[0]),
        "omega_stop": float(omegas[1]),
        "periods": int(options["periods"]),
        "max_amplitude": float(options["max_amplitude"]),
        "conservative": bool(fr.conservative),
    }
    b = fr.bending()
    if b is not None:
        result.values |= {
            "peak_omega": b.peak_omega,
            "peak_amplitude": b.peak_amplitude,
            "mode": int(b.mode),
            "natural_omega": b.natural_frequency,
            "resonance_order": int(b.order),
            "bending": b.kind,
            "bending_source": b.source,
            "relative_shift": b.relative_shift,
        }
    rows = {k: [] for k in ("point", "branch", *_ORBIT_VALUES, "flags")}
    mus = {"point": []} | {k: [] for k in _multipliers([])}
    for i, (o, branch) in enumerate(zip(fr.orbits, fr.branch), 1):
        for k, v in ({"point": i, "branch": int(branch)} | _orbit_values(o)).items():
            rows[k].append(v)
        rows["flags"].append("; ".join(o.flags))
        mus["point"] += [i] * o.multipliers.size
        for k, v in _multipliers(o.multipliers).items():
            mus[k] += v
    result.tables["points"] = Table("point", rows)
    result.tables["multipliers"] = Table("multiplier", mus)
    _event_tables(result, fr)
    _, _, restate = _wording(given.scales)
    result.notes = [restate(note) for note in fr.notes]
    result.flags = _limit_flags(fr, given.scales)
    result.stats = dict(fr.stats)
    return result


def _event_tables(result, fr):
    """The tables `events` (folds, period doublings, …), `jumps` (of a sweep up or down;
    amplitude: the amplitude it leaves) and `natural_modes` of a frequency response."""
    ev = fr.events
    result.tables["events"] = Table(
        "event",
        {
            "kind": [e.kind.value for e in ev],
            "omega": [e.omega for e in ev],
            "amplitude": [e.amplitude for e in ev],
            "branch": [int(e.branch) for e in ev],
        },
    )
    jumps = [("up", j) for j in fr.jumps.sweep_up] + [("down", j) for j in fr.jumps.sweep_down]
    result.tables["jumps"] = Table(
        "jump",
        {
            "direction": [d for d, _ in jumps],
            "omega": [j.omega for _, j in jumps],
            "amplitude": [j.from_amplitude for _, j in jumps],
        },
    )
    w = np.asarray(fr.natural_frequencies, float)
    result.tables["natural_modes"] = Table(
        "mode", {"mode": list(range(1, w.size + 1)), "natural_omega": w.tolist()}
    )


def _limit_flags(fr, s) -> list:
    """One sentence when orbits of the curve reach a physical limit (None: no flag)."""
    at, _, _ = _wording(s)
    flagged = [o for o in fr.orbits if o.flags]
    if not flagged:
        return []
    return [
        f"{len(flagged)} of {len(fr.orbits)} orbits reach a physical limit, "
        f"first at {at(flagged[0].omega)}: {flagged[0].flags[0]}"
    ]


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
    for flag in _limit_flags(fr, s):
        click.echo(f"warning: {flag}", err=True)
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
