"""One sample of `uncertainty`: a case's frequencies, critical loads and apex height in SI.

The forward solve is the nominal case's, made cheap by starting from the nominal's states
(measured on vhb4905, static mesh, 2 cores: equilibrium 1.3 ms, 7 modes 2.8 ms, but a full
critical search 410 ms in pressure and 270 ms in voltage — the continuation from the flat
state with every harmonic watched):

* each critical load that the nominal case reaches at a fold (ω1 → 0 of the r–z problem,
  no bifurcation before it) is refined from the nominal's fold by the minimally augmented
  system (`solvers.fold.refine_fold`: 1–4 Newton steps, 2–10 ms), then checked to be
  the *first* instability of the sample: the tangent is positive semi-definite there
  (K + 10⁻⁸·M positive definite: no direction already unstable, so the branch up to it
  is the stable one), the fold is a maximum of the load along the path
  (μ'' = −vᵀD²F[v,v] / vᵀF_μ < 0), its apex lies within 25% of the nominal fold's, and
  every harmonic family watched by the full search is still stable at it (lowest ω² > 0,
  i.e. its stiffness K_n positive definite: one banded Cholesky factorisation each).
  Where a check fails, or the nominal's first instability is no fold, the sample runs the
  full search (`critical_pressure` / `critical_voltage`);
* the equilibrium at the operating load starts from the nominal's state
  (`solve_equilibrium(initial=...)`), once the load is known to lie below the critical ones.

A sample beyond a critical load, or without equilibrium at its operating load, is a
failure with its reason (`status`, loads in SI) that keeps its critical loads and margins
(negative beyond the load): only its frequencies and apex height, which do not exist, are
NaN.  A sample with an inadmissible value has no number at all.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError, NoEquilibriumError
from ..membrane import as_membrane
from ..scaling import loads_in_si
from ..solvers.banded import is_positive_definite
from ..solvers.fold import refine_fold
from .bifurcation import watched_families
from .critical import critical_pressure, critical_voltage
from .fold_search import NoLimitPointError
from .harmonic_stability import DEFAULT_HARMONICS, harmonic_numbers, stiffness_positive
from .modes import natural_modes
from .problem import load_problem
from .solve import solve_equilibrium

#: The relative shift σ of the semi-definiteness check K + σM ≻ 0 at a refined fold: the
#: fold's own eigenvalue is ~1e-10 (refined to 1e-10 in the load), the others O(1).
PSD_SHIFT = 1e-8
#: How far (relative) a sample's fold apex may lie from the nominal's for the warm start.
APEX_WINDOW = 0.25


@dataclass(frozen=True)
class Fold:
    """A fold to start from: state x, load μ, null vector v, apex (A); kind of the nominal."""

    x: np.ndarray
    mu: float
    null: np.ndarray
    apex: float
    fixed: float = 0.0  # the other load, at which the fold was found
    dx: np.ndarray | None = None  # d x / d fixed and d μ / d fixed (a secant): the predictor
    dmu: float = 0.0

    def start(self, fixed: float) -> tuple[np.ndarray, float]:
        """(x, μ) predicted at the other load `fixed`, to the first order in its change."""
        if self.dx is None:
            return self.x, self.mu
        d = fixed - self.fixed
        return self.x + d * self.dx, self.mu + d * self.dmu


@dataclass(frozen=True)
class Reference:
    """What every sample starts from: the nominal's equilibrium state and folds (None:
    the nominal's first instability is no fold, so samples run the full search)."""

    x: np.ndarray
    pressure_fold: Fold | None
    voltage_fold: Fold | None
    modes: int
    harmonics: tuple = field(default_factory=tuple)
    #: control ("pressure", "voltage") -> why the nominal case has no such critical load
    #: (e.g. a stiffening material holds every pressure): samples skip that load
    absent: dict = field(default_factory=dict)

    def missing(self) -> set:
        """The quantities the nominal case lacks (the critical load and its margin)."""
        return {q for c in self.absent for q in (f"critical_{c}", f"{c}_margin")}


def quantity_names(modes: int) -> list[str]:
    """The quantities of a sample, in order: f1 … f_modes, the critical loads, margins, apex."""
    return [f"f{k + 1}" for k in range(modes)] + [
        "critical_pressure",
        "critical_voltage",
        "pressure_margin",
        "voltage_margin",
        "apex",
    ]


def reference(case, modes: int) -> Reference:
    """The nominal case's `Reference` (full critical searches, with every harmonic)."""
    setup = case.to_setup("static")
    m = as_membrane(setup.membrane)
    ns = harmonic_numbers(f"0:{DEFAULT_HARMONICS}")  # what the full search watches
    P, phi = setup.loads.pressure, setup.loads.voltage
    folds, absent = [], {}
    for control, fixed in (("pressure", phi), ("voltage", P)):
        try:
            crit = (critical_pressure if control == "pressure" else critical_voltage)(m, fixed)
        except NoLimitPointError as exc:
            absent[control] = str(exc).splitlines()[0]
            folds.append(None)
            continue
        folds.append(_nominal_fold(m, control, fixed, crit))
    eq = solve_equilibrium(m, P, phi)
    return Reference(np.array(eq.x), *folds, modes, ns, absent)


def _nominal_fold(m, control, fixed, crit) -> Fold | None:
    """The nominal's fold with its null vector, or None where the first instability is
    no fold (a bifurcation, or the flat membrane's loss of tension at P = 0)."""
    if crit.kind != "fold":
        return None
    mu = crit.pressure if control == "pressure" else crit.voltage
    problem = load_problem(m, control, fixed)
    K = problem.fun(crit.x, mu)[1]
    b = np.linalg.eigh(_dense(K, m.bandwidth))[1][:, 0]  # the null vector at the fold
    res = refine_fold(*problem, m.bandwidth, crit.x, mu, b)
    if not res.converged:
        return None
    h = 1e-4 * max(abs(fixed), 1e-2)  # a secant in the other load, for the predictor
    nxt = refine_fold(*load_problem(m, control, fixed + h), m.bandwidth, res.x, res.mu, b)
    dx, dmu = (None, 0.0)
    if nxt.converged:
        dx, dmu = (nxt.x - res.x) / h, float(nxt.mu - res.mu) / h
    return Fold(
        np.array(res.x), float(res.mu), np.array(res.null_vector), float(res.x[0]), fixed, dx, dmu
    )


def _dense(band, u):
    from ..solvers.banded import to_dense

    return to_dense(band, u)


class _Beyond(NoEquilibriumError):
    """A load at or beyond the sample's critical load (no equilibrium there); `values`
    holds what the sample still has: its critical loads and (negative) margins."""

    def __init__(self, message: str, values: list):
        super().__init__(message)
        self.values = values


class _Partial(Exception):
    """A sample whose critical loads are known but whose equilibrium failed (`cause`)."""

    def __init__(self, cause: Exception, values: list):
        super().__init__(str(cause))
        self.cause, self.values = cause, values


def solve_sample(item) -> dict:
    """{"status": "ok" | reason, "values": [...] (SI, `quantity_names` order) or None}
    of one sample; `item` is (case, {"section.key": value} of the sample, `Reference`).
    A sample beyond a critical load, or without equilibrium at its operating load, keeps
    its critical loads and margins, NaN for the frequencies and the apex."""
    case, values, ref = item
    scales = getattr(case, "scales", None)
    try:
        return {"status": "ok", "values": _solve(case.with_spread_values(values), ref)}
    except _Beyond as exc:
        return {"status": f"beyond a critical load: {_line(exc, scales)}", "values": exc.values}
    except _Partial as exc:
        return {**_failure(exc.cause, scales), "values": exc.values}
    except Exception as exc:  # noqa: BLE001 — `_failure` re-raises what is no model error
        return _failure(exc, scales)


def _failure(exc: Exception, scales) -> dict:
    """{"status": reason (SI), "values": None} of a model error; anything else re-raised."""
    kinds = (
        (NoEquilibriumError, "no equilibrium"),
        (NoLimitPointError, "no critical load"),  # the nominal has the load, this sample none
        (InputError, "inadmissible"),
        (DemembraneError, "numerical failure"),
    )
    for kind, why in kinds:
        if isinstance(exc, kind):
            return {"status": f"{why}: {_line(exc, scales)}", "values": None}
    raise exc


def _line(exc, scales=None) -> str:
    """The first line of `exc`'s message, its normalised loads in SI where `scales` is
    given (`scaling.loads_in_si`)."""
    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return loads_in_si(text, scales)


def _solve(case, ref: Reference) -> list[float]:
    """The sample's values (`quantity_names` order, SI); `_Beyond` or `_Partial` carry
    the critical loads and margins of a sample with no (stable) equilibrium."""
    setup = case.to_setup("static")
    m = _membrane(setup.membrane)
    s = case.scales
    P, phi = setup.loads.pressure, setup.loads.voltage
    Pc, phic = _critical_loads(m, setup.membrane, P, phi, ref)
    pc, vc = float(s.from_pressure(Pc)), float(s.from_voltage(phic))
    loads = [pc, vc, pc - case.pressure, vc - case.voltage - case.ac_voltage]
    missing = [np.nan] * ref.modes
    if not P < Pc:
        raise _Beyond(
            f"pressure {s.from_pressure(P):.6g} Pa ≥ the critical {pc:.6g} Pa",
            missing + loads + [np.nan],
        )
    if not phi < phic:
        raise _Beyond(
            f"voltage {s.from_voltage(phi):.6g} V ≥ the critical {vc:.6g} V",
            missing + loads + [np.nan],
        )
    try:
        eq = solve_equilibrium(m, P, phi, initial=ref.x)
        omega = natural_modes(eq, count=ref.modes).omega
    except DemembraneError as exc:
        raise _Partial(exc, missing + loads + [np.nan]) from None
    return [*(float(f) for f in s.to_hz(omega)), *loads, float(eq.apex_height * s.length)]


def _critical_loads(m, key, P: float, phi: float, ref: Reference) -> tuple[float, float]:
    """(P_c at the sample's φ, φ_c at its P), normalised; NaN where the nominal has no
    such load (`Reference.absent`).  A critical load is 0 where the other load alone is
    at or beyond its own critical load at zero of this one (no stable state at any
    value of it: the limit of the fold curve), so a sample beyond one critical load
    still has both, and a negative margin."""
    folds = {"pressure": ref.pressure_fold, "voltage": ref.voltage_fold}

    def crit(control: str, fixed: float) -> float:
        if control in ref.absent:
            return np.nan
        other = "voltage" if control == "pressure" else "pressure"
        try:
            return _critical(m, key, control, fixed, folds[control], ref.harmonics)
        except DemembraneError:
            if fixed > 0 and fixed >= crit(other, 0.0):  # False where NaN (absent)
                return 0.0
            raise

    Pc = crit("pressure", phi)
    if P > 0 and P >= Pc and "voltage" not in ref.absent:  # beyond in pressure (not NaN)
        phic = 0.0 if P >= (Pc if phi == 0 else crit("pressure", 0.0)) else crit("voltage", P)
    else:
        phic = crit("voltage", P)
    return Pc, phic


_MEMBRANES: dict = {}


def _membrane(spec):
    """The `Membrane` of `spec`, built once per worker (20 ms; most spreads keep it).  Keyed
    by the spec itself (its equality compares λ0, mₑ, the mesh and the material exactly,
    a formula's text and every constant), never by its printed form, which rounds."""
    if spec not in _MEMBRANES:
        if len(_MEMBRANES) > 64:
            _MEMBRANES.clear()
        _MEMBRANES[spec] = as_membrane(spec)
    return _MEMBRANES[spec]


_CRITICAL: dict = {}


def _critical(m, spec_key, control, fixed, fold: Fold | None, harmonics) -> float:
    """The critical load (normalised): refined from `fold` where it checks, else searched.
    Kept per worker by its exact normalised problem (membrane, control, fixed load): the
    same problem has the same answer (at φ = 0, e.g., the critical pressure P_c is one
    number for any spread of μ, ρ, H, A or εr)."""
    key = (spec_key, control, float(fixed))
    if key not in _CRITICAL:
        if len(_CRITICAL) > 4096:
            _CRITICAL.clear()
        _CRITICAL[key] = _search_critical(m, control, fixed, fold, harmonics)
    return _CRITICAL[key]


def _search_critical(m, control, fixed, fold: Fold | None, harmonics) -> float:
    if fold is not None:
        mu = _warm_fold(m, control, fixed, fold, harmonics)
        if mu is not None:
            return mu
    if control == "voltage" and fixed == 0.0:
        return critical_voltage(m, 0.0).voltage
    if control == "pressure":
        return critical_pressure(m, fixed).pressure
    return critical_voltage(m, fixed).voltage


def _warm_fold(m, control, fixed, fold: Fold, harmonics) -> float | None:
    """The fold refined from the nominal's, or None where it fails a check (module doc)."""
    problem = load_problem(m, control, fixed)
    r = refine_fold(*problem, m.bandwidth, *fold.start(fixed), fold.null)
    if not (r.converged and r.mu > 0):
        return None
    if abs(r.x[0] - fold.apex) > APEX_WINDOW * abs(fold.apex):
        return None
    K = problem.fun(r.x, r.mu)[1]
    if not is_positive_definite(K + PSD_SHIFT * m.mass(), m.bandwidth):
        return None
    v = r.null_vector
    F = problem.resid(r.x, r.mu)
    eps = 1e-4 * max(1.0, np.linalg.norm(r.x, np.inf)) / max(1.0, np.linalg.norm(v, np.inf))
    d2 = (problem.resid(r.x + eps * v, r.mu) - 2 * F + problem.resid(r.x - eps * v, r.mu)) / eps**2
    fmu = float(v @ problem.dfun(r.x, r.mu))
    if not (fmu != 0 and -float(v @ d2) / fmu < 0):
        return None
    P, phi = (r.mu, fixed) if control == "pressure" else (fixed, r.mu)
    g = m.gauss_state(np.asarray(r.x, float), phi)
    for n, family in watched_families(harmonics):  # lowest ω² > 0 ⇔ K_n ≻ 0 (Cholesky)
        if not stiffness_positive(m, g, P, n, family):
            return None
    return float(r.mu)
