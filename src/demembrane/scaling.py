"""Normalised groups <-> SI units: the only module that does unit arithmetic.

docs/model.md: lengths by the undeformed radius A, pressure P = pA/(μH),
voltage φ = Φ/(H√(μ/ε)), time by A√(ρ/μ), angular frequency by √(μ/ρ)/A,
volume by A³, energy by 2πμHA², stresses by μ, fields by √(μ/ε).  ρ is the
elastomer's density; the electrodes enter the model as the mass ratio mₑ.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

EPSILON_0 = 8.8541878128e-12  # vacuum permittivity, F/m (CODATA 2018)

#: Each normalised unit a result declares (``attrs["units"]`` in its ``to_xarray()``): its
#: SI unit and the `Scales` property that multiplies a value into it (None: factor 1).
NORMALISED_UNITS: dict[str, tuple[str, str | None]] = {
    "1": ("1", None),
    "A": ("m", "length"),
    "A^3": ("m^3", "volume"),
    "mu": ("Pa", "stress"),
    "mu*H/A": ("Pa", "pressure"),
    "H*sqrt(mu/epsilon)": ("V", "voltage"),
    "sqrt(mu/epsilon)": ("V/m", "field"),
    "sqrt(mu/rho)/A": ("rad/s", "omega"),
    "A*sqrt(rho/mu)": ("s", "time"),
    "2*pi*mu*H*A^2": ("J", "energy"),
    "A^2*sqrt(mu/rho)": ("m^3/s", "volume_velocity"),
}

#: SI units a result may already declare (measured data): left as they are.
SI_UNITS = frozenset(
    {"1", "m", "m^3", "Pa", "V", "V/m", "rad/s", "s", "Hz", "J", "rad", "m^3/s", "dB"}
)

#: Display units of the text outputs: the SI unit each is made from, and the one operation
#: (``"*"`` or ``"/"`` by the number) that turns the SI value into it.
DISPLAY_UNITS: dict[str, tuple[str, str, float]] = {
    "mm": ("m", "*", 1e3),
    "ml": ("m^3", "*", 1e6),
    "kV": ("V", "/", 1e3),
    "Hz": ("rad/s", "/", 2 * np.pi),
    "kPa": ("Pa", "/", 1e3),
    "MV/m": ("V/m", "/", 1e6),
}


def si_unit(unit: str) -> str:
    """The SI unit of values declared in `unit` (a normalised or an SI unit)."""
    if unit in NORMALISED_UNITS:
        return NORMALISED_UNITS[unit][0]
    if unit in SI_UNITS:
        return unit
    raise KeyError(f"unknown unit {unit!r}; normalised units: {', '.join(NORMALISED_UNITS)}")


#: The scales a result records (JSON ``scales``, netCDF ``scale_*`` attributes): name →
#: (`Scales` attribute, SI unit).
SCALES = {
    "radius": ("radius", "m"),
    "thickness": ("thickness", "m"),
    "shear_modulus": ("shear_modulus", "Pa"),
    "permittivity": ("permittivity", "F/m"),
    "density": ("density", "kg/m^3"),
}


def _display(si: str, to: str | None) -> tuple[str, float] | None:
    """(operation, number) from the SI unit `si` to the display unit `to` (None: none)."""
    if to is None or to == si:
        return None
    if to not in DISPLAY_UNITS or DISPLAY_UNITS[to][0] != si:
        raise KeyError(f"cannot show a value in {si} as {to!r}")
    return DISPLAY_UNITS[to][1:]


def in_display_unit(value, si: str, to: str | None):
    """`value` in the SI unit `si` shown in the display unit `to` of `DISPLAY_UNITS`
    (None or `si` itself: unchanged), e.g. ``in_display_unit(2.51e4, "Pa", "kPa")``."""
    step = _display(si, to)
    if step is None:
        return value
    op, number = step
    return value * number if op == "*" else value / number


@dataclass(frozen=True)
class Scales:
    """The reference scales of a membrane, in SI.

    Parameters
    ----------
    radius : undeformed radius A, m.
    thickness : undeformed thickness H, m.
    shear_modulus : μ, Pa.
    permittivity : ε = εr ε0, F/m.
    density : ρ of the elastomer, kg/m³.
    """

    radius: float
    thickness: float
    shear_modulus: float
    permittivity: float
    density: float

    @property
    def pressure(self) -> float:
        """Pa per unit of P: μH/A."""
        return self.shear_modulus * self.thickness / self.radius

    @property
    def voltage(self) -> float:
        """V per unit of φ: H√(μ/ε)."""
        return self.thickness * np.sqrt(self.shear_modulus / self.permittivity)

    @property
    def field(self) -> float:
        """V/m per unit of normalised field: √(μ/ε)."""
        return float(np.sqrt(self.shear_modulus / self.permittivity))

    @property
    def time(self) -> float:
        """s per unit of time: A√(ρ/μ)."""
        return self.radius * np.sqrt(self.density / self.shear_modulus)

    @property
    def omega(self) -> float:
        """rad/s per unit of angular frequency: √(μ/ρ)/A."""
        return 1.0 / self.time

    @property
    def length(self) -> float:
        """m per unit of length: A."""
        return self.radius

    @property
    def volume(self) -> float:
        """m³ per unit of volume: A³."""
        return self.radius**3

    @property
    def energy(self) -> float:
        """J per unit of energy: 2πμHA²."""
        return 2 * np.pi * self.shear_modulus * self.thickness * self.radius**2

    @property
    def stress(self) -> float:
        """Pa per unit of stress: μ."""
        return self.shear_modulus

    @property
    def volume_velocity(self) -> float:
        """m³/s per unit of volume velocity: A³/(A√(ρ/μ)) = A²√(μ/ρ)."""
        return self.radius**3 / self.time

    @property
    def speed(self) -> float:
        """m/s per unit of speed: √(μ/ρ)."""
        return float(np.sqrt(self.shear_modulus / self.density))

    def air(self, air_density: float, sound_speed: float) -> tuple[float, float]:
        """The air's density ρ₀ (kg/m³) and sound speed c (m/s) normalised: (ρ₀/ρ, c/√(μ/ρ));
        an acoustic pressure then comes out in units of μ (`acoustic`)."""
        return air_density / self.density, sound_speed / self.speed

    # -- conversions by unit ------------------------------------------------
    def factor(self, unit: str) -> float:
        """SI value per unit of the normalised (or SI, factor 1) `unit`."""
        si_unit(unit)  # refuses an unknown unit
        name = NORMALISED_UNITS.get(unit, (unit, None))[1]
        return 1.0 if name is None else float(getattr(self, name))

    def to_si(self, value, unit: str, to: str | None = None):
        """`value` declared in `unit` (normalised) in SI, or in the display unit `to`
        (mm, ml, kV, Hz).  The SI value is value × factor; a display unit then applies
        one more operation (so ``to="Hz"`` is the same arithmetic as `to_hz`)."""
        step = _display(si_unit(unit), to)
        name = NORMALISED_UNITS.get(unit, (unit, None))[1]
        out = np.asarray(value)
        if name is not None:
            out = out * getattr(self, name)
        if step is not None:
            op, k = step
            out = out * k if op == "*" else out / k
        return out

    def from_si(self, value, unit: str, given: str | None = None):
        """The inverse of `to_si`: `value` in SI (or the display unit `given`) back in
        the normalised `unit`."""
        out = np.asarray(value)
        step = _display(si_unit(unit), given)
        if step is not None:
            op, k = step
            out = out / k if op == "*" else out * k
        name = NORMALISED_UNITS.get(unit, (unit, None))[1]
        return out if name is None else out / getattr(self, name)

    # -- named conversions -------------------------------------------------
    def to_pressure(self, p_pa):
        return np.asarray(p_pa) / self.pressure

    def from_pressure(self, P):
        return np.asarray(P) * self.pressure

    def to_voltage(self, volts):
        return np.asarray(volts) / self.voltage

    def from_voltage(self, phi):
        return np.asarray(phi) * self.voltage

    def to_omega_from_hz(self, f_hz):
        return 2 * np.pi * np.asarray(f_hz) / self.omega

    def to_hz(self, omega):
        return np.asarray(omega) * self.omega / (2 * np.pi)

    def to_time(self, seconds):
        return np.asarray(seconds) / self.time

    def from_time(self, t):
        return np.asarray(t) * self.time


#: The reference pressure of a sound pressure level, Pa (20 µPa, ISO 1683).
SPL_REFERENCE = 20e-6


def sound_pressure_level(amplitude_pa):
    """SPL = 20 log10(p_rms / 20 µPa) in dB of a harmonic of peak amplitude `amplitude_pa`
    (Pa), p_rms = amplitude/√2."""
    return 20 * np.log10(np.asarray(amplitude_pa, float) / np.sqrt(2) / SPL_REFERENCE)


def electrode_mass_ratio(mass_per_area: float, density: float, thickness: float) -> float:
    """mₑ = (electrode mass per undeformed area) / (ρH), dimensionless."""
    return mass_per_area / (density * thickness)


# -- sensitivities: the chain rule from the normalised model to physical parameters --------
#: The physical parameters that enter only through the scales (`Scales` attribute names).
PHYSICAL_PARAMETERS = ("shear_modulus", "permittivity", "density", "thickness", "radius")

#: d ln(normalised load) / d ln(physical parameter) at fixed physical loads p (Pa), Φ (V):
#: P = pA/(μH) and φ = Φ/(H√(μ/ε)) (docs/model.md).
LOAD_EXPONENTS: dict[str, dict[str, float]] = {
    "pressure": {"pressure": 1.0, "radius": 1.0, "shear_modulus": -1.0, "thickness": -1.0},
    "voltage": {"voltage": 1.0, "thickness": -1.0, "shear_modulus": -0.5, "permittivity": 0.5},
}

#: d ln(SI unit) / d ln(physical parameter) of each normalised unit a sensitivity reports.
UNIT_EXPONENTS: dict[str, dict[str, float]] = {
    "1": {},
    "A": {"radius": 1.0},
    "mu*H/A": {"shear_modulus": 1.0, "thickness": 1.0, "radius": -1.0},
    "H*sqrt(mu/epsilon)": {"thickness": 1.0, "shear_modulus": 0.5, "permittivity": -0.5},
    "sqrt(mu/rho)/A": {"shear_modulus": 0.5, "density": -0.5, "radius": -1.0},
}

#: The SI unit of each physical parameter and of the two physical loads.
PARAMETER_UNITS = {
    "shear_modulus": "Pa",
    "permittivity": "F/m",
    "density": "kg/m^3",
    "thickness": "m",
    "radius": "m",
    "pressure": "Pa",
    "voltage": "V",
}


def physical_value(scales: Scales, name: str, loads: dict) -> float:
    """The SI value of physical parameter `name`: a scale, or the load p (Pa) or Φ (V) of
    the normalised `loads` {"pressure": P, "voltage": φ}."""
    if name == "pressure":
        return float(loads["pressure"] * scales.pressure)
    if name == "voltage":
        return float(loads["voltage"] * scales.voltage)
    return float(getattr(scales, name))


def chain_rule(value: float, unit: str, dload: dict, loads: dict, scales: Scales, to=None):
    """d q/d X for the physical parameters X (`PHYSICAL_PARAMETERS`, "pressure" in Pa and
    "voltage" in V) of a quantity q = q̂ · S, with S the SI factor of its normalised `unit`
    (in the display unit `to`, e.g. "Hz").

    q̂ = `value` depends on X through S (`UNIT_EXPONENTS`) and through the normalised
    loads P, φ at fixed p, Φ (`LOAD_EXPONENTS`): with ∂q̂/∂P, ∂q̂/∂φ = `dload["pressure"]`,
    `dload["voltage"]` at `loads` = {"pressure": P, "voltage": φ},

        dq/dX = S [q̂ e_S,X + Σ_L (∂q̂/∂L) L e_L,X] / X.

    A normalised run has `scales` Scales(1, 1, 1, 1, 1): every derivative then per unit of
    the scale.  Returns {X: dq/dX}."""
    S = float(scales.to_si(1.0, unit, to))
    out = {}
    for X in PHYSICAL_PARAMETERS:
        d = value * UNIT_EXPONENTS[unit].get(X, 0.0)
        for load, exps in LOAD_EXPONENTS.items():
            # L = 0 (no such load) stays 0 whatever X is: no term, even where ∂q̂/∂L is
            # not defined (NaN, the one-sided critical voltage at P = 0)
            if loads[load] != 0.0 and exps.get(X, 0.0) != 0.0:
                d += dload[load] * loads[load] * exps[X]
        out[X] = S * d / physical_value(scales, X, loads)
    for load in LOAD_EXPONENTS:  # the loads themselves: ∂q̂/∂L over the SI per unit of L
        out[load] = S * dload[load] / getattr(scales, load)
    return out


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_CRITICAL_AT = re.compile(rf"(critical (pressure|voltage)(?: at \S+?)?(?: is)? )({_NUMBER})\b")
_LOAD_AT = re.compile(rf"\b(pressure|voltage)\s*=\s*({_NUMBER})")


def loads_in_si(text: str, scales: Scales | None) -> str:
    """`text` (a solver's message) with its normalised loads in SI: "voltage=0.298538" →
    "voltage 3142.84 V", "the critical pressure at … is 0.666592" → "… is 564.62 Pa";
    unchanged without `scales`.  A message of another form keeps its numbers as they
    are (normalised, docs/model.md)."""
    if scales is None:
        return text

    def si(name: str, value: str) -> str:
        if name == "pressure":
            return f"{float(scales.from_pressure(float(value))):.6g} Pa"
        return f"{float(scales.from_voltage(float(value))):.6g} V"

    text = _CRITICAL_AT.sub(lambda m: m[1] + si(m[2], m[3]), text)
    return _LOAD_AT.sub(lambda m: f"{m[1]} {si(m[1], m[2])}", text)
