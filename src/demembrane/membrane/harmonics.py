"""The linearised membrane in Fourier harmonics: stiffness and mass of each harmonic n.

A perturbation of the axisymmetric equilibrium with n nodal diameters,
δx = (u_r cos nΘ, u_θ sin nΘ, u_z cos nΘ) in (e_r, e_θ, e_z), has the stiffness K_n (the
second variation of the full membrane energy Π, pressure load included) and the
consistent mass M_n assembled by `harmonic_kernels.assemble_harmonic` (compiled) or
`assembly.assemble_harmonic` (NumPy, in `vectorised_kernels`) on the same p-FEM mesh in
R.  The other parity (−u_r sin, u_θ cos, −u_z sin) gives the same K_n and M_n for n ≥ 1,
so those modes come in degenerate pairs; at n = 0 the two parities separate into
the paper's r–z problem (`family="rz"`, exactly the tangent and mass of `Membrane`) and
the torsional one, u_θ alone (`family="torsion"`).

Regularity at the centre R = 0 (the fields of a smooth Cartesian displacement): n = 0,
u_r = u_θ = 0 (u_z free); n = 1, u_z = 0 and u_θ = −u_r (an in-plane translation);
n ≥ 2, u_r = u_θ = u_z = 0.  The rim R = 1 is fixed.  Units: K_n in 2πμHA (per unit
amplitude²), M_n in 2πρHA³, so K x̂ = ω² M x̂ gives ω in √(μ/ρ)/A.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..materials.point import compiled_kernels
from . import assembly
from .model import GaussState, Membrane

#: The three families of harmonic perturbations.
RZ = "rz"
TORSION = "torsion"
FULL = "full"
#: Fields of a perturbation, in the order of the dof layout.
FIELDS = ("u_r", "u_theta", "u_z")
#: The largest harmonic number accepted.
MAX_HARMONIC = 200


@dataclass(frozen=True, eq=False)
class HarmonicLayout:
    """Where the free nodal values of one harmonic family sit in its vector.

    Attributes
    ----------
    n : harmonic number (nodal diameters).
    family : `RZ`, `TORSION` (both n = 0) or `FULL` (n ≥ 1).
    dof : (nodes × 3) int array, the index of u_r, u_θ, u_z at each node, −1 if fixed.
    sign : (nodes × 3) float array, ±1 multiplying that field's shape function.
    n_dof, bandwidth : size and number of sub-diagonals of K_n and M_n.
    """

    n: int
    family: str
    dof: np.ndarray
    sign: np.ndarray
    n_dof: int
    bandwidth: int

    def nodal(self, v: np.ndarray) -> np.ndarray:
        """Nodal u_r, u_θ, u_z (zero where fixed) of a vector in this layout, (3 × nodes);
        of the columns of a matrix (n_dof × k), (k × 3 × nodes)."""
        v = np.asarray(v, float)
        cols = v.reshape(len(v), -1)
        fixed = (self.dof < 0)[..., None]
        out = np.where(fixed, 0.0, cols[np.maximum(self.dof, 0)]) * self.sign[..., None]
        out = np.moveaxis(out, 2, 0).transpose(0, 2, 1)  # (k, 3, nodes)
        return out[0].copy() if v.ndim == 1 else np.ascontiguousarray(out)


def families(n: int) -> tuple[str, ...]:
    """The families of harmonic `n`: (rz, torsion) at n = 0, (full,) otherwise."""
    return (RZ, TORSION) if n == 0 else (FULL,)


def layout(membrane: Membrane, n: int, family: str) -> HarmonicLayout:
    """The dof layout of harmonic `n`, `family` on `membrane`'s mesh."""
    if family not in (RZ, TORSION, FULL) or (family == FULL) != (n >= 1):
        raise InputError(f"harmonic family {family!r} does not go with n = {n}")
    nn = membrane.mesh.n_nodes
    free = np.ones((nn, 3), bool)
    free[-1] = False  # the rim is fixed
    if family == RZ:
        free[:, 1] = False
        free[0, 0] = False
    elif family == TORSION:
        free[:, 0] = False
        free[:, 2] = False
        free[0, 1] = False
    elif n == 1:
        free[0, 1:] = False  # u_θ(0) = −u_r(0) shares u_r's dof; u_z(0) = 0
    else:
        free[0] = False
    dof = np.full((nn, 3), -1, np.int64)
    dof[free] = np.arange(int(free.sum()))
    sign = np.ones((nn, 3))
    if family == FULL and n == 1:
        dof[0, 1] = dof[0, 0]
        sign[0, 1] = -1.0
    conn = membrane.mesh.conn
    per_element = dof[conn].reshape(len(conn), -1)
    used = np.where(per_element >= 0, per_element, np.nan)
    u = int(np.nanmax(np.nanmax(used, axis=1) - np.nanmin(used, axis=1)))
    return HarmonicLayout(int(n), family, dof, sign, int(free.sum()), max(u, 0))


def harmonic_system(membrane: Membrane, g: GaussState, pressure: float, lay: HarmonicLayout):
    """(K_n, M_n) in band form (`lay.bandwidth` sub-diagonals) about the Gauss state `g`.

    `g` is `Membrane.gauss_state(x, φ)` of the equilibrium (its Ŵ derivatives carry φ);
    `pressure` is P = pA/(μH).
    """
    m = membrane.mesh
    u = lay.bandwidth
    if not compiled_kernels():
        sc = assembly.scatter(lay.dof, lay.sign, m.conn, lay.n_dof, u)
        args = (g.hat, g.rq, g.a, g.b, g.l1, g.l2, m.Rq, m.wq, m.Nq, m.dNq, float(pressure))
        mf = 1.0 + membrane.electrode_mass
        return assembly.assemble_harmonic(float(lay.n), *args, sc, mf)
    from . import harmonic_kernels

    K = np.empty((2 * u + 1, lay.n_dof))
    M = np.empty((2 * u + 1, lay.n_dof))
    harmonic_kernels.assemble_harmonic(
        float(lay.n),
        g.hat,
        g.rq,
        g.a,
        g.b,
        g.l1,
        g.l2,
        m.Rq,
        m.wq,
        m.Nq,
        m.dNq,
        m.order,
        float(pressure),
        lay.dof,
        lay.sign,
        K,
        M,
        u,
        1.0 + membrane.electrode_mass,
    )
    return K, M
