"""The stability-chart command: the Arnold tongues of the harmonic response (period
doubling), traced by continuation of their boundaries."""

from __future__ import annotations

import math
import re

import click
import numpy as np

from .. import present
from ..errors import InputError
from ..output import Table
from .app import main
from .inputs import inputs
from .messages import FLAG_NAMES, case_names, option_names
from .options import json_flag, orbit_options, out_option, quiet_option, workers_option
from .outputs import check_out, check_plot, emit, write_figure
from .periodic import KEYS, check_omega_units, frequency_flag, load_values, orbit_setup
from .results import new_result


def _ranges(given, omega_text, frequency_text, ac_text):
    """(lo, hi, ac_max, flag): the Ω range and the largest φac (normalised) of --omega (a
    quantity, or normalised) or --frequency (Hz) and --ac 0:MAX, checked in the user's
    words, and the option of the frequencies."""
    freq = frequency_flag(omega_text, frequency_text)
    if freq is None:
        if given.scales is not None:
            raise click.UsageError(
                "with a case give the frequency range: --frequency LO:HI in Hz, or --omega "
                "with units (e.g. --omega 10Hz:80Hz)"
            )
        freq = ("--omega", "0.5:12", "omega")
    flag, text, kind = freq
    check_omega_units(given, flag, text.split(":"))
    lo, hi = _pair(given, flag, text, kind)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise InputError(f"{flag} must be finite with 0 < start < stop, got {text!r}")
    if ac_text is None:
        if given.scales is not None:
            raise click.UsageError("with a case give --ac 0:MAX with a unit, e.g. --ac 0:1.5kV")
        ac_text = "0:0.05"
    a0, a1 = _pair(given, "--ac", ac_text, "voltage")
    if a0 != 0:
        raise InputError(f"--ac must start at 0, got {ac_text!r}")
    if not (math.isfinite(a1) and a1 > 0):
        raise InputError(f"--ac must end above 0 (finite), got {ac_text!r}")
    return lo, hi, a1, flag


def _pair(given, flag, text, kind) -> tuple:
    """start:stop of a quantity flag, each normalised with the run's scales."""
    parts = str(text).split(":")
    if len(parts) != 2:
        raise InputError(f"{flag} must be start:stop, got {text!r}")
    return tuple(given.quantity(flag, p, kind) for p in parts)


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
    default=None,
    help="AC frequency range start:stop: quantities (10Hz:80Hz) or, without a case, "
    "normalised (default 0.5:12).",
)
@click.option(
    "--frequency",
    "frequency_text",
    default=None,
    help="AC frequency range in Hz, start:stop (needs a case or the scale flags).",
)
@click.option(
    "--ac",
    "ac_text",
    default=None,
    help="φac range 0:MAX: with a case or the scale flags a voltage with its unit "
    "(0:1.5kV), without them normalised (default 0:0.05).",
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
    result = _chart_result(inputs, setup, ch, lo, hi)
    kw = {} if s is None else _plot_in_case_units(s)
    write_figure(plot_path, lambda: ch.plot(**kw))
    emit(result, options["as_json"], out_path)
    if options["as_json"]:
        return
    _chart_table(ch, s)


def _plot_in_case_units(s) -> dict:
    """The keywords of `StabilityChart.plot` that draw it in Hz and kV."""
    return {
        "omega_scale": present.quantity("omega", 1.0, s, "Hz"),
        "ac_scale": present.quantity("ac", 1.0, s, "kV"),
        "units": ("AC frequency (Hz)", "AC amplitude (kV)"),
    }


def _chart_result(given, setup, ch, lo, hi):
    """The `Result` of a chart: the loads and ranges as values; the tables `tongues` (one
    row per boundary point), `tongue_tips` (one row per tongue: tip, threshold),
    `uncertain_ranges` (the φac where a boundary is not resolved) and `natural_modes` (ω_n)."""
    result = new_result("stability-chart", given)
    values = load_values(setup)
    values.pop("voltage_ac")
    result.values = values | {
        "omega_start": float(lo),
        "omega_stop": float(hi),
        "voltage_ac_max": float(ch.ac_max),
        "conservative": bool(ch.conservative),
    }
    cols = {k: [] for k in ("mode", "order", "kind", "omega", "voltage_ac", "uncertain")}
    for t in ch.tongues:
        b = np.asarray(t.boundary, float).reshape(-1, 2)
        cols["mode"] += [int(t.mode)] * len(b)
        cols["order"] += [int(t.k)] * len(b)
        cols["kind"] += [t.kind] * len(b)
        cols["omega"] += b[:, 0].tolist()
        cols["voltage_ac"] += b[:, 1].tolist()
        cols["uncertain"] += [bool(u) for u in t.uncertain]
    result.tables["tongues"] = Table("point", cols)
    result.tables["tongue_tips"] = Table(
        "tongue",
        {
            "mode": [int(t.mode) for t in ch.tongues],
            "order": [int(t.k) for t in ch.tongues],
            "kind": [t.kind for t in ch.tongues],
            "tip_omega": [float(t.tip) for t in ch.tongues],
            "voltage_ac_threshold": [t.threshold for t in ch.tongues],
        },
    )
    runs = [(t, r) for t in ch.tongues for r in t.uncertain_ranges()]
    result.tables["uncertain_ranges"] = Table(
        "range",
        {
            "mode": [int(t.mode) for t, _ in runs],
            "order": [int(t.k) for t, _ in runs],
            "voltage_ac_low": [float(r[0]) for _, r in runs],
            "voltage_ac_high": [float(r[1]) for _, r in runs],
        },
    )
    result.tables["natural_modes"] = Table("mode", _natural_modes(ch))
    restate = _notes_in(given.scales)
    result.notes = [f"mode {t.mode}, k = {t.k}: {restate(n)}" for t in ch.tongues for n in t.notes]
    unsure = sum(bool(u) for u in cols["uncertain"])
    if unsure:  # an uncertain result says so in every format (the flags)
        result.flags.append(
            f"{unsure} boundary point(s) in {len(runs)} range(s) not "
            "resolved (uncertain: another mode's multipliers collide with the tracked pair, "
            "or another harmonic orbit than the one from rest may be followed, see the notes); "
            "see the table uncertain_ranges and the column uncertain"
        )
    result.stats = dict(ch.stats)
    return result


_NUMBERS = r"([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?(?:, [-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)*)"


def _notes_in(s):
    """A tongue's note with its φac and Ω levels in kV and Hz with the scales `s`."""
    if s is None:
        return lambda note: note

    def numbers(kind, unit):
        def sub(m):
            vals = (float(v) for v in m.group(2).split(", "))
            shown = ", ".join(f"{present.quantity(kind, v, s, unit):.4g}" for v in vals)
            return f"{m.group(1)} = {shown} {unit}"

        return sub

    def restate(note):
        note = re.sub(r"(φac) = " + _NUMBERS, numbers("ac", "kV"), note)
        return re.sub(r"(Ω) = " + _NUMBERS, numbers("omega", "Hz"), note)

    return restate


def _natural_modes(ch) -> dict:
    """ω_n of every mode at the static state."""
    w = np.asarray(ch.natural_frequencies, float)
    return {"mode": list(range(1, w.size + 1)), "natural_omega": w.tolist()}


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
