"""The `demembrane` command group and the one place its errors become exit statuses.

Flags take normalised values (docs/model.md): pressure P = pA/(μH), voltage
φ = Φ/(H√(μ/ε)).  With ``--case FILE|PRESET`` the inputs come from a case in
physical units (override entries with ``--set key=value``) and JSON output is
in SI with a ``units`` map.  Bad input gives a one-line error on stderr and
exit status 2; a numerical failure exit status 1; ``--debug`` shows tracebacks.
"""

from __future__ import annotations

import sys

import click

from ..errors import DemembraneError
from .messages import restate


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
        except DemembraneError as exc:  # input errors exit 2, numerical failures 1
            if debug:
                _traceback_exit(exc.exit_code)
            fail(restate(exc), exc.exit_code)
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


def warm_up():
    """Load the compiled kernels on a tiny problem, so timings exclude start-up."""
    from ..analyses import natural_modes, solve_equilibrium
    from ..membrane import Membrane

    natural_modes(solve_equilibrium(Membrane(2.0, elements=4, order=6), 0.01, 0.01), 2)


# -- TEMPORARY (H5, removed when the commands move to cli.inputs/options) ---------------
import functools  # noqa: E402

from click.core import ParameterSource  # noqa: E402

from ..errors import InputError, NoEquilibriumError  # noqa: E402, F401
from .messages import in_case_units as _icu  # noqa: E402
from .options import json_flag, out_option  # noqa: E402, F401
from .outputs import (  # noqa: E402, F401
    check_out,
    check_out_dir,
    check_plot,
    echo_json,
    fmt,
    write_out,
)
from .values import MAX_RANGE_COUNT, parse_values  # noqa: E402, F401


def in_case_units(exc, case):
    if case is None or getattr(exc, "_in_case_units", False):
        return exc
    exc.args = (_icu(exc, case, str(exc)),)
    exc._in_case_units = True
    return exc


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
