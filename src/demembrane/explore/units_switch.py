"""The page's units switch: the loads shown in SI or normalised (docs/model.md).

In normalised units the four load controls show P = pA/(μH), φ = Φ/(H√(μ/ε)),
φac and Ω = 2πf·A√(ρ/μ); the membrane's own constants (which make the scales) stay in SI.
The explorer always holds SI values; these functions convert at the controls only, with
the `Scales` of the last feasible case.
"""

from __future__ import annotations

from ..present import QUANTITY_UNITS, normalised, quantity, si
from .controls import Control

#: The load controls, their normalised unit (`present.QUANTITY_UNITS`) and their label in
#: normalised units.
LOADS = {
    "pressure": (QUANTITY_UNITS["pressure"], "pressure P = pA/(μH)"),
    "voltage": (QUANTITY_UNITS["voltage"], "DC voltage φ = Φ/(H√(μ/ε))"),
    "ac_voltage": (QUANTITY_UNITS["ac"], "AC amplitude φac"),
    "frequency": (QUANTITY_UNITS["omega"], "AC frequency Ω (√(μ/ρ)/A)"),
}


def shown_control(control: Control, value, units, scales):
    """(label, shown value) of `control` holding the SI `value` (its display unit); a
    normalised value is shown to 6 digits (the explorer keeps the SI value until the
    control is moved)."""
    if not units.normalised or control.key not in LOADS or scales is None or value is None:
        return control.label, value
    unit, label = LOADS[control.key]
    given = "Hz" if control.key == "frequency" else None
    return label, float(f"{float(normalised(value, unit, scales, given)):.6g}")


def from_shown(key: str, value: float, units, scales) -> float:
    """The SI value (the control's display unit) of `value` as the control shows it."""
    if not units.normalised or key not in LOADS or scales is None:
        return value
    unit, _ = LOADS[key]
    if key == "frequency":
        return float(quantity("omega", value, scales, "Hz"))
    return float(si(value, unit, scales))
