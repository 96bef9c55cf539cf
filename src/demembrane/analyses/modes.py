"""Natural frequencies and modes about an equilibrium (paper §4, eq 23).

Small oscillations x = x₀ + x̂ sin ωt about the equilibrium x₀ solve the
generalised eigenproblem K x̂ = ω² M x̂ with the tangent K (pressure and
voltage held fixed) and the consistent mass M, both banded.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NumericalError
from ..solvers.banded import matvec
from ..solvers.eigen import lowest_eigenpairs, signed_sqrt
from .checks import integer_in
from .equilibrium import Equilibrium

OUT_OF_PLANE = "out-of-plane"
IN_PLANE = "in-plane"


@dataclass(frozen=True, eq=False)
class Modes:
    """The lowest natural modes about an equilibrium.

    Attributes
    ----------
    equilibrium : Equilibrium
    omega : ω_n ascending, units √(μ/ρ)/A; a negative value −√|ω²| marks
        an unstable mode (ω² < 0); a zero is +0.0, never −0.0.
    omega_squared : ω_n².
    kind : "out-of-plane" or "in-plane", by the larger share of kinetic energy.
    out_of_plane_share : ẑᵀM ẑ / x̂ᵀM x̂ of each mode.
    r_hat, z_hat : mode shapes at the nodes (modes × nodes), units A,
        normalised so that ∫₀¹ (r̂² + ẑ²) dR = 1 — the mesh-independent form
        of the paper's |x/A| = 1 — with the largest nodal value positive.
    dstretch1, dstretch2 : the perturbations of λ1 and λ2 that go with them.
    stats : elapsed_s, unknowns.
    """

    equilibrium: Equilibrium
    omega: np.ndarray
    omega_squared: np.ndarray
    kind: list
    out_of_plane_share: np.ndarray
    r_hat: np.ndarray = field(repr=False)
    z_hat: np.ndarray = field(repr=False)
    dstretch1: np.ndarray = field(repr=False)
    dstretch2: np.ndarray = field(repr=False)
    stats: dict = field(default_factory=dict, repr=False)

    @property
    def count(self) -> int:
        return len(self.omega)

    def to_xarray(self):
        """An `xarray.Dataset` over (mode, R), units in attributes."""
        import xarray as xr

        eq = self.equilibrium
        mode = np.arange(1, self.count + 1)
        ds = xr.Dataset(
            {
                "omega": ("mode", self.omega, {"units": "sqrt(mu/rho)/A"}),
                "kind": ("mode", np.array(self.kind, dtype=str)),
                "out_of_plane_share": ("mode", self.out_of_plane_share, {"units": "1"}),
                "r_hat": (("mode", "R"), self.r_hat, {"units": "A"}),
                "z_hat": (("mode", "R"), self.z_hat, {"units": "A"}),
                "dstretch1": (("mode", "R"), self.dstretch1, {"units": "1"}),
                "dstretch2": (("mode", "R"), self.dstretch2, {"units": "1"}),
            },
            coords={"mode": mode, "R": ("R", eq.R, {"units": "A"})},
        )
        ds.attrs.update(
            {k: (str(v) if isinstance(v, (bool, str)) else v) for k, v in eq.summary().items()}
        )
        return ds

    def plot(self, modes=None, ax=None):
        """Mode shapes and stretch perturbations (paper Figs 6–7)."""
        from ..plotting import plot_modes

        return plot_modes(self, modes_to_plot=modes, axes=ax)

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td>{i + 1}</td><td>{w:.6g}</td><td>{k}</td></tr>"
            for i, (w, k) in enumerate(zip(self.omega, self.kind))
        )
        return f"<table><tr><th>mode</th><th>ω</th><th>kind</th></tr>{rows}</table>"


def natural_modes(eq: Equilibrium, *, count: int = 7) -> Modes:
    """The `count` lowest axisymmetric (n = 0, r–z) natural modes about `eq` (eq 23).

    These are the paper's modes, K x̂ = ω² M x̂, only: the modes with n nodal diameters
    and the torsional ones lie between them — `mode_spectrum` gives the whole spectrum.

    Parameters
    ----------
    eq : Equilibrium
        The state (from `solve_equilibrium`); its membrane and loads (P, φ held fixed).
    count : int
        Number of modes (≥ 1, < number of unknowns).

    Returns `Modes`, ω in units √(μ/ρ)/A (docs/model.md, Normalisation).
    """
    if not isinstance(eq, Equilibrium):
        raise InputError(
            f"eq must be a demembrane.Equilibrium (from solve_equilibrium), got {eq!r}",
            parameter="eq",
        )
    m = eq.membrane
    integer_in("count", count, 1, m.n_dof - 1)
    t0 = time.perf_counter()
    u = m.bandwidth
    K = eq.tangent()
    M = m.mass()
    try:
        w2, vecs = lowest_eigenpairs(K, M, u, int(count))
    except NumericalError as exc:
        raise NumericalError(
            f"eigen-solver failed at prestretch={m.prestretch:g}, pressure={eq.pressure:g}, "
            f"voltage={eq.voltage:g}: {exc}"
        ) from None
    elapsed = time.perf_counter() - t0
    nn = m.mesh.n_nodes
    r_hat = np.zeros((len(w2), nn))
    z_hat = np.zeros((len(w2), nn))
    share = np.zeros(len(w2))
    for i in range(len(w2)):
        v = vecs[:, i]
        vz = np.zeros_like(v)
        vz[0::2] = v[0::2]  # z dofs sit at even indices
        Mv = _mv(M, u, v)
        share[i] = float(vz @ _mv(M, u, vz)) / float(v @ Mv)
        rh, zh = _mode_fields(m, v)
        scale = _l2_norm(m, rh, zh)
        big = np.concatenate([rh, zh])
        sign = 1.0 if big[np.argmax(np.abs(big))] >= 0 else -1.0
        r_hat[i], z_hat[i] = sign * rh / scale, sign * zh / scale
    d1, d2 = _stretch_perturbations(eq, r_hat, z_hat)
    omega = signed_sqrt(w2)
    kind = [OUT_OF_PLANE if s > 0.5 else IN_PLANE for s in share]
    return Modes(
        eq,
        omega,
        w2,
        kind,
        share,
        r_hat,
        z_hat,
        d1,
        d2,
        {"elapsed_s": elapsed, "unknowns": m.n_dof},
    )


def _mv(M, u, v):
    return matvec(M, u, np.ascontiguousarray(v))


def _mode_fields(m, v):
    """Nodal r̂, ẑ of a mode (zero where the boundary conditions fix them)."""
    nn = m.mesh.n_nodes
    rh = np.zeros(nn)
    zh = np.zeros(nn)
    zh[0] = v[0]
    rh[1:-1] = v[1::2]
    zh[1:-1] = v[2::2]
    return rh, zh


def _l2_norm(m, rh, zh):
    """√∫₀¹ (r̂² + ẑ²) dR by Gauss quadrature of the interpolants."""
    return np.sqrt(m.mesh.integrate_sq(rh) + m.mesh.integrate_sq(zh))


def _stretch_perturbations(eq, r_hat, z_hat):
    """δλ1 = (r'r̂' + z'ẑ')/λ1 and δλ2 = r̂/R (δλ2(0) = r̂'(0)) at the nodes."""
    m = eq.membrane
    dr, dz = m.nodal_gradients(eq.x)
    R = eq.R
    d1 = np.zeros_like(r_hat)
    d2 = np.zeros_like(r_hat)
    for i in range(r_hat.shape[0]):
        drh, dzh = m.nodal_derivatives(r_hat[i], z_hat[i])
        d1[i] = (dr * drh + dz * dzh) / eq.stretch1
        d2[i, 1:] = r_hat[i, 1:] / R[1:]
        d2[i, 0] = drh[0]
    return d1, d2
