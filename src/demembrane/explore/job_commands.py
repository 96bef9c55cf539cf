"""The command lines of the explorer's background views (`explore.jobs`), one or two
`demembrane` commands per view, with options chosen for a short run (seconds on 2 cores).

Each builder gets the case file the job wrote, the job's folder and the view's options, and
returns its `Step`s; the figure goes to ``figure.png`` and the dataset to ``data.nc`` in the
folder, the JSON result to stdout (``--json``).  Options a view cannot run with raise
`Refused` (the job fails at once with that message); a wrong option (a bug in the page)
raises ValueError.  Values go to the CLI as separate arguments, never through a shell, and
the CLI validates them as it does any user's.
"""

from __future__ import annotations

import os
import re
from typing import NamedTuple

import tomllib


class Step(NamedTuple):
    """One command of a view: its name (its stdout, the ``--json`` result, goes to
    ``<name>.json`` in the job's folder) and the arguments after ``demembrane``."""

    name: str
    args: list[str]


class View(NamedTuple):
    """How a view runs: `build(case_path, folder, options) -> [Step, …]`, the option names
    it accepts, and the share of a step that each named tqdm stage covers (a stage not
    named covers the whole step)."""

    build: object
    options: frozenset
    stages: dict


class Refused(ValueError):
    """Options with which a view cannot run (the job fails at once with this message)."""


def _number(options, key, default=None) -> float | None:
    v = options.get(key, default)
    if v is None:
        return None
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"explore job option {key}: expected a number, got {v!r}") from None
    if not v > 0:
        raise Refused(f"{key} must be > 0, got {v:g}")
    return v


def _text(options, key, default=None) -> str | None:
    v = options.get(key, default)
    if v is None:
        return None
    v = str(v).strip()
    if not v or v.startswith("-") or "\n" in v:
        raise ValueError(f"explore job option {key}: not a value: {v!r}")
    return v


def _outputs(folder, png=True, nc=True) -> list[str]:
    out = ["--json"]
    if png:
        out += ["--plot", os.path.join(folder, "figure.png")]
    if nc:
        out += ["--out", os.path.join(folder, "data.nc")]
    return out


def _workers(options) -> list[str]:
    n = _number(options, "workers")
    return ["--workers", str(int(n))] if n else []


def _f1(options, what) -> float:
    f1 = _number(options, "f1_hz")
    if f1 is None:
        raise Refused(f"the {what} needs f1 of the current inputs, and there is none")
    return f1


def _margins(case, folder, options):
    h = ["--harmonics", _text(options, "harmonics", "0:8")]
    base = ["critical", "--case", case, *h, "--json"]
    return [Step(find, [*base, "--find", find]) for find in ("pressure", "voltage")]


def _curve(case, folder, options):
    points = str(int(_number(options, "points", 40)))
    args = ["critical-curve", "--case", case, "--points", points]
    args += ["--harmonics", _text(options, "harmonics", "0:8")]
    return [Step("curve", args + _outputs(folder))]


def _sweep(case, folder, options):
    """A coarse sweep of Ω from 0.3·f1 to 1.2·f1 (both the φdc = 0 resonance at f1/2 and the
    primary one at f1), `points` frequencies, unless `frequency` gives the CLI's range."""
    freq = _text(options, "frequency")
    if freq is None:
        f1, n = _f1(options, "sweep"), int(_number(options, "points", 25))
        freq = f"{0.3 * f1:.6g} Hz:{1.2 * f1:.6g} Hz:{n}"
    args = ["sweep", "--case", case, "--frequency", freq, *_workers(options)]
    if (duration := _text(options, "duration")) is not None:
        args += ["--duration", duration]
    return [Step("sweep", args + _outputs(folder))]


def _case_ac(case) -> str | None:
    """The case's AC amplitude as written (``"1.5 kV"``), None where absent or zero."""
    try:
        with open(case, "rb") as fh:
            ac = tomllib.load(fh).get("loads", {}).get("ac_voltage")
    except tomllib.TOMLDecodeError as exc:
        raise Refused(f"the case is not valid TOML: {exc}") from None
    number = re.match(r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", str(ac))
    if ac is None or number is None or float(number.group(0)) == 0:
        return None
    return ac if isinstance(ac, str) else f"{ac} V"


def _chart(case, folder, options):
    """Tongues of modes 1…`modes` (2), orders `orders` (1), Ω from 0.5·f1 to 2.2·f1 (the
    principal tongues of modes 1–2 at φdc = 0 and of mode 1 at φdc ≠ 0), AC up to the
    case's amplitude, unless `frequency` / `ac` give the CLI's ranges."""
    freq = _text(options, "frequency")
    if freq is None:
        f1 = _f1(options, "stability chart")
        freq = f"{0.5 * f1:.6g} Hz:{2.2 * f1:.6g} Hz"
    ac = _text(options, "ac")
    if ac is None:
        top = _case_ac(case)
        if top is None:
            raise Refused("the stability chart needs an AC amplitude above 0 V")
        ac = f"0:{top}"
    args = ["stability-chart", "--case", case, "--frequency", freq, "--ac", ac]
    args += ["--modes", str(int(_number(options, "modes", 2)))]
    args += ["--orders", _text(options, "orders", "1"), *_workers(options)]
    return [Step("chart", args + _outputs(folder))]


def _path(case, folder, options):
    """The p–v path: `parameter` (pressure) traced from 0 through its limit point, at most
    `steps` (200) continuation steps."""
    parameter = _text(options, "parameter", "pressure")
    if parameter not in ("pressure", "voltage"):
        raise ValueError(f"explore job option parameter: pressure or voltage, got {parameter!r}")
    args = ["path", "--case", case, "--parameter", parameter]
    args += ["--steps", str(int(_number(options, "steps", 200)))]
    args += ["--harmonics", _text(options, "harmonics", "0:8")]
    return [Step("path", args + _outputs(folder))]


#: The views run as jobs, by name.
VIEWS: dict[str, View] = {
    "margins": View(_margins, frozenset({"harmonics"}), {}),
    "curve": View(_curve, frozenset({"points", "harmonics"}), {}),
    "sweep": View(_sweep, frozenset({"f1_hz", "points", "frequency", "duration", "workers"}), {}),
    "chart": View(
        _chart, frozenset({"f1_hz", "frequency", "ac", "modes", "orders", "workers"}), {}
    ),
    "path": View(
        _path,
        frozenset({"parameter", "steps", "harmonics"}),
        {"continuation": (0.0, 0.5), "points": (0.5, 1.0)},
    ),
}
