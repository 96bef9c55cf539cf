"""`sensitivities`: how the natural frequencies, the critical loads and the apex height
change with every parameter of the membrane (issue 18, item 1).

The derivatives of the normalised model (`sensitivity_core`: exact eigenvalue, fold and
state sensitivities) are carried to the physical parameters by the chain rule of
`scaling.chain_rule`: μ, ε, H and A enter the normalised loads P = pA/(μH) and
φ = Φ/(H√(μ/ε)) at fixed p (Pa) and Φ (V), and the SI unit of each quantity
(frequencies √(μ/ρ)/A, pressures μH/A, voltages H√(μ/ε), lengths A; docs/model.md).
"""

from __future__ import annotations

import re
import time

import numpy as np

from ..errors import InputError
from ..membrane import Setup
from ..membrane.harmonics import RZ
from ..scaling import PARAMETER_UNITS, PHYSICAL_PARAMETERS, Scales, chain_rule, physical_value
from . import sensitivity_core as core
from .fold_search import NoLimitPointError
from .sensitivity_result import Sensitivities

#: The quantities by default.
DEFAULT_QUANTITIES = ("f1", "critical_pressure", "critical_voltage", "apex")
#: The normalised unit of each kind of quantity (docs/model.md) and its SI (display) unit.
QUANTITY_UNITS = {
    "f": ("sqrt(mu/rho)/A", "Hz"),
    "critical_pressure": ("mu*H/A", "Pa"),
    "critical_voltage": ("H*sqrt(mu/epsilon)", "V"),
    "apex": ("A", "m"),
}
#: The normalised unit of each physical parameter (a run without a case).
NORMALISED_PARAMETER_UNITS = {
    "shear_modulus": "mu",
    "permittivity": "epsilon",
    "density": "rho",
    "thickness": "H",
    "radius": "A",
    "pressure": "mu*H/A",
    "voltage": "H*sqrt(mu/epsilon)",
}
_ACCEPTED_QUANTITIES = (
    "f1, f2, … (axisymmetric r–z mode k), f(n,k) (harmonic n, out-of-plane mode k), "
    "critical_pressure, critical_voltage, apex"
)
_MODE = re.compile(r"^f([0-9]+)$")
_HARMONIC = re.compile(r"^f\(\s*([0-9]+)\s*,\s*([0-9]+)\s*\)$")


def parse_quantity(name) -> tuple:
    """("mode", 0, k) for "fk", ("harmonic", n, k) for "f(n,k)", or (name,) for a critical
    load or the apex; `InputError` naming the key and the accepted names otherwise."""
    text = str(name).strip() if isinstance(name, str) else None
    if text in QUANTITY_UNITS and text != "f":
        return (text,)
    hit = _MODE.match(text or "")
    if hit:
        k = int(hit[1])
        if k < 1:
            raise InputError(f"quantity {name!r}: modes count from f1", parameter="quantities")
        return ("mode", 0, k)
    hit = _HARMONIC.match(text or "")
    if hit:
        n, k = int(hit[1]), int(hit[2])
        if k < 1:
            raise InputError(
                f"quantity {name!r}: modes count from k = 1, e.g. f({n},1)", parameter="quantities"
            )
        return ("harmonic", n, k)
    raise InputError(
        f"unknown quantity {name!r}; accepted: {_ACCEPTED_QUANTITIES}", parameter="quantities"
    )


def accepted_parameters(m) -> tuple[str, ...]:
    """The parameter names of membrane `m`, in the order of the output."""
    return (
        "prestretch",
        "pressure",
        "voltage",
        "shear_modulus",
        *core.material_parameters(m),
        "permittivity",
        "density",
        "thickness",
        "radius",
        "electrode_mass",
    )


def _names(given, accepted, what: str) -> tuple:
    if isinstance(given, str):
        given = (given,)
    out = []
    for g in given:
        if g not in accepted:
            raise InputError(
                f"unknown {what[:-1]} {g!r}; accepted: {', '.join(accepted)}", parameter=what
            )
        if g not in out:
            out.append(g)
    if not out:
        raise InputError(f"{what} must name at least one of {', '.join(accepted)}", parameter=what)
    return tuple(out)


def _setup(setup_or_case, mesh):
    """(Setup, Scales or None, case name or None) of the argument: a case is anything with
    `to_setup` and `scales` (`cases.Case`, a layer above this one)."""
    if isinstance(getattr(setup_or_case, "scales", None), Scales) and hasattr(
        setup_or_case, "to_setup"
    ):
        return setup_or_case.to_setup(mesh), setup_or_case.scales, setup_or_case.name
    if isinstance(setup_or_case, Setup):
        return setup_or_case, None, None
    raise InputError(
        f"setup_or_case must be a demembrane.Case (load_case) or a Setup, got {setup_or_case!r}",
        parameter="setup_or_case",
    )


def sensitivities(
    setup_or_case,
    quantities=DEFAULT_QUANTITIES,
    parameters=None,
    *,
    mesh="static",
    harmonics=None,
) -> Sensitivities:
    """d q / d p for each quantity q and parameter p, as elasticities and in SI.

    Parameters
    ----------
    setup_or_case : Case or Setup
        A case (`load_case`, SI units: the values and derivatives in SI, frequencies in
        Hz) or a normalised `Setup` (values normalised: ω in √(μ/ρ)/A, P, φ, lengths in A;
        a physical parameter per unit of its own scale, μ = ε = ρ = H = A = 1).  Its
        membrane (with a case, on `mesh`) and static loads P, φdc.
    quantities : sequence of str
        "f1", "f2", … (axisymmetric r–z mode k, as `natural_modes`; the paper's ω_k),
        "f(n,k)" (harmonic n, out-of-plane mode k, as `ModeSpectrum.select`),
        "critical_pressure" (at the setup's φdc), "critical_voltage" (at its P), "apex"
        (apex height z(0)).
    parameters : sequence of str, optional
        "prestretch" (λ0), "pressure" (p), "voltage" (Φdc), "shear_modulus" (μ), each
        material constant by name (e.g. "jm"), "permittivity" (ε), "density" (ρ),
        "thickness" (H), "radius" (A), "electrode_mass" (mₑ); default all.  μ, ε, ρ, H
        and A are varied at fixed physical loads p, Φ and at fixed mₑ.
    mesh : the mesh of a case's membrane (a preset name or `MeshSpec`).
    harmonics : what the critical states are checked against (`critical_pressure`).

    Returns `Sensitivities`: ``values[q]``, ``si[q][p]`` (d q/d p), ``elasticity[q][p]``
    (d ln q/d ln p, NaN where p or q is 0).  Unknown names, or a mode that does not exist,
    raise `InputError` naming the key.
    """
    t0 = time.perf_counter()
    setup, scales, case = _setup(setup_or_case, mesh)
    m = setup.membrane.build()
    P, phi = setup.loads.pressure, setup.loads.voltage
    parsed = {q: parse_quantity(q) for q in _strings(quantities, "quantities")}
    accepted = accepted_parameters(m)
    names = accepted if parameters is None else _names(parameters, accepted, "parameters")
    model = tuple(n for n in names if n not in PHYSICAL_PARAMETERS)
    if set(names) & {*PHYSICAL_PARAMETERS, "pressure", "voltage"}:  # the chain rule's
        model = tuple(dict.fromkeys((*model, "pressure", "voltage")))
    ev = _Evaluator(m, P, phi, model, harmonics)
    values, derivs = {}, {}
    for q, spec in list(parsed.items()):
        try:
            values[q], derivs[q] = ev.quantity(spec)
        except NoLimitPointError as exc:
            # a critical load the case does not have (a stiffening material has no limit
            # point in pressure): left out of the default list, noted; asked for, an error
            if quantities is not DEFAULT_QUANTITIES:
                raise
            del parsed[q]
            ev.notes.append(f"{q} left out: {exc}")
    return _result(m, setup, scales, case, values, derivs, names, parsed, ev, t0)


def _strings(given, what):
    if isinstance(given, str):
        given = (given,)
    try:
        out = tuple(dict.fromkeys(given))
    except TypeError:
        raise InputError(
            f"{what} must be a sequence of names, got {given!r}", parameter=what
        ) from None
    if not out:
        raise InputError(f"{what} must name at least one quantity", parameter=what)
    return out


class _Evaluator:
    """The normalised value and model-parameter derivatives of each quantity, sharing
    the equilibrium and its state derivatives dx₀/dθ."""

    def __init__(self, m, P, phi, model, harmonics):
        self.m, self.P, self.phi, self.model, self.harmonics = m, P, phi, model, harmonics
        self._eq = self._K = None
        self._dx = {}
        self.notes = []

    @property
    def eq(self):
        if self._eq is None:
            from .solve import solve_equilibrium

            self._eq = solve_equilibrium(self.m, self.P, self.phi)
            self._K = self._eq.tangent()
        return self._eq

    def dx(self, name):
        if name not in self._dx:
            eq = self.eq
            self._dx[name] = core.state_derivative(self.m, eq.x, self.P, self.phi, name, self._K)
        return self._dx[name]

    def quantity(self, spec):
        kind = spec[0]
        if kind == "apex":
            return self.eq.apex_height, {n: float(self.dx(n)[0]) for n in self.model}
        if kind in ("critical_pressure", "critical_voltage"):
            return self._critical(kind.split("_")[1])
        eig = self._eigen(spec)
        w = np.sqrt(eig.w2)
        out = {}
        for n in self.model:
            v = None if n == "electrode_mass" else self.dx(n)
            out[n] = eig.derivative(n, v) / (2.0 * w)
        return float(w), out

    def _eigen(self, spec):
        eq = self.eq
        _, n, k = spec
        if spec[0] == "mode":
            return core.eigenpair(self.m, eq.x, self.P, self.phi, 0, RZ, k - 1, self._K)
        family, index = _harmonic_mode(eq, n, k)
        return core.eigenpair(self.m, eq.x, self.P, self.phi, n, family, index, self._K)

    def _critical(self, control):
        from .critical import critical_pressure, critical_voltage

        m = self.m
        if control == "pressure":
            cs = critical_pressure(m, self.phi, harmonics=self.harmonics)
        else:
            cs = critical_voltage(m, self.P, harmonics=self.harmonics)
        x, Pc, fc = cs.x, cs.pressure, cs.voltage
        out = {}
        for n in self.model:
            if cs.kind == "fold":
                out[n] = core.fold_derivative(m, x, Pc, fc, control, n)
            elif cs.kind == "bifurcation":
                out[n] = core.bifurcation_derivative(
                    m, x, Pc, fc, control, cs.harmonic, cs.family, n
                )
            else:
                out[n] = core.tension_derivative(m, fc, n)
        if cs.kind != "fold":
            self.notes.append(
                f"critical {control}: {cs.kind}" + (f" ({cs.note})" if cs.note else "")
            )
        return float(cs.value), out


def _harmonic_mode(eq, n: int, k: int) -> tuple[str, int]:
    """(family, 0-based index within it) of out-of-plane mode k of harmonic n."""
    from .harmonic_stability import harmonic_numbers
    from .mode_spectrum import mode_spectrum

    harmonic_numbers(n, "quantities")
    count = min(eq.membrane.mesh.n_nodes - 2, 3 * k + 6)
    sp = mode_spectrum(eq, harmonics=[n], count=count)
    try:
        i = sp.select(n, k)
    except InputError:
        raise InputError(
            f"quantity 'f({n},{k})': harmonic n = {n} has no out-of-plane mode k = {k} among "
            f"its lowest {count} modes on this mesh",
            parameter="quantities",
        ) from None
    fam = sp.family[i]
    same = (sp.harmonic == n) & (sp.family == fam)
    return str(fam), int(np.count_nonzero(same[:i]))


def _result(m, setup, scales, case, values, derivs, names, parsed, ev, t0) -> Sensitivities:
    """The SI (or normalised) derivatives and elasticities of every quantity."""
    si_run = scales is not None
    s = scales if si_run else Scales(1.0, 1.0, 1.0, 1.0, 1.0)
    loads = {"pressure": setup.loads.pressure, "voltage": setup.loads.voltage}
    pvals, punits = {}, {}
    for p in names:
        if p in PARAMETER_UNITS:
            pvals[p] = physical_value(s, p, loads)
            punits[p] = PARAMETER_UNITS[p] if si_run else NORMALISED_PARAMETER_UNITS[p]
        else:
            pvals[p], punits[p] = core.parameter_value(m, *loads.values(), p), "1"
    qvals, qunits, si, el = {}, {}, {}, {}
    for q, spec in parsed.items():
        unit, display = QUANTITY_UNITS["f" if spec[0] in ("mode", "harmonic") else spec[0]]
        to = display if si_run and display == "Hz" else None
        S = float(s.to_si(1.0, unit, to))
        d = derivs[q]
        phys = chain_rule(values[q], unit, d, loads, s, to) if "pressure" in d else {}
        si[q] = {p: (phys[p] if p in phys else S * d[p]) + 0.0 for p in names}
        qvals[q] = S * values[q]
        qunits[q] = display if si_run else unit
        el[q] = {p: _elasticity(si[q][p], pvals[p], qvals[q]) for p in names}
    return Sensitivities(
        tuple(parsed),
        tuple(names),
        qvals,
        si,
        el,
        qunits,
        pvals,
        punits,
        case=case,
        scales=scales,
        notes=tuple(ev.notes),
        stats={"elapsed_s": time.perf_counter() - t0, "unknowns": m.n_dof},
    )


def _elasticity(d: float, p: float, q: float) -> float:
    """d ln q / d ln p = (dq/dp)·p/q; NaN where p or q is 0 (then the SI value holds)."""
    if p == 0 or q == 0 or not np.isfinite(d):
        return float("nan")
    return float(d * p / q)
