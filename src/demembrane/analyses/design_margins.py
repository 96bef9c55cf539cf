"""The constraints of an inverse design as normalised margins, with their gradients.

Each constraint is a margin g (a fraction, ≥ its required least value m) computed from a
design's raw quantities (`design_model.Raw`, SI) and its gradient from theirs:

* critical pressure: g = 1 − p/p_c, p_c at the peak voltage Φdc + Φac (Fig. 4);
* critical voltage: g = 1 − (Φdc + Φac)/Φ_c, Φ_c at the design's pressure;
* breakdown field: g = 1 − E/E_b, E the largest true field at the peak state;
* tension: g = σ_min/σ0, the least principal true stress at the peak state over the flat
  prestretched tension (eqs 18–19), required ≥ 0 (no loss of tension);
* band: a signal frequency, or an interval of them, that drives the fundamental mode
  super- or subharmonically (ω1/2, 2ω1; paper §6) or lies in a principal tongue at the
  operating AC amplitude, outside the operating band [lo, hi]: g = (lo − b)/lo below it,
  (a − hi)/hi above it — the larger of the two, or for the optimiser the side chosen at
  its start (each side is smooth, their maximum is not).  With Φdc = 0 the excitation
  is at twice the signal frequency (eq 25), so the signal frequencies halve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .design_model import NO_CRITICAL, UNREACHABLE


@dataclass(frozen=True)
class Constraint:
    """A constraint: its `name`, `required` least margin and `kind` ("pressure",
    "voltage", "field", "tension", "band"); band items name their interval's raw keys
    (`low`, `high`) or the fundamental's multiple `factor` (excitation = factor·f1)."""

    name: str
    required: float
    kind: str
    low: str | None = None
    high: str | None = None
    factor: float | None = None


def constraints(case, free, margins, tongue_modes) -> list[Constraint]:
    """The constraints of designs of `case` with the variables `free`: a critical margin
    wherever that load is present or free, the field where the case gives a breakdown
    field, the tension always, and the band items where the case has an operating band."""
    names = {f.name for f in free}
    out = []
    if case.pressure > 0 or "pressure" in names:
        out.append(Constraint("critical pressure", margins.critical, "pressure"))
    if case.voltage + case.ac_voltage > 0 or "voltage" in names:
        out.append(Constraint("critical voltage", margins.critical, "voltage"))
    if case.breakdown_field is not None:
        out.append(Constraint("breakdown field", margins.field, "field"))
    out.append(Constraint("tension", 0.0, "tension"))
    if case.band is not None:
        out.append(Constraint("ω1/2 (superharmonic)", margins.band, "band", factor=0.5))
        out.append(Constraint("2ω1 (subharmonic)", margins.band, "band", factor=2.0))
        for j in tongue_modes:
            out.append(
                Constraint(
                    f"tongue of mode {j}",
                    margins.band,
                    "band",
                    low=f"tongue{j}_low",
                    high=f"tongue{j}_high",
                )
            )
    return out


def needs(cons) -> set:
    """The raw groups the constraints `cons` need (`DesignModel`'s `needs`)."""
    return {c.kind for c in cons if c.kind != "band"} | (
        {"tongues"} if any(c.low for c in cons) else set()
    )


@dataclass(frozen=True)
class At:
    """A design: its case (SI), the position of each free variable by name and the
    width of each one's box (x = low + u·width: the gradients are in u)."""

    case: object
    index: dict
    width: np.ndarray

    def unit(self, name: str) -> np.ndarray:
        """d(variable `name`)/du: its box width at its position if it is free, else 0."""
        e = np.zeros(len(self.index))
        if name in self.index:
            e[self.index[name]] = self.width[self.index[name]]
        return e


def margin(c: Constraint, design, raw, grads=None, side=None):
    """(g, dg/dx) of constraint `c` at the design `design` (its case, SI, and the index of
    each free variable by name), from the raw values and gradients (None: no gradient).
    `side` ("below"/"above") fixes a band item's side; None takes the larger margin."""
    v, a = raw.values, raw.absent
    zero = np.zeros(len(design.index))
    dv = grads if grads is not None else {}
    case = design.case
    if c.kind == "pressure":
        return _ratio(case.pressure, design.unit("pressure"), v["p_c"], dv.get("p_c"), "p_c" in a)
    if c.kind == "voltage":
        pk = case.voltage + case.ac_voltage
        return _ratio(pk, design.unit("voltage"), v["phi_c"], dv.get("phi_c"), "phi_c" in a)
    if c.kind == "field":
        if "field" in a:
            return UNREACHABLE, zero
        eb = case.breakdown_field
        return 1 - v["field"] / eb, -dv.get("field", zero) / eb
    if c.kind == "tension":
        if "tension" in a:
            return UNREACHABLE, zero
        return v["tension"], dv.get("tension", zero)
    return _band(c, case, v, dv, a, zero, side)


def _ratio(load, dload, critical, dcritical, absent):
    """g = 1 − load/critical and its gradient (`dload`: d(load)/dx)."""
    if absent:
        return (NO_CRITICAL if np.isinf(critical) else UNREACHABLE), np.zeros_like(dload)
    dc = np.zeros_like(dload) if dcritical is None else dcritical
    return 1 - load / critical, -dload / critical + load / critical**2 * dc


def _band(c, case, v, dv, absent, zero, side):
    lo, hi = case.band
    if c.factor is not None:
        k = c.factor * (1.0 if case.voltage > 0 else 0.5)  # signal per excitation, eq 25
        a = b = k * v["f1"]
        da = db = k * dv.get("f1", zero)
    elif c.low in absent:
        return NO_CRITICAL, zero  # below its threshold: no tongue at this amplitude
    else:
        a, b = v[c.low], v[c.high]
        da, db = dv.get(c.low, zero), dv.get(c.high, zero)
    below, above = (lo - b) / lo, (a - hi) / hi
    if side == "below" or (side is None and below >= above):
        return below, -db / lo
    return above, da / hi


def side_of(c: Constraint, design, raw) -> str | None:
    """The side of the band a band item is on at `raw` (the larger margin), else None."""
    if c.kind != "band":
        return None
    g_below = margin(c, design, raw, side="below")[0]
    g_above = margin(c, design, raw, side="above")[0]
    return "below" if g_below >= g_above else "above"
