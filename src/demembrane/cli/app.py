"""The `demembrane` command group and the one place its errors become exit statuses.

Load flags take quantities with units ("80 Pa", "2kV", "50 Hz") when the run has the
membrane's scales (``--case FILE|PRESET``, overridden with ``--set key=value``, or the
scale flags), else bare normalised numbers (docs/model.md): pressure P = pA/(μH),
voltage φ = Φ/(H√(μ/ε)).  Output with scales is in SI; every command's JSON follows
the schema ``demembrane/1`` with a ``units`` map.  Bad input gives a one-line error on stderr and
exit status 2; a numerical failure exit status 1; ``--debug`` shows tracebacks.

Output controls: ``-q/--quiet`` (warnings and errors only, no progress bars: it implies
each command's own --quiet) and ``-v/--verbose`` (-v the steps, -vv details), through the
``demembrane`` logger (`configure_logging`).
"""

from __future__ import annotations

import functools
import sys
import time

import click

from ..errors import DemembraneError
from ..materials.point import compiled_kernels, vectorised_kernels
from .messages import restate
from .outputs import configure_logging, log


class _Group(click.Group):
    """A group whose errors are one line, with exit status 2 or 1."""

    def main(self, args=None, prog_name=None, **kwargs):
        args = list(sys.argv[1:] if args is None else args)
        debug = _global_debug(args)
        try:
            rv = super().main(
                args=args,
                prog_name=prog_name or "demembrane",
                standalone_mode=False,
                **({"obj": {"arguments": args}} | kwargs),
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
@click.option(
    "-v",
    "--verbose",
    count=True,
    help="Say what each step does, on stderr: -v the steps and timings, -vv also the command line.",
)
@click.option(
    "-q",
    "--quiet",
    is_flag=True,
    help="Print only results, warnings and errors: no progress bars (each command's "
    "--quiet) and no notes such as 'figure written to'.",
)
@click.version_option(package_name="demembrane")
@click.pass_context
def main(ctx, debug, verbose, quiet):
    """Nonlinear mechanics of a dielectric-elastomer membrane on a rigid ring.

    In SI: give the membrane with --case FILE|PRESET (presets: vhb4905,
    vhb4910, sylgard184, sylgard186) or the scale flags --modulus,
    --thickness, --radius (or --ring-radius), --density and --permittivity,
    and the loads with units: --pressure 80Pa, --voltage 2kV, --omega "50 Hz",
    --duration "0.5 s".  Every output is then in SI (frequencies also in Hz).

    A bare number is normalised (runs without scales only): P = pA/(μH),
    φ = Φ/(H√(μ/ε)) (the paper's εΦ²/(μH²) is φ²), lengths in units of the
    undeformed radius A, frequencies in √(μ/ρ)/A.

    --json and --out FILE.json|.csv|.nc write one layout, the schema
    "demembrane/1", with the units of every field.

    -q and -v go before the command: demembrane -q sweep …, demembrane -v path ….
    """
    if verbose and quiet:
        raise click.UsageError("give at most one of -q/--quiet and -v/--verbose")
    configure_logging(verbose, quiet)
    given = ctx.obj if isinstance(ctx.obj, dict) else {}
    ctx.obj = given | {"quiet": quiet, "verbose": verbose, "start": time.perf_counter()}
    log.debug("arguments: %s", " ".join(map(str, given.get("arguments", []))))
    log.info("running %s", ctx.invoked_subcommand)


@main.result_callback()
@click.pass_context
def _done(ctx, result, **_):
    """With -v: the command's wall time, once it has finished without an error."""
    log.info("%s done in %.2f s", ctx.invoked_subcommand, time.perf_counter() - ctx.obj["start"])
    return result


def one_off(command):
    """Run `command` with the static loops in NumPy (`materials.point.vectorised_kernels`):
    a command that solves one equilibrium and its modes makes a few dozen assemblies, far
    fewer than would pay back compiling them (seconds on a first run) or even loading numba."""

    @functools.wraps(command)
    def run(*args, **kwargs):
        with vectorised_kernels():
            return command(*args, **kwargs)

    return run


def warm_up():
    """Load the compiled kernels on a tiny problem, so timings exclude start-up (nothing
    to load in a `one_off` command)."""
    if not compiled_kernels():
        return
    from ..analyses import natural_modes, solve_equilibrium
    from ..membrane import Membrane

    natural_modes(solve_equilibrium(Membrane(2.0, elements=4, order=6), 0.01, 0.01), count=2)
