"""Materials: a material is its free energy.

A `Material` evaluates, at arrays of points (λ1, λ2) and a normalised voltage
φ, the Legendre-transformed free energy Ŵ = W − Ẽ D̃ (docs/model.md) and its
derivatives.  From them follow the equations of state (eqs 5–9):

* nominal stresses s1 = ∂Ŵ/∂λ1, s2 = ∂Ŵ/∂λ2 (eqs 7–8, 15–16);
* nominal field Ẽ = Φ/H, i.e. φ in normalised form (eq 13);
* nominal displacement D̃ = −∂Ŵ/∂Ẽ (eq 17 inverted);
* tangent moduli ∂²Ŵ/∂λα∂λβ.

All quantities are normalised: energies and stresses by μ, fields by
√(μ/ε), displacements by √(με), with ε the material's reference permittivity.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import InadmissibleStateError
from .point import PointKernel


def first_invariant(l1, l2):
    """I1 = λ1² + λ2² + λ1⁻²λ2⁻² of the incompressible membrane (eqs 1–2, λ3 = 1/(λ1λ2))."""
    l1 = np.asarray(l1, dtype=float)
    l2 = np.asarray(l2, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return l1 * l1 + l2 * l2 + 1.0 / (l1 * l1 * l2 * l2)


def equibiaxial_stretch(i1: float) -> float:
    """The equibiaxial stretch λ ≥ 1 at which I1(λ, λ) = 2λ² + λ⁻⁴ equals `i1` (≥ 3)."""
    # t = λ²: 2t³ − I1 t² + 1 = 0; the largest real root is the branch t ≥ 1
    roots = np.roots([2.0, -float(i1), 0.0, 1.0])
    real = roots[np.abs(roots.imag) < 1e-9 * max(1.0, float(i1))].real
    return float(np.sqrt(real.max()))


@dataclass(frozen=True)
class Limit:
    """An upper bound of the admissible domain: ``value(λ1, λ2) < bound``.

    Attributes
    ----------
    quantity : str
        The bounded quantity's symbol, e.g. ``"I1 − 3"``.
    parameter : str
        The material parameter that bounds it, e.g. ``"jm"``.
    bound : float
        Its value (dimensionless).
    value : callable
        ``value(l1, l2)``: the quantity at arrays of stretches (NaN-safe numpy).
    meaning : str
        What the limit is, in words (e.g. ``"the Gent lock"``).
    equibiaxial : float
        The equibiaxial stretch λ1 = λ2 at the limit, e.g. the largest
        admissible flat prestretch.
    """

    quantity: str
    parameter: str
    bound: float
    value: Callable = field(repr=False)
    meaning: str = ""
    equibiaxial: float = np.inf

    def describe(self) -> str:
        """One phrase: the limit, its meaning and the equibiaxial stretch at it."""
        text = f"{self.quantity} < {self.parameter} = {self.bound:g}"
        extra = [self.meaning] if self.meaning else []
        if np.isfinite(self.equibiaxial):
            extra.append(f"an equibiaxial stretch below {self.equibiaxial:.4g}")
        return text + (f" ({'; '.join(extra)})" if extra else "")


@dataclass(frozen=True)
class StateOfPoints:
    """Ŵ and its derivatives at points (all dimensionless, units of μ).

    Attributes
    ----------
    W : Legendre-transformed energy Ŵ per reference volume.
    s1, s2 : nominal stresses ∂Ŵ/∂λ1, ∂Ŵ/∂λ2 (eqs 15–16).
    c11, c12, c22 : tangent moduli ∂²Ŵ/∂λα∂λβ.
    """

    W: np.ndarray
    s1: np.ndarray
    s2: np.ndarray
    c11: np.ndarray
    c12: np.ndarray
    c22: np.ndarray


@dataclass(frozen=True, eq=False)
class Material:
    """An incompressible dielectric elastomer, given by its free energy.

    Use the constructors `neo_hookean`, `gent`, `arruda_boyce`,
    `mooney_rivlin`, `Material.from_expression` or `material_by_name`.

    Parameters
    ----------
    name : str
        Human-readable name, e.g. ``"neo-hookean"``.
    params : dict
        The model parameters (dimensionless), for display and serialisation.
    kernel : PointKernel
        The compiled point kernel (`materials.point`): Ŵ and its first and second
        derivatives at a point (λ1, λ2; φ), which every compiled loop calls.
    displacement_fn : callable
        ``displacement_fn(l1, l2, phi)`` gives D̃ = −∂Ŵ/∂φ.
    limit : Limit, optional
        The bound of the admissible domain beyond λ1, λ2 > 0 (e.g. the Gent
        lock), or None.
    expression : str, optional
        The formula of a material made by `from_expression`.
    factory : callable
        Builds the material again from its parameters (for pickling):
        ``factory(**params)``, or ``factory(expression, **params)`` for a formula.

    Notes
    -----
    The admissible domain (`domain`, `admissible`, `check_admissible`) is the
    set of states where the energy is defined: λ1, λ2 > 0 and finite, below
    the material's `limit` if it has one, and Ŵ with its first and second
    derivatives finite and real.  The compiled kernels mark every other
    point with Ŵ = inf and NaN derivatives.
    """

    name: str
    params: dict
    kernel: PointKernel = field(repr=False)
    displacement_fn: Callable = field(repr=False)
    limit: Limit | None = field(default=None, repr=False)
    expression: str | None = None
    factory: Callable | None = field(default=None, repr=False)

    # -- the admissible domain ---------------------------------------------------
    @property
    def domain(self) -> str:
        """The admissible domain in words, e.g. ``"λ1, λ2 > 0 and I1 − 3 < jm = 3 (…)"``."""
        text = "λ1, λ2 > 0"
        if self.limit is not None:
            text += " and " + self.limit.describe()
        return text + ", with a finite real energy"

    def admissible_points(self, hat: np.ndarray) -> np.ndarray:
        """Admissibility of the points whose `evaluate_raw` output is `hat` (n × 6).

        The test of `admissible` without evaluating the energy again: the
        kernels mark every point outside the domain (λ ≤ 0 or not finite,
        beyond the `limit`, a non-finite result) with Ŵ = inf and NaN
        derivatives, so a point is admissible when its row of `hat` is finite.
        """
        return np.isfinite(hat).all(axis=1)

    def admissible(self, l1, l2, phi: float = 0.0) -> np.ndarray:
        """True where (λ1, λ2; φ) lies inside the material's admissible `domain`.

        Returns a bool array of the broadcast shape of `l1` and `l2`.
        """
        a, b = np.broadcast_arrays(np.asarray(l1, float), np.asarray(l2, float))
        with np.errstate(all="ignore"):
            hat = self.evaluate_raw(a, b, phi)
        return self.admissible_points(hat).reshape(a.shape)

    def check_admissible(self, l1, l2, phi: float = 0.0, where: str = "the state") -> None:
        """Raise `InadmissibleStateError` if any point lies outside the `domain`.

        Parameters
        ----------
        l1, l2 : array_like
            Principal stretches λ1 (meridional), λ2 (circumferential).
        phi : float
            Normalised nominal field φ = Φ/(H√(μ/ε)) (eq 13).
        where : str
            Which state this is, for the message: ``"the prestretch"``,
            ``"the equilibrium"``, ``"time step 12 (t = 0.3)"``, ``"the orbit"``.

        The one-line message names the material, the limit and the worst point,
        e.g. ``gent: I1 − 3 = 15 exceeds jm = 3 at the prestretch (…)``.
        """
        a, b = np.broadcast_arrays(np.asarray(l1, float), np.asarray(l2, float))
        a, b = a.ravel(), b.ravel()
        with np.errstate(all="ignore"):
            hat = self.evaluate_raw(a, b, phi)
        ok = self.admissible_points(hat)
        if not np.all(ok):
            raise InadmissibleStateError(
                self._violation(a, b, float(phi), ok, where), material=self.name, where=where
            )

    def limit_ratio(self, l1, l2) -> float:
        """max over the points of `limit.value`/`limit.bound`: 1 at the edge of the domain.

        0 for a material without a `limit`; non-finite points are ignored.
        """
        if self.limit is None:
            return 0.0
        with np.errstate(all="ignore"):
            v = np.asarray(self.limit.value(np.asarray(l1, float), np.asarray(l2, float)))
        v = v[np.isfinite(v)]
        return float(v.max() / self.limit.bound) if v.size else 0.0

    def limit_stall_error(
        self, l1, l2, where: str, tolerance: float = 1e-2
    ) -> InadmissibleStateError | None:
        """The error for a solver that stalls at the edge of the domain, or None if not there.

        When the last state reached has `limit_ratio` ≥ 1 − `tolerance`, the load
        cannot be carried further inside the domain (e.g. the truncated
        Arruda–Boyce series stays finite at the locking stretch); the message
        names the limit and `where` (e.g. ``"load fraction 0.59 of P = 2"``).
        """
        ratio = self.limit_ratio(l1, l2)
        if self.limit is None or ratio < 1.0 - tolerance:
            return None
        lim = self.limit
        ends = [lim.meaning] if lim.meaning else []
        if np.isfinite(lim.equibiaxial):
            ends.append(f"an equibiaxial stretch of {lim.equibiaxial:.4g}")
        return InadmissibleStateError(
            f"{self.name}: {lim.quantity} reaches {100 * ratio:.2f}% of {lim.parameter} = "
            f"{lim.bound:g} "
            f"at {where}, and the load cannot be carried further inside the material's domain"
            + (f" ({', '.join(ends)})" if ends else ""),
            material=self.name,
            where=where,
        )

    def _violation(self, a, b, phi, ok, where) -> str:
        """The one-line message for the worst inadmissible point."""
        bad = ~ok
        with np.errstate(all="ignore"):
            geometric = ~(np.isfinite(a) & np.isfinite(b) & (a > 0) & (b > 0))
        if np.any(geometric):
            k = int(np.flatnonzero(geometric)[0])
            return (
                f"{self.name}: the stretches λ1 = {a[k]:.6g}, λ2 = {b[k]:.6g} at {where} "
                "are not positive and finite (a folded or torn membrane); "
                f"the material's domain is {self.domain}"
            )
        lim = self.limit
        if lim is not None:
            with np.errstate(invalid="ignore"):
                v = lim.value(a, b)
            over = bad & ~(v < lim.bound * (1 - 1e-12))  # the kernel's test, to round-off
            if np.any(over):
                k = int(np.flatnonzero(over)[np.argmax(v[over])])
                ends = [lim.meaning] if lim.meaning else []
                if np.isfinite(lim.equibiaxial):
                    ends.append(f"an equibiaxial stretch of {lim.equibiaxial:.4g}")
                return (
                    f"{self.name}: {lim.quantity} = {v[k]:.6g} exceeds {lim.parameter} = "
                    f"{lim.bound:g} at {where} (λ1 = {a[k]:.6g}, λ2 = {b[k]:.6g})"
                    + (f"; the domain ends at {', '.join(ends)}" if ends else "")
                )
        k = int(np.flatnonzero(bad)[0])
        return (
            f"{self.name}: the energy or its derivatives are not finite and real at {where} "
            f"(λ1 = {a[k]:.6g}, λ2 = {b[k]:.6g}, φ = {phi:.6g}); "
            f"the material's domain is {self.domain}"
        )

    # -- the protocol ---------------------------------------------------------
    def evaluate_raw(self, l1: np.ndarray, l2: np.ndarray, phi: float) -> np.ndarray:
        """(n × 6) array of Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22 at the points."""
        return self.kernel.evaluate_raw(l1, l2, phi)

    def evaluate(self, l1, l2, phi: float = 0.0) -> StateOfPoints:
        """Ŵ, nominal stresses and tangent moduli at arrays of stretches."""
        shape = np.shape(np.broadcast_arrays(l1, l2)[0])
        a, b = (np.broadcast_to(x, shape) for x in (l1, l2))
        out = self.evaluate_raw(a, b, phi)
        cols = [out[:, j].reshape(shape) for j in range(6)]
        return StateOfPoints(*cols)

    def energy(self, l1, l2, phi: float = 0.0) -> np.ndarray:
        """Ŵ(λ1, λ2; φ) per reference volume, units of μ (eq 14 transformed)."""
        return self.evaluate(l1, l2, phi).W

    def nominal_stresses(self, l1, l2, phi: float = 0.0):
        """(s1, s2) = (∂Ŵ/∂λ1, ∂Ŵ/∂λ2), units of μ (eqs 7–8, 15–16)."""
        s = self.evaluate(l1, l2, phi)
        return s.s1, s.s2

    def true_stresses(self, l1, l2, phi: float = 0.0):
        """(σ1, σ2) = (λ1 s1, λ2 s2), units of μ (eqs 18–19)."""
        s1, s2 = self.nominal_stresses(l1, l2, phi)
        return np.asarray(l1) * s1, np.asarray(l2) * s2

    def moduli(self, l1, l2, phi: float = 0.0):
        """Tangent moduli (∂²Ŵ/∂λ1², ∂²Ŵ/∂λ1∂λ2, ∂²Ŵ/∂λ2²), units of μ."""
        s = self.evaluate(l1, l2, phi)
        return s.c11, s.c12, s.c22

    @staticmethod
    def nominal_field(phi: float) -> float:
        """Nominal field Ẽ = Φ/H, normalised by √(μ/ε): equal to φ (eq 13)."""
        return float(phi)

    def nominal_displacement(self, l1, l2, phi: float = 0.0) -> np.ndarray:
        """Nominal displacement D̃ = −∂Ŵ/∂Ẽ, normalised by √(με) (eq 17)."""
        a, b = np.broadcast_arrays(np.asarray(l1, float), np.asarray(l2, float))
        return self.displacement_fn(a, b, float(phi))

    @staticmethod
    def true_field(l1, l2, phi: float) -> np.ndarray:
        """True field E = λ1λ2 Ẽ, normalised by √(μ/ε) (§2)."""
        return np.asarray(l1) * np.asarray(l2) * phi

    # -- constructors -----------------------------------------------------------
    @staticmethod
    def from_expression(expression: str, **params: float) -> Material:
        """A material from a formula for its elastic free energy.

        Parameters
        ----------
        expression : str
            W(l1, l2) per reference volume in units of the reference shear
            modulus μ, e.g. ``"(l1**2+l2**2+l1**-2*l2**-2-3)/2"`` or
            ``"-jm/2*log(1-(I1-3)/jm)"``.  It may use l1, l2, phi, the
            invariants I1, I2 and l3 = 1/(l1 l2) (eqs 1–2), pi, numbers,
            + - * / ** and the functions of `expression.FUNCTIONS`; nothing
            else (the text is parsed under a whitelist, never evaluated).
            If it uses ``phi`` (the normalised nominal field) it is taken as
            the whole Legendre-transformed energy Ŵ; otherwise the ideal
            dielectric term −½φ²λ1²λ2² is added (eq 14).
        **params : float
            Values (finite numbers) of the other names in the expression.

        Notes
        -----
        Derivatives are taken symbolically and compiled once (numba); the
        compiled code is cached on disk keyed by the formula.  The energy and
        its derivatives must be finite and real at the unloaded state
        λ1 = λ2 = 1; the material's domain is where they are (`domain`).
        """
        from .codegen import compile_formula

        kernel, values, displacement = compile_formula(expression, params)
        return Material(
            "expression",
            values,
            kernel,
            displacement,
            expression=expression,
            factory=Material.from_expression,
        )

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v:g}" for k, v in self.params.items())
        return f"Material({self.name}{', ' if args else ''}{args})"

    # -- identity and pickling -----------------------------------------------------
    @property
    def key(self) -> tuple:
        """What defines this material: its name, its formula (if any) and its parameters.

        Two materials with equal keys have the same energy; `==` and `hash` use it.  A
        material pickles as its `factory`, formula and parameters (its compiled kernels are
        rebuilt, from numba's disk cache, in the process that unpickles it), so a
        `MembraneSpec` can be sent to worker processes.
        """
        return (self.name, self.expression, tuple(sorted(self.params.items())))

    def __eq__(self, other) -> bool:
        return isinstance(other, Material) and self.key == other.key

    def __hash__(self) -> int:
        return hash(self.key)

    def __reduce__(self):
        if self.factory is None:
            raise TypeError(f"{self!r} has no factory to rebuild it from, so it cannot pickle")
        return (_rebuild, (self.factory, self.expression, self.params))


def _rebuild(factory: Callable, expression: str | None, params: dict) -> Material:
    """The material `factory` builds from `params` (and the formula `expression`): pickle."""
    if expression is not None:
        return factory(expression, **params)
    return factory(**params)
