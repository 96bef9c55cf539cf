"""The forward model of an inverse design: one design's raw quantities and their gradients.

A design x (SI values of the free variables, `design_spec.Free`) is the case with those
values (`Case.with_values`).  Its raw quantities, all in SI:

* (the prestretch changes on the case's ring, a = λ0 A held: A = a/λ0)
* the natural frequencies the targets name, f = ω/2π in Hz (eq 23; `natural_modes`,
  `mode_spectrum`'s out-of-plane mode k of harmonic n for "f(n,k)"), and f1 where the
  case has an operating band;
* the critical pressure p_c at the peak voltage Φdc + Φac (Pa) and the critical voltage
  Φ_c at the design's pressure (V) (`critical_pressure`, `critical_voltage`, Fig. 4);
* at the quasi-static peak state (P, Φdc + Φac): the largest true field E = λ1λ2Φ/H
  (V/m) and the least principal true stress σ_min (eqs 18–19) over the flat prestretched
  tension σ0 = λ0 s1(λ0, λ0; 0) (dimensionless);
* the principal tongue of each r–z mode of `tongue_modes` at the operating AC amplitude
  (`MathieuReduction.principal_tongue`, signal frequencies in Hz).

Gradients d(raw)/dx: the frequencies and critical loads from the exact sensitivities
(`demembrane.sensitivities`: eigenvalue and fold derivatives); the peak-state field, the
tension and the tongue edges — quantities the sensitivities do not cover — by central
differences of the forward solve (step `FD_STEP` of each variable's box, an error ≈ 1e-8
relative: the solves converge to ~1e-12, truncation ≈ FD_STEP²).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError
from .fold_search import NoLimitPointError
from .mathieu import single_mode_reduction
from .mode_spectrum import mode_spectrum
from .modes import natural_modes
from .solve import solve_equilibrium

#: Central-difference step of the quantities without exact sensitivities, as a fraction of
#: each free variable's box (see the module docstring for the error it gives).
FD_STEP = 1e-5
#: The margin given to a critical load that does not exist (none up to the material's
#: limit): as good as an unloaded membrane.
NO_CRITICAL = 1.0
#: The margin of a state that cannot be reached (beyond the critical state at the peak).
UNREACHABLE = -1.0


@dataclass
class Raw:
    """One design's raw quantities (SI), by name: "f1", "f(2,1)" (Hz), "p_c" (Pa),
    "phi_c" (V), "field" (V/m), "tension" (σ_min/σ0), "tongue<j>_low"/"_high" (Hz);
    `absent` lists those given a fixed stand-in (no critical state, an unreachable peak
    state, a tongue below its threshold), whose gradient is zero; `grads` holds the
    gradients (in x) that came with the values (the critical loads')."""

    values: dict
    absent: set
    grads: dict = field(default_factory=dict)


class DesignModel:
    """The raw quantities of the designs of `case` with the variables `free` (SI), for
    the target frequencies `freqs` (`design_spec.Frequency`).

    needs : which groups to compute, a subset of {"pressure", "voltage", "field",
        "tension", "tongues"}.  tongue_modes : the r–z modes whose principal tongues count.
    """

    def __init__(self, case, free, freqs, needs, tongue_modes=()):
        self.case, self.free = case, tuple(free)
        self.freqs = tuple(dict.fromkeys(freqs))
        self.needs, self.tongue_modes = set(needs), tuple(tongue_modes)
        self.width = np.array([f.high - f.low for f in self.free])
        self.evaluations = 0

    # -- the design as a case ------------------------------------------------
    def case_at(self, x):
        """The case with the free variables at `x` (SI).  The prestretch changes on the
        case's ring (the frame, a = λ0 A, held): the undeformed radius is A = a/λ0."""
        kw = {f.variable.field: float(v) for f, v in zip(self.free, x)}
        if "prestretch" in kw:
            kw["radius"] = self.case.ring_radius / kw["prestretch"]
        return self.case.with_values(**kw)

    def frequencies(self, eq, scales, names=None) -> dict:
        """The frequencies (Hz) of `names` (default `self.freqs`) about the state `eq`."""
        names = self.freqs if names is None else names
        out = {}
        rz = [f.k for f in names if not f.pair]
        if rz:
            w = natural_modes(eq, count=max(rz)).omega
            out |= {f.name: float(scales.to_hz(w[f.k - 1])) for f in names if not f.pair}
        for n in sorted({f.n for f in names if f.pair}):
            ks = [f.k for f in names if f.pair and f.n == n]
            # as `sensitivities` looks for them: out-of-plane mode k among the 3k + 6 lowest
            count = min(eq.membrane.mesh.n_nodes - 2, 3 * max(ks) + 6)
            sp = mode_spectrum(eq, harmonics=[n], count=count)
            for k in ks:
                try:
                    i = sp.select(n, k)
                except InputError:
                    raise InputError(
                        f"target 'f({n},{k})': harmonic n = {n} has no out-of-plane mode "
                        f"k = {k} among its lowest {count} modes",
                        parameter="target",
                    ) from None
                out[f"f({n},{k})"] = float(scales.to_hz(sp.omega[i]))
        return out

    # -- values ---------------------------------------------------------------
    def raw(self, x, full: bool = True) -> Raw:
        """The raw quantities at `x`: the frequencies and, when `full`, the critical loads,
        the peak-state and the tongue quantities."""
        self.evaluations += 1
        case = self.case_at(x)
        setup = case.to_setup()
        m = setup.membrane.build()
        loads = setup.loads
        eq = solve_equilibrium(m, loads.pressure, loads.voltage)
        values, absent = self.frequencies(eq, case.scales), set()
        if not full:
            return Raw(values, absent)
        grads = self._criticals(case, values, absent)
        values |= self._secondary(case, setup, m, eq, absent)
        return Raw(values, absent, grads)

    def _criticals(self, case, values, absent) -> dict:
        """The critical pressure at the peak voltage and the critical voltage (SI) into
        `values`, from `sensitivities` (its critical searches, Fig. 4), which gives their
        exact gradients at once (returned; SLSQP asks for them at nearly every point)."""
        from .sensitivity import sensitivities

        params = self._parameters()
        out = {}
        jobs = []
        if "pressure" in self.needs:
            peak = case.with_values(voltage=case.voltage + case.ac_voltage)
            jobs.append(("p_c", "critical_pressure", peak))
        if "voltage" in self.needs:
            jobs.append(("phi_c", "critical_voltage", case))
        for key, q, at in jobs:
            res = _critical(
                lambda at=at, q=q: sensitivities(at, quantities=(q,), parameters=params),
                absent,
                key,
            )
            if isinstance(res, float):
                values[key] = res
            else:
                values[key] = float(res.values[q])
                out[key] = self._chain(res, q, params, case)
        return out

    def _parameters(self) -> tuple:
        """The sensitivities' parameters of the free variables (and A for λ0 on the ring)."""
        params = tuple(f.variable.parameter for f in self.free)
        return params + (("radius",) if "prestretch" in params else ())

    def _secondary(self, case, setup, m, eq, absent) -> dict:
        """The peak state's field and tension and the tongue edges (see `Raw`)."""
        loads, out = setup.loads, {}
        if self.needs & {"field", "tension"}:
            try:
                peak = (
                    eq
                    if loads.ac == 0
                    else solve_equilibrium(m, loads.pressure, loads.voltage + loads.ac)
                )
            except DemembraneError:
                peak = None
            if "field" in self.needs:
                out["field"] = np.nan if peak is None else float(np.max(peak.true_field))
                out["field"] *= case.scales.field
            if "tension" in self.needs:
                lam = m.prestretch
                s0 = lam * float(np.asarray(m.material.evaluate(lam, lam, 0.0).s1).ravel()[0])
                out["tension"] = (
                    np.nan
                    if peak is None
                    else float(min(peak.sigma1.min(), peak.sigma2.min())) / s0
                )
            if peak is None:
                absent |= {k for k in ("field", "tension") if k in out}
        for j in self.tongue_modes:
            red = single_mode_reduction(
                setup.membrane, loads.pressure, loads.voltage, mode=j, damping=setup.damping
            )
            iv = red.principal_tongue(loads.ac)
            keys = (f"tongue{j}_low", f"tongue{j}_high")
            if iv is None:
                absent |= set(keys)
                iv = (np.nan, np.nan)
            out |= {k: float(case.scales.to_hz(w)) for k, w in zip(keys, iv)}
        return out

    # -- gradients ------------------------------------------------------------
    def gradients(self, x, raw: Raw) -> dict:
        """d(raw)/dx at `x` (SI per SI unit of each free variable), by name; zero for
        the stand-ins of `raw.absent`."""
        grads = self._exact(x, raw)
        secondary = [k for k in raw.values if k not in grads]
        if secondary:
            grads |= self._differences(x, secondary, self._secondary_at)
        return {k: np.zeros(len(self.free)) if k in raw.absent else g for k, g in grads.items()}

    def _exact(self, x, raw: Raw) -> dict:
        """The frequencies' gradients from `sensitivities`, and the critical loads' that
        came with their values (zero for a stand-in)."""
        from .sensitivity import sensitivities

        params = self._parameters()
        case = self.case_at(x)
        out = {}
        names = tuple(f.name for f in self.freqs)
        if names:
            res = sensitivities(case, quantities=names, parameters=params)
            out |= {q: self._chain(res, q, params, case) for q in names}
        for key in ("p_c", "phi_c"):
            if key in raw.values:
                out[key] = raw.grads.get(key, np.zeros(len(self.free)))
        return out

    def _chain(self, res, q: str, params, case) -> np.ndarray:
        """dq/dx of the free variables from the sensitivities `res` (SI): on the ring,
        dq/dλ0|a = ∂q/∂λ0|A − (A/λ0) ∂q/∂A, since A = a/λ0."""
        out = np.array([_si(res, q, f.variable.parameter) for f in self.free])
        for i, f in enumerate(self.free):
            if f.name == "prestretch":
                d_radius = _si(res, q, "radius")
                if np.isnan(d_radius) and case.pressure == 0:
                    # at p = 0 the normalised P = pA/(μH) is 0 for every A, so A enters q
                    # only through its own unit, and the chain rule's ∂q/∂P·∂P/∂A is 0·∞
                    # (the critical voltage's slope in P is unbounded at P = 0): take 0
                    d_radius = 0.0 if q.startswith("critical") else d_radius
                out[i] -= case.radius / case.prestretch * d_radius
        return out

    def _differences(self, x, names, fn) -> dict:
        """Central differences of the raw quantities `names` of `fn(x)` (`FD_STEP`)."""
        out = {k: np.zeros(len(self.free)) for k in names}
        for i, f in enumerate(self.free):
            h = FD_STEP * self.width[i]
            lo, hi = np.array(x, float), np.array(x, float)
            lo[i], hi[i] = max(x[i] - h, f.low), min(x[i] + h, f.high)
            a, b = fn(lo), fn(hi)
            for k in names:
                if k in a and k in b:
                    out[k][i] = (b[k] - a[k]) / (hi[i] - lo[i])
        return out

    def _secondary_at(self, x) -> dict:
        case = self.case_at(x)
        setup = case.to_setup()
        m = setup.membrane.build()
        eq = solve_equilibrium(m, setup.loads.pressure, setup.loads.voltage)
        return self._secondary(case, setup, m, eq, set())


def _si(res, q: str, p: str) -> float:
    """dq/dp in SI from a sensitivities result; 0 where q does not depend on p."""
    row = res.si[q]
    return float(row.get(p, 0.0)) if hasattr(row, "get") else float(row[p])


def _critical(compute, absent: set, key: str):
    """The result of `compute` (a critical load's sensitivities), or a stand-in (SI)
    recorded in `absent`: +inf where no critical state exists up to the material's limit
    (margin `NO_CRITICAL`), 0 where no load at all can be held (margin `UNREACHABLE`)."""
    try:
        return compute()
    except NoLimitPointError:
        absent.add(key)
        return float("inf")
    except InputError:
        absent.add(key)
        return 0.0
