"""The explorer's 3D view: the revolved surface, or a mode displacing it, drawn in an
axonometric projection as Bokeh patches (numpy only; the geometry is `plotting.revolve`).

Each quadrilateral of the (R, θ) grid is projected onto the screen of a camera at
azimuth `AZIMUTH` and elevation `ELEVATION`, and drawn far to near (the painter's order);
its colour is the mean stretch λ1λ2 (area ratio) of its corners — or, for a mode, its
normal displacement.  Lengths in units of the undeformed radius A (the page labels them).
"""

from __future__ import annotations

import numpy as np

from ..plotting.revolve import displaced_surface, surface_points

#: The camera: azimuth about the axis and elevation above the ring's plane (radians).
AZIMUTH = np.radians(35.0)
ELEVATION = np.radians(28.0)
#: The grid drawn: about this many rings of nodes and this many angles.
RINGS = 12
ANGLES = 32


def theta_grid() -> np.ndarray:
    return np.linspace(0.0, 2.0 * np.pi, ANGLES + 1)


def _rings(nodes: int) -> np.ndarray:
    """The nodes drawn as rings: every k-th, the centre and the ring included."""
    step = max(1, nodes // RINGS)
    idx = np.arange(0, nodes, step)
    return idx if idx[-1] == nodes - 1 else np.append(idx, nodes - 1)


def project(points: np.ndarray):
    """Screen coordinates (sx, sy) and depth of points (3, …) in x, y, z."""
    x, y, z = points
    ca, sa, ce, se = np.cos(AZIMUTH), np.sin(AZIMUTH), np.cos(ELEVATION), np.sin(ELEVATION)
    sx = -x * sa + y * ca
    toward = x * ca + y * sa
    sy = z * ce - toward * se
    depth = toward * ce + z * se
    return sx, sy, depth


def patches(points: np.ndarray, value: np.ndarray) -> dict:
    """The Bokeh patches data of a surface grid (3, rings, angles) with a value per grid
    point: ``xs``, ``ys`` (one quadrilateral each, far to near), ``value`` and ``depth``
    (the means of its corners)."""
    sx, sy, depth = project(points)

    def corners(a):
        return np.stack([a[:-1, :-1], a[1:, :-1], a[1:, 1:], a[:-1, 1:]], axis=-1)

    qx, qy = corners(sx).reshape(-1, 4), corners(sy).reshape(-1, 4)
    qd = corners(depth).reshape(-1, 4).mean(axis=1)
    qv = corners(value).reshape(-1, 4).mean(axis=1)
    order = np.argsort(-qd)  # the camera looks along −toward: the largest depth is far
    return {"xs": list(qx[order]), "ys": list(qy[order]), "value": qv[order], "depth": qd[order]}


def equilibrium_patches(eq) -> dict:
    """The inflated surface coloured by the area stretch λ1λ2."""
    idx = _rings(len(eq.R))
    theta = theta_grid()
    points = surface_points(eq, theta)[:, idx, :]
    area = (eq.stretch1 * eq.stretch2)[idx][:, None] * np.ones_like(theta)[None, :]
    return patches(points, area)


def mode_patches(spectrum, i: int, phase: float) -> dict:
    """The surface displaced by mode i at `phase` (sin ωt), coloured by the normal
    displacement (units A)."""
    idx = _rings(len(spectrum.equilibrium.R))
    theta = theta_grid()
    points, normal, _ = displaced_surface(spectrum, i, theta, phase=phase)
    return patches(points[:, idx, :], normal[idx, :])


def section(eq, spectrum=None, i: int | None = None, phase: float = 0.0) -> dict:
    """The meridian section x–z (θ = 0 and π) of the surface, or of mode i at `phase`:
    ``x``, ``z`` in units of A, from the ring at −a through the centre to the ring at a."""
    theta = np.array([0.0, np.pi])
    if spectrum is None or i is None:
        points = surface_points(eq, theta)
    else:
        points = displaced_surface(spectrum, i, theta, phase=phase)[0]
    x = np.concatenate([points[0, ::-1, 1], points[0, :, 0]])
    z = np.concatenate([points[2, ::-1, 1], points[2, :, 0]])
    return {"x": x, "z": z}
