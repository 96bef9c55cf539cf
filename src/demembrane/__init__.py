"""demembrane: nonlinear mechanics of dielectric-elastomer membranes.

Equilibrium shapes, stability, natural frequencies and resonances of a
prestretched membrane on a rigid ring, inflated by pressure and voltage
(Zhu, Cai & Suo, *Resonant behavior of a membrane of a dielectric elastomer*).
"""

from .analyses import Equilibrium, Modes, natural_modes, solve_equilibrium
from .errors import (
    DemembraneError,
    InadmissibleStateError,
    InputError,
    NoEquilibriumError,
    NumericalError,
)
from .materials import (
    Material,
    arruda_boyce,
    gent,
    material_by_name,
    mooney_rivlin,
    neo_hookean,
)
from .membrane import Membrane

__version__ = "0.1.0"

__all__ = [
    "DemembraneError",
    "Equilibrium",
    "InadmissibleStateError",
    "InputError",
    "Material",
    "Membrane",
    "Modes",
    "NoEquilibriumError",
    "NumericalError",
    "arruda_boyce",
    "gent",
    "material_by_name",
    "mooney_rivlin",
    "natural_modes",
    "neo_hookean",
    "solve_equilibrium",
]
