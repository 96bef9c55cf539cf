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

import importlib
from collections import namedtuple
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass
from types import ModuleType

import numpy as np

#: Whether the static loops (a membrane's energy, residual, tangent, mass, harmonic
#: stiffness, the eigen-solver of its spectrum) run compiled (numba: the library's hot
#: loops, which pay back the compilation) or vectorised in NumPy (`vectorised_kernels`:
#: a one-off command, which would spend most of its time compiling).
_COMPILED = [True]


def compiled_kernels() -> bool:
    """True when the static loops run compiled (numba), False inside `vectorised_kernels`."""
    return _COMPILED[-1]


@contextmanager
def vectorised_kernels():
    """Run the static loops in NumPy within this block: no numba import, no compilation.

    The results agree with the compiled loops' to round-off (the same sums, added in
    another order); for a command that solves one equilibrium and its modes.
    """
    _COMPILED.append(False)
    try:
        yield
    finally:
        _COMPILED.pop()


#: The arguments of a point kernel: the model code of a built-in law (see
#: `materials.kernels`; 0 for a formula, which ignores it) and the parameter array.
Law = namedtuple("Law", ["model", "params"])


@dataclass(frozen=True, eq=False)
class PointKernel:
    """A material's compiled point kernel: the point module and the law it is called with.

    Attributes
    ----------
    source : module or str
        The module holding the numba functions `point`, `stress` and `hat_points` (module
        docstring), or its dotted name: then it is imported (and numba loaded) on the
        first use of `module`, which the compiled time stepping makes.
    law : Law
        (model code, parameter array) passed to them.
    vectorised : callable, optional
        ``vectorised(law, l1, l2, phi)`` -> (n × 6): `hat_points` in NumPy, used by
        `evaluate_raw` in its place within `vectorised_kernels`; None: always the
        compiled `hat_points`.
    """

    source: ModuleType | str
    law: Law
    vectorised: Callable | None = None

    @property
    def module(self) -> ModuleType:
        """The point module (imported on first use when `source` is its name)."""
        if isinstance(self.source, str):
            return importlib.import_module(self.source)
        return self.source

    def evaluate_raw(self, l1, l2, phi: float) -> np.ndarray:
        """(n × 6) array of Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22 at the points (units of μ)."""
        if self.vectorised is not None and not compiled_kernels():
            a = np.asarray(l1, dtype=float).ravel()
            b = np.asarray(l2, dtype=float).ravel()
            return self.vectorised(self.law, a, b, float(phi))
        # a fresh (writeable, contiguous) copy where needed: one compiled specialisation
        l1 = np.require(np.asarray(l1, dtype=float).ravel(), requirements=("C", "W"))
        l2 = np.require(np.asarray(l2, dtype=float).ravel(), requirements=("C", "W"))
        out = np.empty((l1.size, 6))
        self.module.hat_points(self.law, l1, l2, float(phi), out)
        return out


def law(model: int, params) -> Law:
    """The `Law` of model code `model` with parameters `params` (as a float array)."""
    return Law(int(model), np.ascontiguousarray(params, dtype=float))
