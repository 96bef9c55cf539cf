"""Free energies of dielectric elastomers (eqs 5–17)."""

from .base import Material, StateOfPoints
from .builtin import (
    BUILTIN,
    arruda_boyce,
    gent,
    material_by_name,
    mooney_rivlin,
    neo_hookean,
)

__all__ = [
    "BUILTIN",
    "Material",
    "StateOfPoints",
    "arruda_boyce",
    "gent",
    "material_by_name",
    "mooney_rivlin",
    "neo_hookean",
]
