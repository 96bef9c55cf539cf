"""Command for the browser explorer (issue 20): explore."""

from __future__ import annotations

import click

from ..errors import InputError
from .app import main

#: The message when the optional extra is missing.
NEEDS_EXTRA = "the explorer needs the optional extra: pip install -e '.[explore]'"


@main.command()
@click.argument("case_spec", required=False, default="vhb4905", metavar="[CASE]")
@click.option(
    "--port",
    type=int,
    default=5006,
    show_default=True,
    help="The port to serve on (0: a free one).",
)
@click.option("--no-browser", is_flag=True, help="Do not open the page in a browser.")
@click.option(
    "--host",
    default="127.0.0.1",
    show_default=True,
    help="The address to bind; another than loopback needs --allow-remote.",
)
@click.option(
    "--allow-remote",
    is_flag=True,
    help="Allow a --host other than loopback (anyone who reaches it can use the "
    "page); a warning is printed.",
)
def explore(case_spec, port, no_browser, host, allow_remote):
    """An interactive explorer of CASE (a case file or a preset, default vhb4905) in the
    browser: sliders in SI for the membrane, material and loads; the inflated shape, its
    stretches and field, the spectrum and its modes, the margins to the critical loads,
    all updated as a slider moves; sweeps, the stability chart and the p–v path on
    request; the state exported as a case file.  Served on 127.0.0.1 only (Panel, the
    optional extra ``pip install -e '.[explore]'``); Ctrl-C stops it."""
    try:
        import panel  # noqa: F401
        import tomli_w  # noqa: F401
    except ImportError:
        raise InputError(NEEDS_EXTRA) from None
    from ..cases import load_case
    from ..explore.server import check_address, is_loopback, serve

    check_address(host, port, allow_remote)
    try:
        load_case(case_spec)  # refused before the server starts, in this command's words
    except InputError as exc:
        raise InputError(str(exc).replace("--case ", "CASE ", 1)) from None
    if not is_loopback(host):
        click.echo(
            f"warning: serving on {host}: anyone who can reach this address and port can "
            "use the explorer (it has no login)",
            err=True,
        )
    serve(
        case_spec, port, host, show=not no_browser, allow_remote=allow_remote, announce=click.echo
    )
