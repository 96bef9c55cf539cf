"""The parts of a command's `output.Result` that commands share: a new result with the
run's scales and case, the membrane's values, an equilibrium's state."""

from __future__ import annotations

from ..output import Result


def new_result(command: str, inputs) -> Result:
    """An empty `Result` of `command` with the scales and the case of `inputs` (a
    `cli.inputs.Inputs`; the case made from scale flags counts as a case)."""
    case = inputs.case
    return Result(command, inputs.scales, None if case is None else case.name)


def membrane_values(spec) -> dict:
    """λ0, mₑ and the material of a `MembraneSpec` or `Membrane`."""
    return {
        "prestretch": float(spec.prestretch),
        "electrode_mass": float(spec.electrode_mass),
        "material": material_text(spec.material),
    }


def state_values(eq) -> dict:
    """The loads and the state of an `Equilibrium`: pressure, voltage_dc, apex_height,
    volume, apex_stretch, stable and the harmonics it was checked against."""
    return {
        "pressure": float(eq.pressure),
        "voltage_dc": float(eq.voltage),
        "apex_height": float(eq.apex_height),
        "volume": float(eq.volume),
        "apex_stretch": float(eq.apex_stretch),
        "stable": bool(eq.stable),
        "unstable_harmonics": [int(n) for n in eq.unstable_harmonics],
        "stability_harmonics": [int(n) for n in eq.harmonics],
    }


def material_text(material) -> str:
    """A material as `material_by_name` reads it, e.g. "gent:jm=97.2"."""
    if isinstance(material, str):
        return material
    params = dict(getattr(material, "params", None) or {})
    if not params:
        return str(material.name)
    return f"{material.name}:" + ",".join(f"{k}={v!r}" for k, v in params.items())
