"""The explorer's controls and the case they describe (no Panel here).

Each `Control` is one entry of a case file (`cases.schema`) shown in a display unit (Pa,
V, kPa, mm, …).  An `Explorer` holds a base case's entries (a preset or a case file) and
the controls' values; `Explorer.entries()` writes the values back into the entries as
quantity strings ("26.5 kPa"), so the case is read by the same checked reader as every
command (`cases.case_from_entries`) and the exported TOML (`Explorer.to_toml`) loads with
``demembrane modes --case FILE`` to the same state.  No value typed on the page is ever
evaluated: each is a float from a numeric widget, checked here and by the case reader.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

from ..cases import load
from ..cases.case import Case
from ..cases.schema import MODEL_PARAMS, MODELS
from ..errors import InputError
from ..scaling import in_display_unit


@dataclass(frozen=True)
class Control:
    """One control: its `key` on the page, its case entry ``section.key`` (`entry`; the
    model parameter's key depends on the model), its label, its display `unit` (the text
    of the quantity string, "" for a pure number), the SI unit of the `Case` attribute it
    reads (`si`), and the slider's span `low`–`high` with its `step`.  A `None` value means
    "not given" (the breakdown field) and is written as no entry."""

    key: str
    entry: str
    label: str
    unit: str
    si: str
    low: float
    high: float
    step: float
    optional: bool = False

    def text(self, value: float) -> float | str:
        """The case-file entry of `value`: a number, or a quantity string in `unit`."""
        number = f"{value:.12g}"
        return float(number) if not self.unit else f"{number} {self.unit}"


#: The controls, in the order of the page.
CONTROLS = (
    Control("prestretch", "membrane.prestretch", "prestretch λ0", "", "", 1.0, 6.0, 0.01),
    Control("pressure", "loads.pressure", "pressure p (Pa)", "Pa", "Pa", 0.0, 1000.0, 1.0),
    Control("voltage", "loads.voltage", "DC voltage Φ (V)", "V", "V", 0.0, 8000.0, 10.0),
    Control("ac_voltage", "loads.ac_voltage", "AC amplitude Φac (V)", "V", "V", 0, 4000, 10),
    Control("frequency", "loads.frequency", "AC frequency f (Hz)", "Hz", "Hz", 1, 400, 0.5),
    Control(
        "electrode_mass_ratio",
        "membrane.electrode_mass_ratio",
        "electrode mass mₑ (× membrane)",
        "",
        "",
        0.0,
        10.0,
        0.1,
    ),
    Control(
        "shear_modulus",
        "material.shear_modulus",
        "shear modulus μ (kPa)",
        "kPa",
        "Pa",
        1.0,
        1000.0,
        0.1,
    ),
    Control(
        "relative_permittivity",
        "material.relative_permittivity",
        "relative permittivity εr",
        "",
        "",
        1.0,
        12.0,
        0.01,
    ),
    Control("model_parameter", "material.", "model parameter", "", "", 0.0, 200.0, 0.1),
    Control(
        "density", "membrane.density", "density ρ (kg/m³)", "kg/m^3", "kg/m^3", 500.0, 2500.0, 1.0
    ),
    Control("thickness", "membrane.thickness", "thickness H (mm)", "mm", "m", 0.005, 3.0, 0.005),
    Control(
        "ring_radius", "membrane.ring_radius", "ring radius a (mm)", "mm", "m", 1.0, 100.0, 0.1
    ),
    Control(
        "breakdown_field",
        "membrane.breakdown_field",
        "breakdown field (MV/m, 0 = none)",
        "MV/m",
        "V/m",
        0.0,
        500.0,
        1.0,
        True,
    ),
)
BY_KEY = {c.key: c for c in CONTROLS}

#: The parameter of each model that has one, its label and a starting value when the
#: model is chosen on the page (typical of VHB: Jm ≈ 100; Arruda–Boyce λ_lim; α).
MODEL_DEFAULTS = {"gent": 100.0, "arruda-boyce": 6.0, "mooney-rivlin": 0.1}
MODEL_LABELS = {
    "gent": "Gent limit Jm",
    "arruda-boyce": "Arruda–Boyce stretch limit",
    "mooney-rivlin": "Mooney–Rivlin α",
}


def _case_value(control: Control, case: Case):
    """The value of `control` in `case`, in the control's display unit."""
    raw = {
        "prestretch": case.prestretch,
        "pressure": case.pressure,
        "voltage": case.voltage,
        "ac_voltage": case.ac_voltage,
        "frequency": case.frequency,
        "electrode_mass_ratio": case.electrode_mass_ratio,
        "shear_modulus": case.shear_modulus,
        "relative_permittivity": case.relative_permittivity,
        "model_parameter": case.model_parameter,
        "density": case.density,
        "thickness": case.thickness,
        "ring_radius": case.ring_radius,
        "breakdown_field": case.breakdown_field,
    }[control.key]
    if raw is None:
        return None
    shown = float(in_display_unit(raw, control.si, control.unit or None)) if control.si else raw
    return float(f"{shown:.10g}")  # 44.45 mm, not the 44.449999999999996 of 1.75 in


@dataclass
class Explorer:
    """The state of one page: the base case's `name` and `entries` (as its file holds
    them), the material `model`, and the controls' `values` in display units."""

    name: str
    base: dict
    model: str
    values: dict = field(default_factory=dict)

    @classmethod
    def from_case(cls, spec: str) -> Explorer:
        """The explorer of a preset name or a case file (read and checked as ``--case``)."""
        name, raw = load._read(spec)  # read once: the case, and the entries it came from
        base = copy.deepcopy(raw)
        case = load.case_from_entries(name, raw)
        values = {c.key: _case_value(c, case) for c in CONTROLS}
        if values["frequency"] is None:
            values["frequency"] = 50.0
        return cls(name, base, case.model, values)

    def set(self, key: str, value) -> None:
        """Set control `key` to `value` (display units); a bad number is refused here with
        the control's name (the case reader then checks the physical range)."""
        control = BY_KEY.get(key)
        if control is None:
            raise InputError(f"unknown control {key!r}; controls: {', '.join(BY_KEY)}")
        if value is None and control.optional:
            self.values[key] = None
            return
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise InputError(f"{control.label} must be a number, got {value!r}") from None
        if not math.isfinite(number):
            raise InputError(f"{control.label} must be a finite number, got {value!r}")
        self.values[key] = None if (control.optional and number == 0) else number

    def set_model(self, model: str) -> None:
        """Choose the material model (one of `MODELS`); its parameter starts at
        `MODEL_DEFAULTS` unless the base case already gives one."""
        if model not in MODELS:
            raise InputError(f"material model {model!r} is not one of {', '.join(MODELS)}")
        if model != self.model:
            own = (self.base.get("material") or {}).get(MODEL_PARAMS.get(model, ""))
            self.values["model_parameter"] = (
                float(own) if isinstance(own, (int, float)) else MODEL_DEFAULTS.get(model)
            )
        self.model = model

    def entries(self) -> dict:
        """The case's entries with the controls' values written in, for
        `cases.case_from_entries` and the TOML export."""
        data = copy.deepcopy(self.base)
        membrane = data.setdefault("membrane", {})
        material = data.setdefault("material", {})
        membrane.pop("undeformed_radius", None)  # the ring radius is the control
        membrane.pop("electrode_mass_per_area", None)  # the mass ratio is the control
        for k in ("jm", "stretch_limit", "alpha"):
            material.pop(k, None)
        material["model"] = self.model
        for control in CONTROLS:
            value = self.values.get(control.key)
            if control.key == "model_parameter":
                if self.model in MODEL_PARAMS and value is not None:
                    material[MODEL_PARAMS[self.model]] = value
                continue
            section, _, key = control.entry.partition(".")
            body = data.setdefault(section, {})
            if value is None:
                body.pop(key, None)
            else:
                body[key] = control.text(value)
        return data

    def case(self) -> Case:
        """The `Case` of the current values, checked as a case file is (InputError)."""
        return load.case_from_entries(self.name, self.entries())

    def to_toml(self) -> str:
        """The current state as a case file (loadable by every command)."""
        import tomli_w

        head = (
            f"# demembrane explore: the state of case {self.name!r} as set on the page\n"
            "# load it with: demembrane modes --case THIS_FILE\n"
        )
        return head + tomli_w.dumps(self.entries())


def control_of(message: str) -> str | None:
    """The control that an error message of the case reader names (its entry), or None."""
    for control in CONTROLS:
        section, _, key = control.entry.partition(".")
        if key and f"{section}.{key}" in message:
            return control.key
    for k in ("jm", "stretch_limit", "alpha"):
        if f"material.{k}" in message or f" {k} " in message:
            return "model_parameter"
    return None
