"""Commands for periodic steady states: periodic (frequency response by continuation of
periodic orbits, Floquet stability) and stability-chart (Arnold tongues)."""

from __future__ import annotations

import re

import click

from .app import (
    _apply,
    check_out,
    check_plot,
    echo_json,
    json_flag,
    main,
    out_option,
    with_case,
    write_out,
)
from .dynamics import (
    DAMPING_OPTIONS,
    FLAG_NAMES,
    MEMBRANE_OPTIONS,
    MEMORY_OPTION,
    _breakdown,
    _dissipation,
    _dissipation_objects,
    case_names,
    option_names,
    parse_memory,
)

KEYS = ("prestretch", "pressure", "voltage", "ac", "material", "electrode_mass")


def orbit_options(f):
    return _apply(
        f,
        MEMBRANE_OPTIONS
        + DAMPING_OPTIONS
        + [
            click.option(
                "--plot",
                "plot_path",
                type=click.Path(dir_okay=False),
                default=None,
                help="Write a figure (.png, .pdf or .svg).",
            ),
        ],
    )


def _membrane(prestretch, material, electrode_mass, elements, order):
    from ..analyses.response import dynamic_membrane
    from ..materials import material_by_name

    return dynamic_membrane(prestretch, material_by_name(material), electrode_mass, elements, order)


def _damping(case, ratio, mode, kind):
    damping, viscoelastic, _ = _dissipation(case, ratio, mode, kind, None)
    if viscoelastic:
        raise click.UsageError(
            "periodic orbits take viscous damping only; the case's [viscoelastic] branches "
            "add internal state that shooting does not carry (use respond or sweep)"
        )
    return _dissipation_objects(damping, None, None).get("damping")


def _outputs(out_path, plot_path, dataset, record, draw):
    """Write --out (dataset and record) and --plot (the figure of `draw()`, an Axes)."""
    if out_path:
        write_out(out_path, dataset, record)
    if plot_path:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig = draw().figure
        fig.savefig(plot_path, dpi=130)
        plt.close(fig)
        click.echo(f"figure written to {plot_path}", err=True)


def _range(name, text, n_parts):
    """start:stop (n_parts 2) or start:stop:count (3) → floats (count as int)."""
    parts = str(text).split(":")
    if len(parts) != n_parts:
        form = "start:stop" if n_parts == 2 else "start:stop:count (or one value)"
        raise click.BadParameter(f"must be {form}, got {text!r}", param_hint=name)
    try:
        vals = [float(p) for p in parts[:2]]
        if n_parts == 3:
            vals.append(int(parts[2]))
    except ValueError:
        raise click.BadParameter(f"must be numbers, got {text!r}", param_hint=name) from None
    return vals


@main.command()
@with_case(*KEYS)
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
@MEMORY_OPTION
@json_flag
@out_option
def periodic(
    prestretch,
    pressure,
    voltage,
    ac,
    material,
    electrode_mass,
    elements,
    order,
    damping_ratio,
    damping_mode,
    damping_kind,
    plot_path,
    omega_text,
    frequency_text,
    periods,
    settle_periods,
    max_amplitude,
    memory_limit,
    as_json,
    out_path,
    case,
):
    """Periodic response by shooting, with its Floquet multipliers.

    One Ω: the periodic orbit, its stability and multipliers.  start:stop:count: the
    frequency-response curve by continuation of periodic orbits in Ω (folds, period
    doubling, jumps of an up/down sweep), with amplitude, stability and the leading
    multipliers per point.  Without damping the system is conservative and stability is at
    best neutral (all multipliers on the unit circle).
    """
    check_out(out_path)
    check_plot(plot_path)
    text = frequency_text if case is not None else omega_text
    if case is not None and omega_text is not None:
        raise click.UsageError("with --case give --frequency in Hz")
    if case is None and frequency_text is not None:
        raise click.UsageError("--frequency (Hz) needs --case; without it use --omega")
    if text is None:
        raise click.UsageError("give --omega (or --frequency with --case)")
    conv = case.scales.to_omega_from_hz if case is not None else float
    option = "--frequency" if case is not None else "--omega"
    limit = parse_memory(memory_limit)
    names = case_names(case, FLAG_NAMES | {"omega": option}, damping_ratio is None)
    names |= {"omega_start": f"{option} start", "omega_stop": f"{option} stop"}
    names |= {"count": f"{option} count"}
    if ":" in str(text):
        lo, hi, count = _range(option, text, 3)
        if not hi > lo:
            raise click.BadParameter(f"stop must exceed start, got {text!r}", param_hint=option)
        if count < 2:
            raise click.BadParameter(f"count must be ≥ 2, got {text!r}", param_hint=option)
    with option_names(names, case):
        _periodic(
            prestretch,
            pressure,
            voltage,
            ac,
            material,
            electrode_mass,
            elements,
            order,
            damping_ratio,
            damping_mode,
            damping_kind,
            plot_path,
            text,
            conv,
            periods,
            settle_periods,
            max_amplitude,
            limit,
            as_json,
            out_path,
            case,
        )


def _periodic(
    prestretch,
    pressure,
    voltage,
    ac,
    material,
    electrode_mass,
    elements,
    order,
    damping_ratio,
    damping_mode,
    damping_kind,
    plot_path,
    text,
    conv,
    periods,
    settle_periods,
    max_amplitude,
    limit,
    as_json,
    out_path,
    case,
):
    from ..analyses.frequency_response import frequency_response
    from ..analyses.periodic import periodic_orbit

    m = _membrane(prestretch, material, electrode_mass, elements, order)
    damping = _damping(case, damping_ratio, damping_mode, damping_kind)
    if ":" not in str(text):
        try:
            om = float(conv(float(text)))
        except ValueError:
            raise click.BadParameter(
                f"must be a number, got {text!r}", param_hint="--omega"
            ) from None
        if settle_periods is not None and settle_periods < 1:
            raise click.BadParameter(
                f"must be ≥ 1, got {settle_periods}", param_hint="--settle-periods"
            )
        kw = {"guess": "integrate", "settle_periods": settle_periods} if settle_periods else {}
        o = periodic_orbit(
            m,
            pressure,
            voltage,
            ac,
            om,
            periods=periods,
            damping=damping,
            breakdown_field=_breakdown(case),
            **kw,
        )
        d = o.to_dict(multipliers=None if out_path else 8)
        if case is not None:
            d["frequency_hz"] = float(case.scales.to_hz(om))
            d["amplitude_m"] = o.amplitude * case.scales.length
        ds = o.to_xarray()
        if out_path and out_path.lower().endswith(".csv"):  # the results on every row too
            for k, v in d.items():
                if isinstance(v, (int, float, str)) and k not in ds:
                    ds[k] = v
        _outputs(out_path, plot_path, ds, d, lambda: o.plot()[0])
        if as_json:
            echo_json(d)
            return
        where = f"Ω {om:g}: amplitude {o.amplitude:.6g} A"
        if case is not None:  # the case's units, as its input
            where = f"{d['frequency_hz']:g} Hz: amplitude {d['amplitude_m'] * 1e3:.6g} mm"
        click.echo(
            f"{where}, {o.stability}, max |μ| "
            f"{o.max_modulus:.6f}; {o.iterations} Newton steps in {o.elapsed_s:.3f} s"
        )
        for note in o.notes:
            click.echo("note: " + note)
        for flag in o.flags:
            click.echo(f"warning: {flag}", err=True)
        return
    lo, hi, count = _range("--omega", text, 3)
    fr = frequency_response(
        m,
        pressure,
        voltage,
        ac,
        float(conv(lo)),
        float(conv(hi)),
        count,
        damping=damping,
        periods=periods,
        max_amplitude=max_amplitude,
        breakdown_field=_breakdown(case),
        memory_limit=limit,
    )
    d = fr.to_dict()
    if case is not None:
        for p in d["points"]:
            p["frequency_hz"] = float(case.scales.to_hz(p["omega"]))
            p["amplitude_m"] = p["amplitude"] * case.scales.length
        d["case"] = case.name
    _outputs(out_path, plot_path, fr.to_xarray(), d, fr.plot)
    if as_json:
        echo_json(d)
        return
    if case is not None:
        s = case.scales
        click.echo(f"{'f (Hz)':>9} {'amp (mm)':>10} {'max|mu|':>9}  stability")
        for o in fr.orbits:
            click.echo(
                f"{float(s.to_hz(o.omega)):>9.4f} {o.amplitude * s.length * 1e3:>10.4f} "
                f"{o.max_modulus:>9.5f}  {o.stability}"
            )
    else:
        click.echo(f"{'omega':>9} {'amplitude':>10} {'max|mu|':>9}  stability")
        for o in fr.orbits:
            click.echo(f"{o.omega:>9.5f} {o.amplitude:>10.5f} {o.max_modulus:>9.5f}  {o.stability}")
    if case is not None:  # events, jumps and notes in the case's units too

        def at(w):
            return f"{float(case.scales.to_hz(w)):.5g} Hz"

        def amp(a):
            return f"{a * case.scales.length * 1e3:.4g} mm"

        def restate(note):
            note = re.sub(r"Ω = ([-+0-9.eE]+)", lambda m: at(float(m.group(1))), note)
            return re.sub(
                r"max_amplitude = ([-+0-9.eE]+) A",
                lambda m: f"--max-amplitude = {m.group(1)} A ({amp(float(m.group(1)))})",
                note,
            )
    else:

        def at(w):
            return f"Ω = {w:.5g}"

        def amp(a):
            return f"{a:.4g}"

        def restate(note):
            return note

    flagged = [o for o in fr.orbits if o.flags]
    if flagged:
        click.echo(
            f"warning: {len(flagged)} of {len(fr.orbits)} orbits reach a physical limit, "
            f"first at {at(flagged[0].omega)}: {flagged[0].flags[0]}",
            err=True,
        )
    for e in fr.events:
        click.echo(f"{e['type']} at {at(e['omega'])} (amplitude {amp(e['amplitude'])})")
    b = fr.bending()
    if b:
        shift = f", Δω/ω = {b['relative_shift']:.2g} along it" if "relative_shift" in b else ""
        where = (
            f"{b['peak_amplitude'] * case.scales.length * 1e3:.4g} mm at "
            f"{float(case.scales.to_hz(b['peak_omega'])):.5g} Hz"
            if case is not None
            else f"{b['peak_amplitude']:.4g} A at Ω = {b['peak_omega']:.5g}"
        )
        click.echo(
            f"peak {where}: mode {b['mode']} (order {b['order']}), {b['bending']} "
            f"(from the {b['from']}{shift})"
        )
    for j in fr.jumps["sweep_up"]:
        click.echo(
            f"sweeping up: jump at {at(j['omega'])} from amplitude {amp(j['from_amplitude'])}"
        )
    for j in fr.jumps["sweep_down"]:
        click.echo(
            f"sweeping down: jump at {at(j['omega'])} from amplitude {amp(j['from_amplitude'])}"
        )
    for note in fr.notes:
        click.echo("note: " + restate(note))
    click.echo(f"({len(fr.orbits)} orbits in {fr.stats['elapsed_s']:.2f} s)")


@main.command("stability-chart")
@with_case(*(k for k in KEYS if k != "ac"))
@orbit_options
@click.option(
    "--omega",
    "omega_text",
    default="0.5:12",
    show_default=True,
    help="AC frequency range start:stop (normalised).",
)
@click.option(
    "--frequency",
    "frequency_text",
    default=None,
    help="With --case: AC frequency range in Hz, start:stop.",
)
@click.option(
    "--ac",
    "ac_text",
    default="0:0.05",
    show_default=True,
    help="φac range 0:max (normalised); with --case in kV.",
)
@click.option("--modes", type=int, default=7, show_default=True, help="Tongues of modes 1…n.")
@click.option(
    "--orders",
    default="1,3",
    show_default=True,
    help="Tongue orders k (odd: period doubling), a comma list.",
)
@click.option(
    "--workers", type=int, default=None, help="Local worker processes (default: every core)."
)
@json_flag
@out_option
@click.option("--quiet", is_flag=True, help="No progress bar.")
def stability_chart(
    prestretch,
    pressure,
    voltage,
    material,
    electrode_mass,
    elements,
    order,
    damping_ratio,
    damping_mode,
    damping_kind,
    plot_path,
    omega_text,
    frequency_text,
    ac_text,
    modes,
    orders,
    workers,
    as_json,
    out_path,
    quiet,
    case,
):
    """Arnold tongues: where the harmonic response loses stability by period doubling.

    The tongues grow from Ω_e ≈ 2ω_n/k (Ω_e = Ω, or 2Ω when φdc = 0); each is traced by
    continuation of its boundary, not by sampling a grid.  Inside the principal tongue
    (k = 1) a subharmonic response grows (the paper's Fig. 11d).
    """
    import math

    from ..analyses.stability_chart import stability_chart as run

    check_out(out_path)
    check_plot(plot_path)
    if case is not None and frequency_text is None:
        raise click.UsageError("with --case give --frequency LO:HI in Hz")
    text = frequency_text if case is not None else omega_text
    flag = "--frequency" if case is not None else "--omega"
    lo, hi = _range(flag, text, 2)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise click.BadParameter(
            f"must be finite with 0 < start < stop, got {text!r}", param_hint=flag
        )
    a0, a1 = _range("--ac", ac_text, 2)
    if a0 != 0:
        raise click.BadParameter(f"must start at 0, got {ac_text!r}", param_hint="--ac")
    if not (math.isfinite(a1) and a1 > 0):
        raise click.BadParameter(f"must end above 0 (finite), got {ac_text!r}", param_hint="--ac")
    try:
        ks = tuple(int(k) for k in orders.split(","))
    except ValueError:
        raise click.BadParameter(
            f"must be integers, got {orders!r}", param_hint="--orders"
        ) from None
    if any(k < 1 or k % 2 == 0 for k in ks):
        raise click.BadParameter(
            f"must be odd integers ≥ 1 (period doubling), got {orders!r}", param_hint="--orders"
        )
    ks = tuple(sorted(set(ks)))  # an order listed twice is one tongue per mode
    if workers is not None and workers < 1:
        raise click.BadParameter(f"must be ≥ 1, got {workers}", param_hint="--workers")
    if modes < 1:
        raise click.BadParameter(f"must be ≥ 1, got {modes}", param_hint="--modes")
    if case is not None:
        s = case.scales
        lo, hi = float(s.to_omega_from_hz(lo)), float(s.to_omega_from_hz(hi))
        a1 = float(s.to_voltage(a1 * 1e3))
    names = case_names(case, FLAG_NAMES | {"modes": "--modes"}, damping_ratio is None)
    names |= {"omega": flag, "omega_range": flag, "ac_max": "--ac"}
    with option_names(names, case):
        m = _membrane(prestretch, material, electrode_mass, elements, order)
        damping = _damping(case, damping_ratio, damping_mode, damping_kind)
        ch = run(
            m,
            pressure,
            voltage,
            (lo, hi),
            a1,
            damping=damping,
            modes=modes,
            orders=ks,
            workers=workers,
            progress=not quiet,
        )
    d = ch.to_dict()
    if case is not None:
        s = case.scales
        d["case"] = case.name
        d["units"] = {"frequency_hz": "Hz", "ac_kv": "kV"}
        d["frequency_range_hz"] = [float(s.to_hz(w)) for w in (lo, hi)]
        d["ac_max_kv"] = float(s.from_voltage(a1)) / 1e3
        for t in d["tongues"]:
            t["boundary_hz_kv"] = [
                [float(s.to_hz(u)), float(s.from_voltage(v)) / 1e3] for u, v in t["boundary"]
            ]
            t["tip_hz"] = float(s.to_hz(t["tip"]))
            t["uncertain_ac_ranges_kv"] = [
                [float(s.from_voltage(v)) / 1e3 for v in r] for r in t["uncertain_ac_ranges"]
            ]
    kw = {}
    if case is not None:
        s = case.scales
        kw = {
            "omega_scale": float(s.to_hz(1.0)),
            "ac_scale": float(s.from_voltage(1.0)) / 1e3,
            "units": ("AC frequency (Hz)", "AC amplitude (kV)"),
        }
    _outputs(out_path, plot_path, ch.to_xarray(), d, lambda: ch.plot(**kw))
    if as_json:
        echo_json(d)
        return
    if case is not None:  # the table in the case's units (Hz, kV), as its --json
        s = case.scales

        def om(w, w2=None):
            hz = f"{float(s.to_hz(w)):.4f}"
            return hz + (f"–{float(s.to_hz(w2)):.4f}" if w2 is not None else "") + " Hz"

        def ac(v, v2=None):
            kv = f"φac {float(s.from_voltage(v)) / 1e3:.4g}"
            return (
                kv + (f"–{float(s.from_voltage(v2)) / 1e3:.4g}" if v2 is not None else "") + " kV"
            )
    else:

        def om(w, w2=None):
            return f"Ω {w:.4f}" + (f"–{w2:.4f}" if w2 is not None else "")

        def ac(v, v2=None):
            return f"φac {v:.4g}" + (f"–{v2:.4g}" if v2 is not None else "")

    for t in ch.tongues:
        w = t.width_at(0.5 * ch.ac_max)
        span = f"{om(w[0], w[1])} at {ac(0.5 * ch.ac_max)}" if w else "—"
        if any(u for _, u in t.cuts_at(0.5 * ch.ac_max)):
            span += " (uncertain)"
        click.echo(
            f"mode {t.mode}, k = {t.k}: tip {om(t.tip)}, threshold "
            f"{ac(t.threshold) if t.threshold is not None else '—'}, {span}"
        )
        runs = t.uncertain_ranges()
        if runs:
            click.echo(
                "  boundary not resolved (uncertain) at "
                + ", ".join(ac(a, b) for a, b in runs)
                + "; see the notes in --json or --out"
            )
        elif len(t.boundary) == 0 and t.notes:  # no tongue drawn: say why
            click.echo(
                "  no boundary traced: "
                + (t.notes[0] if case is None else "see the notes in --json or --out")
            )
    click.echo(f"({len(ch.tongues)} tongues in {ch.stats['elapsed_s']:.1f} s)")
