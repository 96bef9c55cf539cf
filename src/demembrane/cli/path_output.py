"""The output of the `path` command: its `output.Result` (the tables `points` and
`limit_points`) and its text table.

The points table has one row per path point: the loads (``pressure``, ``voltage_dc``;
``prestretch`` on a prestretch path), ``volume``, ``apex_height``, ``apex_stretch``, the
``count`` lowest frequencies under pressure control as ``omega_1`` … ``omega_K`` (with
scales also ``frequency_hz_1`` …; negative: −√|ω²|, unstable), ``stable``, the
``unstable_harmonics`` as words ("1,2"), the ``point_flags`` of the point (loss of
tension, breakdown) and its ``branch`` ("rising" or "falling": the traced load — the
pressure on a volume path — grows or shrinks towards that point).
"""

from __future__ import annotations

import re

import click
import numpy as np

from ..output import Table
from .outputs import fmt
from .results import membrane_values, new_result

#: The state columns of a path point and of a limit point.
STATE_COLUMNS = ("pressure", "voltage_dc", "volume", "apex_height", "apex_stretch")


def path_result(p, given, parameter, point_flags, note, stats):
    """The `Result` of `path` for the `Path` p of `parameter` (see the module)."""
    result = new_result("path", given)
    values = membrane_values(p.membrane)
    if parameter == "prestretch":
        values.pop("prestretch")  # a column of the points
    values["parameter"] = parameter
    if parameter not in ("pressure", "volume") and len(p.pressure):
        values["pressure"] = float(p.pressure[0])
    if parameter != "voltage" and len(p.voltage):
        values["voltage_dc"] = float(p.voltage[0])
    values |= {
        "count": int(p.omega.shape[1]),
        "stability_harmonics": [int(n) for n in p.harmonics],
        "note": note,
    }
    result.values = values
    result.tables["points"] = Table("point", _point_columns(p, point_flags))
    lam = None if parameter == "prestretch" else float(p.membrane.prestretch)
    result.tables["limit_points"] = Table("limit_point", _limit_columns(p, lam))
    result.flags = list(dict.fromkeys(f for fl in point_flags for f in fl))
    result.stats = stats
    return result


def _point_columns(p, point_flags) -> dict:
    cols = {"prestretch": p.prestretch.tolist()} if p.parameter == "prestretch" else {}
    cols |= {
        "pressure": p.pressure.tolist(),
        "voltage_dc": p.voltage.tolist(),
        "volume": p.volume.tolist(),
        "apex_height": p.apex_height.tolist(),
        "apex_stretch": p.apex_stretch.tolist(),
    }
    omega = np.asarray(p.omega, float).reshape(len(p.pressure), -1)
    cols |= {f"omega_{k + 1}": omega[:, k].tolist() for k in range(omega.shape[1])}
    cols |= {
        "stable": [bool(v) for v in p.stable],
        "unstable_harmonics": [",".join(map(str, u)) for u in p.unstable_harmonics],
        "point_flags": [list(f) for f in point_flags],
        "branch": branches(p),
    }
    return cols


def _limit_columns(p, prestretch) -> dict:
    """The refined limit points: kind, the parameter they are a limit of, the state."""
    lps = p.limit_points
    return {
        "kind": [lp.kind for lp in lps],
        "parameter": [lp.parameter for lp in lps],
        "pressure": [float(lp.pressure) for lp in lps],
        "voltage_dc": [float(lp.voltage) for lp in lps],
        "volume": [float(lp.volume) for lp in lps],
        "apex_height": [float(lp.apex_height) for lp in lps],
        "apex_stretch": [float(lp.apex_stretch) for lp in lps],
        "prestretch": [
            float(lp.value if lp.parameter == "prestretch" else prestretch) for lp in lps
        ],
    }


def branches(p) -> list[str]:
    """Per point, "rising" or "falling": whether the traced load (the pressure on a volume
    path) grew or shrank from the point before (the first point: towards the next)."""
    q = np.asarray(p.pressure if p.parameter == "volume" else getattr(p, p.parameter), float)
    d = np.diff(q)
    d = np.concatenate([d[:1], d]) if len(d) else np.zeros(len(q))
    words, last = [], "rising"
    for x in d:
        last = "rising" if x > 0 else "falling" if x < 0 else last
        words.append(last)
    return words


# -- the note, in the command's words and the run's units --------------------------------

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"

#: Quantities a library note names as ``name = value`` (normalised): their field.
_NOTE_FIELDS = {"pressure": "pressure", "voltage": "voltage_dc", "volume": "volume"}


def cli_note(note: str, steps: int, result) -> str:
    """`Path.note` restated with this command's options instead of `trace_path`'s keywords,
    its loads and volumes in SI when the run has scales (`result` converts)."""
    note = note.replace(
        f"stopped after max_steps = {steps} steps",
        f"stopped after --steps {steps} continuation steps; pass a larger --steps to go further",
    )
    note = note.replace("stretch_limit = ", "--stretch-limit ")
    note = note.replace("pass a larger stretch_limit", "pass a larger --stretch-limit")
    note = re.sub(
        r"> apex_limit = (\S+) \(A\)", r"> \1 A, where the path command ends a path", note
    )
    note = note.replace("start = ", "its start, ")
    if result.scales is None:
        return note

    def si(m):
        name = _NOTE_FIELDS[m["name"]]
        value = float(result.convert(name, float(m["value"])))
        return f"{m['name']}{m['eq']}{fmt(value)} {result.unit(name)}"

    pattern = rf"(?P<name>pressure|voltage|volume)(?P<eq>\s*=\s*)(?P<value>{_NUMBER})"
    note = re.sub(pattern, si, note)
    if "A, where the path command" in note:
        note += f" (A = {fmt(result.scales.radius)} m)"
    return note


# -- the text table ------------------------------------------------------------------------

#: The text table's columns: (heading, field, format).
_TEXT_COLUMNS = (
    ("pressure", "pressure", ">12.6g"),
    ("voltage", "voltage_dc", ">12.6g"),
    ("volume", "volume", ">12.4g"),
    ("apex", "apex_height", ">10.4g"),
    ("stretch", "apex_stretch", ">8.4f"),
)


def path_table(result, harmonics_text: str):
    """The human text of a path: one line per point (SI with scales), then the limit
    points, the note and the harmonics the stability was checked against."""
    rec = result.to_json()
    pts, si = rec["points"], result.scales is not None
    units = rec["units"]
    lam = pts.get("prestretch") or [rec.get("prestretch")] * len(pts["pressure"])
    w = "frequency_hz_1" if si else "omega_1"
    heads = [f"{'prestretch':>10}"]
    for head, name, spec in _TEXT_COLUMNS:
        unit = units.get(name, "1")
        heads.append(
            format(head + (f" [{unit}]" if si and unit != "1" else ""), spec.split(".")[0])
        )
    heads.append(f"{('f1 [Hz]' if si else 'omega1'):>10}")
    click.echo(" ".join(heads) + "  stable")
    for i in range(len(pts["pressure"])):
        row = [f"{lam[i]:>10.5f}"]
        row += [fmt(pts[name][i], spec) for _, name, spec in _TEXT_COLUMNS]
        row.append(fmt(pts[w][i], ">10.4f" if si else ">10.5f"))
        click.echo(
            " ".join(row)
            + f"  {_stable_words(pts, i)}"
            + "".join(f"  warning: {f}" for f in pts["point_flags"][i])
        )
    lps = rec["limit_points"]
    for j, kind in enumerate(lps["kind"]):
        par = lps["parameter"][j]
        name = _NOTE_FIELDS.get(par, par)
        unit = units.get(name, "1") if si else "1"
        value = fmt(lps[name][j], ".10g") + ("" if unit == "1" else f" {unit}")
        click.echo(f"limit point ({kind} of {par}): {value}")
    if rec["note"]:
        click.echo(f"note: {rec['note']}")
    click.echo(f"stable: against every harmonic n in {harmonics_text} (pressure control)")


def _stable_words(pts, i) -> str:
    """'yes', or 'no' with the harmonics the point is unstable against."""
    if pts["stable"][i]:
        return "yes"
    u = pts["unstable_harmonics"][i]
    if not u or u == "0":
        return "no"
    from ..analyses.equilibrium import span

    return f"no (n = {span(tuple(int(n) for n in u.split(',')))})"
