"""The geometry of a mode of the whole spectrum in three dimensions (numpy only).

The axisymmetric equilibrium r(R), z(R) is revolved about the axis; the mode i of a
`ModeSpectrum` adds the displacement (`membrane.harmonics`)

    δx = c · (u_r(R) cos nθ e_r + u_θ(R) sin nθ e_θ + u_z(R) cos nθ e_z),

with sin nθ replaced by 1 for the n = 0 torsional family (u_θ alone) and c the scale that
makes the largest displacement `amplitude` (units A).  Used by the figures
(`plotting.spectrum`), the animation (`plotting.animation`) and the VTU export
(`plotting.vtu`); it reads the data a result holds and imports no analysis.
"""

from __future__ import annotations

import numpy as np

#: The default largest displacement of a drawn mode, as a fraction of the ring radius.
AMPLITUDE_FRACTION = 0.15
#: The family name of the n = 0 torsional modes (`membrane.harmonics.TORSION`).
TORSION_FAMILY = "torsion"


def mode_name(spectrum, i: int) -> str:
    """The name of mode i as point data and in titles: ``mode_n{n}_k{k}_{kind}``, with
    kind ``out`` (out-of-plane), ``in`` (in-plane) or ``torsion`` (the n = 0 torsional
    family): k counts within each (n, kind)."""
    n, k = int(spectrum.harmonic[i]), int(spectrum.index[i])
    tail = {"out-of-plane": "out", "in-plane": "in", "torsional": "torsion"}[spectrum.group[i]]
    return f"mode_n{n}_k{k}_{tail}"


def cylindrical_field(spectrum, i: int, theta) -> np.ndarray:
    """(3, nodes, len(theta)): the components (u_r, u_θ, u_z) of mode i's unscaled
    displacement along (e_r, e_θ, e_z) at the nodes R and the angles θ."""
    theta = np.asarray(theta, float)
    n = int(spectrum.harmonic[i])
    u = spectrum.shapes[i]
    cos = np.cos(n * theta)
    sin = np.ones_like(theta) if spectrum.family[i] == TORSION_FAMILY else np.sin(n * theta)
    return np.stack([np.outer(u[0], cos), np.outer(u[1], sin), np.outer(u[2], cos)])


def to_cartesian(field: np.ndarray, theta) -> np.ndarray:
    """(3, nodes, angles) cylindrical components (along e_r, e_θ, e_z) → (x, y, z)."""
    c, s = np.cos(theta), np.sin(theta)
    fr, ft, fz = field
    return np.stack([fr * c - ft * s, fr * s + ft * c, fz])


def surface_points(eq, theta) -> np.ndarray:
    """(3, nodes, angles): the equilibrium surface r(R) e_r(θ) + z(R) e_z, units A."""
    theta = np.asarray(theta, float)
    r = np.outer(eq.r, np.ones_like(theta))
    z = np.outer(eq.z, np.ones_like(theta))
    return to_cartesian(np.stack([r, np.zeros_like(r), z]), theta)


def unit_normal(eq) -> tuple[np.ndarray, np.ndarray]:
    """(n_r, n_z) of the equilibrium surface's unit normal at the nodes, (−z′, r′)/λ1
    with ′ = d/dR (finite differences of second order on the nodes; e_z at the apex)."""
    dr = np.gradient(eq.r, eq.R, edge_order=2)
    dz = np.gradient(eq.z, eq.R, edge_order=2)
    length = np.hypot(dr, dz)
    return -dz / length, dr / length


def normal_component(eq, field: np.ndarray) -> np.ndarray:
    """(nodes, angles): a cylindrical `field`'s component along the surface normal."""
    nr, nz = unit_normal(eq)
    return nr[:, None] * field[0] + nz[:, None] * field[2]


def peak_displacement(spectrum, i: int) -> float:
    """The largest |δx| of mode i's unscaled displacement over the surface:
    max over R of max(√(u_r² + u_z²), |u_θ|) (the extremes over θ of cos² and sin²)."""
    u = spectrum.shapes[i]
    if spectrum.family[i] == TORSION_FAMILY or int(spectrum.harmonic[i]) > 0:
        return float(np.max(np.maximum(np.hypot(u[0], u[2]), np.abs(u[1]))))
    return float(np.max(np.sqrt(np.sum(u * u, axis=0))))


def mode_scale(spectrum, i: int, amplitude=None) -> float:
    """The factor c that makes the largest displacement of mode i `amplitude` (units A;
    default `AMPLITUDE_FRACTION` of the ring radius r(1))."""
    eq = spectrum.equilibrium
    target = AMPLITUDE_FRACTION * float(eq.r[-1]) if amplitude is None else float(amplitude)
    peak = peak_displacement(spectrum, i)
    return target / peak if peak > 0 else 0.0


def displaced_surface(spectrum, i: int, theta, amplitude=None, phase: float = 1.0):
    """The surface of mode i: (points (3, nodes, angles) in x, y, z, the scaled normal
    displacement (nodes, angles), the scaled circumferential one (nodes, angles)).

    `phase` multiplies the displacement (sin ωt in an animation)."""
    eq = spectrum.equilibrium
    c = mode_scale(spectrum, i, amplitude) * phase
    field = c * cylindrical_field(spectrum, i, theta)
    points = surface_points(eq, theta) + to_cartesian(field, theta)
    return points, normal_component(eq, field), field[1]
