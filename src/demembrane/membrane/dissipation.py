"""Dissipation for the dynamics: viscous (Rayleigh) damping and finite viscoelasticity.

* `Damping(ratio, mode, kind)`: C = αM + βK₀ with the damping ratio ζ of one mode as the
  user-facing number — "mass" (α = 2ζω_n), "stiffness" (β = 2ζ/ω_n) or "rayleigh" (ζ at
  mode 1 and at mode n, or modes 1 and 2 when n = 1).
* `Viscoelastic`: an equilibrium network (the membrane's material, scaled by
  `equilibrium_factor`) and Maxwell branches (neo-Hookean springs of moduli `moduli`, in
  units of the reference μ, with dashpots of relaxation times `times`, in units of
  A√(ρ/μ)) — Zhao, Koh & Suo (2011), Hong (2011).  `VHB_WANG_2016` holds a published
  three-branch VHB set in SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_finite

KINDS = ("stiffness", "mass", "rayleigh")


@dataclass(frozen=True)
class Damping:
    """Viscous damping with damping ratio `ratio` (dimensionless) at mode `mode`."""

    ratio: float
    mode: int = 1
    kind: str = "stiffness"

    def __post_init__(self):
        z = check_finite("damping ratio", self.ratio)
        if not 0 <= z < 1:
            raise InputError(f"damping ratio must be in [0, 1), got {z:g}")
        if not (isinstance(self.mode, (int, np.integer)) and self.mode >= 1):
            raise InputError(f"damping mode must be an integer ≥ 1, got {self.mode!r}")
        if self.kind not in KINDS:
            raise InputError(f"damping kind must be one of {', '.join(KINDS)}, got {self.kind!r}")

    def coefficients(self, omegas) -> tuple[float, float]:
        """(α, β) of C = αM + βK₀ from the natural frequencies ω (ascending)."""
        w = np.asarray(omegas, float)
        if self.mode > w.size:
            raise InputError(
                f"damping mode must be in 1…{w.size} (the modes of this mesh), got {self.mode}"
            )
        wn = w[self.mode - 1]
        z = self.ratio
        if self.kind == "mass":
            return 2 * z * wn, 0.0
        if self.kind == "stiffness":
            return 0.0, 2 * z / wn
        w1 = w[0] if self.mode > 1 else w[0]
        w2 = wn if self.mode > 1 else w[1]
        # ζ(ω) = α/(2ω) + βω/2 equal to ζ at ω1 and ω2
        A = np.array([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]])
        a, b = np.linalg.solve(A, [z, z])
        return float(a), float(b)

    def ratio_at(self, omegas) -> np.ndarray:
        """The damping ratio ζ(ω) = α/(2ω) + βω/2 this gives at each ω."""
        a, b = self.coefficients(omegas)
        w = np.asarray(omegas, float)
        return a / (2 * w) + b * w / 2


@dataclass(frozen=True)
class Viscoelastic:
    """Equilibrium network + Maxwell branches, normalised (moduli by μ, times by A√(ρ/μ))."""

    equilibrium_factor: float
    moduli: tuple
    times: tuple
    source: str = field(default="", compare=False)

    def __post_init__(self):
        if not self.equilibrium_factor > 0:
            raise InputError("viscoelastic equilibrium modulus must be > 0")
        if len(self.moduli) != len(self.times):
            raise InputError("viscoelastic branches need one modulus and one time each")
        for m, t in zip(self.moduli, self.times):
            if not (check_finite("branch modulus", m) > 0 and check_finite("branch time", t) > 0):
                raise InputError("viscoelastic branch moduli and times must be > 0")

    @property
    def instantaneous_factor(self) -> float:
        """Modulus of the instantaneous (glassy) response over μ."""
        return self.equilibrium_factor + float(sum(self.moduli))

    @staticmethod
    def from_si(
        shear_modulus_ref: float,
        time_ref: float,
        equilibrium_modulus: float,
        branches,
        source: str = "",
    ) -> Viscoelastic:
        """From SI values: moduli in Pa, relaxation times in s."""
        return Viscoelastic(
            equilibrium_modulus / shear_modulus_ref,
            tuple(g / shear_modulus_ref for g, _ in branches),
            tuple(t / time_ref for _, t in branches),
            source,
        )


#: A three-branch VHB 4910 set (Wang et al. 2016, as quoted in this project's issue 8):
#: equilibrium Arruda–Boyce network G_eq = 15.36 kPa with λL = 5.99, and Maxwell branches of
#: 26.06, 26.53 and 10.83 kPa with τ = 0.6074, 6.56 and 61.25 s.
VHB_WANG_2016 = {
    "equilibrium_model": "arruda-boyce:stretch_limit=5.99",
    "equilibrium_modulus": 15.36e3,
    "branches": [(26.06e3, 0.6074), (26.53e3, 6.56), (10.83e3, 61.25)],
    "source": "Wang et al. (2016), three-branch fit for VHB (values as quoted in issue 8)",
}
