"""A case: a membrane, its material and its loads in SI units, and its normalised `Setup`."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from ..membrane.dissipation import Damping, Viscoelastic
from ..scaling import EPSILON_0, Scales
from .schema import MODEL_PARAMS


@dataclass(frozen=True)
class CaseViscoelastic:
    """The viscoelastic section of a case, in SI: the equilibrium network's law (a
    `material_by_name` string) and modulus (Pa), and the Maxwell branches as
    (modulus in Pa, relaxation time in s)."""

    equilibrium_model: str
    equilibrium_modulus: float
    branches: tuple[tuple[float, float], ...]
    source: str = ""

    def normalised(self, shear_modulus: float, scales: Scales) -> Viscoelastic:
        """The branches normalised: moduli by μ, times by A√(ρ/μ) (docs/model.md)."""
        return Viscoelastic(
            self.equilibrium_modulus / shear_modulus,
            tuple(g / shear_modulus for g, _ in self.branches),
            tuple(float(scales.to_time(t)) for _, t in self.branches),
        )


@dataclass(frozen=True)
class Case:
    """A membrane and its loads in SI units (m, Pa, V, Hz, s, kg).

    Build one with `load_case`.  `scales` converts to the normalised groups; `to_setup`
    gives the normalised `Setup` that the analyses take.
    """

    name: str
    radius: float  # undeformed radius A, m
    thickness: float  # H, m
    prestretch: float
    density: float  # kg/m³
    electrode_mass_ratio: float
    model: str
    shear_modulus: float  # Pa
    relative_permittivity: float
    model_parameter: float | None = None
    breakdown_field: float | None = None  # V/m
    pressure: float = 0.0  # Pa
    voltage: float = 0.0  # V (DC)
    ac_voltage: float = 0.0  # V
    frequency: float | None = None  # Hz, of the AC voltage
    duration: float | None = None  # s
    band: tuple | None = None  # (low, high) Hz, operating band of the input signal
    damping: Damping | None = None
    viscoelastic: CaseViscoelastic | None = None
    source: dict = field(default_factory=dict, repr=False, compare=False)
    #: the spreads of its values (`cases.uncertainty.Spread`), for `uncertainty`; () if none
    uncertainty: tuple = field(default=(), compare=False)
    #: the air of the acoustic output (`acoustic_response`): density ρ₀ (kg/m³), sound
    #: speed c (m/s); and the listening distance d (m) of the [operation] section, or None
    air_density: float = 1.2
    sound_speed: float = 343.0
    listening_distance: float | None = None

    @property
    def ring_radius(self) -> float:
        """a = λ0 A, m."""
        return self.radius * self.prestretch

    @property
    def scales(self) -> Scales:
        return Scales(
            self.radius,
            self.thickness,
            self.shear_modulus,
            self.relative_permittivity * EPSILON_0,
            self.density,
        )

    def breakdown_normalised(self) -> float | None:
        """The breakdown field in units of √(μ/ε), or None when the case gives none."""
        if self.breakdown_field is None:
            return None
        return self.breakdown_field / self.scales.field

    def material_spec(self) -> str:
        """The material as a `material_by_name` string."""
        if self.model in MODEL_PARAMS and self.model_parameter is not None:
            return f"{self.model}:{MODEL_PARAMS[self.model]}={self.model_parameter!r}"
        return self.model

    def to_setup(self, mesh="static"):
        """The normalised `Setup` of this case, its membrane on `mesh` (a name or `MeshSpec`).

        Loads in P = pA/(μH), φ = Φ/(H√(μ/ε)), Ω in √(μ/ρ)/A, t in A√(ρ/μ) (docs/model.md).
        With a viscoelastic section the membrane's material is the equilibrium network.
        """
        from ..materials import material_by_name
        from ..membrane.setup import Loads, Setup
        from ..membrane.spec import MembraneSpec

        s = self.scales
        visco = None
        if self.viscoelastic is None:
            material = material_by_name(self.material_spec())
        else:
            material = material_by_name(self.viscoelastic.equilibrium_model)
            visco = self.viscoelastic.normalised(self.shear_modulus, s)
        loads = Loads(
            float(s.to_pressure(self.pressure)),
            float(s.to_voltage(self.voltage)),
            float(s.to_voltage(self.ac_voltage)),
            None if self.frequency is None else float(s.to_omega_from_hz(self.frequency)),
            None if self.duration is None else float(s.to_time(self.duration)),
        )
        spec = MembraneSpec(self.prestretch, material, self.electrode_mass_ratio, mesh)
        return Setup(spec, loads, self.damping, visco, self.breakdown_normalised())

    def with_spread_values(self, values: dict) -> Case:
        """This case at one sample of its spreads: {"section.key": value in the key's schema
        unit} (`cases.uncertainty.apply_values`; an out-of-range value is an `InputError`)."""
        from .uncertainty import apply_values

        return apply_values(self, values)

    def with_values(self, **kw) -> Case:
        """This case with some fields replaced (SI), e.g. ``case.with_values(pressure=60.0)``."""
        return replace(self, **kw)


def state_flags(state, case: Case | None = None) -> list[str]:
    """The physical limits reached at an equilibrium `state`, as sentences: loss of
    tension (a compressive true stress, eqs 18–19), a true field E = λ1λ2φ above the
    case's breakdown field, and the state's branch note when it carries one (e.g. the
    upper branch reached after a snap-through).  Every command that reports states
    flags them with this one function, in every output format."""
    out = list(state.flags(None if case is None else case.breakdown_normalised()))
    for attr in ("branch_note", "note"):
        note = getattr(state, attr, None)
        if isinstance(note, str) and note and note not in out:
            out.append(note)
    return out
