"""A command's membrane and loads — its normalised flags or its --case — as one `Setup`.

`inputs(mesh, *case_keys)` adds --case and --set to a command and hands it an `Inputs`
in place of the membrane and load flags (prestretch, material, electrode mass, elements,
order, pressure, voltage, ac, omega, duration, damping).  With a case the values of `case_keys`
come from `Case.to_setup` (their normalised flags are then refused: use --set), the mesh
from --elements/--order; without one every value comes from the flags.  `Inputs.setup()`
is the one place a command's `Setup` is built.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import click
from click.core import ParameterSource

from ..errors import DemembraneError
from .messages import mark
from .options import case_options
from .quantities import normalised, normalised_values
from .scale_flags import given_scales, scale_options
from .values import parse_values

#: The flags an `Inputs` holds, and their values where a command has no such flag.
DEFAULTS = {
    "prestretch": 3.0,
    "material": "neo-hookean",
    "electrode_mass": 0.0,
    "elements": None,
    "order": None,
    "pressure": 0.0,
    "voltage": 0.0,
    "ac": 0.0,
    "omega": None,
    "duration": None,
    "damping_ratio": None,
    "damping_mode": 1,
    "damping_kind": "stiffness",
}

#: The flags that take a quantity (a bare normalised number, or a value with a unit),
#: and their kind (`cli.quantities.KINDS`).
QUANTITY_KINDS = {
    "pressure": "pressure",
    "voltage": "voltage",
    "ac": "voltage",
    "omega": "omega",
    "duration": "time",
}

#: Where a case's `Setup` holds the value of each flag.
_FROM_SETUP = {
    "prestretch": lambda s: s.membrane.prestretch,
    "material": lambda s: s.membrane.material,
    "electrode_mass": lambda s: s.membrane.electrode_mass,
    "pressure": lambda s: s.loads.pressure,
    "voltage": lambda s: s.loads.voltage,
    "ac": lambda s: s.loads.ac,
    "omega": lambda s: s.loads.omega,
    "duration": lambda s: s.loads.duration,
}


@dataclass
class Inputs:
    """The membrane and loads of one command run (normalised).

    mesh_name : "static" or "dynamics", the preset refined by --elements/--order.
    case : the --case (None without).
    flags : the values of the command's membrane and load flags.
    case_keys : the flags whose values a case gives.
    """

    mesh_name: str
    case: object = None
    flags: dict = field(default_factory=dict)
    case_keys: tuple = ()
    _case_setup: object = field(default=None, init=False, repr=False)

    @property
    def scales(self):
        """The case's `Scales` (None without a case)."""
        return None if self.case is None else self.case.scales

    @property
    def breakdown_field(self):
        """The case's breakdown field, normalised by √(μ/ε) (None without)."""
        return None if self.case is None else self.case_setup().breakdown_field

    @property
    def mesh(self):
        from ..membrane.spec import MeshSpec

        f = self.flags
        return MeshSpec.named(self.mesh_name).refined(f.get("elements"), f.get("order"))

    def case_setup(self):
        """The case's own `Setup` on this mesh (None without a case)."""
        if self.case is not None and self._case_setup is None:
            self._case_setup = self.case.to_setup(self.mesh)
        return self._case_setup

    def value(self, name: str):
        """The normalised value of flag `name`: the flag's where it is given on the command
        line (a quantity with a unit needs the scales: `cli.quantities`), else the case's
        where it gives one, else the flag's default (`DEFAULTS` where the command has no
        such flag)."""
        if name in QUANTITY_KINDS and given_on_command_line(name):
            return normalised(name, self.flags[name], QUANTITY_KINDS[name], self.scales)
        if name == "electrode_mass" and given_on_command_line(name):
            lam = self.value("prestretch") if "prestretch" in self.flags else None
            return electrode_mass(self.flags[name], self.case, lam)
        if self.case is not None and name in self.case_keys and not given_on_command_line(name):
            v = _FROM_SETUP[name](self.case_setup())
            if v is not None:
                return v
        v = self.flags.get(name, DEFAULTS[name])
        if name in QUANTITY_KINDS and v is not None:
            return normalised(name, v, QUANTITY_KINDS[name])
        return float(v) if name == "electrode_mass" else v

    def values(self, name: str) -> list[float]:
        """A flag that takes a value, a comma list or start:stop:count (loads with units
        with the scales); with a case that gives it and the flag not given, its one value."""
        if self.case is not None and name in self.case_keys and not given_on_command_line(name):
            return [self.value(name)]
        if name in QUANTITY_KINDS:
            return normalised_values(name, self.flags[name], QUANTITY_KINDS[name], self.scales)
        return parse_values(name, self.flags[name])

    def quantities(self, flag: str, text, kind: str) -> list[float]:
        """The normalised values of a command's own quantity flag (`cli.quantities.KINDS`
        names the kinds), with this run's scales."""
        return normalised_values(flag, text, kind, self.scales)

    def quantity(self, flag: str, text, kind: str) -> float:
        """One normalised value of a command's own quantity flag, with this run's scales."""
        return normalised(flag, text, kind, self.scales)

    def membrane(self, prestretch: float | None = None):
        """The `MembraneSpec` (at `prestretch` if given)."""
        from ..materials import material_by_name
        from ..membrane.spec import MembraneSpec

        material = self.value("material")
        if isinstance(material, str):
            material = material_by_name(material)
        lam = self.value("prestretch") if prestretch is None else prestretch
        return MembraneSpec(lam, material, self.value("electrode_mass"), self.mesh)

    def damping(self):
        """Viscous damping from --damping-ratio (with --damping-mode and --damping-kind),
        else the case's [damping] (None without either)."""
        from ..membrane.dissipation import Damping

        f = self.flags
        if f.get("damping_ratio") is None:  # a mode or kind alone would be silently dropped
            for name in ("damping_mode", "damping_kind"):
                if given_on_command_line(name):
                    where = " (the case's [damping] is set by --set damping.*)" if self.case else ""
                    raise click.UsageError(
                        f"--{name.replace('_', '-')} needs --damping-ratio (0 ≤ ζ < 1){where}"
                    )
            own = self.case_setup()
            return None if own is None else own.damping
        return Damping(f["damping_ratio"], f["damping_mode"], f["damping_kind"])

    def setup(self, **loads):
        """The `Setup`: the membrane, the loads (`loads` replace some), the dissipation
        (`damping`; a case's viscoelastic branches) and the case's breakdown field."""
        from ..membrane.setup import Loads, Setup

        values = {k: self.value(k) for k in ("pressure", "voltage", "ac", "omega", "duration")}
        own = self.case_setup()
        return Setup(
            self.membrane(),
            Loads(**(values | loads)),
            self.damping(),
            None if own is None else own.viscoelastic,
            self.breakdown_field,
        )


def electrode_mass(text, case, prestretch=None) -> float:
    """mₑ of --electrode-mass: a ratio (a bare number), or with a case (or the scale
    flags) the electrode mass per area of the mounted membrane with a unit (e.g.
    "20 g/m^2"), as a case's membrane.electrode_mass_per_area: mₑ = m λ0²/(ρH)."""
    from ..errors import check_finite
    from .quantities import has_unit

    if not has_unit(text):
        try:
            return check_finite("--electrode-mass", float(text))
        except ValueError:
            pass
    if case is None:
        raise click.UsageError(
            f"--electrode-mass {text!r}: a mass per area needs the density and thickness "
            "(--case or the scale flags); a bare number is the ratio mₑ"
        )
    from ..cases.quantities import quantity
    from ..scaling import electrode_mass_ratio

    lam = case.prestretch if prestretch is None else float(prestretch)
    per_area = quantity("--electrode-mass", text, "", "kg/m^2")
    return electrode_mass_ratio(per_area * lam**2, case.density, case.thickness)


def given_on_command_line(name: str) -> bool:
    ctx = click.get_current_context(silent=True)
    return ctx is not None and ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE


def _load(case_spec, sets, scales, flags):
    """The case of --case (with --set), or the one the scale flags make; refusing the
    flags a case gives (the material and the scales: use --set)."""
    from .scale_flags import case_from_flags, check_with_case

    if case_spec is None:
        if sets:
            raise click.UsageError("--set needs --case")
        return case_from_flags(
            scales,
            flags.get("prestretch", DEFAULTS["prestretch"]),
            flags.get("material", DEFAULTS["material"]),
            flags.get("electrode_mass") if given_on_command_line("electrode_mass") else None,
        )
    from ..cases import load_case

    check_with_case(scales)
    if given_on_command_line("material"):
        raise click.UsageError(
            "--material cannot be combined with --case; use --set material.model=NAME"
        )
    return load_case(case_spec, sets)


def inputs(mesh: str, *case_keys: str):
    """Add --case and --set; pass the membrane and load flags (and the case) to the
    command as one `Inputs` (keyword ``inputs``).  An error of the run is marked with the
    case, so that its loads are restated in the case's units (`messages.restate`)."""

    def deco(f):
        @functools.wraps(f)
        def wrapper(*args, case_spec=None, sets=(), **kw):
            flags = {k: kw.pop(k) for k in DEFAULTS if k in kw}
            case = _load(case_spec, sets, given_scales(kw), flags)
            try:
                return f(*args, inputs=Inputs(mesh, case, flags, case_keys), **kw)
            except DemembraneError as exc:
                raise mark(exc, case=case) from None

        return case_options(scale_options(wrapper))

    return deco
