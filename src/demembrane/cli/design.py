"""Command for inverse design (issue 18, item 3): design.

The texts of --target and --free are read under a small grammar (`analyses.design_spec`:
``f1``, ``f(2,1)``, ``f2/f1``; ``name=low:high``), never evaluated; their values with
units through the project's quantity parsing (`cases.quantities`, `cli.quantities`).
"""

from __future__ import annotations

import click

from ..errors import InputError
from .app import main
from .options import compose, json_flag, quiet_option


def parse_target(text: str):
    """ "f1 = 120 Hz", "f(2,1) = 300 Hz", "f2/f1 = 1.8" → a `Target` (Hz, or a ratio)."""
    from ..analyses.design_spec import target
    from .quantities import si_value

    name, eq, value = str(text).partition("=")
    if not eq or "=" in value or not name.strip() or not value.strip():
        raise InputError(
            f"--target {text!r}: write NAME = VALUE, e.g. 'f1 = 120 Hz', "
            "'f(2,1) = 300 Hz' or 'f2/f1 = 1.8'"
        )
    name, value = name.strip(), value.strip()
    if "/" in name:
        try:
            number = float(value)
        except ValueError:
            raise InputError(
                f"--target {text!r}: a ratio of frequencies is a bare number, got {value!r}"
            ) from None
    else:
        number = si_value(f"--target {name}", value, "frequency")
    return target(name, number)


def parse_free(text: str):
    """ "prestretch=2:4", "pressure=20Pa:150Pa" → a `Free` variable (SI bounds)."""
    from ..analyses.design_spec import free_variable, variable
    from ..cases.quantities import quantity

    name, eq, bounds = str(text).partition("=")
    ends = bounds.split(":")
    if not eq or len(ends) != 2 or not all(e.strip() for e in ends):
        raise InputError(
            f"--free {text!r}: write NAME=LOW:HIGH, e.g. 'prestretch=2:4' or 'pressure=20Pa:150Pa'"
        )
    v = variable(name)
    low, high = (quantity(f"--free {v.name}", e.strip(), v.dimension, v.unit) for e in ends)
    return free_variable(v.name, low, high)


def parse_fraction(flag: str, text: str) -> float:
    """ "10%" or "0.1" → 0.1; an `InputError` naming `flag` otherwise."""
    s = str(text).strip()
    try:
        value = float(s[:-1]) / 100 if s.endswith("%") else float(s)
    except ValueError:
        raise InputError(f"{flag} {text!r}: give a percentage (10%) or a fraction (0.1)") from None
    if not 0 <= value < 1:
        raise InputError(f"{flag} {text!r}: must be in [0%, 100%)")
    return value


#: The options of `design` (in --help in this order).
_OPTIONS = compose(
    click.option(
        "--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override one entry of the case."
    ),
    click.option(
        "--target",
        "targets",
        multiple=True,
        metavar="NAME = VALUE",
        help="A target (repeat for several): 'f1 = 120 Hz' (r–z mode k: fk), 'f(2,1) = 300 Hz' "
        "(out-of-plane mode k of harmonic n: f(n,k)) or 'f2/f1 = 1.8'.",
    ),
    click.option(
        "--free",
        "free",
        multiple=True,
        metavar="NAME=LOW:HIGH",
        help="A free variable and its bounds (repeat): prestretch, pressure, voltage (Φdc), "
        "thickness, electrode_mass; e.g. 'prestretch=2:4', 'pressure=20Pa:150Pa'.",
    ),
    click.option(
        "--min-margin",
        default="10%",
        show_default=True,
        help="Least margin to the critical pressure and voltage (at the peak Φdc + Φac).",
    ),
    click.option(
        "--field-margin",
        default="10%",
        show_default=True,
        help="Least margin of the true field below the case's breakdown field.",
    ),
    click.option(
        "--band-margin",
        default="0%",
        show_default=True,
        help="Least distance of ω1/2, 2ω1 and the principal tongues from the operating band "
        "(relative to the band's nearer edge).",
    ),
    click.option("--starts", type=int, default=16, show_default=True, help="Sobol start points."),
    click.option(
        "--tongue-modes",
        type=int,
        default=3,
        show_default=True,
        help="r–z modes whose principal tongue must stay out of the band.",
    ),
    click.option(
        "--out",
        "out_dir",
        type=click.Path(file_okay=False),
        default=None,
        help="Folder for the report (report.md, report.html), figures and datasets.",
    ),
)


@main.command()
@click.argument("case_spec", metavar="CASE")
@_OPTIONS
@json_flag
@quiet_option
def design(
    case_spec,
    sets,
    targets,
    free,
    min_margin,
    field_margin,
    band_margin,
    starts,
    tongue_modes,
    out_dir,
    as_json,
    quiet,
):
    """Inverse design: the values of the free variables that meet the targets with the
    largest worst-case margin.

    CASE is a case file (TOML) or a preset; its values fix every variable that is not
    free.  Constraints: margins to the critical pressure and voltage (the AC peak
    included), the true field below the breakdown field (where the case gives one), no
    loss of tension, and ω1/2, 2ω1 and each principal tongue at the operating AC
    amplitude outside [operation] band_low/band_high (where the case gives a band).
    When no design is feasible, exit status 2 and one line naming the binding bound or
    constraint.
    """
    from ..analyses.design import design as run
    from ..analyses.design_spec import Margins
    from ..case_analysis.design_output import design_result
    from ..cases import load_case
    from .outputs import check_out_dir, command_line, emit

    if out_dir:
        from ..plotting import require_matplotlib

        require_matplotlib("design")
        check_out_dir(out_dir, "--out")
    margins = Margins(
        parse_fraction("--min-margin", min_margin),
        parse_fraction("--field-margin", field_margin),
        parse_fraction("--band-margin", band_margin),
    )
    parsed_targets = [parse_target(t) for t in targets]
    parsed_free = [parse_free(f) for f in free]
    case = load_case(case_spec, sets)
    res = run(
        case, parsed_targets, parsed_free, margins=margins, starts=starts, tongue_modes=tongue_modes
    )
    record = design_result(res)
    record.command_line = command_line()
    if out_dir:
        from ..case_analysis.design_report import write_design_report

        write_design_report(res, out_dir, record)
    emit(record, as_json)
    if not as_json:
        _echo(res, out_dir)


def _echo(res, out_dir) -> None:
    for n, u, v in zip(res.variables, res.units, res.values):
        click.echo(f"{n} = {v:.8g}{' ' + u if u else ''}")
    for n, r, a in zip(res.targets, res.requested, res.achieved):
        u = "" if "/" in n else " Hz"  # a frequency, or a ratio of two
        click.echo(
            f"target {n}: {a:.10g}{u} (requested {r:.8g}{u}, relative error {a / r - 1:.1e})"
        )
    for n, m, q in zip(res.constraints, res.margins, res.required):
        mark = "  (binding)" if n == res.binding else ""
        click.echo(f"margin {n}: {100 * m:.4g}% (least {100 * q:.3g}%){mark}")
    for note in res.notes:
        click.echo(f"warning: {note}")
    if out_dir:
        click.echo(f"wrote the design report to {out_dir}/report.md (and .html)")
