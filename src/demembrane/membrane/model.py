"""The discretised axisymmetric membrane: energy, forces, tangent and mass.

State vector x holds the free nodal values, interleaved by node:
z(0), r(R₁), z(R₁), …, r(R_{n−2}), z(R_{n−2}).  The boundary conditions
r(0) = 0, r(1) = λ0 and z(1) = 0 are built in (docs/model.md); z'(0) = 0
holds naturally.  All quantities are normalised: lengths by A, energy by
2πμHA², pressure P = pA/(μH), voltage φ = Φ/(H√(μ/ε)).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..errors import InputError, NumericalError, check_finite
from ..materials import Material, neo_hookean
from ..materials.point import compiled_kernels
from . import assembly
from .mesh import Mesh

#: Default discretisation: 10 elements of order 6 (117 unknowns).  It gives
#: ω1…ω7 of the paper's §4 case to better than 1e-7 relative of the converged
#: values (benchmarks/core_accuracy_speed.py).
DEFAULT_ELEMENTS = 10
DEFAULT_ORDER = 6

#: Largest accepted ring prestretch λ0 (dimensionless).
MAX_PRESTRETCH = 1e3
#: Largest accepted electrode mass mₑ (per area, over ρH).
MAX_ELECTRODE_MASS = 1e6
#: Largest accepted mesh, in nodes (elements·order + 1): keeps memory and time sane.
MAX_NODES = 20001


def _real(name: str, value) -> float:
    """`value` as a finite float; bools and non-numbers are refused, naming `name`."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
        raise InputError(f"{name} must be a number, got {value!r}")
    return check_finite(name, value)


def _integer(name: str, value, lo: int, hi: int) -> int:
    """`value` as an int in [lo, hi]; bools, floats and strings are refused, naming `name`."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name} must be an integer from {lo} to {hi}, got {value!r}")
    if not lo <= value <= hi:
        raise InputError(f"{name} must be an integer from {lo} to {hi}, got {value}")
    return int(value)


def _check_prestretch(value) -> float:
    """λ0 in [1, MAX_PRESTRETCH] (ring radius over undeformed radius)."""
    lam = _real("prestretch", value)
    if not 1.0 <= lam <= MAX_PRESTRETCH:
        raise InputError(
            f"prestretch must be in [1, {MAX_PRESTRETCH:g}] "
            f"(ring radius/undeformed radius), got {lam:g}"
        )
    return lam


@dataclass(frozen=True, eq=False)
class GaussState:
    """Kinematics and material response at the Gauss points.

    Attributes
    ----------
    rq, a, b : r, ∂r/∂R and ∂z/∂R at the points (elements × points), units A.
    l1, l2 : stretches λ1 = √(r'² + z'²), λ2 = r/R (eqs 1–2).
    hat : (Ŵ, Ŵ1, Ŵ2, Ŵ11, Ŵ12, Ŵ22) per point (n × 6), units μ.
    admissible : per point, inside the material's domain (`Material.admissible`);
        None for a state built without a material (all finite `hat` then).
    """

    rq: np.ndarray
    a: np.ndarray
    b: np.ndarray
    l1: np.ndarray
    l2: np.ndarray
    hat: np.ndarray
    admissible: np.ndarray | None = None

    @property
    def valid(self) -> bool:
        """True when every point is inside the material's admissible domain."""
        if self.admissible is not None:
            return bool(np.all(self.admissible))
        return bool(np.all(np.isfinite(self.hat)))


@dataclass(frozen=True, eq=False)
class Membrane:
    """A prestretched membrane on a rigid ring, discretised by finite elements.

    Parameters
    ----------
    prestretch : float
        λ0 = a/A, ring radius over undeformed radius (dimensionless, in
        [1, 1e3]).  The flat prestretched state λ1 = λ2 = λ0 must lie in the
        material's admissible domain (`Material.domain`), or
        `InadmissibleStateError` is raised.
    material : Material
        The free energy; neo-Hookean ideal dielectric by default (eq 14).
    electrode_mass : float
        mₑ, electrode mass per area over ρH (dimensionless, in [0, 1e6]); the
        kinetic energy is ½(1 + mₑ)∫(ṙ² + ż²) R dR.
    elements, order : int
        The mesh: number of elements (≥ 1) and their polynomial order (1 to
        12), with 3 to 20001 nodes (elements·order + 1).
    quadrature : int
        Gauss points per element (0: order + 3, see `Mesh`; at most 32).

    Invalid arguments raise `InputError` naming the parameter.
    """

    prestretch: float
    material: Material = field(default_factory=neo_hookean)
    electrode_mass: float = 0.0
    elements: int = DEFAULT_ELEMENTS
    order: int = DEFAULT_ORDER
    quadrature: int = 0
    mesh: Mesh = field(init=False, repr=False)
    dof_r: np.ndarray = field(init=False, repr=False)
    dof_z: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.material, Material):
            raise InputError(
                f"material must be a Material (e.g. demembrane.gent(97.2) or "
                f"demembrane.material_by_name('gent:jm=97.2')), got {self.material!r}"
            )
        lam = _check_prestretch(self.prestretch)
        me = _real("electrode_mass", self.electrode_mass)
        if not 0 <= me <= MAX_ELECTRODE_MASS:
            raise InputError(
                f"electrode_mass must be in [0, {MAX_ELECTRODE_MASS:g}] "
                f"(ratio to membrane mass), got {me:g}"
            )
        elements = _integer("elements", self.elements, 1, MAX_NODES - 1)
        order = _integer("order", self.order, 1, 12)
        if not 3 <= elements * order + 1 <= MAX_NODES:
            raise InputError(
                f"elements·order + 1 (the number of nodes) must be from 3 (one free interior "
                f"node) to {MAX_NODES}, got elements = {elements}, order = {order}"
            )
        quadrature = _integer("quadrature", self.quadrature, 0, 32)
        object.__setattr__(self, "prestretch", lam)
        object.__setattr__(self, "electrode_mass", me)
        object.__setattr__(self, "elements", elements)
        object.__setattr__(self, "order", order)
        mesh = Mesh(elements, order, quadrature)
        nn = mesh.n_nodes
        dof_r = np.full(nn, -1, np.int64)
        dof_z = np.full(nn, -1, np.int64)
        dof_z[0] = 0
        dof_r[1 : nn - 1] = 2 * np.arange(1, nn - 1) - 1
        dof_z[1 : nn - 1] = 2 * np.arange(1, nn - 1)
        object.__setattr__(self, "mesh", mesh)
        object.__setattr__(self, "dof_r", dof_r)
        object.__setattr__(self, "dof_z", dof_z)
        self._check_prestretch_admissible()

    def _check_prestretch_admissible(self) -> None:
        """The flat prestretched state λ1 = λ2 = λ0, φ = 0 must lie in the material's domain."""
        self.material.check_admissible(
            [self.prestretch],
            [self.prestretch],
            0.0,
            where=f"the prestretch λ0 = {self.prestretch:g}",
        )

    def with_prestretch(self, prestretch: float) -> Membrane:
        """The same membrane and mesh on a ring of another prestretch (cheap copy)."""
        lam = _check_prestretch(prestretch)
        new = object.__new__(Membrane)
        new.__dict__.update(self.__dict__)
        object.__setattr__(new, "prestretch", lam)
        new._check_prestretch_admissible()
        return new

    def check_admissible(self, x: np.ndarray, phi: float, where: str = "the state") -> None:
        """Raise `InadmissibleStateError` if a Gauss point of state `x` is outside the domain.

        Parameters
        ----------
        x : ndarray
            State vector (nodal r, z; see the module docstring), units A.
        phi : float
            Normalised voltage φ = Φ/(H√(μ/ε)) (eq 13).
        where : str
            Which state this is, for the one-line message: ``"the equilibrium"``,
            ``"time step 12 (t = 0.3)"``, ``"the orbit"``, …

        The stretches λ1, λ2 (eqs 1–2) at every Gauss point must satisfy
        `Material.admissible` (λ > 0, below the material's limit such as the
        Gent lock I1 − 3 < Jm, finite Ŵ and derivatives).  The message names
        the material, the limit and `where`; the error is an `InputError`.
        A state with NaN or infinite coordinates raises `NumericalError`.
        """
        x = np.asarray(x, dtype=float)
        if x.shape != (self.n_dof,):
            raise InputError(f"state vector must have {self.n_dof} entries, got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise NumericalError(f"{where} has non-finite coordinates (NaN or inf)")
        g = self.gauss_state(x, phi)
        if not g.valid:
            self.material.check_admissible(g.l1, g.l2, phi, where=where)

    def limit_stall_error(self, x: np.ndarray, where: str, tolerance: float = 1e-2):
        """`Material.limit_stall_error` at the Gauss points of state `x` (or None).

        For a solver that stalls: if `x`, the last state reached, lies within
        `tolerance` (relative) of the material's limit (the Gent lock, the
        Arruda–Boyce locking stretch), the `InadmissibleStateError` to raise
        instead of a numerical failure; None otherwise.
        """
        g = self.gauss_state(np.asarray(x, dtype=float), 0.0)
        return self.material.limit_stall_error(g.l1, g.l2, where, tolerance)

    # -- sizes -------------------------------------------------------------------
    @property
    def n_dof(self) -> int:
        """Number of unknowns, 2·nodes − 3."""
        return 2 * self.mesh.n_nodes - 3

    @property
    def bandwidth(self) -> int:
        """Number of sub-(= super-)diagonals of K and M, 2p + 1."""
        return 2 * self.order + 1

    # -- state vector <-> nodal fields --------------------------------------------
    def fields(self, x: np.ndarray):
        """Nodal r and z (with the boundary values) from the state vector."""
        nn = self.mesh.n_nodes
        r = np.empty(nn)
        z = np.empty(nn)
        r[0] = 0.0
        r[-1] = self.prestretch
        z[-1] = 0.0
        z[0] = x[0]
        r[1:-1] = x[1::2]
        z[1:-1] = x[2::2]
        return r, z

    def pack(self, r: np.ndarray, z: np.ndarray) -> np.ndarray:
        """State vector from nodal fields (boundary values are dropped)."""
        x = np.empty(self.n_dof)
        x[0] = z[0]
        x[1::2] = r[1:-1]
        x[2::2] = z[1:-1]
        return x

    def flat_state(self) -> np.ndarray:
        """The flat prestretched state r = λ0 R, z = 0."""
        R = self.mesh.nodes
        return self.pack(self.prestretch * R, np.zeros_like(R))

    def cap_state(self, apex: float) -> np.ndarray:
        """A spherical-cap-like guess z = apex·(1 − R²), r = λ0 R."""
        R = self.mesh.nodes
        return self.pack(self.prestretch * R, apex * (1 - R**2))

    # -- energy and its derivatives -------------------------------------------------
    # Compiled (`kernels`, numba) or vectorised (`assembly`, NumPy) by `compiled_kernels`.
    @cached_property
    def scatter(self) -> assembly.BandScatter:
        """Where the element entries of (r, z) go in the residual and the band matrices."""
        dof = np.stack([self.dof_r, self.dof_z], axis=1)
        return assembly.scatter(dof, np.ones(dof.shape), self.mesh.conn, self.n_dof, self.bandwidth)

    def gauss_state(self, x: np.ndarray, phi: float) -> GaussState:
        """Stretches and Ŵ derivatives at every Gauss point."""
        m = self.mesh
        r, z = self.fields(x)
        if compiled_kernels():
            from . import kernels

            rq, a, b, l1, l2 = kernels.gauss_state(r, z, m.Rq, m.Nq, m.dNq, m.order)
        else:
            rq, a, b, l1, l2 = assembly.gauss_state(r, z, m.Rq, m.Nq, m.dNq, m.conn)
        hat = self.material.evaluate_raw(l1, l2, phi)
        ok = self.material.admissible_points(hat)
        return GaussState(rq, a, b, l1, l2, hat, ok)

    def energy(self, x: np.ndarray, pressure: float, phi: float) -> float:
        """Potential energy Π (units 2πμHA²); inf for an inadmissible state."""
        g = self.gauss_state(x, phi)
        if not g.valid:
            return np.inf
        if not compiled_kernels():
            return assembly.energy(g.hat, g.rq, g.b, self.mesh.Rq, self.mesh.wq, pressure)
        from . import kernels

        return kernels.energy(g.hat, g.rq, g.b, self.mesh.Rq, self.mesh.wq, pressure)

    def _assemble(self, g: GaussState, pressure: float, tangent: bool):
        m = self.mesh
        if not compiled_kernels():
            args = (g.hat, g.rq, g.a, g.b, g.l1, m.Rq, m.wq, m.Nq, m.dNq, pressure)
            return assembly.assemble(*args, self.scatter, tangent)
        from . import kernels

        res = np.empty(self.n_dof)
        u = self.bandwidth
        band = np.empty((2 * u + 1, self.n_dof) if tangent else (1, 1))
        kernels.assemble(
            g.hat,
            g.rq,
            g.a,
            g.b,
            g.l1,
            m.Rq,
            m.wq,
            m.Nq,
            m.dNq,
            m.order,
            pressure,
            self.dof_r,
            self.dof_z,
            res,
            band,
            u,
            tangent,
        )
        return res, band

    def residual(self, x: np.ndarray, pressure: float, phi: float) -> np.ndarray:
        """∂Π/∂x; all NaN for an inadmissible state."""
        g = self.gauss_state(x, phi)
        if not g.valid:
            return np.full(self.n_dof, np.nan)
        return self._assemble(g, pressure, False)[0]

    def residual_and_tangent(self, x: np.ndarray, pressure: float, phi: float):
        """(∂Π/∂x, ∂²Π/∂x² in band form); the tangent is symmetric."""
        g = self.gauss_state(x, phi)
        if not g.valid:
            u = self.bandwidth
            return np.full(self.n_dof, np.nan), np.full((2 * u + 1, self.n_dof), np.nan)
        return self._assemble(g, pressure, True)

    def dresidual_dpressure(self, x: np.ndarray) -> np.ndarray:
        """∂(∂Π/∂x)/∂P: the pressure part of the residual is linear in P."""
        g = self.gauss_state(x, 0.0)
        zero = GaussState(g.rq, g.a, g.b, g.l1, g.l2, np.zeros_like(g.hat))
        return self._assemble(zero, 1.0, False)[0]

    def mass(self) -> np.ndarray:
        """Consistent mass matrix in band form (units ρHA³·2π)."""
        m = self.mesh
        if not compiled_kernels():
            return assembly.assemble_mass(m.Rq, m.wq, m.Nq, self.scatter, 1.0 + self.electrode_mass)
        from . import kernels

        u = self.bandwidth
        band = np.empty((2 * u + 1, self.n_dof))
        kernels.assemble_mass(
            m.Rq, m.wq, m.Nq, m.order, self.dof_r, self.dof_z, band, u, 1.0 + self.electrode_mass
        )
        return band

    # -- derived quantities ----------------------------------------------------------
    def volume(self, x: np.ndarray) -> float:
        """Enclosed volume v = −π ∫ r² z' dR (eq 3), units A³."""
        g = self.gauss_state(x, 0.0)
        return float(-np.pi * np.sum(self.mesh.wq * g.rq**2 * g.b))

    def apex_height(self, x: np.ndarray) -> float:
        """Height of the centre z(0) above the ring, units A."""
        return float(x[0])

    def nodal_gradients(self, x: np.ndarray):
        """(r', z') of a state vector at the nodes."""
        return self.nodal_derivatives(*self.fields(x))

    def nodal_derivatives(self, r: np.ndarray, z: np.ndarray):
        """(∂r/∂R, ∂z/∂R) of nodal fields, averaged over elements sharing a node."""
        return self.mesh.nodal_derivative(r), self.mesh.nodal_derivative(z)

    def nodal_stretches(self, x: np.ndarray):
        """(λ1, λ2) at the nodes; at R = 0, λ2 = r'(0) (the limit of r/R)."""
        r, _ = self.fields(x)
        dr, dz = self.nodal_gradients(x)
        l1 = np.sqrt(dr**2 + dz**2)
        R = self.mesh.nodes
        l2 = np.empty_like(r)
        l2[1:] = r[1:] / R[1:]
        l2[0] = dr[0]
        return l1, l2


def check_loads(pressure: float, phi: float) -> tuple[float, float]:
    """Validate normalised loads: finite, pressure ≥ 0 and voltage ≥ 0."""
    P = check_finite("pressure", pressure)
    f = check_finite("voltage", phi)
    if P < 0:
        raise InputError(f"pressure must be ≥ 0 (normalised pA/(μH)), got {P:g}")
    if f < 0:
        raise InputError(f"voltage must be ≥ 0 (normalised Φ/(H√(μ/ε))), got {f:g}")
    return P, f
