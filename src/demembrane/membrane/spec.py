"""Picklable descriptions of a membrane: its mesh and its physics, built on demand.

A `Membrane` holds compiled-kernel inputs (quadrature tables, degree-of-freedom maps); a
`MembraneSpec` holds only what defines it — λ0, the material, mₑ and a `MeshSpec` — so it
is small, hashable and pickles to worker processes, which call `.build()`.

Two named meshes (`MeshSpec.named`):

* ``"static"``: 10 elements of order 6 (the default of `Membrane`; statics, modes and
  critical states converge to 1e-8 or better on it, docs/numerics.md);
* ``"dynamics"``: 5 elements of order 4 with 5 Gauss points (39 unknowns).  It gives the
  displacement amplitudes of the paper's Fig. 10 sweep to 0.3% (worst of 24 frequencies)
  of a converged mesh (benchmarks/dynamics_speed.py) at about 1 µs per step; coarser than
  the static one because a sweep needs ~10⁷ steps.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from ..errors import InputError
from ..materials import Material, neo_hookean
from .model import DEFAULT_ELEMENTS, DEFAULT_ORDER, Membrane

#: The dynamics mesh (see the module docstring).
DYNAMIC_ELEMENTS = 5
DYNAMIC_ORDER = 4
DYNAMIC_QUADRATURE = 5


@dataclass(frozen=True)
class MeshSpec:
    """A mesh of `elements` elements of polynomial `order`, `quadrature` Gauss points each.

    ``quadrature = 0`` means order + 3 (see `Mesh`).  Use `MeshSpec.named("static")` or
    `MeshSpec.named("dynamics")` for the two presets, and `.refined(elements, order)` to
    change one of them (None keeps a value).
    """

    elements: int = DEFAULT_ELEMENTS
    order: int = DEFAULT_ORDER
    quadrature: int = 0

    @staticmethod
    def named(name: str) -> MeshSpec:
        """The preset mesh ``"static"`` or ``"dynamics"``."""
        if name not in MESHES:
            raise InputError(f"mesh must be one of {', '.join(MESHES)}, got {name!r}")
        return MESHES[name]

    def refined(self, elements: int | None = None, order: int | None = None) -> MeshSpec:
        """This mesh with `elements` and/or `order` replaced (None keeps the value).

        A new order drops a preset's quadrature rule back to the default (order + 3).
        """
        if order is not None and order != self.order:
            return MeshSpec(self.elements if elements is None else elements, order, 0)
        if elements is not None:
            return replace(self, elements=elements)
        return self


#: The named meshes.
MESHES = {
    "static": MeshSpec(DEFAULT_ELEMENTS, DEFAULT_ORDER, 0),
    "dynamics": MeshSpec(DYNAMIC_ELEMENTS, DYNAMIC_ORDER, DYNAMIC_QUADRATURE),
}


@dataclass(frozen=True)
class MembraneSpec:
    """A membrane, described: λ0, the material, mₑ and the mesh.

    Parameters
    ----------
    prestretch : float
        λ0 = a/A, ring radius over undeformed radius (dimensionless, ≥ 1).
    material : Material
        The free energy (neo-Hookean ideal dielectric by default, eq 14).
    electrode_mass : float
        mₑ, electrode mass per area over ρH (dimensionless, ≥ 0).
    mesh : MeshSpec or str
        The mesh, or the name of a preset (``"static"``, ``"dynamics"``).

    `.build()` makes the `Membrane` (and validates every value, naming the parameter).
    """

    prestretch: float
    material: Material = field(default_factory=neo_hookean)
    electrode_mass: float = 0.0
    mesh: MeshSpec = field(default_factory=lambda: MESHES["static"])

    def __post_init__(self):
        if isinstance(self.mesh, str):
            object.__setattr__(self, "mesh", MeshSpec.named(self.mesh))
        elif not isinstance(self.mesh, MeshSpec):
            raise InputError(f"mesh must be a MeshSpec or a preset name, got {self.mesh!r}")

    def build(self) -> Membrane:
        """The discretised `Membrane` of this description."""
        m = self.mesh
        return Membrane(
            self.prestretch, self.material, self.electrode_mass, m.elements, m.order, m.quadrature
        )

    def on(self, mesh: MeshSpec | str) -> MembraneSpec:
        """This membrane on another mesh (a `MeshSpec` or a preset name)."""
        return replace(self, mesh=MeshSpec.named(mesh) if isinstance(mesh, str) else mesh)

    def with_prestretch(self, prestretch: float) -> MembraneSpec:
        """This membrane at another prestretch λ0."""
        return replace(self, prestretch=prestretch)

    @staticmethod
    def of(membrane: Membrane) -> MembraneSpec:
        """The description of a built `Membrane`."""
        return MembraneSpec(
            membrane.prestretch,
            membrane.material,
            membrane.electrode_mass,
            MeshSpec(membrane.elements, membrane.order, membrane.quadrature),
        )


def as_membrane(membrane: Membrane | MembraneSpec, mesh: str = "static") -> Membrane:
    """A `Membrane` from a `Membrane` (returned as it is) or a `MembraneSpec` (built).

    `mesh` is not used: a spec carries its own mesh.  It names, for the error message,
    which preset an analysis expects.
    """
    if isinstance(membrane, Membrane):
        return membrane
    if isinstance(membrane, MembraneSpec):
        return membrane.build()
    raise InputError(
        f"membrane must be a Membrane or a MembraneSpec (e.g. "
        f"demembrane.MembraneSpec(3.0, mesh={mesh!r})), got {membrane!r}"
    )


def as_spec(membrane: Membrane | MembraneSpec) -> MembraneSpec:
    """A `MembraneSpec` from a `MembraneSpec` (returned as it is) or a built `Membrane`."""
    if isinstance(membrane, MembraneSpec):
        return membrane
    if isinstance(membrane, Membrane):
        return MembraneSpec.of(membrane)
    raise InputError(f"membrane must be a Membrane or a MembraneSpec, got {membrane!r}")
