"""The options the commands share, as click decorators.

A load, frequency or time flag takes a quantity with a unit ("80 Pa", "2kV", "50 Hz",
"0.5 s"; it needs the membrane's scales: a --case or the scale flags of
`cli.scale_flags`) or a bare normalised number (docs/model.md): P = pA/(μH),
φ = Φ/(H√(μ/ε)), Ω in √(μ/ρ)/A, times in A√(ρ/μ).  `membrane_options(mesh)` are the
membrane's (material, mₑ, mesh); the prestretch and the loads have their own factories
because their defaults and help differ by command.  `cli.inputs.inputs` turns the values
of all of them, or a --case, into a `Setup`.
"""

from __future__ import annotations

import click


def compose(*decorators):
    """One decorator applying `decorators` so that they appear in --help in this order."""

    def deco(f):
        for d in reversed(decorators):
            f = d(f)
        return f

    return deco


def prestretch_option(default=3.0, help="λ0 = a/A (≥ 1).", values=False):
    """--prestretch: a float, or with `values` a text of values (see `parse_values`)."""
    if values:
        return click.option("--prestretch", default=default, show_default=True, help=help)
    return click.option("--prestretch", type=float, default=default, show_default=True, help=help)


def load_option(name: str, help: str, default=0.0, values=False):
    """--pressure, --voltage, --ac, --duration …: a text read by `cli.inputs.Inputs.value`
    (a bare normalised number, or a quantity with a unit such as "80 Pa"; None: not
    given), or with `values` a value, list or range of them."""
    flag = "--" + name.replace("_", "-")
    return click.option(
        flag,
        type=str,  # click would infer a float from the default
        default=default,
        show_default=default is not None,
        metavar="VALUES" if values else "QUANTITY",
        help=help,
    )


#: The help of the material and mesh options on the static and the dynamics mesh.
_MEMBRANE_HELP = {
    "static": (
        "neo-hookean, gent, arruda-boyce or mooney-rivlin; parameters (required, no "
        "defaults) as name:key=value, e.g. gent:jm=97.2.",
        "mₑ: electrode mass per reference area over ρH (≥ 0); or with --case or the scale "
        "flags the electrodes' mass per area of the mounted membrane, e.g. 20g/m2.",
        "Number of finite elements (default 10).",
        "Polynomial order of the elements, 1–12 (default 6).",
    ),
    "dynamics": (
        "A built-in material, e.g. gent:jm=97.2.",
        "mₑ: electrode mass per reference area over ρH; or the mass per mounted area, e.g. "
        "20g/m2 (with --case or the scale flags).",
        "Elements of the dynamics mesh (default 5).",
        "Element order of the dynamics mesh (default 4).",
    ),
}


def material_option(default="neo-hookean", help=_MEMBRANE_HELP["static"][0]):
    return click.option("--material", default=default, show_default=True, help=help)


def mesh_options(elements_help: str, order_help: str):
    """--elements and --order (None: the mesh preset's value)."""
    return compose(
        click.option("--elements", type=int, default=None, help=elements_help),
        click.option("--order", type=int, default=None, help=order_help),
    )


def membrane_options(mesh: str = "static"):
    """--material, --electrode-mass, --elements and --order, with the help of `mesh`."""
    material, mass, elements, order = _MEMBRANE_HELP[mesh]
    return compose(
        material_option(help=material),
        click.option(
            "--electrode-mass", default="0", show_default=True, metavar="VALUE", help=mass
        ),
        mesh_options(elements, order),
    )


def static_options(f):
    """--prestretch, --pressure, --voltage and the membrane options (static mesh)."""
    return compose(
        prestretch_option(help="λ0 = a/A, ring radius over undeformed radius (≥ 1)."),
        load_option(
            "pressure",
            "Pressure, e.g. 80Pa (with --case or the scale flags), or "
            "a bare normalised P = pA/(μH) (≥ 0).",
        ),
        load_option(
            "voltage",
            "Voltage, e.g. 2kV (with --case or the scale flags), or a "
            "bare normalised φ = Φ/(H√(μ/ε)) (≥ 0).",
        ),
        membrane_options("static"),
    )(f)


#: --prestretch, --pressure and --voltage of the dynamics commands.
DYNAMIC_LOADS = (
    prestretch_option(),
    load_option("pressure", "Static pressure, e.g. 80Pa, or a bare normalised P = pA/(μH)."),
    load_option("voltage", "DC voltage, e.g. 1kV, or a bare normalised φdc = Φdc/(H√(μ/ε))."),
)

#: Viscous damping by the damping ratio of one mode.
damping_options = compose(
    click.option(
        "--damping-ratio",
        type=float,
        default=None,
        help="Viscous damping ratio ζ of --damping-mode (0 ≤ ζ < 1); or [damping] in a case.",
    ),
    click.option(
        "--damping-mode",
        type=int,
        default=1,
        show_default=True,
        help="The mode whose damping ratio is given.",
    ),
    click.option(
        "--damping-kind",
        type=click.Choice(["stiffness", "mass", "rayleigh"]),
        default="stiffness",
        show_default=True,
        help="C ∝ K₀, C ∝ M, or Rayleigh with ζ at mode 1 and --damping-mode.",
    ),
)

#: The memory budget of a run (its recorded histories, or a sweep's points at once).
memory_option = click.option(
    "--memory-limit",
    "memory_limit",
    default="2GB",
    show_default=True,
    help="Memory the run may take, e.g. 2GB or 500MB (a plain number is in GB); larger "
    "runs are refused before they start.",
)

#: The time-integration options of respond and sweep.
integration_options = compose(
    click.option(
        "--cfl",
        type=float,
        default=0.5,
        show_default=True,
        help="Time step as a fraction of the stability limit 2/ω_max.",
    ),
    click.option(
        "--steps-per-period",
        type=int,
        default=None,
        help="Time steps per AC period 2π/Ω, at least (≥ 40; default 384, from an "
        "accuracy study: amplitudes within 1e-3 of a 10× finer step).",
    ),
    memory_option,
    damping_options,
    click.option(
        "--settle",
        default=None,
        help="Time discarded before measuring: a time (e.g. '0.1 s', which needs --case "
        "or the scale flags) or a bare number in units A√(ρ/μ); default from the "
        "dissipation (none without).",
    ),
)


def dynamics_options(f):
    """The membrane, the loads and the integration options of respond and sweep."""
    return compose(
        *DYNAMIC_LOADS,
        load_option("ac", "AC amplitude φac, same unit as --voltage (eq 24)."),
        load_option(
            "duration",
            "Simulated time, e.g. '0.5 s' (with --case or the scale flags), or a bare number "
            "in units A√(ρ/μ).",
            default=300.0,
        ),
        membrane_options("dynamics"),
        integration_options,
    )(f)


def orbit_options(f):
    """The membrane, the static loads, damping and --plot of periodic and stability-chart."""
    return compose(
        *DYNAMIC_LOADS,
        membrane_options("dynamics"),
        damping_options,
        plot_option("Write a figure (.png, .pdf or .svg)."),
    )(f)


def plot_option(help: str):
    return click.option(
        "--plot", "plot_path", type=click.Path(dir_okay=False), default=None, help=help
    )


def workers_option(f):
    return click.option(
        "--workers", type=int, default=None, help="Local worker processes (default: every core)."
    )(f)


def group_quiet(ctx: click.Context | None = None) -> bool:
    """Whether `demembrane -q` was given (the group's `obj`), from `ctx` or the current
    context."""
    ctx = ctx or click.get_current_context(silent=True)
    obj = ctx.find_root().obj if ctx is not None else None
    return bool(isinstance(obj, dict) and obj.get("quiet"))


def _quiet(ctx, param, value):
    """--quiet, or the group's -q (`demembrane -q COMMAND` implies it)."""
    return bool(value) or group_quiet(ctx)


def quiet_option(f):
    """--quiet: no progress bar; also set by `demembrane -q` before the command."""
    return click.option(
        "--quiet",
        is_flag=True,
        callback=_quiet,
        help="No progress bar (also set by demembrane -q COMMAND).",
    )(f)


def json_flag(f):
    return click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")(f)


def _valid_out(ctx, param, value):
    if value:
        from ..io import check_out_path

        check_out_path(value)  # an InputError here is a one-line usage error
    return value


def checked_out_option(callback, help: str):
    """--out FILE, checked by `callback` (a click callback) before any work."""
    return click.option(
        "--out",
        "out_path",
        type=click.Path(dir_okay=False),
        default=None,
        callback=callback,
        help=help,
    )


def out_option(f):
    return checked_out_option(_valid_out, "Write the result to .nc, .csv or .json (by extension).")(
        f
    )


#: --case and --set (read by `cli.inputs.inputs`).
case_options = compose(
    click.option(
        "--case",
        "case_spec",
        default=None,
        metavar="FILE|PRESET",
        help="A case in physical units: a TOML file or a preset "
        "(vhb4905, vhb4910, sylgard184, sylgard186).",
    ),
    click.option(
        "--set",
        "sets",
        multiple=True,
        metavar="KEY=VALUE",
        help="Override one entry of the case, e.g. --set "
        "thickness='1 mm' or --set loads.pressure='60 Pa'.",
    ),
)


def harmonics_option(help: str, default: str = "0:8"):
    """--harmonics N|A:B: the harmonic numbers n, as text (the command parses it with
    `harmonic_numbers(value, name="harmonics")` before any work)."""
    return click.option(
        "--harmonics", default=default, show_default=True, metavar="N|A:B", help=help
    )
