"""The stability-chart command: the Arnold tongues of the harmonic response (period
doubling), traced by continuation of their boundaries."""

from __future__ import annotations

import math

import click

from .. import present
from .app import main
from .inputs import inputs
from .messages import FLAG_NAMES, case_names, option_names
from .options import json_flag, orbit_options, out_option, quiet_option, workers_option
from .outputs import check_out, check_plot, echo_json
from .periodic import KEYS, orbit_setup, write_outputs
from .values import parse_range


def _ranges(given, omega_text, frequency_text, ac_text):
    """(lo, hi, ac_max, flag): the Ω range and the largest φac as given (Hz and kV with a
    case), checked, and the option of the frequencies."""
    if given.case is not None and frequency_text is None:
        raise click.UsageError("with --case give --frequency LO:HI in Hz")
    text = frequency_text if given.case is not None else omega_text
    flag = "--frequency" if given.case is not None else "--omega"
    lo, hi = parse_range(flag, text, 2)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise click.BadParameter(
            f"must be finite with 0 < start < stop, got {text!r}", param_hint=flag
        )
    a0, a1 = parse_range("--ac", ac_text, 2)
    if a0 != 0:
        raise click.BadParameter(f"must start at 0, got {ac_text!r}", param_hint="--ac")
    if not (math.isfinite(a1) and a1 > 0):
        raise click.BadParameter(f"must end above 0 (finite), got {ac_text!r}", param_hint="--ac")
    return lo, hi, a1, flag


def _orders(orders: str) -> tuple:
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
    return tuple(sorted(set(ks)))  # an order listed twice is one tongue per mode


@main.command("stability-chart")
@inputs("dynamics", *(k for k in KEYS if k != "ac"))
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
@workers_option
@json_flag
@out_option
@quiet_option
def stability_chart(inputs, plot_path, omega_text, frequency_text, ac_text, orders, **options):
    """Arnold tongues: where the harmonic response loses stability by period doubling.

    The tongues grow from Ω_e ≈ 2ω_n/k (Ω_e = Ω, or 2Ω when φdc = 0); each is traced by
    continuation of its boundary, not by sampling a grid.  Inside the principal tongue
    (k = 1) a subharmonic response grows (the paper's Fig. 11d).
    """
    from ..analyses.stability_chart import stability_chart as run

    out_path, workers, modes = options["out_path"], options["workers"], options["modes"]
    check_out(out_path)
    check_plot(plot_path)
    lo, hi, a1, flag = _ranges(inputs, omega_text, frequency_text, ac_text)
    ks = _orders(orders)
    for value, flag_of_count in ((workers, "--workers"), (modes, "--modes")):
        if value is not None and value < 1:
            raise click.BadParameter(f"must be ≥ 1, got {value}", param_hint=flag_of_count)
    s = inputs.scales
    if s is not None:
        lo, hi = (present.normalised(w, "sqrt(mu/rho)/A", s, "Hz") for w in (lo, hi))
        a1 = present.normalised(a1, "H*sqrt(mu/epsilon)", s, "kV")
    names = case_names(
        inputs.case, FLAG_NAMES | {"modes": "--modes"}, inputs.flags["damping_ratio"] is None
    )
    names |= {"omega": flag, "omega_range": flag, "ac_max": "--ac"}
    with option_names(names, inputs.case):
        setup, mem = orbit_setup(inputs)
        ch = run(
            mem,
            setup.loads.pressure,
            setup.loads.voltage,
            (lo, hi),
            a1,
            damping=setup.damping,
            modes=modes,
            orders=ks,
            workers=workers,
            progress=not options["quiet"],
        )
    d = _chart_record(ch, inputs.case, lo, hi, a1)
    kw = {} if s is None else _plot_in_case_units(s)
    write_outputs(out_path, plot_path, ch.to_xarray(), d, lambda: ch.plot(**kw))
    if options["as_json"]:
        echo_json(d)
        return
    _chart_table(ch, s)


def _plot_in_case_units(s) -> dict:
    """The keywords of `StabilityChart.plot` that draw it in Hz and kV."""
    return {
        "omega_scale": present.quantity("omega", 1.0, s, "Hz"),
        "ac_scale": present.quantity("ac", 1.0, s, "kV"),
        "units": ("AC frequency (Hz)", "AC amplitude (kV)"),
    }


def _chart_record(ch, case, lo, hi, a1) -> dict:
    """The --json record of a chart; with a case its ranges and tongues in Hz and kV too."""
    d = ch.to_dict()
    if case is None:
        return d
    s = case.scales

    def hz(w):
        return present.quantity("omega", w, s, "Hz")

    def kv(v):
        return present.quantity("ac", v, s, "kV")

    d["case"] = case.name
    d["units"] = {"frequency_hz": "Hz", "ac_kv": "kV"}
    d["frequency_range_hz"] = [hz(w) for w in (lo, hi)]
    d["ac_max_kv"] = kv(a1)
    for t in d["tongues"]:
        t["boundary_hz_kv"] = [[hz(u), kv(v)] for u, v in t["boundary"]]
        t["tip_hz"] = hz(t["tip"])
        t["uncertain_ac_ranges_kv"] = [[kv(v) for v in r] for r in t["uncertain_ac_ranges"]]
    return d


def _wording(s):
    """(om, ac): a frequency (or range) and an AC level (or range) as the table says them,
    in Hz and kV with a case's scales `s`, else normalised."""
    if s is None:

        def om(w, w2=None):
            return f"Ω {w:.4f}" + (f"–{w2:.4f}" if w2 is not None else "")

        def ac(v, v2=None):
            return f"φac {v:.4g}" + (f"–{v2:.4g}" if v2 is not None else "")

        return om, ac

    def hz(w):
        return f"{present.quantity('omega', w, s, 'Hz'):.4f}"

    def kv(v):
        return f"{present.quantity('ac', v, s, 'kV'):.4g}"

    def om(w, w2=None):
        return hz(w) + (f"–{hz(w2)}" if w2 is not None else "") + " Hz"

    def ac(v, v2=None):
        return f"φac {kv(v)}" + (f"–{kv(v2)}" if v2 is not None else "") + " kV"

    return om, ac


def _chart_table(ch, s):
    """One line per tongue (tip, threshold, width at half the largest φac), in the case's
    units (Hz, kV) with `s`, as its --json."""
    om, ac = _wording(s)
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
                + (t.notes[0] if s is None else "see the notes in --json or --out")
            )
    click.echo(f"({len(ch.tongues)} tongues in {ch.stats['elapsed_s']:.1f} s)")
