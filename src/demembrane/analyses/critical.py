"""Critical states: where the membrane loses stability (paper §3, Fig. 4).

* `critical_pressure` — the pressure peak of the p–v curve at fixed voltage,
  where ω1 → 0 (Fig. 4): continuation in P to the first limit point, refined
  by the minimally augmented system to ~1e-10 in P (`fold_search.first_fold`).
* `critical_voltage` — the voltage peak at fixed pressure; at P = 0 the
  membrane stays flat and the critical voltage is where it loses tension,
  1 − λ0⁻⁶ − φ²λ0² = 0 for the neo-Hookean model (`flat.flat_critical_voltage`).
* `beyond_critical` — the sentence naming the critical state a load is beyond, with
  which `solve_equilibrium` refuses it.

All values are normalised (docs/model.md, Normalisation).  The critical curve in the
(P, φ) plane is in `critical_curve`, the snap-through in `snap`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError
from ..membrane import Membrane, MembraneSpec, as_membrane
from .checks import loads
from .display import SummaryHTML
from .flat import flat_critical_voltage, is_prestretched
from .fold_search import first_fold
from .loading import equilibrium_by_loading
from .problem import locking_stretch


@dataclass(frozen=True, eq=False)
class CriticalState(SummaryHTML):
    """A critical state (limit point) of the membrane, normalised units.

    Attributes
    ----------
    control : "pressure" (critical pressure at fixed voltage) or "voltage"
        (critical voltage at fixed pressure).
    pressure, voltage : the loads at the critical state, P = pA/(μH), φ = Φ/(H√(μ/ε)).
    volume, apex_height : the state there (units A³, A).
    stretch1, stretch2 : λ1 and λ2 at the apex (equal by symmetry).
    x : the state vector.
    stats : elapsed_s and fold_iterations (timing, for information).
    """

    membrane: Membrane
    control: str
    pressure: float
    voltage: float
    volume: float
    apex_height: float
    stretch1: float
    stretch2: float
    x: np.ndarray = field(repr=False)
    stats: dict = field(default_factory=dict, repr=False)

    @property
    def value(self) -> float:
        """The critical value of the controlled load."""
        return self.pressure if self.control == "pressure" else self.voltage

    def _summary_fields(self) -> dict:
        return self.to_dict()

    def to_xarray(self):
        """The critical state's numbers and its shape r(R), z(R) as a Dataset."""
        import xarray as xr

        r, z = self.membrane.fields(self.x)
        ds = xr.Dataset(
            {"r": ("R", r, {"units": "A"}), "z": ("R", z, {"units": "A"})},
            coords={"R": ("R", self.membrane.mesh.nodes, {"units": "A"})},
        )
        ds.attrs.update({k: v for k, v in self.to_dict().items()})
        return ds

    def to_dict(self) -> dict:
        return {
            "prestretch": self.membrane.prestretch,
            "control": self.control,
            "critical": f"{self.control} (the {self.control} at which the "
            "equilibrium loses stability, the other load fixed)",
            "pressure": self.pressure,
            "voltage": self.voltage,
            "volume": self.volume,
            "apex_height": self.apex_height,
            "stretch1": self.stretch1,
            "stretch2": self.stretch2,
        }


def _state(m, control, x, P, phi, stats):
    l1, l2 = m.nodal_stretches(x)
    return CriticalState(
        m,
        control,
        float(P) + 0.0,
        float(phi) + 0.0,
        float(m.volume(x)) + 0.0,  # + 0.0: no negative zero (a flat state's volume)
        float(m.apex_height(x)) + 0.0,
        float(l1[0]),
        float(l2[0]),
        x,
        stats,
    )


def critical_pressure(membrane: Membrane | MembraneSpec, voltage: float = 0.0) -> CriticalState:
    """The critical (peak) pressure P_c at fixed voltage φ (Fig. 4), normalised.

    The pressure path at fixed φ is followed from the flat state (or, for an
    unstretched ring λ0 = 1 or a voltage past the flat loss of tension, from
    a stable inflated state at a small pressure) to its first maximum.

    Raises
    ------
    InputError
        No pressure can be held at this voltage, or (`NoLimitPointError`) the
        pressure rises without a maximum up to the material's limit.
    """
    m = as_membrane(membrane)
    _, phi = loads(0.0, voltage)
    t0 = time.perf_counter()
    flat_crit = flat_critical_voltage(m)
    if phi < flat_crit and is_prestretched(m):
        x0, P0 = m.flat_state(), 0.0
    else:
        start = _inflated_start(m, phi)
        if start is None:
            raise InputError(
                f"voltage={phi:g} is at or beyond the critical voltage {flat_crit:.6g} of the "
                f"flat membrane at prestretch={m.prestretch:g}, and no inflated state is taut "
                "at it: no pressure can be held"
            )
        x0, P0 = start
    res = first_fold(m, "pressure", phi, x0, mu0=P0)
    return _state(
        m,
        "pressure",
        res.x,
        res.mu,
        phi,
        {"elapsed_s": time.perf_counter() - t0, "fold_iterations": res.iterations},
    )


def critical_voltage(membrane: Membrane | MembraneSpec, pressure: float = 0.0) -> CriticalState:
    """The critical voltage φ_c at fixed pressure P (normalised).

    At P = 0 the membrane stays flat and φ_c is where it loses tension, the
    zero of ω1² of the flat state (1 − λ0⁻⁶ − φ²λ0² = 0 for the neo-Hookean
    model, docs/model.md); it is 0 for an unstretched ring (λ0 = 1).  At
    P > 0 it is the first maximum of the voltage path at fixed P, from the
    equilibrium at (P, 0).

    Raises
    ------
    NoEquilibriumError
        P is beyond the critical pressure at zero voltage.
    InputError
        (`NoLimitPointError`) the voltage rises without a maximum up to the material's limit.
    """
    m = as_membrane(membrane)
    P, _ = loads(pressure, 0.0)
    t0 = time.perf_counter()
    if P == 0.0:
        phi = flat_critical_voltage(m)
        return _state(
            m, "voltage", m.flat_state(), 0.0, phi, {"elapsed_s": time.perf_counter() - t0}
        )
    x0 = equilibrium_by_loading(m, P, 0.0, explain=beyond_critical).x
    res = first_fold(m, "voltage", P, x0, ds=0.02)
    return _state(
        m,
        "voltage",
        res.x,
        P,
        res.mu,
        {"elapsed_s": time.perf_counter() - t0, "fold_iterations": res.iterations},
    )


def beyond_critical(m: Membrane, P: float, phi: float, known_pressure: float | None = None):
    """('; the critical pressure at voltage=… is …', P_c, None), or the flat loss of
    tension ('; the flat membrane loses tension at voltage=…', None, φ_flat).

    The sentence with which a load (P, φ) beyond the critical state is refused.
    `known_pressure`, the critical pressure when known (from the loading path at
    φ = 0), is used as is; otherwise it is computed.  Unknown values are None (and
    the sentence "").
    """
    Pc = known_pressure
    try:
        if Pc is None:
            phi_flat = flat_critical_voltage(m)
            if phi >= phi_flat:
                return (
                    f"; the flat membrane loses tension at voltage={phi_flat:.6g}, "
                    "so no pressure can be held",
                    None,
                    phi_flat,
                )
            Pc = critical_pressure(m, phi).pressure
    except DemembraneError:
        return "", None, None
    return f"; the critical pressure at voltage={phi:g} is {Pc:.6g}", Pc, None


def inflation_holds_tension(m: Membrane, phi: float) -> bool:
    """Whether some equibiaxial stretch λ ≥ λ0 keeps a positive tension s(λ, λ; φ) > 0.

    The apex of an inflated membrane is stretched equibiaxially; if no such
    stretch up to the material's limit (or 10λ0) is taut under φ, no inflated
    state is stable and no pressure can be held.
    """
    top = min(locking_stretch(m), 10.0 * m.prestretch)
    lam = np.linspace(m.prestretch, top, 400)[:-1]
    lam = lam[m.material.admissible(lam, lam, phi)]
    if lam.size == 0:
        return False
    with np.errstate(all="ignore"):
        s1 = m.material.evaluate(lam, lam, phi).s1
    return bool(np.any(s1 > 0))


def _inflated_start(m: Membrane, phi: float):
    """(x, P0) of a stable inflated state at voltage φ and a small pressure P0, or None.

    Used where the flat state cannot start the path: an unstretched ring
    (λ0 = 1, no transverse stiffness), or a voltage past the flat loss of
    tension that inflation can still hold (the tension rises with stretch).
    """
    if not inflation_holds_tension(m, phi):
        return None
    for P0 in (1e-3, 1e-2, 0.05, 0.2):
        try:
            # phi + 0.0: a given −0.0 is 0.0, as `solve_equilibrium` makes it
            eq = equilibrium_by_loading(m, P0, phi + 0.0, explain=beyond_critical)
        except DemembraneError:
            continue
        if eq.stable:
            return eq.x, P0
    return None
