"""The discretised axisymmetric membrane (Galerkin finite elements on Π and T), its
picklable description (`MembraneSpec`, `MeshSpec`), its loads and dissipation (`Setup`)."""

from .dissipation import Damping, Viscoelastic
from .mesh import Mesh
from .model import DEFAULT_ELEMENTS, DEFAULT_ORDER, GaussState, Membrane, check_loads
from .setup import Loads, Setup
from .spec import MESHES, MembraneSpec, MeshSpec, as_membrane, as_spec

__all__ = [
    "DEFAULT_ELEMENTS",
    "DEFAULT_ORDER",
    "MESHES",
    "Damping",
    "GaussState",
    "Loads",
    "Membrane",
    "MembraneSpec",
    "Mesh",
    "MeshSpec",
    "Setup",
    "Viscoelastic",
    "as_membrane",
    "as_spec",
    "check_loads",
]
