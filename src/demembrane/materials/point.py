"""The point-kernel contract of a material: what compiled loops call at one point.

A material's free energy enters every compiled loop of the package through one *point
kernel*: a module holding three numba functions of the same signature for every material,

* ``point(law, l1, l2, phi)`` -> (Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22): the Legendre-transformed
  energy Ŵ(λ1, λ2; φ) and its first and second derivatives in λ1, λ2 (units of μ; the
  first derivatives are the nominal stresses s1, s2 of eqs 15–16), or (inf, NaN, …) at a
  point outside the material's admissible domain;
* ``stress(law, l1, l2, phi)`` -> (s1, s2): the first derivatives alone (NaN, NaN outside
  the domain), for the force of the time stepping;
* ``hat_points(law, l1, l2, phi, out)``: `point` at arrays of points, into ``out`` (n × 6);

and the material's `Law`, the arguments they take.  The built-in laws are the module
`demembrane.materials.kernels` with a model code; a formula material
(`Material.from_expression`) compiles a module of its own.  The time stepping kernels
(`demembrane.membrane.stepping`) are compiled against a point module by name, so each
material law gets its own compiled, disk-cached copy of them (`membrane.integrator`).
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass
from types import ModuleType

import numpy as np

#: The arguments of a point kernel: the model code of a built-in law (see
#: `materials.kernels`; 0 for a formula, which ignores it) and the parameter array.
Law = namedtuple("Law", ["model", "params"])


@dataclass(frozen=True, eq=False)
class PointKernel:
    """A material's compiled point kernel: the point module and the law it is called with.

    Attributes
    ----------
    module : module
        Holds the numba functions `point`, `stress` and `hat_points` (module docstring).
    law : Law
        (model code, parameter array) passed to them.
    """

    module: ModuleType
    law: Law

    def evaluate_raw(self, l1, l2, phi: float) -> np.ndarray:
        """(n × 6) array of Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22 at the points (units of μ)."""
        l1 = np.ascontiguousarray(l1, dtype=float).ravel()
        l2 = np.ascontiguousarray(l2, dtype=float).ravel()
        out = np.empty((l1.size, 6))
        self.module.hat_points(self.law, l1, l2, float(phi), out)
        return out


def law(model: int, params) -> Law:
    """The `Law` of model code `model` with parameters `params` (as a float array)."""
    return Law(int(model), np.ascontiguousarray(params, dtype=float))
