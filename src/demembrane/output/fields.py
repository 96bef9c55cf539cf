"""The one vocabulary of every command's output: each field's name, unit and long name.

A field's unit is the normalised unit of docs/model.md (``"mu*H/A"`` …, or ``"1"``: a
pure number), converted to SI by `scaling.Scales` when the run has scales.  Every
number a command writes — in --json, .csv or .nc — is one of these fields, or one of
them with a suffix ``_<k>`` (``omega_1``: the first of a list), so one name means one
thing in every command.  A field measured in an angular frequency names its value in
hertz (`Field.hz`), written beside it when the run has scales.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..scaling import SCALES  # noqa: F401  (the scales a result records)

SCHEMA_ID = "demembrane/1"


@dataclass(frozen=True)
class Field:
    """unit : the normalised unit (a key of `scaling.NORMALISED_UNITS`), or an SI unit for
    a field that is SI in every run (measured data, "Hz"; "rad" for a phase).
    long_name : what it is, in words (the CF long_name).
    hz : for an angular frequency, the name of its value in Hz (SI runs only)."""

    unit: str
    long_name: str
    hz: str | None = None


_P, _V, _W, _T = "mu*H/A", "H*sqrt(mu/epsilon)", "sqrt(mu/rho)/A", "A*sqrt(rho/mu)"


def _omega(long_name: str, hz: str) -> Field:
    return Field(_W, long_name, hz)


def _hz(long_name: str) -> Field:
    return Field("Hz", long_name)


#: Every field, by name.
FIELDS: dict[str, Field] = {
    # the membrane and its loads
    "prestretch": Field("1", "prestretch λ0 = a/A"),
    "electrode_mass": Field("1", "electrode mass ratio mₑ (electrode mass over ρH)"),
    "pressure": Field(_P, "pressure p"),
    "voltage_dc": Field(_V, "DC voltage Φdc"),
    "voltage_ac": Field(_V, "AC voltage amplitude Φac"),
    "voltage_ac_max": Field(_V, "largest AC voltage amplitude"),
    "ring_radius": Field("A", "ring radius a = λ0 A"),
    # the state
    "volume": Field("A^3", "volume enclosed under the membrane"),
    "apex_height": Field("A", "apex height"),
    "apex_stretch": Field("1", "stretch at the apex"),
    "R": Field("A", "undeformed radial coordinate R"),
    "r": Field("A", "deformed radial coordinate r"),
    "z": Field("A", "deformed height z"),
    "stretch1": Field("1", "meridional stretch λ1"),
    "stretch2": Field("1", "circumferential (hoop) stretch λ2"),
    "true_field": Field("sqrt(mu/epsilon)", "true electric field E = λ1λ2Φ/H"),
    "s1": Field("mu", "nominal meridional stress s1"),
    "s2": Field("mu", "nominal hoop stress s2"),
    "sigma1": Field("mu", "true meridional stress σ1"),
    "sigma2": Field("mu", "true hoop stress σ2"),
    "fold_pressure": Field(_P, "pressure at the fold (limit point) of the path"),
    "fold_voltage": Field(_V, "voltage at the fold (limit point) of the path"),
    "tension_lost_pressure": Field(_P, "pressure by which the path has lost tension"),
    "tension_lost_voltage": Field(_V, "voltage by which the path has lost tension"),
    "volume_after": Field("A^3", "volume just after the snap-through jump at this pressure"),
    "apex_height_after": Field("A", "apex height just after the snap-through jump"),
    "arclength": Field("1", "pseudo-arclength along the path"),
    # modes
    "harmonic": Field("1", "harmonic number n (nodal diameters)"),
    "index": Field("1", "mode index k within its harmonic and kind"),
    "mode": Field("1", "mode number, by ascending frequency"),
    "multiplicity": Field("1", "multiplicity (2: a cos nθ / sin nθ pair)"),
    "omega": _omega("angular frequency ω", "frequency_hz"),
    "frequency_hz": _hz("frequency f = ω/2π"),
    "paper_omega": _omega("angular frequency the paper gives", "paper_frequency_hz"),
    "paper_frequency_hz": _hz("frequency the paper gives"),
    "omega_squared": Field("1", "ω² in units of μ/(ρA²) (negative: unstable)"),
    "complete_below": _omega(
        "angular frequency below which the list is complete", "complete_below_hz"
    ),
    "complete_below_hz": _hz("frequency below which the list is complete"),
    "share_normal": Field("1", "kinetic-energy share along the surface normal"),
    "share_meridional": Field("1", "kinetic-energy share along the meridian"),
    "share_circumferential": Field("1", "kinetic-energy share along the hoop"),
    "share_r": Field("1", "kinetic-energy share in r"),
    "share_theta": Field("1", "kinetic-energy share in θ"),
    "share_z": Field("1", "kinetic-energy share in z"),
    # dynamics
    "time": Field(_T, "time t"),
    "duration": Field(_T, "simulated time"),
    "settle": Field(_T, "time discarded before measuring"),
    "dt": Field(_T, "time step"),
    "excitation_omega": _omega(
        "angular frequency of the force (Ω, or 2Ω at Φdc = 0)", "excitation_frequency_hz"
    ),
    "excitation_frequency_hz": _hz("frequency of the force"),
    "dominant_omega": _omega("dominant angular frequency of the response", "dominant_frequency_hz"),
    "dominant_frequency_hz": _hz("dominant frequency of the response"),
    "natural_omega": _omega("natural angular frequency", "natural_frequency_hz"),
    "natural_frequency_hz": _hz("natural frequency"),
    "amplitude": Field("A", "amplitude of the apex height (max − min, peak to peak)"),
    "harmonic_amplitude": Field("A", "amplitude of the apex height at the forcing frequency"),
    "phase": Field("rad", "phase of the apex height behind the force"),
    "stretch_amplitude": Field("1", "amplitude of the apex stretch"),
    "mean_apex": Field("A", "mean apex height over a period"),
    "dissipated_per_cycle": Field("2*pi*mu*H*A^2", "energy dissipated per cycle"),
    "damping_ratio": Field("1", "viscous damping ratio ζ"),
    "multiplier_real": Field("1", "Floquet multiplier, real part"),
    "multiplier_imag": Field("1", "Floquet multiplier, imaginary part"),
    "multiplier_modulus": Field("1", "Floquet multiplier, modulus"),
    "max_modulus": Field("1", "largest modulus of the Floquet multipliers"),
    "residual": Field("1", "residual of the periodic orbit"),
    "periods": Field("1", "number of forcing periods in the orbit"),
    "order": Field("1", "order k of the tongue (resonance Ω_e ≈ 2ω/k)"),
    # periodic orbits, frequency responses and stability charts
    "omega_start": _omega("first angular frequency of the range", "frequency_start_hz"),
    "frequency_start_hz": _hz("first frequency of the range"),
    "omega_stop": _omega("last angular frequency of the range", "frequency_stop_hz"),
    "frequency_stop_hz": _hz("last frequency of the range"),
    "max_amplitude": Field("A", "apex amplitude (max − min) at which a branch ends"),
    "peak_omega": _omega("angular frequency of the largest amplitude", "peak_frequency_hz"),
    "peak_frequency_hz": _hz("frequency of the largest amplitude"),
    "peak_amplitude": Field("A", "largest amplitude (max − min) of the apex height"),
    "resonance_order": Field("1", "order m of the resonance m·Ω_e ≈ ω_n at the peak"),
    "relative_shift": Field("1", "relative frequency shift Δω/ω along the backbone"),
    "tip_omega": _omega("angular frequency at the tip of the tongue", "tip_frequency_hz"),
    "tip_frequency_hz": _hz("frequency at the tip of the tongue"),
    "voltage_ac_threshold": Field(_V, "lowest AC voltage amplitude on the tongue's boundary"),
    "voltage_ac_low": Field(_V, "AC voltage amplitude where a range not resolved starts"),
    "voltage_ac_high": Field(_V, "AC voltage amplitude where a range not resolved ends"),
    # fit (measured data, fitted material parameters: SI in every run)
    "fitted_pressure": Field(_P, "pressure of the fitted model at the measured point"),
    "relative_error": Field("1", "relative pressure error (p_model − p_data)/p_data"),
    "average_error": Field("1", "average relative pressure error mean |p_model − p_data|/p_data"),
    "shear_modulus": Field("Pa", "fitted shear modulus μ"),
    "shear_modulus_low": Field("Pa", "fitted shear modulus μ, lower end of the 95% interval"),
    "shear_modulus_high": Field("Pa", "fitted shear modulus μ, upper end of the 95% interval"),
    "relative_permittivity": Field("1", "fitted relative permittivity εr"),
    "relative_permittivity_low": Field("1", "fitted εr, lower end of the 95% interval"),
    "relative_permittivity_high": Field("1", "fitted εr, upper end of the 95% interval"),
    # sensitivities (one row per quantity q and parameter p; the units of q, p and d q/d p
    # differ by row, so each row names them in quantity_unit, parameter_unit, derivative_unit)
    "elasticity": Field("1", "elasticity d ln q / d ln p"),
    "derivative": Field("per row: derivative_unit", "derivative d q / d p"),
    "quantity_value": Field("per row: quantity_unit", "value of the quantity q"),
    "parameter_value": Field("per row: parameter_unit", "value of the parameter p"),
    # uncertainty (SI, one row per quantity q: its unit in quantity_unit; one row per spread
    # p: its unit in parameter_unit)
    "nominal": Field("per row: quantity_unit", "value of q at the nominal case"),
    "q05": Field("per row: quantity_unit", "5% quantile of the sampled q"),
    "q50": Field("per row: quantity_unit", "median (50% quantile) of the sampled q"),
    "q95": Field("per row: quantity_unit", "95% quantile of the sampled q"),
    "mean": Field("per row: quantity_unit", "sampled mean of q"),
    "sd": Field("per row: quantity_unit", "sampled standard deviation of q"),
    "sem": Field("per row: quantity_unit", "standard error of the sampled mean of q"),
    "first_order_mean": Field("per row: quantity_unit", "mean of q, first-order estimate"),
    "first_order_sd": Field(
        "per row: quantity_unit", "standard deviation of q, first-order estimate"
    ),
    "parameter_sd": Field("per row: parameter_unit", "standard deviation of the spread p"),
    "sobol_first": Field("1", "first-order Sobol index S of p on q"),
    "sobol_first_low": Field("1", "first-order Sobol index, lower end of its interval"),
    "sobol_first_high": Field("1", "first-order Sobol index, upper end of its interval"),
    "sobol_total": Field("1", "total Sobol index S_T of p on q"),
    "sobol_total_low": Field("1", "total Sobol index, lower end of its interval"),
    "sobol_total_high": Field("1", "total Sobol index, upper end of its interval"),
    "confidence_level": Field("1", "confidence level of the intervals"),
    "sobol_rows": Field("1", "rows N of Saltelli's design behind the indices"),
    "solves": Field("1", "number of forward solves"),
    "samples_used": Field("1", "number of finite samples behind the statistics"),
    "p_exceed": Field("1", "probability of exceeding the critical load (share of margins < 0)"),
    "p_exceed_se": Field("1", "sampling error √(p(1 − p)/n) of p_exceed"),
    # inverse design (SI; the unit of each variable and target in its row)
    "variable_value": Field("per row: variable_unit", "designed value of the free variable"),
    "variable_low": Field("per row: variable_unit", "lower bound of the free variable"),
    "variable_high": Field("per row: variable_unit", "upper bound of the free variable"),
    "requested": Field("per row: target_unit", "requested value of the target"),
    "achieved": Field("per row: target_unit", "value of the target at the design"),
    "target_error": Field("1", "relative error of the target, achieved/requested − 1"),
    "margin": Field("1", "margin g of the constraint at the design (a fraction)"),
    "required_margin": Field("1", "least margin m the constraint asks (a fraction)"),
    "slack": Field("1", "slack g − m of the constraint (≥ 0: met)"),
    "worst_slack": Field("1", "worst-case slack min(g − m) the design maximises"),
    # counts
    "iterations": Field("1", "iterations"),
    "point": Field("1", "point number"),
    "count": Field("1", "count"),
    "failed": Field("1", "number of points that failed"),
}

#: Fields that carry words, flags or truth values (no unit).
WORDS = frozenset(
    {
        "case",
        "material",
        "kind",
        "family",
        "branch",
        "control",
        "critical",
        "response",
        "stability",
        "loss",
        "note",
        "limit_kind",
        "error",
        "flags",
        "point_flags",
        "stable",
        "conservative",
        "parameter",
        "harmonics",
        "unstable_harmonics",
        "stability_harmonics",
        "tension_lost",
        "torsion_left_out",
        "name",
        "bending",
        "bending_source",
        "uncertain",
        "direction",
        "quantity",
        "quantity_unit",
        "parameter_unit",
        "derivative_unit",
        "distribution",
        "reason",
        "variable",
        "variable_unit",
        "target",
        "target_unit",
        "constraint",
        "binding",
        "binding_constraint",
        "certified",
    }
)

_SUFFIX = re.compile(r"^(?P<base>.+?)_(?P<k>\d+)$")


def field(name: str) -> Field:
    """The field of `name` (``omega_3`` is ``omega``'s); an unknown name is a KeyError —
    a new output adds its field to `FIELDS` first."""
    if name in FIELDS:
        return FIELDS[name]
    m = _SUFFIX.match(name)
    if m and m["base"] in FIELDS:
        return FIELDS[m["base"]]
    raise KeyError(f"{name!r} is not a field of demembrane's output (output.fields.FIELDS)")


def is_word(name: str) -> bool:
    """Whether `name` is a word/flag field (no unit)."""
    m = _SUFFIX.match(name)
    return name in WORDS or bool(m and m["base"] in WORDS)


def hz_name(name: str) -> str | None:
    """The Hz field beside the angular frequency `name` (``omega_2`` → ``frequency_hz_2``)."""
    f = field(name)
    if f.hz is None:
        return None
    m = _SUFFIX.match(name)
    return f.hz if name in FIELDS else f"{f.hz}_{m['k']}"
