"""The equilibrium state of the membrane and its post-processing (paper §3).

`Equilibrium` holds a solved state vector with its shape, stretches (eqs 1–2), true field
and stresses (eqs 15–19), all normalised (docs/model.md, Normalisation).
`build_equilibrium` makes one from a state vector; `solve_equilibrium` (analyses.solve)
finds the state.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from functools import cached_property

import numpy as np

from ..errors import NumericalError
from ..membrane import Membrane
from .harmonic_stability import (
    DEFAULT_HARMONICS,
    HarmonicStability,
    harmonic_numbers,
    harmonic_stability,
)

#: Values of `Equilibrium.branch`.
BRANCHES = ("loading", "upper", "initial", "unloaded")


@dataclass(frozen=True)
class SolveStats:
    """How `solve_equilibrium` reached a state.

    Attributes
    ----------
    newton_iterations : Newton iterations in all (load steps and continuation).
    load_steps : load steps tried (accepted or not).
    continuation_steps : arclength continuation steps past a stall of the load stepping.
    elapsed_s : wall time, s.
    unknowns : the number of unknowns (free nodal r, z).
    """

    newton_iterations: int = 0
    load_steps: int = 0
    continuation_steps: int = 0
    elapsed_s: float = 0.0
    unknowns: int = 0

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True, eq=False)
class Equilibrium:
    """A state of equilibrium of the membrane (normalised units, docs/model.md).

    Attributes
    ----------
    membrane : Membrane
    pressure : P = pA/(μH).
    voltage : φ = Φ/(H√(μ/ε)).
    x : state vector (free nodal r, z).
    R, r, z : nodes and their deformed coordinates (units A).
    stretch1, stretch2 : λ1 (eq 1), λ2 (eq 2) at the nodes.
    true_field : E = λ1λ2φ at the nodes (units √(μ/ε)).
    s1, s2 : nominal stresses (eqs 15–16, units μ).
    sigma1, sigma2 : true stresses λ1 s1, λ2 s2 (eqs 18–19, units μ).
    apex_height : z(0), units A.
    volume : v (eq 3), units A³.
    harmonics : the harmonic numbers n its stability is checked against (default
        0 … 8, `harmonic_stability`).
    stable : stable against every harmonic checked, under pressure control: K_n
        positive definite for each n in `harmonics` (n = 0: the paper's r–z tangent
        and the torsional stiffness).  Computed on first use (a banded Cholesky per
        harmonic, a few ms in all), or the verdict given to `build_equilibrium`.
    unstable_harmonics : the harmonics checked whose stiffness is not positive definite
        (empty when stable); a harmonic n ≥ 1 here with n = 0 stable is a
        non-axisymmetric bifurcation (bulging, wrinkling) already passed.
    branch : which equilibrium this is, where several may exist at one load:
        "loading" (reached by loading s·(P, φ) from the flat state without a
        jump), "upper" (reached by loading after a snap-through: the loading
        path passed a limit point and jumped to the upper branch), "initial"
        (continued from a given initial state) or "unloaded" (P = φ = 0).
    note : one sentence on how the state was reached (empty when by plain
        load stepping), e.g. "upper branch, reached after a snap-through at
        pressure=1.75263".
    stats : how the state was solved (`SolveStats`; None when built from a given
        state vector).
    """

    membrane: Membrane
    pressure: float
    voltage: float
    x: np.ndarray = field(repr=False)
    R: np.ndarray = field(repr=False)
    r: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    stretch1: np.ndarray = field(repr=False)
    stretch2: np.ndarray = field(repr=False)
    true_field: np.ndarray = field(repr=False)
    s1: np.ndarray = field(repr=False)
    s2: np.ndarray = field(repr=False)
    sigma1: np.ndarray = field(repr=False)
    sigma2: np.ndarray = field(repr=False)
    apex_height: float = 0.0
    volume: float = 0.0
    stats: SolveStats | None = field(default=None, repr=False)
    branch: str = "loading"
    note: str = ""
    harmonics: tuple = tuple(range(DEFAULT_HARMONICS + 1))
    verdict: bool | None = field(default=None, repr=False)

    @cached_property
    def stability(self) -> HarmonicStability:
        """`HarmonicStability` of this state against `harmonics` (computed once)."""
        return harmonic_stability(
            self.membrane, self.x, self.pressure, self.voltage, self.harmonics
        )

    @property
    def stable(self) -> bool:
        """Stable against every harmonic checked (see the class docstring)."""
        return self.stability.stable if self.verdict is None else bool(self.verdict)

    @property
    def unstable_harmonics(self) -> tuple:
        """The harmonics checked whose stiffness K_n is not positive definite."""
        return self.stability.unstable

    @property
    def tension_lost(self) -> np.ndarray:
        """Nodes where a principal true stress is compressive (σ1 < 0 or σ2 < 0): the
        membrane would wrinkle there and membrane theory no longer holds."""
        return (self.sigma1 < 0) | (self.sigma2 < 0)

    def field_exceeds(self, breakdown_field: float) -> np.ndarray:
        """Nodes where the true field is above `breakdown_field` (normalised, √(μ/ε))."""
        return self.true_field > breakdown_field

    def flags(self, breakdown_field: float | None = None) -> list[str]:
        """Physical limits reached at this state, as sentences (empty when none)."""
        out = []
        lost = self.tension_lost
        if lost.any():
            R = self.R[lost]
            out.append(
                f"loss of tension (compressive principal stress) at R/A in "
                f"[{R.min():.3g}, {R.max():.3g}]: the membrane would wrinkle"
            )
        if breakdown_field is not None:
            over = self.field_exceeds(breakdown_field)
            if over.any():
                out.append(
                    f"true field above the breakdown field at R/A in "
                    f"[{self.R[over].min():.3g}, {self.R[over].max():.3g}] "
                    f"(max {self.true_field.max() / breakdown_field:.3g}× breakdown)"
                )
        return out

    @property
    def prestretch(self) -> float:
        return self.membrane.prestretch

    @property
    def apex_stretch(self) -> float:
        """λ1 = λ2 at the centre (the membrane's most stretched point)."""
        return float(self.stretch2[0])

    def tangent(self) -> np.ndarray:
        """The tangent stiffness K at this state (band form)."""
        return self.membrane.residual_and_tangent(self.x, self.pressure, self.voltage)[1]

    def table(self) -> dict:
        """Column name -> nodal array: the shape and stretch table."""
        return {
            "R": self.R,
            "r": self.r,
            "z": self.z,
            "stretch1": self.stretch1,
            "stretch2": self.stretch2,
            "true_field": self.true_field,
            "s1": self.s1,
            "s2": self.s2,
            "sigma1": self.sigma1,
            "sigma2": self.sigma2,
        }

    def summary(self) -> dict:
        return {
            "prestretch": self.prestretch,
            "pressure": self.pressure,
            "voltage": self.voltage,
            "material": repr(self.membrane.material),
            "apex_height": self.apex_height,
            "volume": self.volume,
            "apex_stretch": self.apex_stretch,
            "stable": self.stable,
            "harmonics": span(self.harmonics),
            "unstable_harmonics": list(self.unstable_harmonics),
            "branch": self.branch,
            "note": self.note,
            "flags": self.flags(),
        }

    def to_xarray(self):
        """An `xarray.Dataset` over the nodes R, units in attributes."""
        import xarray as xr

        units = {
            "R": "A",
            "r": "A",
            "z": "A",
            "stretch1": "1",
            "stretch2": "1",
            "true_field": "sqrt(mu/epsilon)",
            "s1": "mu",
            "s2": "mu",
            "sigma1": "mu",
            "sigma2": "mu",
        }
        t = self.table()
        ds = xr.Dataset(
            {k: ("R", v, {"units": units[k]}) for k, v in t.items() if k != "R"},
            coords={"R": ("R", t["R"], {"units": "A", "long_name": "reference radius"})},
        )
        ds.attrs.update(
            {
                k: (str(v) if isinstance(v, (bool, str)) else v)
                for k, v in self.summary().items()
                if k != "unstable_harmonics"
            }
        )
        # netCDF attributes hold no empty lists: the unstable harmonics as a text
        ds.attrs["unstable_harmonics"] = ",".join(map(str, self.unstable_harmonics))
        return ds

    def plot(self, ax=None):
        """Deformed shape z(r) (paper Fig. 2); returns the axes."""
        from ..plotting import plot_shape

        return plot_shape([self], ax=ax)

    def _repr_html_(self) -> str:
        s = self.summary()
        rows = "".join(f"<tr><td>{k}</td><td>{v}</td></tr>" for k, v in s.items())
        return f"<table><caption>Equilibrium</caption>{rows}</table>"


def build_equilibrium(
    m: Membrane,
    x,
    P: float,
    phi: float,
    stable: bool | None = None,
    stats: SolveStats | None = None,
    branch: str = "loading",
    note: str = "",
    *,
    harmonics=None,
) -> Equilibrium:
    """Post-process a solved state vector x at loads P, φ into an `Equilibrium`.

    `harmonics` (`harmonic_numbers`; default 0 … 8): what `Equilibrium.stable` is
    checked against, on first use.  `stable`, when given, is the caller's verdict,
    taken as is (e.g. False at a critical state, which is only marginally stable);
    `unstable_harmonics` is still computed from the K_n.  Raises
    `InadmissibleStateError` when the state leaves the material's domain.
    """
    ns = harmonic_numbers(range(DEFAULT_HARMONICS + 1) if harmonics is None else harmonics)
    m.check_admissible(x, phi, where="the equilibrium")
    r, z = m.fields(x)
    l1, l2 = m.nodal_stretches(x)
    if not (np.all(np.isfinite(l1)) and np.all(l1 > 0)):
        raise NumericalError("equilibrium has a non-positive stretch; refine the mesh")
    st = m.material.evaluate(l1, l2, phi)
    # + 0.0 turns a negative zero (the flat state's volume, −0.0) into 0.0: no "-0" in outputs
    r, z, l1, l2 = r + 0.0, z + 0.0, l1 + 0.0, l2 + 0.0
    s1, s2 = st.s1 + 0.0, st.s2 + 0.0
    return Equilibrium(
        membrane=m,
        pressure=P,
        voltage=phi,
        x=np.asarray(x),
        R=m.mesh.nodes.copy(),
        r=r,
        z=z,
        stretch1=l1,
        stretch2=l2,
        true_field=l1 * l2 * phi + 0.0,
        s1=s1,
        s2=s2,
        sigma1=l1 * s1 + 0.0,
        sigma2=l2 * s2 + 0.0,
        apex_height=float(m.apex_height(x)) + 0.0,
        volume=float(m.volume(x)) + 0.0,
        stats=stats,
        branch=branch,
        note=note,
        harmonics=ns,
        verdict=None if stable is None else bool(stable),
    )


def span(ns) -> str:
    """Harmonic numbers as text, runs as a:b: (0, 1, 2, 5) -> "0:2,5"."""
    runs, ns = [], sorted(ns)
    for n in ns:
        if runs and n == runs[-1][1] + 1:
            runs[-1][1] = n
        else:
            runs.append([n, n])
    return ",".join(f"{a}:{b}" if b > a else str(a) for a, b in runs)
