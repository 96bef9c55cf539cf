"""The `demembrane` command group, its error handling and the shared options.

Flags take normalised values (DESIGN.md §1): pressure P = pA/(μH), voltage
φ = Φ/(H√(μ/ε)).  With ``--case FILE|PRESET`` the inputs come from a case in
physical units (override entries with ``--set key=value``) and JSON output is
in SI with a ``units`` map.  Bad input gives a one-line error on stderr and
exit status 2; a numerical failure exit status 1; ``--debug`` shows tracebacks.
"""

from __future__ import annotations

import functools
import json
import sys

import click
from click.core import ParameterSource

from ..errors import DemembraneError, InputError, NoEquilibriumError, check_finite


class _Group(click.Group):
    """A group whose errors are one line, with exit status 2 or 1."""

    def main(self, args=None, prog_name=None, **kwargs):
        args = list(sys.argv[1:] if args is None else args)
        debug = _global_debug(args)
        try:
            rv = super().main(
                args=args, prog_name=prog_name or "demembrane", standalone_mode=False, **kwargs
            )
        except click.exceptions.NoArgsIsHelpError as exc:
            click.echo(exc.ctx.get_help())
            sys.exit(0)
        except click.UsageError as exc:
            if debug:
                _traceback_exit(2)
            message = exc.format_message()
            low = message.lower()
            if "--debug" in args and "no such option" in low and "--debug" in low:
                message = "--debug is an option of demembrane itself: demembrane --debug COMMAND …"
            fail(message, 2)
        except click.exceptions.Abort:
            fail("aborted", 130)
        except DemembraneError as exc:
            if debug:
                _traceback_exit(exc.exit_code)
            fail(str(exc), exc.exit_code)
        except KeyboardInterrupt:
            fail("interrupted", 130)
        except Exception as exc:  # an unexpected failure is still one line
            if debug:
                _traceback_exit(1)
            fail(f"internal error: {type(exc).__name__}: {exc} (rerun with --debug)", 1)
        sys.exit(rv if isinstance(rv, int) else 0)


def _traceback_exit(code: int):
    """With --debug: the full traceback on stderr, and the same exit status as without."""
    import traceback

    traceback.print_exc()
    sys.exit(code)


def _global_debug(args) -> bool:
    """Whether --debug is given to the group itself, before the command name.

    The group's own options (--debug, --version, --help) take no value, so the
    command is the first word that does not start with '-'; a "--debug" after it
    is the command's business (an unknown option, or another option's value).
    """
    for a in args:
        if a == "--debug":
            return True
        if a == "--" or not a.startswith("-"):
            return False
    return False


def fail(message: str, code: int):
    click.echo(f"demembrane: error: {' '.join(str(message).split())}", err=True)
    sys.exit(code)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--debug", is_flag=True, help="Show full tracebacks on errors.")
@click.version_option(package_name="demembrane")
def main(debug):
    """Nonlinear mechanics of a dielectric-elastomer membrane on a rigid ring.

    Loads are normalised: --pressure is P = pA/(μH) and --voltage is
    φ = Φ/(H√(μ/ε)), so the paper's εΦ²/(μH²) is φ².  Lengths are in units
    of the undeformed radius A, frequencies in √(μ/ρ)/A.  Or give a case in
    physical units with --case FILE|PRESET (presets: vhb4905, vhb4910,
    sylgard184, sylgard186) and get SI results.
    """


# -- shared helpers ---------------------------------------------------------------------


def echo_json(obj):
    from ..io import jsonable

    click.echo(json.dumps(jsonable(obj), indent=2, allow_nan=False))


#: The most values one start:stop:count range may ask for (checked before allocating).
MAX_RANGE_COUNT = 1_000_000


def _flag(name: str) -> str:
    return name if name.startswith("-") else "--" + name.replace("_", "-")


def parse_values(name: str, text: str) -> list[float]:
    """A value, a comma list, or start:stop:count (1 ≤ count ≤ MAX_RANGE_COUNT, inclusive
    ends, stop > start when count > 1); errors name the option ``--name``."""
    import numpy as np

    flag = _flag(name)
    text = str(text).strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise InputError(f"{flag} range must be start:stop:count, got {text!r}")
        try:
            a, b = (check_finite(flag, float(p)) for p in parts[:2])
            n = int(parts[2])
        except ValueError:
            raise InputError(
                f"{flag} range must be start:stop:count with an integer count, got {text!r}"
            ) from None
        if not 1 <= n <= MAX_RANGE_COUNT:
            raise InputError(f"{flag} range count must be in 1…{MAX_RANGE_COUNT}, got {text!r}")
        if n > 1 and b <= a:
            raise InputError(f"{flag} range stop must exceed start, got {text!r}")
        return [float(v) for v in np.linspace(a, b, n)]
    items = text.split(",")
    if len(items) > MAX_RANGE_COUNT:
        raise InputError(f"{flag} takes at most {MAX_RANGE_COUNT} values")
    vals = []
    for item in items:
        try:
            vals.append(check_finite(flag, float(item)))
        except ValueError:
            raise InputError(
                f"{flag} must be a number, a comma list or start:stop:count, got {text!r}"
            ) from None
    return vals


def fmt(value: float, spec: str = ".6g") -> str:
    """`value` formatted by `spec`, never as a negative zero ("-0", "-0.0000000")."""
    text = format(value, spec)
    try:
        if "-" in text and float(text) == 0:
            return format(abs(value), spec)
    except ValueError:
        pass
    return text


def warm_up():
    """Load the compiled kernels on a tiny problem, so timings exclude start-up."""
    from ..analyses import natural_modes, solve_equilibrium
    from ..membrane import Membrane

    natural_modes(solve_equilibrium(Membrane(2.0, elements=4, order=6), 0.01, 0.01), 2)


def make_membrane(prestretch, material, electrode_mass, elements, order):
    from ..materials import material_by_name
    from ..membrane import DEFAULT_ELEMENTS, DEFAULT_ORDER, Membrane

    return Membrane(
        prestretch,
        material_by_name(material),
        electrode_mass,
        DEFAULT_ELEMENTS if elements is None else elements,
        DEFAULT_ORDER if order is None else order,
    )


def check_out(out):
    if out:
        from ..io import check_out_path

        check_out_path(out)


def check_plot(path, option: str = "--plot"):
    """A figure path, checked before any computing: a format matplotlib writes (.png,
    .pdf, .svg), in an existing writable folder, and matplotlib installed."""
    if not path:
        return
    import os
    from pathlib import Path

    if not str(path).lower().endswith((".png", ".pdf", ".svg")):
        raise click.BadParameter("must end in .png, .pdf or .svg", param_hint=option)
    p = Path(path)
    folder = p.parent
    if p.is_dir():
        raise InputError(f"{option} {path}: is a folder; name a figure file")
    if not folder.is_dir():
        raise InputError(f"{option} {path}: the folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"{option} {path}: cannot write in the folder {str(folder)!r}")
    from ..plotting import require_matplotlib

    require_matplotlib(option)


def check_out_dir(path, option: str = "--out"):
    """A folder output (reproduce, analyze), checked before any computing."""
    from ..io import check_out_dir as check

    check(path, option)


def write_out(path: str, dataset=None, record: dict | None = None):
    """Write a result to .nc (netCDF via h5netcdf), .csv or .json by extension."""
    from ..io import write_result

    try:
        write_result(path, dataset, record)
    except OSError as exc:
        raise InputError(f"--out {path}: cannot write ({exc.strerror or exc})") from None


# -- shared options ---------------------------------------------------------------------


def _apply(f, opts):
    for o in reversed(opts):
        f = o(f)
    return f


def mesh_options(f, default_elements="10", default_order="6"):
    return _apply(
        f,
        [
            click.option(
                "--material",
                default="neo-hookean",
                show_default=True,
                help="neo-hookean, gent, arruda-boyce or mooney-rivlin; parameters as "
                "name:key=value, e.g. gent:jm=97.2.",
            ),
            click.option(
                "--electrode-mass",
                type=float,
                default=0.0,
                show_default=True,
                help="mₑ: electrode mass per reference area over ρH (≥ 0).",
            ),
            click.option(
                "--elements",
                type=int,
                default=None,
                help=f"Number of finite elements (default {default_elements}).",
            ),
            click.option(
                "--order",
                type=int,
                default=None,
                help=f"Polynomial order of the elements, 1–12 (default {default_order}).",
            ),
        ],
    )


def membrane_options(f):
    """--prestretch, --pressure, --voltage and the mesh options."""
    return _apply(
        f,
        [
            click.option(
                "--prestretch",
                type=float,
                default=3.0,
                show_default=True,
                help="λ0 = a/A, ring radius over undeformed radius (≥ 1).",
            ),
            click.option(
                "--pressure", type=float, default=0.0, show_default=True, help="P = pA/(μH) (≥ 0)."
            ),
            click.option(
                "--voltage",
                type=float,
                default=0.0,
                show_default=True,
                help="φ = Φ/(H√(μ/ε)) (≥ 0).",
            ),
            mesh_options,
        ],
    )


def with_case(*keys, text=()):
    """Add --case and --set; with a case, fill `keys` from it and pass ``case=``.

    The normalised flags in `keys` cannot be combined with --case (use --set);
    keys in `text` are passed as strings (for flags that take value lists).
    """

    def deco(f):
        @functools.wraps(f)
        def wrapper(*args, case_spec=None, sets=(), **kw):
            ctx = click.get_current_context()
            case = None
            if case_spec is None:
                if sets:
                    raise click.UsageError("--set needs --case")
            else:
                from ..cases import load_case

                case = load_case(case_spec, sets)
                norm = case.normalised()
                for k in keys:
                    if ctx.get_parameter_source(k) is ParameterSource.COMMANDLINE:
                        flag = "--" + k.replace("_", "-")
                        raise click.UsageError(
                            f"{flag} takes a normalised value and cannot be "
                            "combined with --case; use --set KEY=VALUE"
                        )
                    if k in norm:
                        kw[k] = str(norm[k]) if k in text else norm[k]
            try:
                return f(*args, case=case, **kw)
            except DemembraneError as exc:
                raise in_case_units(exc, case) from None

        wrapper = click.option(
            "--set",
            "sets",
            multiple=True,
            metavar="KEY=VALUE",
            help="Override one entry of the case, e.g. --set "
            "thickness='1 mm' or --set loads.pressure='60 Pa'.",
        )(wrapper)
        wrapper = click.option(
            "--case",
            "case_spec",
            default=None,
            metavar="FILE|PRESET",
            help="A case in physical units: a TOML file or a preset "
            "(vhb4905, vhb4910, sylgard184, sylgard186).",
        )(wrapper)
        return wrapper

    return deco


def in_case_units(exc: DemembraneError, case) -> DemembraneError:
    """`exc` with its loads restated in the case's units (Pa, V) when it carries them
    as normalised attributes (`pressure`, `voltage`, `critical_pressure`,
    `critical_voltage`); the original message follows in brackets.  Without a case,
    or without those attributes, `exc` is returned as it is."""
    if case is None or getattr(exc, "_in_case_units", False):
        return exc
    s = case.scales
    got = {
        k: getattr(exc, k, None)
        for k in ("pressure", "voltage", "critical_pressure", "critical_voltage")
    }
    got = {k: float(v) for k, v in got.items() if isinstance(v, (int, float)) and v == v}
    if not got:
        return exc
    parts = []
    if "pressure" in got:
        parts.append(f"pressure {fmt(float(s.from_pressure(got['pressure'])))} Pa")
    if "voltage" in got:
        parts.append(f"voltage {fmt(float(s.from_voltage(got['voltage'])))} V")
    crit = []
    if "critical_pressure" in got:
        crit.append(f"critical pressure {fmt(float(s.from_pressure(got['critical_pressure'])))} Pa")
    if "critical_voltage" in got:
        crit.append(f"critical voltage {fmt(float(s.from_voltage(got['critical_voltage'])))} V")
    head = "no stable equilibrium" if isinstance(exc, NoEquilibriumError) else "refused"
    where = f" at {', '.join(parts)}" if parts else ""
    message = f"case {case.name}: {head}{where}" + (f"; {', '.join(crit)}" if crit else "")
    exc.args = (f"{message} [normalised: {exc}]",)
    exc._in_case_units = True
    return exc


def json_flag(f):
    return click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")(f)


def _valid_out(ctx, param, value):
    if value:
        from ..io import check_out_path

        check_out_path(value)  # an InputError here is a one-line usage error
    return value


def out_option(f):
    return click.option(
        "--out",
        "out_path",
        type=click.Path(dir_okay=False),
        default=None,
        callback=_valid_out,
        help="Write the result to .nc, .csv or .json (by extension).",
    )(f)
