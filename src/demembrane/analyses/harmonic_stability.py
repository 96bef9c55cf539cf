"""Stability of an axisymmetric equilibrium against every Fourier harmonic n = 0 … N.

Under pressure and voltage control an equilibrium is stable when the second variation of
the energy is positive for every perturbation.  The perturbations separate into harmonics
n (nodal diameters, `membrane.harmonics`), so the state is stable when each harmonic's
stiffness K_n is positive definite: K_0 of the r–z problem (the paper's axisymmetric
tangent), K_0 of the torsional one, and K_n for n = 1 … N.  A banded Cholesky
factorisation of each decides it, O(unknowns) per harmonic.

The membrane has no bending stiffness, so where the tension is lost (a compressive
principal stress) the harmonics with many nodal diameters lose stiffness first
(wrinkling); `Equilibrium.flags` names that state separately.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..membrane import Membrane
from ..membrane.harmonics import (
    MAX_HARMONIC,
    RZ,
    TORSION,
    families,
    harmonic_system,
    layout,
)
from ..solvers import banded
from .checks import is_integer

#: The harmonics a stability check covers by default: n = 0 … DEFAULT_HARMONICS.
DEFAULT_HARMONICS = 8


def harmonic_numbers(harmonics, name: str = "harmonics") -> tuple[int, ...]:
    """The harmonic numbers asked for, sorted and without repeats.

    Accepts an integer n (that harmonic alone), a range or a sequence of integers, or a
    string ``"a:b"`` (a to b inclusive) or ``"n"``; each n must be an integer from 0 to
    `MAX_HARMONIC`.  Anything else is an `InputError` naming `name`.
    """
    bad = InputError(
        f"{name} must be an integer n or a range a:b of integers with 0 ≤ a ≤ b ≤ "
        f"{MAX_HARMONIC}, got {harmonics!r}",
        parameter=name,
    )
    if isinstance(harmonics, str):
        parts = harmonics.strip().split(":")
        if len(parts) not in (1, 2) or not all(p.strip().isdigit() for p in parts):
            raise bad
        lo, hi = int(parts[0]), int(parts[-1])
        if not lo <= hi <= MAX_HARMONIC:
            raise bad
        return tuple(range(lo, hi + 1))
    if is_integer(harmonics):
        harmonics = [harmonics]
    if isinstance(harmonics, (bytes, dict, set)) or not hasattr(harmonics, "__iter__"):
        raise bad
    values = list(harmonics)
    if not values or len(values) > MAX_HARMONIC + 1:
        raise bad
    if not all(is_integer(v) and 0 <= v <= MAX_HARMONIC for v in values):
        raise bad
    return tuple(sorted({int(v) for v in values}))


@dataclass(frozen=True)
class HarmonicStability:
    """Which harmonics an equilibrium is stable against.

    Attributes
    ----------
    harmonics : the harmonic numbers checked.
    unstable : those whose stiffness is not positive definite (n = 0 counts when its
        r–z or its torsional stiffness is not).
    rz_stable : the paper's axisymmetric r–z stiffness (n = 0) is positive definite.
    torsion_stable : the n = 0 torsional stiffness is positive definite.
    """

    harmonics: tuple
    unstable: tuple
    rz_stable: bool = True
    torsion_stable: bool = True

    @property
    def stable(self) -> bool:
        """Stable against every harmonic checked."""
        return not self.unstable


def stiffness_positive(m: Membrane, g, pressure: float, n: int, family: str) -> bool:
    """Whether K_n of `family` is positive definite at the Gauss state `g`."""
    lay = layout(m, n, family)
    K, _ = harmonic_system(m, g, pressure, lay)
    return banded.is_positive_definite(K, lay.bandwidth)


def harmonic_stability(m: Membrane, x, pressure: float, voltage: float, harmonics=None):
    """`HarmonicStability` of the state `x` of `m` at loads P = `pressure`, φ = `voltage`.

    `harmonics`: the harmonic numbers (`harmonic_numbers`); default 0 … 8.  The r–z
    stiffness at n = 0 is `m`'s own tangent (the same matrix, up to the dof order).
    """
    ns = harmonic_numbers(range(DEFAULT_HARMONICS + 1) if harmonics is None else harmonics)
    g = m.gauss_state(np.asarray(x, float), voltage)
    positive = {
        (n, fam): stiffness_positive(m, g, pressure, n, fam) for n in ns for fam in families(n)
    }
    unstable = tuple(n for n in ns if not all(positive[n, f] for f in families(n)))
    return HarmonicStability(
        ns, unstable, positive.get((0, RZ), True), positive.get((0, TORSION), True)
    )
