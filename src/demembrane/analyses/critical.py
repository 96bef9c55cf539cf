"""Critical states: where the membrane first loses stability (paper §3, Fig. 4).

* `critical_pressure` — the first instability along the pressure path at fixed
  voltage: the pressure peak of the p–v curve, where ω1 → 0 (Fig. 4), found by
  continuation in P to the first limit point and refined by the minimally augmented
  system to ~1e-10 in P (`fold_search.first_fold`), or a bifurcation into a harmonic
  n ≥ 1 (or the n = 0 torsional family) before it, where that harmonic's lowest ω²
  crosses zero (`bifurcation`, `fold_search.first_instability`).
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
from ..membrane.harmonics import RZ, TORSION
from .checks import loads
from .display import SummaryHTML
from .equilibrium import span
from .flat import flat_critical_voltage, is_prestretched
from .fold_search import Instability, first_fold, first_instability
from .harmonic_stability import DEFAULT_HARMONICS, harmonic_numbers
from .loading import equilibrium_by_loading
from .problem import locking_stretch


@dataclass(frozen=True, eq=False)
class CriticalState(SummaryHTML):
    """The first instability of the membrane along a loading path, normalised units.

    Attributes
    ----------
    control : "pressure" (critical pressure at fixed voltage) or "voltage"
        (critical voltage at fixed pressure).
    pressure, voltage : the loads at the critical state, P = pA/(μH), φ = Φ/(H√(μ/ε)).
    volume, apex_height : the state there (units A³, A).
    stretch1, stretch2 : λ1 and λ2 at the apex (equal by symmetry).
    x : the state vector.
    stats : elapsed_s, fold_iterations and bifurcation_evaluations (for information).
    kind : "fold" (the axisymmetric limit point, ω1² of the r–z problem → 0),
        "bifurcation" (the lowest ω² of harmonic `harmonic` crosses zero first) or
        "loss of tension" (the flat membrane at P = 0, where every harmonic's
        out-of-plane stiffness vanishes at once).
    harmonic, family : the harmonic n that goes unstable and its family ("rz" at a
        fold, "torsion" or "full" at a bifurcation; None at a loss of tension).
    fold : the controlled load at the fold, for reference (equal to `value` when the
        fold comes first; None where the path has no fold, and at a loss of tension).
    harmonics : the harmonic numbers checked.
    tension_lost : where the path has lost tension before the critical state (None
        otherwise): the controlled load at the first continuation step with a compressive
        principal stress — an upper bound of the onset, which lies between it and the
        step before — or, for the flat membrane, the loss of tension itself.  Beyond the
        onset the wrinkling harmonics (n → ∞, no bending stiffness) go unstable.
    note : a sentence on what came first (empty for a plain fold).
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
    kind: str = "fold"
    harmonic: int | None = 0
    family: str | None = RZ
    fold: float | None = None
    harmonics: tuple = ()
    tension_lost: float | None = None
    note: str = ""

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
        # netCDF attributes hold no None: "" stands for "none" there
        ds.attrs.update({k: ("" if v is None else v) for k, v in self.to_dict().items()})
        return ds

    def to_dict(self) -> dict:
        return {
            "prestretch": self.membrane.prestretch,
            "control": self.control,
            "critical": f"{self.control} (the {self.control} at which the "
            "equilibrium first loses stability, the other load fixed)",
            "kind": self.kind,
            "harmonic": self.harmonic,
            "family": self.family,
            "pressure": self.pressure,
            "voltage": self.voltage,
            "fold": self.fold,
            "harmonics": span(self.harmonics),
            "tension_lost": self.tension_lost,
            "volume": self.volume,
            "apex_height": self.apex_height,
            "stretch1": self.stretch1,
            "stretch2": self.stretch2,
            "note": self.note,
        }


def _state(m, control, x, P, phi, stats, **more):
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
        **more,
    )


def checked_harmonics(harmonics) -> tuple:
    """`harmonic_numbers` of `harmonics`, default 0 … `DEFAULT_HARMONICS`."""
    return harmonic_numbers(range(DEFAULT_HARMONICS + 1) if harmonics is None else harmonics)


def critical_pressure(
    membrane: Membrane | MembraneSpec, voltage: float = 0.0, *, harmonics=None
) -> CriticalState:
    """The critical pressure P_c at fixed voltage φ: the first instability (Fig. 4).

    The pressure path at fixed φ is followed from the flat state (or, for an
    unstretched ring λ0 = 1 or a voltage past the flat loss of tension, from
    a stable inflated state at a small pressure) to its first maximum, the fold
    (where ω1 → 0), watching every harmonic n in `harmonics` (default 0 … 8,
    `harmonic_numbers`) on the way: where the lowest ω² of one crosses zero first,
    that bifurcation is the critical state (`kind`, `harmonic`; `fold` keeps the
    fold's pressure).  Both are located to ~1e-10 in P.

    Raises
    ------
    InputError
        No pressure can be held at this voltage, the path starts unstable against a
        harmonic, or (`NoLimitPointError`) the pressure rises without a maximum up to
        the material's limit and no bifurcation comes before.
    """
    m = as_membrane(membrane)
    _, phi = loads(0.0, voltage)
    ns = checked_harmonics(harmonics)
    t0 = time.perf_counter()
    return _critical(m, "pressure", phi, pressure_instability(m, phi, ns), ns, t0)


def pressure_instability(m: Membrane, phi: float, harmonics: tuple) -> Instability:
    """The fold and first bifurcation of the pressure path at voltage φ (checked
    arguments; see `critical_pressure`)."""
    x0, P0 = _pressure_start(m, phi, harmonics)
    return first_instability(m, "pressure", phi, x0, harmonics, mu0=P0)


def _pressure_start(m: Membrane, phi: float, harmonics) -> tuple:
    """(x0, P0): where the pressure path at voltage φ starts (see `critical_pressure`)."""
    flat_crit = flat_critical_voltage(m)
    if phi < flat_crit and is_prestretched(m):
        return m.flat_state(), 0.0
    start = _inflated_start(m, phi, harmonics)
    if start is None:
        raise InputError(
            f"voltage={phi:g} is at or beyond the critical voltage {flat_crit:.6g} of the "
            f"flat membrane at prestretch={m.prestretch:g}, and no inflated state is taut "
            "at it"
            + ("" if harmonics == (0,) else f" and stable against harmonics {span(harmonics)}")
            + ": no pressure can be held"
        )
    return start


def _compressed(m: Membrane, x, P: float, phi: float) -> bool:
    """Whether a principal stress is compressive somewhere at the state x (tension lost)."""
    l1, l2 = m.nodal_stretches(x)
    st = m.material.evaluate(l1, l2, phi)
    return bool(np.any(st.s1 < 0) or np.any(st.s2 < 0))


def _critical(m, control, fixed, inst: Instability, ns, t0) -> CriticalState:
    """The `CriticalState` of the first instability `inst` of the `control` path."""
    stats = {"fold_iterations": inst.fold.iterations if inst.fold is not None else 0}
    fold = None if inst.fold is None else float(inst.fold.mu)

    def loads_at(mu):
        return (mu, fixed) if control == "pressure" else (fixed, mu)

    if inst.bifurcation is None:
        x, mu, more = inst.fold.x, fold, {"fold": fold}
        note = ""
    else:
        b = inst.bifurcation
        stats["bifurcation_evaluations"] = b.evaluations
        x, mu = b.x, b.mu
        more = {"kind": "bifurcation", "harmonic": b.harmonic, "family": b.family, "fold": fold}
        what = "the n = 0 torsional family" if b.family == TORSION else f"harmonic n = {b.harmonic}"
        note = f"a bifurcation into {what} comes before the fold" + (
            f" (at {control}={fold:.8g})" if fold is not None else f" ({inst.fold_error})"
        )
    lost = inst.tension_lost
    if lost is not None and lost < mu:
        more["tension_lost"] = lost
        note = (note + "; " if note else "") + (
            f"the membrane has lost tension by {control}={lost:.6g} (the first path step with "
            f"a compressive principal stress), before this state: harmonics above "
            f"n = {max(ns)} (wrinkling) may go unstable first there"
        )
    elif _compressed(m, x, *loads_at(mu)):
        more["tension_lost"] = float(mu)
        note = (note + "; " if note else "") + (
            "the membrane has lost tension at this state (a compressive principal stress, "
            f"onset between the last path steps): harmonics above n = {max(ns)} (wrinkling) "
            "may go unstable before it"
        )
    if inst.bifurcation is not None and inst.bifurcation.harmonic == max(ns) > 0:
        note += (
            f"; n = {max(ns)} is the highest harmonic checked: higher ones may go unstable "
            "earlier (check more with harmonics=)"
        )
    stats["elapsed_s"] = time.perf_counter() - t0
    return _state(m, control, x, *loads_at(mu), stats, harmonics=ns, note=note, **more)


def critical_voltage(
    membrane: Membrane | MembraneSpec, pressure: float = 0.0, *, harmonics=None
) -> CriticalState:
    """The critical voltage φ_c at fixed pressure P: the first instability (normalised).

    At P = 0 the membrane stays flat and φ_c is where it loses tension, the
    zero of ω1² of the flat state (1 − λ0⁻⁶ − φ²λ0² = 0 for the neo-Hookean
    model, docs/model.md); it is 0 for an unstretched ring (λ0 = 1).  There the
    out-of-plane stiffness of every harmonic vanishes at once (∝ the tension), so
    `kind` is "loss of tension".  At P > 0 it is the first maximum of the voltage
    path at fixed P, from the equilibrium at (P, 0), or a bifurcation into a harmonic
    of `harmonics` before it (see `critical_pressure`).

    Raises
    ------
    NoEquilibriumError
        P is beyond the critical pressure at zero voltage.
    InputError
        (`NoLimitPointError`) the voltage rises without a maximum up to the material's
        limit and no bifurcation comes before, or the path starts unstable.
    """
    m = as_membrane(membrane)
    P, _ = loads(pressure, 0.0)
    ns = checked_harmonics(harmonics)
    t0 = time.perf_counter()
    if P == 0.0:
        phi = flat_critical_voltage(m)
        return _state(
            m,
            "voltage",
            m.flat_state(),
            0.0,
            phi,
            {"elapsed_s": time.perf_counter() - t0},
            kind="loss of tension",
            harmonic=None,
            family=None,
            harmonics=ns,
            tension_lost=phi,
            note="the flat membrane loses tension: the out-of-plane stiffness of every "
            "harmonic n vanishes here at once",
        )
    x0 = equilibrium_by_loading(m, P, 0.0, explain=beyond_critical).x
    inst = first_instability(m, "voltage", P, x0, ns, ds=0.02)
    return _critical(m, "voltage", P, inst, ns, t0)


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
            x0, P0 = _pressure_start(m, phi, (0,))
            Pc = first_fold(m, "pressure", phi, x0, mu0=P0).mu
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


def _inflated_start(m: Membrane, phi: float, harmonics):
    """(x, P0) of an inflated state at voltage φ and a small pressure P0, stable against
    `harmonics`, or None.

    Used where the flat state cannot start the path: an unstretched ring
    (λ0 = 1, no transverse stiffness), or a voltage past the flat loss of
    tension that inflation can still hold (the tension rises with stretch).
    """
    if not inflation_holds_tension(m, phi):
        return None
    for P0 in (1e-3, 1e-2, 0.05, 0.2):
        try:
            # phi + 0.0: a given −0.0 is 0.0, as `solve_equilibrium` makes it
            eq = equilibrium_by_loading(
                m, P0, phi + 0.0, explain=beyond_critical, harmonics=harmonics
            )
        except DemembraneError:
            continue
        if eq.stable:
            return eq.x, P0
    return None
