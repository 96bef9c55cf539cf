"""One picklable set-up of an analysis: the membrane, its loads and its dissipation.

All values are normalised (docs/model.md): P = pA/(μH), φ = Φ/(H√(μ/ε)), Ω in units of
√(μ/ρ)/A, t in A√(ρ/μ), fields in √(μ/ε).  `Case.to_setup()` makes one from a case in
physical units; the CLI, `analyze`, `reproduce` and the sweeps pass it on, and worker
processes receive it (or its `MembraneSpec`) rather than closures.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from ..errors import InputError, check_finite
from .dissipation import Damping, Viscoelastic
from .spec import MembraneSpec


@dataclass(frozen=True)
class Loads:
    """Static and AC loads, normalised.

    Attributes
    ----------
    pressure : float
        P = pA/(μH).
    voltage : float
        DC voltage φdc = Φdc/(H√(μ/ε)) (eq 13).
    ac : float
        AC amplitude φac of Φ = Φdc + Φac sin Ωt (eq 24).
    omega : float or None
        Ω, the AC angular frequency in units of √(μ/ρ)/A (None: no AC frequency given).
    duration : float or None
        Length of a time integration in units of A√(ρ/μ) (None: not given).
    """

    pressure: float = 0.0
    voltage: float = 0.0
    ac: float = 0.0
    omega: float | None = None
    duration: float | None = None

    def __post_init__(self):
        for name in ("pressure", "voltage", "ac", "omega", "duration"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, check_finite(name, value))


@dataclass(frozen=True)
class Setup:
    """What an analysis needs besides its own options.

    Attributes
    ----------
    membrane : MembraneSpec
        λ0, material, mₑ and mesh.
    loads : Loads
        Pressure, DC and AC voltage, frequency and duration (normalised).
    damping : Damping or None
        Viscous (Rayleigh) damping.
    viscoelastic : Viscoelastic or None
        Maxwell branches; the membrane's material is then the equilibrium network.
    breakdown_field : float or None
        The electrical breakdown field in units of √(μ/ε), if known.
    """

    membrane: MembraneSpec
    loads: Loads = field(default_factory=Loads)
    damping: Damping | None = None
    viscoelastic: Viscoelastic | None = None
    breakdown_field: float | None = None

    def __post_init__(self):
        if not isinstance(self.membrane, MembraneSpec):
            raise InputError(f"membrane must be a MembraneSpec, got {self.membrane!r}")
        if not isinstance(self.loads, Loads):
            raise InputError(f"loads must be a Loads, got {self.loads!r}")
        if self.damping is not None and not isinstance(self.damping, Damping):
            raise InputError(f"damping must be a Damping or None, got {self.damping!r}")
        if self.viscoelastic is not None and not isinstance(self.viscoelastic, Viscoelastic):
            raise InputError(
                f"viscoelastic must be a Viscoelastic or None, got {self.viscoelastic!r}"
            )

    def on(self, mesh) -> Setup:
        """This set-up with the membrane on another mesh (a `MeshSpec` or a preset name)."""
        return replace(self, membrane=self.membrane.on(mesh))

    def with_loads(self, **values) -> Setup:
        """This set-up with some loads replaced, e.g. ``setup.with_loads(omega=2.0)``."""
        return replace(self, loads=replace(self.loads, **values))

    def dissipation(self) -> dict:
        """The keyword arguments `damping`/`viscoelastic` that are set, for the dynamics."""
        out = {}
        if self.damping is not None:
            out["damping"] = self.damping
        if self.viscoelastic is not None:
            out["viscoelastic"] = self.viscoelastic
        return out
