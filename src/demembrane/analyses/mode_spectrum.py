"""The whole spectrum: natural modes of every Fourier harmonic n about an equilibrium.

A membrane on a ring vibrates with n nodal diameters as well as axisymmetrically: the
perturbation (u_r cos nΘ, u_θ sin nΘ, u_z cos nΘ) has the stiffness K_n and mass M_n of
`membrane.harmonics` (the second variation of the full membrane energy, pressure load
included), and K_n x̂ = ω² M_n x̂ gives its frequencies.  n = 0 holds the paper's r–z
modes (eq 23, `natural_modes`) and the torsional modes (u_θ alone); each mode with n ≥ 1
is one of a degenerate pair (cos nΘ ↔ sin nΘ).

Each mode is classed by the shares of its kinetic energy along the deformed surface's own
frame — the normal n, the meridional tangent t and the circumferential tangent e_θ — not
along z, r and θ: out-of-plane when the normal share exceeds ½, otherwise in-plane, and an
in-plane mode is radial (meridional share > `PURE_SHARE`), torsional (circumferential
share > `PURE_SHARE`) or mixed.  Units: ω in √(μ/ρ)/A (docs/model.md).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NumericalError
from ..membrane.harmonics import RZ, TORSION, families, harmonic_system, layout
from ..solvers.eigen import lowest_eigenpairs_compiled, signed_sqrt
from .checks import integer_in
from .equilibrium import Equilibrium
from .harmonic_stability import DEFAULT_HARMONICS, harmonic_numbers

OUT_OF_PLANE = "out-of-plane"
RADIAL = "radial"
TORSIONAL = "torsional"
MIXED = "mixed"
#: An in-plane mode is called radial or torsional when that tangent's share of the
#: kinetic energy exceeds this, mixed otherwise (the issue's "about 0.8").
PURE_SHARE = 0.8
IN_PLANE = "in-plane"
#: The names `ModeSpectrum.select` accepts for each (n, kind) family.
GROUP_ALIASES = {
    OUT_OF_PLANE: OUT_OF_PLANE,
    "out": OUT_OF_PLANE,
    IN_PLANE: IN_PLANE,
    "in": IN_PLANE,
    TORSIONAL: TORSIONAL,
    "torsion": TORSIONAL,
}
#: Why a spectrum of a state that has lost tension is not complete anywhere.
TENSION_NOTE = (
    "the state has lost tension (a compressive principal stress): the harmonics with many "
    "nodal diameters (wrinkling) are then the softest, and may be unstable, so no finite "
    "list of harmonics is complete"
)
#: Default number of modes per harmonic family.
DEFAULT_COUNT = 10
#: Names of the kinetic-energy shares, surface frame and cylindrical frame.
SURFACE_SHARES = ("normal", "meridional", "circumferential")
CYLINDRICAL_SHARES = ("r", "theta", "z")


def classify(shares) -> str:
    """The kind of a mode from its surface-frame shares (normal, meridional, circumferential)."""
    normal, meridional, circumferential = shares
    if normal > 0.5:
        return OUT_OF_PLANE
    if meridional > PURE_SHARE:
        return RADIAL
    if circumferential > PURE_SHARE:
        return TORSIONAL
    return MIXED


@dataclass(frozen=True, eq=False)
class ModeSpectrum:
    """Natural modes of harmonics n about an equilibrium, sorted by ω.

    Attributes (one entry per mode, modes sorted by ω ascending)
    ----------
    equilibrium : Equilibrium
    harmonics : the harmonic numbers computed.
    count : modes computed per harmonic family.
    harmonic : n, the number of nodal diameters.
    family : "rz" (n = 0, the paper's r–z modes), "torsion" (n = 0, u_θ alone) or "full"
        (n ≥ 1).
    index : k = 1, 2, … within the mode's (n, kind) family (`group`: out-of-plane,
        in-plane, or the n = 0 torsional family), by ω; for a flat membrane the
        out-of-plane (n, k) is the drum mode ω = c_t j_{n,k}.
    omega : ω, units √(μ/ρ)/A; negative (−√|ω²|) for ω² < 0 (unstable).
    omega_squared : ω².
    kind : "out-of-plane", "radial", "torsional" or "mixed" (`classify`).
    multiplicity : 1 for n = 0, 2 for n ≥ 1 (the cos/sin pair).
    surface_shares : (modes × 3) kinetic-energy shares along the normal, the meridional
        and the circumferential tangent of the deformed surface.
    cylindrical_shares : (modes × 3) shares along e_r, e_θ, e_z.
    shapes : (modes × 3 × nodes) nodal amplitudes u_r, u_θ, u_z (units A, of the
        displacement (u_r cos nΘ, u_θ sin nΘ, u_z cos nΘ)), normalised so that
        ∫₀¹ (u_r² + u_θ² + u_z²) dR = 1, the largest nodal value positive.
    complete_below : every mode with ω below this is in the list: the smaller of the
        highest ω computed in any family, the lowest ω of each harmonic left out below
        max(n), and the lowest ω of harmonic max(n) + 1 (beyond it the lowest ω grows
        with n in a membrane in tension).  0 where the state has lost tension: then the
        harmonics with many nodal diameters are the softest and no finite list is
        complete (`note` says so).
    note : empty, or why the list may be incomplete.
    stats : elapsed_s, unknowns per harmonic, fallbacks.
    """

    equilibrium: Equilibrium
    harmonics: tuple
    count: int
    harmonic: np.ndarray
    family: np.ndarray
    index: np.ndarray
    omega: np.ndarray
    omega_squared: np.ndarray
    kind: np.ndarray
    multiplicity: np.ndarray
    surface_shares: np.ndarray = field(repr=False)
    cylindrical_shares: np.ndarray = field(repr=False)
    shapes: np.ndarray = field(repr=False)
    complete_below: float = np.inf
    note: str = ""
    stats: dict = field(default_factory=dict, repr=False)

    def __len__(self) -> int:
        return len(self.omega)

    @property
    def group(self) -> np.ndarray:
        """The (n, kind) family each mode is counted in: "out-of-plane", "in-plane"
        (radial or mixed) or "torsional" (the n = 0 torsional family)."""
        return _groups(self.kind, self.family)

    def select(self, n: int, k: int, kind: str | None = None) -> int:
        """The position in the list of mode k of harmonic n and `kind` ("out-of-plane",
        the default; "in-plane"; or "torsional", the n = 0 torsional family)."""
        group = GROUP_ALIASES.get(str(kind or OUT_OF_PLANE).lower())
        if group is None:
            raise InputError(
                f"mode kind must be one of out-of-plane, in-plane, torsional, got {kind!r}",
                parameter="mode",
            )
        hit = np.flatnonzero((self.harmonic == n) & (self.index == k) & (self.group == group))
        if hit.size == 0:
            raise InputError(
                f"mode (n={n}, k={k}, {group}) is not in the spectrum (harmonics "
                f"{_span(self.harmonics)}, {self.count} modes per family)",
                parameter="mode",
            )
        return int(hit[0])

    def to_xarray(self):
        """An `xarray.Dataset` over (mode, field, R), units in attributes."""
        import xarray as xr

        eq = self.equilibrium
        mode = np.arange(1, len(self) + 1)
        ds = xr.Dataset(
            {
                "harmonic": ("mode", self.harmonic, {"units": "1", "long_name": "n"}),
                "index": ("mode", self.index, {"units": "1", "long_name": "k in (n, kind)"}),
                "family": ("mode", self.family.astype(str)),
                "kind": ("mode", self.kind.astype(str)),
                "multiplicity": ("mode", self.multiplicity, {"units": "1"}),
                "omega": ("mode", self.omega, {"units": "sqrt(mu/rho)/A"}),
                "surface_share": (
                    ("mode", "surface_direction"),
                    self.surface_shares,
                    {"units": "1"},
                ),
                "cylindrical_share": (
                    ("mode", "cylindrical_direction"),
                    self.cylindrical_shares,
                    {"units": "1"},
                ),
                "shape": (
                    ("mode", "field", "R"),
                    self.shapes,
                    {"units": "1", "long_name": "mode shape (u_r, u_θ, u_z; arbitrary scale)"},
                ),
            },
            coords={
                "mode": mode,
                "surface_direction": list(SURFACE_SHARES),
                "cylindrical_direction": list(CYLINDRICAL_SHARES),
                "field": ["u_r", "u_theta", "u_z"],
                "R": ("R", eq.R, {"units": "A", "long_name": "undeformed radial coordinate R"}),
            },
        )
        ds.attrs.update(
            {k: (str(v) if isinstance(v, (bool, str)) else v) for k, v in eq.summary().items()}
        )
        ds.attrs["harmonics"] = list(self.harmonics)
        ds.attrs["count_per_family"] = self.count
        ds.attrs["complete_below"] = float(self.complete_below)
        ds.attrs["note"] = self.note
        return ds

    def to_dict(self) -> dict:
        """JSON-ready lists, one entry per mode (ω normalised)."""
        return {
            "harmonic": [int(v) for v in self.harmonic],
            "index": [int(v) for v in self.index],
            "family": [str(v) for v in self.family],
            "kind": [str(v) for v in self.kind],
            "multiplicity": [int(v) for v in self.multiplicity],
            "omega": [float(v) for v in self.omega],
            "surface_shares": {
                name: [float(v) for v in self.surface_shares[:, j]]
                for j, name in enumerate(SURFACE_SHARES)
            },
            "cylindrical_shares": {
                name: [float(v) for v in self.cylindrical_shares[:, j]]
                for j, name in enumerate(CYLINDRICAL_SHARES)
            },
            "harmonics": list(self.harmonics),
            "count_per_family": self.count,
            "complete_below": float(self.complete_below),
            "note": self.note,
        }

    def plot(self, mode=None, ax=None):
        """The frequency ladder by n, or the 3D surface of one mode: `mode` = (n, k) or
        (n, k, kind) (see `select`), or a position in the list."""
        from ..plotting.spectrum import plot_ladder, plot_mode_surface

        if mode is None:
            return plot_ladder(self, ax=ax)
        i = mode if isinstance(mode, (int, np.integer)) else self.select(*mode)
        return plot_mode_surface(self, i, ax=ax)

    def animate(self, path, mode, frames: int = 24, fps: float = 12, amplitude=None):
        """Write an animation (.gif, or .mp4 with ffmpeg) of `mode` = (n, k), or (0, k,
        "torsion"), oscillating about the inflated shape; see
        `demembrane.plotting.animation.animate_mode`.  The path is checked first."""
        from ..plotting.animation import animate_mode, check_animation_path

        check_animation_path(path)
        return animate_mode(self, self.select(*mode), path, frames, fps, amplitude)

    def to_vtu(self, path, theta_samples: int = 72):
        """Write the revolved equilibrium surface with every mode as point data (.vtu, for
        ParaView; needs meshio); see `demembrane.plotting.vtu.write_vtu`."""
        from ..plotting.vtu import write_vtu

        return write_vtu(self, path, theta_samples)

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td>{n}</td><td>{k}</td><td>{kd}</td><td>{m}</td><td>{w:.6g}</td></tr>"
            for n, k, kd, m, w in zip(
                self.harmonic, self.index, self.kind, self.multiplicity, self.omega
            )
        )
        return (
            "<table><caption><b>ModeSpectrum</b> (complete below ω = "
            f"{self.complete_below:.6g})</caption><tr><th>n</th><th>k</th><th>kind</th>"
            f"<th>multiplicity</th><th>ω</th></tr>{rows}</table>"
        )


def _span(ns) -> str:
    ns = list(ns)
    return f"{ns[0]}:{ns[-1]}" if ns == list(range(ns[0], ns[-1] + 1)) else str(ns)


def mode_spectrum(eq: Equilibrium, *, harmonics=None, count: int = DEFAULT_COUNT) -> ModeSpectrum:
    """The `count` lowest modes of every harmonic family about `eq`, sorted by ω.

    Parameters
    ----------
    eq : Equilibrium
        The state (from `solve_equilibrium`); its loads P, φ are held fixed.
    harmonics : int, range, sequence or "a:b", optional
        The harmonic numbers n (nodal diameters); default 0 … 8.  0 alone gives the
        paper's r–z modes (as `natural_modes`) and the torsional modes.
    count : int
        Modes per harmonic family (n ≥ 1: one family; n = 0: r–z and torsional), ≥ 1.

    Returns `ModeSpectrum`, ω in units √(μ/ρ)/A.
    """
    if not isinstance(eq, Equilibrium):
        raise InputError(
            f"eq must be a demembrane.Equilibrium (from solve_equilibrium), got {eq!r}",
            parameter="eq",
        )
    ns = harmonic_numbers(range(DEFAULT_HARMONICS + 1) if harmonics is None else harmonics)
    m = eq.membrane
    integer_in("count", count, 1, m.mesh.n_nodes - 2)
    t0 = time.perf_counter()
    g = m.gauss_state(eq.x, eq.voltage)
    if not g.valid:
        m.check_admissible(eq.x, eq.voltage, where="the equilibrium")
    rows = []
    tops = []
    for n in ns:
        for fam in families(n):
            lay = layout(m, n, fam)
            w2, vecs = _family(m, g, eq, lay, count)
            tops.append(w2[-1])
            shapes = lay.nodal(vecs)
            rows += [(n, fam, k + 1, w2[k], shapes[k]) for k in range(len(w2))]
    # the lowest mode of every harmonic left out, below max(n) and just above it
    for n in sorted(set(range(ns[-1] + 2)) - set(ns)):
        for fam in families(n):
            tops.append(_family(m, g, eq, layout(m, n, fam), 1)[0][0])
    note = ""
    if np.any(eq.tension_lost):
        note = TENSION_NOTE
        tops.append(0.0)
    elapsed = time.perf_counter() - t0
    return _assemble(eq, ns, count, rows, min(tops), g, elapsed, note)


def _family(m, g, eq, lay, count):
    K, M = harmonic_system(m, g, eq.pressure, lay)
    try:
        return lowest_eigenpairs_compiled(K, M, lay.bandwidth, min(count, lay.n_dof))
    except NumericalError as exc:
        raise NumericalError(
            f"eigen-solver failed for harmonic n = {lay.n} ({lay.family}) at prestretch="
            f"{m.prestretch:g}, pressure={eq.pressure:g}, voltage={eq.voltage:g}: {exc}"
        ) from None


def _groups(kind, family) -> np.ndarray:
    """The (n, kind) family of each mode: out-of-plane, in-plane or torsional."""
    return np.where(
        family == TORSION, TORSIONAL, np.where(kind == OUT_OF_PLANE, OUT_OF_PLANE, IN_PLANE)
    )


def _assemble(eq, ns, count, rows, top_w2, g, elapsed, note) -> ModeSpectrum:
    rows.sort(key=lambda r: (r[3], r[0], r[1] != RZ, r[2]))
    m = eq.membrane
    shapes = _normalised(m, np.array([r[4] for r in rows]))
    surf, cyl = _shares(m, g, shapes)
    w2 = np.array([r[3] for r in rows])
    harmonic = np.array([r[0] for r in rows], int)
    family = np.array([r[1] for r in rows])
    kind = np.array(
        [TORSIONAL if f == TORSION else classify(s) for f, s in zip(family, surf)], dtype=object
    )
    return ModeSpectrum(
        equilibrium=eq,
        harmonics=ns,
        count=int(count),
        harmonic=harmonic,
        family=family,
        index=_index(harmonic, _groups(kind.astype(str), family)),
        omega=signed_sqrt(w2),
        omega_squared=w2,
        kind=kind.astype(str),
        multiplicity=np.where(harmonic == 0, 1, 2),
        surface_shares=surf,
        cylindrical_shares=cyl,
        shapes=shapes,
        complete_below=float(signed_sqrt(top_w2)),
        note=note,
        stats={"elapsed_s": elapsed, "harmonics": len(ns), "unknowns": 3 * m.mesh.n_nodes},
    )


def _index(harmonic, group) -> np.ndarray:
    """k = 1, 2, … within each (n, group), in the list's (ω) order."""
    index = np.zeros(len(harmonic), int)
    seen: dict = {}
    for i, key in enumerate(zip(harmonic.tolist(), group.tolist())):
        seen[key] = seen.get(key, 0) + 1
        index[i] = seen[key]
    return index


def _normalised(m, u):
    """Shapes u (modes × 3 × nodes) scaled to ∫₀¹ |u|² dR = 1, the largest nodal value
    of each positive (Gauss quadrature of the interpolants, as `Mesh.integrate_sq`)."""
    mesh = m.mesh
    at_q = np.einsum("qj,mfej->mfeq", mesh.Nq, u[:, :, mesh.conn])
    scale = np.sqrt(np.einsum("eq,mfeq->m", mesh.wq, at_q * at_q))
    flat = u.reshape(len(u), -1)
    big = flat[np.arange(len(u)), np.argmax(np.abs(flat), axis=1)]
    sign = np.where(big < 0, -1.0, 1.0)
    return u * (sign / scale)[:, None, None]


def _shares(m, g, shapes):
    """Kinetic-energy shares (modes × 3) in the surface frame and the cylindrical frame."""
    mesh = m.mesh
    # fields at the Gauss points: (modes, 3, elements, points)
    at_q = np.einsum("qj,mfej->mfeq", mesh.Nq, shapes[:, :, mesh.conn])
    ur, ut, uz = at_q[:, 0], at_q[:, 1], at_q[:, 2]
    a, b, l1 = g.a, g.b, g.l1
    weight = mesh.wq * mesh.Rq
    normal = (a * uz - b * ur) / l1
    meridional = (a * ur + b * uz) / l1

    def energy(f):
        return np.sum(weight * f * f, axis=(1, 2))

    total = energy(ur) + energy(ut) + energy(uz)
    surf = np.stack([energy(normal), energy(meridional), energy(ut)], axis=1) / total[:, None]
    cyl = np.stack([energy(ur), energy(ut), energy(uz)], axis=1) / total[:, None]
    return surf, cyl
