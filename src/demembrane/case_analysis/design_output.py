"""The `output.Result` (schema demembrane/1) of an inverse design (`design`): what
`demembrane design --json` prints and what its report folder holds (``summary.json``,
``design.nc``), built in one place so that the two agree."""

from __future__ import annotations

from ..output import Result, Table


def design_result(res) -> Result:
    """The `Result` (schema demembrane/1) of the design `res`: the designed membrane's
    values and the tables `design_variables` (value and bounds), `targets` (requested,
    achieved), `constraints` (margin, least margin, slack, binding) and
    `design_quantities` (the raw quantities at the design).  The tables are SI already,
    each row naming its unit (as `sensitivity` does); the values are normalised and made
    SI by the designed case's scales (a free thickness or prestretch changes them)."""
    case = res.case
    s = case.scales
    result = Result("design", s, case.name)
    result.values = {
        "prestretch": float(case.prestretch),
        "electrode_mass": float(case.electrode_mass_ratio),
        "material": case.material_spec(),
        "pressure": float(s.to_pressure(case.pressure)),
        "voltage_dc": float(s.to_voltage(case.voltage)),
        "voltage_ac": float(s.to_voltage(case.ac_voltage)),
        "worst_slack": res.worst,
        "binding_constraint": res.binding,
        "certified": bool(res.certified),
    }
    result.tables["design_variables"] = Table(
        "variable_row",
        {
            "variable": list(res.variables),
            "variable_value": res.values,
            "variable_low": res.low,
            "variable_high": res.high,
            "variable_unit": [u or "1" for u in res.units],
        },
    )
    result.tables["targets"] = Table(
        "target_row",
        {
            "target": list(res.targets),
            "requested": res.requested,
            "achieved": res.achieved,
            "target_error": res.achieved / res.requested - 1,
            "target_unit": ["1" if "/" in t else "Hz" for t in res.targets],
        },
    )
    result.tables["constraints"] = Table(
        "constraint_row",
        {
            "constraint": list(res.constraints),
            "margin": res.margins,
            "required_margin": res.required,
            "slack": res.slack,
            "binding": [n == res.binding for n in res.constraints],
        },
    )
    q = res.quantities
    result.tables["design_quantities"] = Table(
        "quantity_row",
        {
            "quantity": list(q),
            "quantity_value": list(q.values()),
            "quantity_unit": [_QUANTITY_UNITS.get(k, "Hz") for k in q],
        },
    )
    result.notes = [
        "margins are fractions: g = 1 − load/critical load, 1 − field/breakdown field, the "
        "least tension over the flat prestretched tension, the band's relative distance",
        f"gradients: {res.gradients}",
    ]
    if not res.certified:
        result.flags = [f"warning: {n}" for n in res.notes]
        result.notes.append("the optimum is not certified: see flags")
    result.stats = dict(res.stats)
    return result


#: The SI unit of each raw quantity at the design that is not a frequency (Hz).
_QUANTITY_UNITS = {"p_c": "Pa", "phi_c": "V", "field": "V/m", "tension": "1"}
