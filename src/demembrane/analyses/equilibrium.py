"""Static equilibrium at given (λ0, P, φ) (paper §3).

Newton's method with a line search on the exact discrete residual, and
automatic load stepping along the proportional path s·(P, φ), s: 0 → 1, from
the flat prestretched state.  Each accepted step must be a stable state
(positive-definite tangent), so the solution stays on the branch reached by
loading; if the steps shrink to nothing before s = 1, the load lies beyond
the critical state and `NoEquilibriumError` says so.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import NoEquilibriumError, NumericalError
from ..membrane import Membrane, check_loads
from ..solvers import banded
from ..solvers.newton import newton


@dataclass(frozen=True, eq=False)
class Equilibrium:
    """A state of equilibrium of the membrane (normalised units, DESIGN.md §1).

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
    stable : whether the tangent is positive definite (pressure control).
    stats : solver statistics (newton iterations, load steps, elapsed_s).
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
    stable: bool = True
    stats: dict = field(default_factory=dict, repr=False)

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
            {k: (str(v) if isinstance(v, (bool, str)) else v) for k, v in self.summary().items()}
        )
        return ds

    def plot(self, ax=None):
        """Deformed shape z(r) (paper Fig. 2); returns the axes."""
        from ..plotting import plot_shape

        return plot_shape([self], ax=ax)

    def _repr_html_(self) -> str:
        s = self.summary()
        rows = "".join(f"<tr><td>{k}</td><td>{v}</td></tr>" for k, v in s.items())
        return f"<table><caption>Equilibrium</caption>{rows}</table>"


def _newton_at(m: Membrane, x0, P, phi, max_iter=25):
    u = m.bandwidth
    return newton(
        lambda x: m.residual(x, P, phi),
        lambda x: m.residual_and_tangent(x, P, phi),
        lambda K, f: banded.solve(K, u, f),
        x0,
        rtol=1e-11,
        max_iter=max_iter,
    )


def solve_equilibrium(
    membrane: Membrane, pressure: float, voltage: float = 0.0, *, initial=None, min_step=1e-7
) -> Equilibrium:
    """Equilibrium of `membrane` under pressure P and voltage φ (normalised).

    Parameters
    ----------
    membrane : Membrane
    pressure : float
        P = pA/(μH) ≥ 0.
    voltage : float
        φ = Φ/(H√(μ/ε)) ≥ 0.
    initial : array, optional
        A starting state vector (e.g. a neighbouring solution); tried first
        with a full step.
    min_step : float
        Smallest load-step fraction before the load is declared beyond the
        critical state.

    Raises
    ------
    NoEquilibriumError
        No stable equilibrium exists at this load (beyond the critical state).
    """
    P, phi = check_loads(pressure, voltage)
    m = membrane
    u = m.bandwidth
    t0 = time.perf_counter()
    iters = 0
    steps = 0

    def attempt(x0, s):
        nonlocal iters
        res = _newton_at(m, x0, s * P, s * phi)
        iters += res.iterations
        if res.converged and banded.is_positive_definite(res.tangent, u):
            return res.x
        return None

    x = None
    if initial is not None:
        x = attempt(np.asarray(initial, float), 1.0)
        steps += 1
    if x is None and P == 0.0 and phi == 0.0:
        x = m.flat_state()  # the unloaded state, an exact equilibrium for any λ0
    if x is None:
        s, ds = 0.0, 1.0
        xs, x_prev, s_prev = m.flat_state(), None, None
        if not _flat_is_stiff(m):
            # λ0 ≈ 1: the flat state has no transverse stiffness, so loading cannot
            # start from it; start from a cap-shaped guess at a fraction of the load
            xs, s = _slack_start(m, P, attempt)
            steps += 1
            if xs is None:
                raise NoEquilibriumError(
                    f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
                    f"prestretch={m.prestretch:g}: the unstretched membrane has no "
                    "transverse stiffness and voltage alone makes it lose tension"
                    if P == 0.0
                    else f"no stable equilibrium found at pressure={P:g}, voltage={phi:g} for "
                    f"prestretch={m.prestretch:g} from a slack start",
                    reached={"pressure": 0.0, "voltage": 0.0, "fraction": 0.0},
                )
            ds = 1.0 - s if s < 1.0 else 1.0
        while s < 1.0:
            s_try = min(1.0, s + ds)
            pred = xs if x_prev is None else xs + (s_try - s) / (s - s_prev) * (xs - x_prev)
            xn = attempt(pred, s_try)
            steps += 1
            if xn is not None:
                x_prev, s_prev, xs, s = xs, s, xn, s_try
                ds *= 2.0
            else:
                ds *= 0.5
                if ds < min_step:
                    raise NoEquilibriumError(
                        f"no stable equilibrium at pressure={P:g}, voltage={phi:g} for "
                        f"prestretch={m.prestretch:g}: the load is beyond the critical state"
                        + _explain(m, P, phi),
                        reached={"pressure": s * P, "voltage": s * phi, "fraction": s},
                    )
        x = xs
    elapsed = time.perf_counter() - t0
    return build_equilibrium(
        m,
        x,
        P,
        phi,
        stats={
            "newton_iterations": iters,
            "load_steps": steps,
            "elapsed_s": elapsed,
            "unknowns": m.n_dof,
        },
    )


def _explain(m: Membrane, P: float, phi: float) -> str:
    """'; the critical pressure at voltage=… is …' (or the flat critical voltage)."""
    from ..errors import DemembraneError
    from .critical import critical_pressure, critical_voltage

    try:
        phi_flat = critical_voltage(m, 0.0).voltage
        if phi >= phi_flat:
            return (
                f"; the flat membrane loses tension at voltage={phi_flat:.6g}, "
                "so no pressure can be held"
            )
        Pc = critical_pressure(m, phi).pressure
        return f"; the critical pressure at voltage={phi:g} is {Pc:.6g}"
    except DemembraneError:
        return ""


def _flat_is_stiff(m: Membrane) -> bool:
    """Whether the unloaded flat state is a stable start (positive transverse tension)."""
    x = m.flat_state()
    K = m.residual_and_tangent(x, 0.0, 0.0)[1]
    return banded.is_positive_definite(K, m.bandwidth) and m.prestretch > 1.0 + 1e-6


def _slack_start(m: Membrane, P: float, attempt):
    """First stable state of a slack membrane: caps of height ~ (sP)^(1/3).

    A membrane without prestretch deflects as P^(1/3) (its stiffness comes from
    the stretching the deflection itself causes).  Returns (x, s) or (None, 0).
    """
    if P <= 0.0:
        return None, 0.0
    for s in (1.0, 0.3, 0.1, 0.03, 0.01):
        for c in (0.6, 0.3, 1.2):
            x = attempt(m.cap_state(c * (s * P) ** (1 / 3)), s)
            if x is not None:
                return x, s
    return None, 0.0


def build_equilibrium(m: Membrane, x, P, phi, stable=None, stats=None) -> Equilibrium:
    """Post-process a solved state vector into an `Equilibrium`."""
    m.check_admissible(x, phi, where="the equilibrium")
    r, z = m.fields(x)
    l1, l2 = m.nodal_stretches(x)
    if not (np.all(np.isfinite(l1)) and np.all(l1 > 0)):
        raise NumericalError("equilibrium has a non-positive stretch; refine the mesh")
    st = m.material.evaluate(l1, l2, phi)
    if stable is None:
        stable = banded.is_positive_definite(m.residual_and_tangent(x, P, phi)[1], m.bandwidth)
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
        true_field=l1 * l2 * phi,
        s1=st.s1,
        s2=st.s2,
        sigma1=l1 * st.s1,
        sigma2=l2 * st.s2,
        apex_height=m.apex_height(x),
        volume=m.volume(x),
        stable=bool(stable),
        stats=stats or {},
    )
