"""Figures of the whole spectrum (a `ModeSpectrum`): the frequency ladder by harmonic n,
and the 3D surface of one mode, the inflated shape revolved with the mode added."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import axes_or_new
from .revolve import TORSION_FAMILY, displaced_surface, mode_scale, peak_displacement

#: Marker and colour of each kind of mode (`analyses.mode_spectrum.classify`).
KIND_STYLE = {
    "out-of-plane": ("o", "tab:blue"),
    "radial": ("s", "tab:orange"),
    "torsional": ("^", "tab:green"),
    "mixed": ("D", "tab:red"),
}
#: Angles θ sampled around the ring in a surface figure (the first repeated at 2π).
THETA_SAMPLES = 97
#: The least height of a surface figure's box, as a fraction of its width.
MIN_HEIGHT_RATIO = 0.3
#: Mesh lines drawn on a surface: every this many nodes in R and angles in θ.
GRID_STRIDE = (6, 8)
#: The units of ω on the figures' axes.
OMEGA_LABEL = r"$\omega A\sqrt{\rho/\mu}$"


def plot_ladder(spectrum, ax=None):
    """The frequency ladder: ω of every mode against its harmonic n (nodal diameters).

    Marker and colour give the kind (`KIND_STYLE`); a filled marker is a degenerate pair
    (multiplicity 2, cos nθ ↔ sin nθ), an open one a single mode (n = 0).  At n = 0 the
    r–z modes sit just left of n and the torsional ones just right.  The dashed line is
    `complete_below`: every mode below it is drawn; above it (faded) modes of harmonics
    beyond the range, or beyond the count per family, may be missing.  ω in √(μ/ρ)/A.
    """
    ax = axes_or_new(ax, figsize=(7.6, 4.2))
    n = np.asarray(spectrum.harmonic, float)
    x = n + np.where(spectrum.family == TORSION_FAMILY, 0.12, np.where(n == 0, -0.12, 0.0))
    below = spectrum.omega < spectrum.complete_below
    labelled = set()
    for kind, (marker, color) in KIND_STYLE.items():
        for pair, complete in ((False, True), (True, True), (False, False), (True, False)):
            sel = (spectrum.kind == kind) & ((spectrum.multiplicity == 2) == pair)
            sel &= below == complete
            if not sel.any():
                continue
            ax.scatter(
                x[sel],
                spectrum.omega[sel],
                marker=marker,
                s=42,
                facecolors=color if pair else "none",
                edgecolors=color,
                linewidths=1.3,
                alpha=1.0 if complete else 0.35,
                label=None if kind in labelled else kind,
                zorder=3,
            )
            labelled.add(kind)
    top = spectrum.complete_below
    if np.isfinite(top):
        ax.axhline(top, color="k", ls="--", lw=1, label=f"complete below ω = {top:.4g}")
    ax.scatter([], [], marker="o", facecolors="none", edgecolors="0.3", label="open: single")
    ax.scatter([], [], marker="o", color="0.3", label="filled: pair (×2)")
    ax.set_xticks(list(spectrum.harmonics))
    ax.set_xlabel("harmonic n (nodal diameters)")
    ax.set_ylabel(OMEGA_LABEL)
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    eq = spectrum.equilibrium
    ax.set_title(
        f"spectrum at λ0 = {eq.prestretch:g}, P = {eq.pressure:.3g}, φ = {eq.voltage:.3g}",
        loc="left",
        fontsize="small",
    )
    return ax


def mode_title(spectrum, i: int) -> str:
    """A figure title for mode i: n, k, family, kind, ω and multiplicity."""
    n, k = int(spectrum.harmonic[i]), int(spectrum.index[i])
    fam = ", torsion family" if spectrum.family[i] == TORSION_FAMILY else ""
    pair = ", one of a pair" if spectrum.multiplicity[i] == 2 else ""
    return f"n = {n}, k = {k}{fam}: {spectrum.kind[i]}{pair}, ω = {spectrum.omega[i]:.5g}"


def check_mode_index(spectrum, i) -> int:
    """`i` as a position in the spectrum's list, or an InputError."""
    if isinstance(i, (bool, np.bool_)) or not isinstance(i, (int, np.integer)):
        raise InputError(f"i must be a mode's position (an integer), got {i!r}", parameter="i")
    if not 0 <= i < len(spectrum.omega):
        raise InputError(f"i must be from 0 to {len(spectrum.omega) - 1}, got {i}", parameter="i")
    return int(i)


def surface_axes(ax=None):
    """`ax` when it is a 3D axes, else a new figure's 3D axes."""
    if ax is not None:
        if getattr(ax, "name", None) != "3d":
            raise InputError("ax must be 3D axes (projection='3d')", parameter="ax")
        return ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6.4, 5.0), constrained_layout=True)
    return fig.add_subplot(projection="3d")


def colour_field(spectrum, i: int, normal, circumferential):
    """The colour data of a surface and its label: the normal displacement, or for a
    torsional mode (n = 0, u_θ alone: no normal motion) the circumferential one."""
    if spectrum.family[i] == TORSION_FAMILY:
        return circumferential, "circumferential displacement / A"
    return normal, "normal displacement / A"


def _quads(points, values):
    """The quadrilaterals (faces × 4 × 3) between neighbouring nodes and angles of a
    (3, nodes, angles) surface, and the mean of `values` (nodes × angles) on each."""
    p = np.moveaxis(points, 0, -1)
    verts = np.stack([p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:]], axis=2)
    face = 0.25 * (values[:-1, :-1] + values[1:, :-1] + values[1:, 1:] + values[:-1, 1:])
    return verts.reshape(-1, 4, 3), face.ravel()


def draw_surface(ax, spectrum, i, theta, amplitude, phase, limit):
    """Draw mode i at `phase` on `ax` (3D), coloured on ±`limit`; returns the artists
    (surface, mesh lines), a mappable for a colour bar and its label.  The faces are one
    shaded `Poly3DCollection` with an RGBA array of colours (`plot_surface` converts the
    colours face by face, ten times slower, which an animation feels)."""
    import matplotlib as mpl
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    points, normal, circ = displaced_surface(spectrum, i, theta, amplitude, phase)
    values, label = colour_field(spectrum, i, normal, circ)
    norm = mpl.colors.Normalize(-limit, limit)
    cmap = mpl.colormaps["coolwarm"]
    verts, face = _quads(points, values)
    surf = Poly3DCollection(
        verts, facecolors=cmap(norm(face)), linewidths=0, antialiased=False, shade=True
    )
    ax.add_collection3d(surf)
    grid = ax.plot_wireframe(
        *points, rstride=GRID_STRIDE[0], cstride=GRID_STRIDE[1], color="k", lw=0.25, alpha=0.5
    )
    return (surf, grid), mpl.cm.ScalarMappable(norm=norm, cmap=cmap), label


def frame_axes(ax, spectrum, i, theta, amplitude):
    """Fixed limits for mode i at its extremes (phase ±1), equal scales in x and y and
    in z unless the surface is flatter than `MIN_HEIGHT_RATIO` of its width (then z is
    stretched, and its label says so); the ring drawn.  Returns the colour limit: the
    largest displacement |δx| (so an in-plane mode, with little normal motion, is pale)."""
    from matplotlib.ticker import MaxNLocator

    eq = spectrum.equilibrium
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for phase in (-1.0, 1.0):
        points = displaced_surface(spectrum, i, theta, amplitude, phase)[0]
        lo = np.minimum(lo, points.reshape(3, -1).min(axis=1))
        hi = np.maximum(hi, points.reshape(3, -1).max(axis=1))
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    size = hi - lo
    width = max(size[0], size[1])
    height = max(size[2], MIN_HEIGHT_RATIO * width)
    ax.set_box_aspect((size[0], size[1], height))
    stretch = height / size[2] if size[2] > 0 else 1.0
    ring = float(eq.r[-1])
    t = np.linspace(0, 2 * np.pi, 181)
    ax.plot(ring * np.cos(t), ring * np.sin(t), np.zeros_like(t), color="k", lw=1.2)
    ax.set_xlabel("$x/A$")
    ax.set_ylabel("$y/A$")
    ax.set_zlabel("$z/A$" + (f" (×{stretch:.2g})" if stretch > 1.01 else ""))
    ax.zaxis.set_major_locator(MaxNLocator(4))
    ax.view_init(elev=28, azim=-60)
    c = mode_scale(spectrum, i, amplitude)
    return c * peak_displacement(spectrum, i) or 1.0


def plot_mode_surface(spectrum, i, ax=None, amplitude=None):
    """The 3D surface of mode i (a position in the spectrum's list, e.g. from
    `ModeSpectrum.select`): the equilibrium r(R), z(R) revolved in θ with the mode's
    displacement δx = c(u_r cos nθ e_r + u_θ sin nθ e_θ + u_z cos nθ e_z) added ((0, u_θ,
    0) for the n = 0 torsional family), c such that the largest |δx| is `amplitude`
    (units A; default 0.15 of the ring radius).  Coloured by the displacement along the
    surface's normal (the circumferential one for a torsional mode, which has none).
    Returns the 3D axes."""
    i = check_mode_index(spectrum, i)
    ax = surface_axes(ax)
    theta = np.linspace(0.0, 2 * np.pi, THETA_SAMPLES)
    limit = frame_axes(ax, spectrum, i, theta, amplitude)
    _, mappable, label = draw_surface(ax, spectrum, i, theta, amplitude, 1.0, limit)
    ax.figure.colorbar(mappable, ax=ax, shrink=0.6, pad=0.14, label=label)
    c = mode_scale(spectrum, i, amplitude)
    ax.set_title(f"{mode_title(spectrum, i)}\n(displacement × {c:.3g})", fontsize="small")
    return ax
