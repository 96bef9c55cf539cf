"""Sound from the membrane's motion: volume velocity and on-axis pressure (paper §6).

All values are normalised (docs/model.md): lengths in A, time in A√(ρ/μ), the volume
velocity U in A³/(A√(ρ/μ)), the air's density ρ₀ in units of the elastomer's ρ and its sound
speed c in √(μ/ρ), so that the acoustic pressure comes out in units of μ.

* **Volume velocity** U = dV/dt of the enclosed volume V = −π∫r²z' dR (eq 3) of the
  discretised shape, exactly: V is integrated exactly for the finite-element polynomials
  (a Gauss rule of 2p + 4 points per element, exact for the degree 3p − 1 of r²z'), and U is
  its derivative along the motion, U = (∂V/∂x)·ẋ = −π∫(2rṙz' + r²ż') dR (no small-deflection
  approximation).  Integrated by parts (r(0) = 0, ż(1) = 0) it is the flux of the normal
  velocity through the deformed surface, U = ∫ v_n dS = 2π∫ r (r'ż − z'ṙ) dR; that
  integrand, at each point of the rule, is the source strength of the Rayleigh integral.
* **On-axis pressure** at the point (0, 0, d), d above the centre of the ring's plane on
  the side the membrane bulges to, per harmonic of angular frequency ω (wavenumber κ = ω/c):

  - ``infinite_baffle`` (default), the Rayleigh integral
    p(t) = ρ₀/(2π) ∫ v̇_n(t − R/c)/R dS, per harmonic p = iρ₀ω/(2π) ∫ v_n e^{−iκR}/R dS,
    with the flux v_n dS of each point taken from the motion (nonlinear, exact for the
    shape) and its distance R to the listening point at the point's time-mean position (the
    motion is small against the distance and the wavelength: retarded time and 1/R are not
    modulated by the motion).  The Rayleigh integral is exact for a plane surface in an
    infinite rigid baffle; on the domed membrane it is the shallow-dome approximation
    (the double-layer term of the Kirchhoff–Helmholtz integral is left out).
  - ``monopole``: p = ρ₀ U̇(t − d/c)/(4πd), a small source radiating into free space
    (4π); for d ≫ a and κa ≪ 1 the baffled pressure is twice this (+6 dB, 2π space).

  Limits: no fluid loading on the membrane (the air's reaction, radiation resistance and
  the air-load mass, does not enter the motion) and no enclosure (the air behind the
  membrane is neither a spring nor a second source).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..errors import InputError
from ..membrane import Membrane
from ..membrane.mesh import Mesh

#: The radiation models of the on-axis pressure (see the module docstring).
RADIATION_MODELS = ("infinite_baffle", "monopole")


def check_model(model) -> str:
    """The radiation model's name, or an InputError naming `model` and the choices."""
    if model not in RADIATION_MODELS:
        raise InputError(
            f"model must be one of {', '.join(RADIATION_MODELS)}, got {model!r}",
            parameter="model",
        )
    return model


def check_distance(distance) -> float:
    """The listening distance d > 0 (InputError naming `distance` otherwise)."""
    try:
        d = float(distance)
    except (TypeError, ValueError):
        raise InputError(
            f"distance must be a number > 0, got {distance!r}", parameter="distance"
        ) from None
    if not (np.isfinite(d) and d > 0):
        raise InputError(f"distance must be finite and > 0, got {d:g}", parameter="distance")
    return d


@lru_cache(maxsize=16)
def _rule(elements: int, order: int) -> Mesh:
    """The mesh's elements with 2p + 4 Gauss points each: exact for r²z' and r r'ż."""
    return Mesh(elements, order, 2 * order + 4)


def _nodal(m: Membrane, x: np.ndarray, rates: bool) -> tuple[np.ndarray, np.ndarray]:
    """Nodal r and z of state vectors `x` (rows), with the boundary values: those of the
    shape, or 0 (`rates`: the velocities of the fixed rim and of r at the centre)."""
    x = np.atleast_2d(x)
    nn = m.mesh.n_nodes
    r = np.zeros((x.shape[0], nn))
    z = np.zeros((x.shape[0], nn))
    if not rates:
        r[:, -1] = m.prestretch
    z[:, 0] = x[:, 0]
    r[:, 1:-1] = x[:, 1::2]
    z[:, 1:-1] = x[:, 2::2]
    return r, z


def _at_points(rule: Mesh, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(value, ∂/∂R) of nodal fields `f` (rows) at the rule's points, flattened per row."""
    fe = f[:, rule.conn]  # (rows, elements, p + 1)
    val = np.einsum("qk,tek->teq", rule.Nq, fe)
    der = np.einsum("eqk,tek->teq", rule.dNq, fe)
    return val.reshape(f.shape[0], -1), der.reshape(f.shape[0], -1)


def surface_points(m: Membrane, x: np.ndarray) -> dict:
    """r, r', z, z' at the rule's points of each state in `x` (rows), and the weights."""
    rule = _rule(m.mesh.elements, m.mesh.order)
    r, z = _nodal(m, x, rates=False)
    rq, a = _at_points(rule, r)
    zq, b = _at_points(rule, z)
    return {"r": rq, "dr": a, "z": zq, "dz": b, "w": rule.wq.ravel()}


def enclosed_volume(m: Membrane, x: np.ndarray) -> np.ndarray:
    """V = −π∫r²z' dR (eq 3) of the discretised shape, exactly (units A³), per row of `x`."""
    s = surface_points(m, x)
    return -np.pi * (s["r"] ** 2 * s["dz"]) @ s["w"]


def volume_gradient(m: Membrane, x: np.ndarray) -> np.ndarray:
    """∂V/∂x of the exact discrete volume at one state `x` (units A³ per unit of x)."""
    rule = _rule(m.mesh.elements, m.mesh.order)
    s = surface_points(m, x)
    shape = rule.Rq.shape
    w = rule.wq
    r, dz = s["r"].reshape(shape), s["dz"].reshape(shape)
    gr_e = -np.pi * np.einsum("eq,qk->ek", w * 2 * r * dz, rule.Nq)
    gz_e = -np.pi * np.einsum("eq,eqk->ek", w * r**2, rule.dNq)
    gr = np.zeros(m.mesh.n_nodes)
    gz = np.zeros(m.mesh.n_nodes)
    np.add.at(gr, rule.conn, gr_e)
    np.add.at(gz, rule.conn, gz_e)
    return m.pack(gr, gz)


def _rates(m: Membrane, x, xdot) -> tuple[dict, np.ndarray, np.ndarray]:
    s = surface_points(m, x)
    rule = _rule(m.mesh.elements, m.mesh.order)
    rd, zd = _nodal(m, xdot, rates=True)
    return s, _at_points(rule, rd)[0], _at_points(rule, zd)[0]


def volume_velocity(m: Membrane, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
    """U = (∂V/∂x)·ẋ = −π∫(2rṙz' + r²ż') dR, per row of (`x`, `xdot`) (units A³ per unit
    of time): the rate of the exact discrete volume along the motion."""
    s, rd, _ = _rates(m, x, xdot)
    rule = _rule(m.mesh.elements, m.mesh.order)
    zd_der = _at_points(rule, _nodal(m, xdot, rates=True)[1])[1]
    return -np.pi * (2 * s["r"] * rd * s["dz"] + s["r"] ** 2 * zd_der) @ s["w"]


def normal_flux(m: Membrane, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
    """v_n dS = 2π w r (r'ż − z'ṙ) at each point of the rule (columns), per row of (`x`,
    `xdot`): the flux of the normal velocity through the deformed surface, summing to U."""
    s, rd, zd = _rates(m, x, xdot)
    return 2 * np.pi * s["w"] * s["r"] * (s["dr"] * zd - s["dz"] * rd)


def on_axis_pressure(
    radius, height, flux, omegas, distance: float, air_density: float, sound_speed: float,
    model: str = "infinite_baffle",
):  # fmt: skip
    """Complex pressure amplitudes p_j at (0, 0, d) of sources of complex flux amplitudes
    `flux` (harmonics j along rows, points along columns; v_n dS in A³ per unit of time) at
    the points (`radius`, `height`), of angular frequencies `omegas` (normalised).

    ``infinite_baffle``: p_j = iρ₀ω_j/(2π) Σ_g q_jg e^{−iκ_j R_g}/R_g (Rayleigh), R_g the
    distance of point g to the listening point; ``monopole``: p_j = iρ₀ω_j U_j
    e^{−iκ_j d}/(4πd), U_j = Σ_g q_jg.  κ_j = ω_j/c; units of μ with ρ₀ in ρ, c in √(μ/ρ).
    """
    check_model(model)
    d = check_distance(distance)
    q = np.atleast_2d(np.asarray(flux, complex))
    w = np.asarray(omegas, float).reshape(-1, 1)
    k = w / sound_speed
    if model == "monopole":
        U = q.sum(axis=1, keepdims=True)
        p = 1j * air_density * w * U * np.exp(-1j * k * d) / (4 * np.pi * d)
        return p[:, 0]
    R = np.sqrt(np.asarray(radius, float) ** 2 + (d - np.asarray(height, float)) ** 2)
    return 1j * air_density * w[:, 0] / (2 * np.pi) * np.sum(q * np.exp(-1j * k * R) / R, axis=1)


def piston_pressure(velocity, radius, omega, distance, air_density, sound_speed):
    """|p| on the axis of a rigid baffled piston: 2ρ₀c u |sin(κ(√(d² + a²) − d)/2)|
    (the textbook closed form, e.g. Kinsler et al., *Fundamentals of Acoustics*, §7.4)."""
    k = omega / sound_speed
    d = distance
    return (
        2
        * air_density
        * sound_speed
        * abs(velocity)
        * np.abs(np.sin(k * (np.sqrt(d * d + radius * radius) - d) / 2))
    )


def drive_harmonics(m: Membrane, x, pressure, voltage, ac, omega, orders=(0, 1, 2, 3, 4)):
    """‖F_j‖ of the electrostatic force F(t) = ∂Π/∂x(x; P, Φ(t)) − ∂Π/∂x(x; P, 0) on the
    state `x`, Φ = Φdc + Φac sin Ωt (eq 24), at the orders j of Ω (eq 25: with Φdc = 0 only
    j = 0 and 2 remain, for the ideal dielectric whose force is linear in Φ²)."""
    from ..solvers.quadrature import fourier_coefficients

    N = 64
    t = np.arange(N) * 2 * np.pi / (omega * N)
    base = m.residual(x, pressure, 0.0)
    F = np.array([m.residual(x, pressure, abs(voltage + ac * np.sin(omega * tk))) for tk in t])
    c = fourier_coefficients(F - base, list(orders))
    return np.linalg.norm(c, axis=1)
