"""The outputs of `demembrane tune`, `critical-curve` and `snap-through` (cli.stability):
their `Result` (normalised numbers, SI with the run's scales) and their text.

`tune` gives one tidy table `points`, wide: a row per point of the grid with its
prestretch, ring radius, loads, stability, branch, point_flags and error, and the frequencies
of the harmonic tuned as ``omega_1`` … ``omega_K`` (``frequency_hz_k`` beside them in SI).
`critical-curve` gives one table `curve`, the points of every prestretch's curve one after
another.  `snap-through` gives a table `limit_points`: the maximum and the minimum of the pressure,
each with the state just after the jump there (``volume_after``, ``apex_height_after``).
"""

from __future__ import annotations

import click

from ..output import Table
from .outputs import fmt
from .results import membrane_values, new_result

#: The note of a run with scales whose --prestretch is given: A stays the case's.
RING_NOTE = (
    "the undeformed radius A stays the case's: the ring radius a = λ0·A changes with the "
    "prestretch λ0 (ring_radius per point)"
)

#: The words before a solver's message in an SI run: its loads are normalised.
NORMALISED_WORDS = "in normalised loads P = pA/(μH), φ = Φ/(H√(μ/ε)): "


def state_flags(membrane, x, pressure, voltage, case, stable=None):
    """`cases.state_flags` of the state vector `x` (loss of tension, breakdown)."""
    from ..analyses import build_equilibrium
    from ..cases import state_flags as flags

    return flags(build_equilibrium(membrane, x, pressure, voltage, stable=stable), case)


def point_error(p, scales) -> str:
    """The error of a tune point ("" without), saying that its loads are normalised when
    the run is in SI."""
    if not p.error:
        return ""
    return (NORMALISED_WORDS if scales is not None else "") + p.error


def tune_result(inputs, mem, res, count: int, harmonic: int, ns):
    """The `Result` of `tune`: the membrane and the harmonics as values, the table
    `points` (see the module)."""
    from .inputs import given_on_command_line

    result = new_result("tune", inputs)
    values = membrane_values(mem)
    del values["prestretch"]  # a column
    result.values = values | {
        "harmonic": int(harmonic),
        "count": int(count),
        "stability_harmonics": [int(n) for n in ns],
    }
    pts = res.points
    cols = {
        "prestretch": [float(p.prestretch) for p in pts],
        "ring_radius": [float(p.prestretch) for p in pts],  # a = λ0 A
        "pressure": [float(p.pressure) for p in pts],
        "voltage_dc": [float(p.voltage) for p in pts],
    }
    for i in range(count):
        cols[f"omega_{i + 1}"] = [
            float(p.omega[i]) if p.omega is not None and i < len(p.omega) else None for p in pts
        ]
    cols |= {
        "stable": [bool(p.stable) for p in pts],  # False where no equilibrium
        "unstable_harmonics": [",".join(map(str, p.unstable_harmonics)) for p in pts],
        "branch": [p.branch or "" for p in pts],
        "point_flags": [list(p.flags) for p in pts],
        "error": [point_error(p, inputs.scales) for p in pts],
    }
    result.tables["points"] = Table("point", cols)
    result.flags = list(dict.fromkeys(f for p in pts for f in p.flags))  # as `path`
    if inputs.scales is not None and given_on_command_line("prestretch"):
        result.notes = [RING_NOTE]
    result.stats = dict(res.stats)
    return result


def tune_table(result):
    """The text table of `tune` (SI loads and the frequencies in Hz with scales)."""
    from ..analyses.equilibrium import span

    rows = result.to_json()["points"]
    hz = result.scales is not None
    count = result.values["count"]
    key = "frequency_hz" if hz else "omega"
    click.echo(
        f"{'prestretch':>10} {'pressure':>10} {'voltage':>10}  "
        + ("f (Hz)" if hz else "omega")
        + ("  (loads in Pa, V)" if hz else "")
    )
    for i in range(len(rows["prestretch"])):
        ws = [rows[f"{key}_{k + 1}"][i] for k in range(count)]
        w = (
            ", ".join(fmt(v, ".6g" if hz else ".6f") for v in ws)
            if ws[0] is not None
            else f"- ({rows['error'][i]})"
        )
        click.echo(
            f"{fmt(rows['prestretch'][i], '>10g')} {fmt(rows['pressure'][i], '>10g')} "
            f"{fmt(rows['voltage_dc'][i], '>10g')}  {w}"
        )
        for flag in rows["point_flags"][i]:
            click.echo(f"{'':>10} warning: {flag}")
    click.echo(
        f"omega: harmonic n = {result.values['harmonic']}; stable: against harmonics "
        f"{span(result.values['stability_harmonics'])}"
    )
    for i in range(len(rows["prestretch"])):
        if rows["stable"][i] is False and rows["omega_1"][i] is not None:
            click.echo(
                f"  unstable at prestretch {rows['prestretch'][i]:g}, pressure "
                f"{rows['pressure'][i]:g}, voltage {rows['voltage_dc'][i]:g} "
                f"(n = {rows['unstable_harmonics'][i]})"
            )
    for note in result.notes:
        click.echo(f"note: {note}")


def curve_result(inputs, mem, lams, results, ns):
    """The `Result` of `critical-curve`: one table `curve`, the points of every
    prestretch's curve one after another."""
    from .inputs import given_on_command_line

    result = new_result("critical-curve", inputs)
    values = membrane_values(mem)
    del values["prestretch"]  # a column
    result.values = values | {"stability_harmonics": [int(n) for n in ns]}
    cols = {k: [] for k in ("prestretch", "ring_radius", "pressure", "voltage_dc")}
    cols |= {"kind": [], "harmonic": [], "fold_pressure": []}
    for lam, cc in zip(lams, results):
        cols["prestretch"] += [float(lam)] * len(cc.pressure)
        cols["ring_radius"] += [float(lam)] * len(cc.pressure)  # a = λ0 A
        cols["pressure"] += [float(v) for v in cc.pressure]
        cols["voltage_dc"] += [float(v) for v in cc.voltage]
        cols["kind"] += [str(k) for k in cc.kind]
        cols["harmonic"] += [None if n < 0 else int(n) for n in cc.harmonic]
        cols["fold_pressure"] += [float(v) for v in cc.fold_pressure]
    result.tables["curve"] = Table("point", cols)
    if inputs.scales is not None and given_on_command_line("prestretch"):
        result.notes = [RING_NOTE]
    result.stats = {
        "elapsed_s": sum(cc.stats["elapsed_s"] for cc in results),
        "elapsed_s_per_curve": [cc.stats["elapsed_s"] for cc in results],
    }
    return result


def curve_text(result, lams, results, si):
    """The text of `critical-curve`: each curve's points (Pa, V with scales)."""
    from ..analyses.equilibrium import span

    rows = result.to_json()["curve"]
    unit = " (Pa, V)" if si else ""
    start = 0
    for lam, cc in zip(lams, results):
        n = len(cc.pressure)
        click.echo(f"prestretch {lam:g} ({n} points, {cc.stats['elapsed_s']:.2f} s)")
        click.echo(f"  {'pressure':>10}  {'voltage':>10}  first instability{unit}")
        for i in range(start, start + n):
            kind, harmonic = rows["kind"][i], rows["harmonic"][i]
            what = f"{kind} (n = {harmonic})" if kind == "bifurcation" else kind
            click.echo(
                f"  {fmt(rows['pressure'][i], '>10.6g')}  "
                f"{fmt(rows['voltage_dc'][i], '>10.6g')}  {what}"
            )
        start += n
        click.echo(f"  (harmonics {span(result.values['stability_harmonics'])} checked)")
    for note in result.notes:
        click.echo(f"note: {note}")


def snap_result(inputs, mem, st):
    """The `Result` of `snap-through`: the membrane and the voltage as values, the table
    `limit_points` (maximum, minimum) with the state after the jump at each; the flags
    of each limit point, named by it."""
    result = new_result("snap-through", inputs)
    result.values = membrane_values(mem) | {"voltage_dc": float(st.maximum.voltage)}
    lps = (st.maximum, st.minimum)
    jumps = (st.jump_up, st.jump_down)  # the jump at each limit point's pressure
    cols = {"kind": ["maximum", "minimum"]}
    for key in ("pressure", "volume", "apex_height", "apex_stretch"):
        cols[key] = [float(getattr(lp, key)) for lp in lps]
    cols["volume_after"] = [float(j.volume_after) for j in jumps]
    cols["apex_height_after"] = [float(j.apex_height_after) for j in jumps]
    result.tables["limit_points"] = Table("limit_point", cols)
    for name, lp in zip(cols["kind"], lps):
        flags = state_flags(mem, lp.x, lp.pressure, lp.voltage, inputs.case, stable=False)
        result.flags += [f"{name}: {flag}" for flag in flags]
    result.notes = ["at the maximum the membrane jumps up (to volume_after), at the minimum down"]
    return result


def snap_text(result):
    """The text of `snap-through` (SI with scales)."""
    rows = result.to_json()["limit_points"]
    si = result.scales is not None
    vu, lu, pu = ("m^3", "m", " Pa") if si else ("A^3", "A", "")
    for i, key in enumerate(rows["kind"]):
        click.echo(
            f"{key}: pressure {fmt(rows['pressure'][i], '.8g')}{pu}, volume "
            f"{fmt(rows['volume'][i])} {vu}, apex stretch {rows['apex_stretch'][i]:.6g}"
        )
        for flag in result.flags:
            if flag.startswith(f"{key}: "):
                click.echo(f"  warning: {flag[len(key) + 2 :]}")
    for i, jump in enumerate(("jump up", "jump down")):
        click.echo(
            f"{jump} at pressure {rows['pressure'][i]:.8g}{pu}: volume "
            f"{rows['volume'][i]:.6g} -> {rows['volume_after'][i]:.6g} {vu}, apex height "
            f"{rows['apex_height'][i]:.6g} -> {rows['apex_height_after'][i]:.6g} {lu}"
        )
