"""Derivatives of the normalised model's quantities in its own parameters (issue 18, item 1).

The normalised model (docs/model.md) has the parameters θ = λ0 ("prestretch"), P
("pressure"), φ ("voltage"), the material's constants by name (e.g. a Gent "jm") and mₑ
("electrode_mass").  At an equilibrium R(x₀; θ) = ∂Π/∂x = 0 (eq 10):

* the state's change is the direct sensitivity dx₀/dθ = −K⁻¹ ∂R/∂θ, one banded solve with
  the tangent K = ∂²Π/∂x²; the apex height is its entry z(0);
* a natural frequency, K φ = ω² M φ (eq 23; K_n, M_n for harmonic n), changes by
  dω²/dθ = φᵀ(dK/dθ − ω² dM/dθ)φ / φᵀMφ, dK/dθ the total derivative along (dx₀/dθ, θ):
  ∂K/∂x·dx₀/dθ + ∂K/∂θ (K symmetric, so no eigenvector derivative enters);
* M = (1 + mₑ) M₀ exactly (`membrane.kernels.assemble_mass`): dM/dmₑ = M/(1 + mₑ), and
  nothing else changes M;
* a fold in the load μ (P or φ) with the null vector ψ of K moves by
  dμ_c/dθ = −ψᵀ ∂R/∂θ / ψᵀ ∂R/∂μ; a bifurcation into harmonic n, where the lowest
  eigenvalue of K_n on the path crosses zero, by dμ_b/dθ = −(dλ_n/dθ)/(dλ_n/dμ) with each
  total derivative taken along the path's own change of x (as for ω² above).

∂R/∂P is exact (`Membrane.dresidual_dpressure`); every other partial derivative of the
*assembly* — ∂R/∂θ, and dK along one direction (dx, dθ) — is a sixth-order central
difference of the residual or tangent assembly in that one direction (`central`).  The
assembly is a smooth function of (x, θ) with no solver inside, so its truncation error is
O(t⁶) ≈ 1e-13 relative at the steps of `STEP` and its round-off ≈ 1e-16·‖K‖/t; the
verification (tests/verification/test_sensitivity.py) checks every result against
Richardson-extrapolated differences of the forward solve to 1e-6.  An analytic dK would
need the third derivatives of Ŵ, which the material kernels (`materials.point`) do not
provide.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, NumericalError
from ..membrane import Membrane
from ..membrane.harmonics import RZ, harmonic_system, layout
from ..solvers import banded
from ..solvers.eigen import lowest_eigenpairs

#: One-sided offsets and weights of the sixth-order central first derivative:
#: f'(0) ≈ Σ_k c_k (f(k t) − f(−k t)) / t, truncation error t⁶ f⁽⁷⁾/140.
STENCIL = ((1, 3.0 / 4.0), (2, -3.0 / 20.0), (3, 1.0 / 60.0))
#: Base relative step t of `central` (the outer points at 3t = 1.5%): truncation
#: (0.015)⁶/140 ≈ 1e-13 relative; round-off ≈ 1e-16·‖K‖/(t·|dK|), ≈ 1e-10 on the static mesh.
STEP = 5e-3
#: The typical size of each load where its value is zero (a step of STEP times it).
TYPICAL = {"pressure": 0.1, "voltage": 0.1, "prestretch": 1.0, "electrode_mass": 1.0}
#: The model parameters every membrane has (its material adds its constants).
MODEL = ("prestretch", "pressure", "voltage", "electrode_mass")


def central(f, t: float):
    """Σ_k c_k (f(k t) − f(−k t)) / t: f'(0) to O(t⁶) (`STENCIL`); f returns an array."""
    return sum(c * (f(k * t) - f(-k * t)) for k, c in STENCIL) / t


def material_parameters(m: Membrane) -> tuple[str, ...]:
    """The names of the material's constants (e.g. ("jm",) for Gent; () for neo-Hookean)."""
    return tuple(m.material.params)


def parameter_value(m: Membrane, P: float, phi: float, name: str) -> float:
    """The value of model parameter `name` at (m, P, φ)."""
    if name == "prestretch":
        return m.prestretch
    if name == "pressure":
        return P
    if name == "voltage":
        return phi
    if name == "electrode_mass":
        return m.electrode_mass
    return float(m.material.params[name])


def _with_material(m: Membrane, material) -> Membrane:
    """`m` with another material, mesh and scatter kept (as `Membrane.with_prestretch`)."""
    new = object.__new__(Membrane)
    new.__dict__.update(m.__dict__)
    object.__setattr__(new, "material", material)
    return new


def perturbed(m: Membrane, P: float, phi: float, name: str, t: float):
    """(membrane, P, φ) with model parameter `name` increased by t."""
    if name == "prestretch":
        return m.with_prestretch(m.prestretch + t), P, phi
    if name == "pressure":
        return m, P + t, phi
    if name == "voltage":
        return m, P, phi + t
    if name == "electrode_mass":
        new = object.__new__(Membrane)
        new.__dict__.update(m.__dict__)
        object.__setattr__(new, "electrode_mass", m.electrode_mass + t)
        return new, P, phi
    mat = m.material
    params = dict(mat.params) | {name: float(mat.params[name]) + t}
    if mat.expression is not None:
        return _with_material(m, mat.factory(mat.expression, **params)), P, phi
    return _with_material(m, mat.factory(**params)), P, phi


def step(m: Membrane, P: float, phi: float, name: str) -> float:
    """The base step t of `central` in parameter `name` (`STEP` times its size)."""
    v = abs(parameter_value(m, P, phi, name))
    if name == "prestretch":  # the stencil's λ0 − 3t must stay ≥ 1
        t = min(STEP * v, (v - 1.0) / 3.5)
        if not t > 0:
            raise InputError(
                "a sensitivity to the prestretch needs prestretch > 1 (the ring's λ0 − t "
                "is then still a prestretch)",
                parameter="parameters",
            )
        return t
    return STEP * (v if v > 0 else TYPICAL.get(name, 1.0))


def dresidual(m: Membrane, x, P: float, phi: float, name: str) -> np.ndarray:
    """∂R/∂θ at the state x (exact for P, zero for mₑ, else `central`)."""
    if name == "pressure":
        return m.dresidual_dpressure(x)
    if name == "electrode_mass":
        return np.zeros(m.n_dof)

    if name == "prestretch":
        # moving the rim alone would distort the last element (steps ≫ its size are
        # needed for accuracy): difference along the homothety x(1 + t/λ0), λ0 + t instead,
        # d/dt R = ∂R/∂λ0 + K x/λ0, and take K x/λ0 (exact) off
        lam = m.prestretch
        K = m.residual_and_tangent(x, P, phi)[1]

        def f(t):
            return m.with_prestretch(lam + t).residual(x * (1.0 + t / lam), P, phi)

        d = central(f, step(m, P, phi, name)) - banded.matvec(K, m.bandwidth, x / lam)
        return _finite(d, "∂R/∂prestretch")

    def f(t):
        mt, Pt, ft = perturbed(m, P, phi, name, t)
        return mt.residual(x, Pt, ft)

    return _finite(central(f, step(m, P, phi, name)), f"∂R/∂{name}")


def state_derivative(m: Membrane, x, P: float, phi: float, name: str, K=None) -> np.ndarray:
    """dx₀/dθ = −K⁻¹ ∂R/∂θ at the equilibrium x (K: its tangent, computed if None)."""
    if K is None:
        K = m.residual_and_tangent(x, P, phi)[1]
    return banded.solve(K, m.bandwidth, -dresidual(m, x, P, phi, name))


def _stretch_rate(m: Membrane, v, rim: float = 0.0) -> float:
    """max over the Gauss points of |r'|, |z'| and |r/R| of the field v (the rim moving by
    `rim`): how fast the stretches change along x + t v."""
    from ..membrane import assembly

    r, z = m.fields(np.asarray(v, float))
    r[-1] = rim
    me = m.mesh
    rq, a, b, _, l2 = assembly.gauss_state(r, z, me.Rq, me.Nq, me.dNq, me.conn)
    return float(max(np.max(np.abs(a)), np.max(np.abs(b)), np.max(np.abs(l2))))


def directional_step(m: Membrane, P: float, phi: float, name: str | None, v) -> float:
    """A step t along (x + t v, θ + t) that changes θ and the stretches by ≈ `STEP`."""
    t = np.inf if name is None else step(m, P, phi, name)
    rate = _stretch_rate(m, v, 1.0 if name == "prestretch" else 0.0)
    if rate > 0:
        t = min(t, STEP * m.prestretch / rate)
    return float(t)


def tangent_derivative(m, x, P, phi, name, v, system=None) -> np.ndarray:
    """dK/dt along (x + t v, θ + t) in band form (`name` None: x alone); `system(m, x, P,
    φ)` gives the stiffness (default the r–z tangent K), e.g. a harmonic's K_n."""
    if system is None:

        def system(mt, xt, Pt, ft):
            return mt.residual_and_tangent(xt, Pt, ft)[1]

    def f(t):
        if name is None:
            return system(m, x + t * v, P, phi)
        mt, Pt, ft = perturbed(m, P, phi, name, t)
        return system(mt, x + t * v, Pt, ft)

    return _finite(central(f, directional_step(m, P, phi, name, v)), "dK")


def harmonic_stiffness(n: int, family: str):
    """`system` of `tangent_derivative` for harmonic n's family: (m, x, P, φ) → K_n."""

    def system(m, x, P, phi):
        g = m.gauss_state(x, phi)
        return harmonic_system(m, g, P, layout(m, n, family))[0]

    return system


def _finite(a, what: str):
    if not np.all(np.isfinite(a)):
        raise NumericalError(
            f"{what}: a difference step left the material's domain (the state is too close "
            "to its limit for a sensitivity)"
        )
    return a


def quadratic(band, u: int, v) -> float:
    """vᵀ A v of a band matrix A."""
    return float(v @ banded.matvec(band, u, np.ascontiguousarray(v)))


class Eigen:
    """One eigenpair (ω², φ) of harmonic n's family about the equilibrium (x, P, φ), and
    the derivatives of ω² in the model parameters (`derivative`)."""

    def __init__(self, m: Membrane, x, P, phi, n: int, family: str, w2: float, vec, K):
        self.m, self.x, self.P, self.phi, self.K = m, x, P, phi, K
        self.n, self.family, self.w2, self.vec = n, family, float(w2), vec
        self.system = None if (n == 0 and family == RZ) else harmonic_stiffness(n, family)
        lay = None if self.system is None else layout(m, n, family)
        self.u = m.bandwidth if lay is None else lay.bandwidth
        M = m.mass() if lay is None else harmonic_system(m, m.gauss_state(x, phi), P, lay)[1]
        self.vMv = quadratic(M, self.u, vec)

    def derivative(self, name: str, v=None) -> float:
        """dω²/dθ = φᵀ(dK − ω² dM)φ / φᵀMφ, dK along (dx₀/dθ, θ); `v` is dx₀/dθ when
        known (`state_derivative`)."""
        m, x, P, phi = self.m, self.x, self.P, self.phi
        if name == "electrode_mass":  # K and x₀ do not depend on mₑ; M = (1 + mₑ) M₀
            return -self.w2 / (1.0 + m.electrode_mass)
        if v is None:
            v = state_derivative(m, x, P, phi, name, self.K)
        dK = tangent_derivative(m, x, P, phi, name, v, self.system)
        return quadratic(dK, self.u, self.vec) / self.vMv


def eigenpair(m: Membrane, x, P, phi, n: int, family: str, index: int, K=None) -> Eigen:
    """The `index`-th (0-based) lowest eigenpair of harmonic n's family as an `Eigen`."""
    if K is None:
        K = m.residual_and_tangent(x, P, phi)[1]
    if n == 0 and family == RZ:
        Ks, M, u = K, m.mass(), m.bandwidth
    else:
        lay = layout(m, n, family)
        Ks, M = harmonic_system(m, m.gauss_state(x, phi), P, lay)
        u = lay.bandwidth
    if index >= Ks.shape[1] - 1:
        raise InputError(
            f"mode {index + 1} of harmonic n = {n} ({family}) does not exist on this mesh "
            f"(at most {Ks.shape[1] - 1})",
            parameter="quantities",
        )
    w2, vecs = lowest_eigenpairs(Ks, M, u, index + 1)
    return Eigen(m, x, P, phi, n, family, w2[index], vecs[:, index], K)


def fold_derivative(m: Membrane, x, P, phi, control: str, name: str) -> float:
    """dμ_c/dθ of a fold in the load `control` ("pressure" or "voltage") at the state x:
    −ψᵀ∂R/∂θ / ψᵀ∂R/∂μ, ψ the null vector of the tangent there (0 for θ = μ itself,
    and for mₑ, which no equilibrium sees)."""
    if name in (control, "electrode_mass"):
        return 0.0
    K = m.residual_and_tangent(x, P, phi)[1]
    psi = lowest_eigenpairs(K, m.mass(), m.bandwidth, 1)[1][:, 0]
    num = float(psi @ dresidual(m, x, P, phi, name))
    return -num / float(psi @ dresidual(m, x, P, phi, control))


def bifurcation_derivative(m, x, P, phi, control: str, n: int, family: str, name: str):
    """dμ_b/dθ of a bifurcation into harmonic n's `family` on the `control` path:
    −(dλ/dθ)/(dλ/dμ), λ the lowest eigenvalue of K_n along the path (x₀(θ, μ))."""
    if name in (control, "electrode_mass"):
        return 0.0
    eig = eigenpair(m, x, P, phi, n, family, 0)
    return -eig.derivative(name) / eig.derivative(control)


def tension_derivative(m: Membrane, phi: float, name: str) -> float:
    """dφ_c/dθ where the flat membrane loses tension, Ŵ1(λ0, λ0; φ) = 0:
    −(dŴ1/dθ)/(∂Ŵ1/∂φ); dŴ1/dλ0 = Ŵ11 + Ŵ12 (both stretches are λ0).  NaN for P: the
    critical voltage at P = 0 has no two-sided derivative in P (a loss of tension at
    P = 0, a fold for P > 0)."""
    if name == "pressure":
        return np.nan
    if name in ("voltage", "electrode_mass"):
        return 0.0
    lam = m.prestretch

    def w1(mat, f):
        return float(mat.evaluate_raw(np.array([lam]), np.array([lam]), f)[0, 1])

    dphi = central(lambda t: w1(m.material, phi + t), STEP * max(phi, 1e-3))
    if name == "prestretch":
        hat = m.material.evaluate_raw(np.array([lam]), np.array([lam]), phi)[0]
        num = hat[3] + hat[4]
    else:
        t = step(m, 0.0, phi, name)
        num = central(lambda s: w1(perturbed(m, 0.0, phi, name, s)[0].material, phi), t)
    return -float(num) / float(dphi)
