"""The acoustic frequency response (`acoustic_response`): SPL, harmonics and distortion."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .display import SummaryHTML


def excitation_note(voltage: float, ac: float) -> str:
    """What Φ² (eq 25) does with the signal frequency Ω: doubled with Φdc = 0."""
    if voltage == 0.0:
        return (
            "Φdc = 0: the electrostatic force goes with Φ² = ½Φac²(1 − cos 2Ωt), so the "
            "excitation — and the output's fundamental — is at 2Ω, twice the signal "
            "frequency (eq 25); harmonics k are at 2kΩ"
        )
    return (
        "Φdc > 0: the excitation is at the signal frequency Ω (2ΦdcΦac sin Ωt, eq 25), with "
        f"a term ½Φac² cos 2Ωt at 2Ω of {ac / (4 * voltage):.3g} times its amplitude "
        "(Φac/(4Φdc)): the source of the second harmonic at small Φac"
    )


#: The normalised units of the record's numbers (docs/model.md); with scales each point
#: also carries its SI values (frequency_hz, spl_db, pressure_amplitude_pa, …).
UNITS = {
    "omega": "sqrt(mu/rho)/A",
    "excitation_omega": "sqrt(mu/rho)/A",
    "pressure_amplitude": "mu",
    "subharmonic_pressure": "mu",
    "volume_velocity_amplitude": "A^2*sqrt(mu/rho)",
    "distance": "A",
    "natural_frequencies": "sqrt(mu/rho)/A",
}


@dataclass(frozen=True, eq=False)
class AcousticResponse(SummaryHTML):
    """The acoustic output over the drive frequencies (normalised, docs/model.md).

    points : one `acoustic_orbit.AcousticPoint` per AC frequency Ω (in order); settings :
    the `AcousticSettings`; natural : the natural frequencies ω_n of the static state;
    scales : the case's `Scales` (SI and SPL in dB), or None; band : the operating band
    (Hz) or None; notes : what the excitation is (eq 25), and any failed points; tongues :
    the single-mode estimate of the principal tongues at the drive's φac.
    """

    points: list = field(repr=False)
    settings: object = field(repr=False)
    natural: np.ndarray = field(repr=False)
    scales: object = None
    band: tuple | None = None
    notes: list = field(default_factory=list)
    stats: dict = field(default_factory=dict, repr=False)
    #: the principal tongues of the lowest modes at the drive's φac, by the single-mode
    #: reduction: {"mode", "omega_low", "omega_high"} (AC frequency Ω, normalised)
    tongues: list = field(default_factory=list)

    @property
    def omega(self) -> np.ndarray:
        return np.array([p.omega for p in self.points])

    @property
    def excitation(self) -> np.ndarray:
        return np.array([p.excitation for p in self.points])

    @property
    def pressure(self) -> np.ndarray:
        """Complex p_k at kΩ_e (points × K), units μ."""
        return np.array([p.pressure for p in self.points])

    @property
    def volume_velocity(self) -> np.ndarray:
        """Complex U_k at kΩ_e (points × K), units A³/(A√(ρ/μ))."""
        return np.array([p.volume_velocity for p in self.points])

    @property
    def thd(self) -> np.ndarray:
        return np.array([p.thd for p in self.points])

    @property
    def converged(self) -> np.ndarray:
        return np.array([p.converged for p in self.points])

    @property
    def in_tongue(self) -> np.ndarray:
        return np.array([p.in_tongue for p in self.points])

    @property
    def methods(self) -> list[str]:
        return [p.method for p in self.points]

    @property
    def frequency_hz(self) -> np.ndarray | None:
        """The AC (signal) frequencies in Hz, with scales."""
        return None if self.scales is None else np.asarray(self.scales.to_hz(self.omega))

    def spl(self) -> np.ndarray | None:
        """SPL of each harmonic in dB re 20 µPa (points × K), with scales; else None."""
        from ..scaling import sound_pressure_level

        if self.scales is None:
            return None
        with np.errstate(divide="ignore", invalid="ignore"):
            return sound_pressure_level(np.abs(self.pressure) * self.scales.stress)

    def _summary_fields(self) -> dict:
        conv = self.converged
        return {
            "points": len(self.points),
            "converged": int(conv.sum()),
            "in tongue": int(self.in_tongue.sum()),
            "model": self.settings.model,
            "max THD": float(np.nanmax(self.thd)) if conv.any() else np.nan,
        }

    def to_dict(self) -> dict:
        spl = self.spl()
        hz = self.frequency_hz
        rows = []
        for i, p in enumerate(self.points):
            row = {
                "omega": p.omega,
                "excitation_omega": p.excitation,
                "method": p.method,
                "converged": bool(p.converged),
                "thd": p.thd,
                "in_tongue": bool(p.in_tongue),
                "stable": bool(p.stable),
                "max_modulus": p.max_modulus,
                "pressure_amplitude": np.abs(p.pressure).tolist(),
                "volume_velocity_amplitude": np.abs(p.volume_velocity).tolist(),
                "subharmonic_pressure": abs(p.subharmonic_pressure),
                "message": p.message,
            }
            if hz is not None:
                row |= self._si_row(i, p, float(hz[i]), spl[i])
            rows.append(row)
        s = self.settings
        out = {
            "model": s.model,
            "distance": s.distance,
            "harmonics": s.harmonics,
            "method": s.method,
            "notes": list(self.notes),
            "natural_frequencies": np.asarray(self.natural).tolist(),
            "units": dict(UNITS),
            "tongues": list(self.tongues),
            "points": rows,
            "stats": dict(self.stats),
        }
        if self.scales is not None:
            sc = self.scales
            out["distance_m"] = float(s.distance * sc.length)
            out["natural_frequencies_hz"] = np.asarray(sc.to_hz(self.natural)).tolist()
            out["tongues_hz"] = [
                {"mode": t["mode"], "low": float(sc.to_hz(t["omega_low"])),
                 "high": float(sc.to_hz(t["omega_high"]))}
                for t in self.tongues
            ]  # fmt: skip
        return out

    def _si_row(self, i, p, hz, spl) -> dict:
        """The SI values of point `i`: Hz, dB, Pa and m³/s."""
        sc = self.scales
        return {
            "frequency_hz": hz,
            "spl_db": spl.tolist(),
            "pressure_amplitude_pa": (np.abs(p.pressure) * sc.stress).tolist(),
            "volume_velocity_amplitude_m3_per_s": (
                np.abs(p.volume_velocity) * sc.volume_velocity
            ).tolist(),
        }

    def to_xarray(self):
        """A dataset over (point, harmonic) with units: amplitudes and phases of U and p at
        kΩ_e, THD, the subharmonic, the method and status of each point; with scales the
        frequencies in Hz and the SPL in dB re 20 µPa."""
        import xarray as xr

        P, U = self.pressure, self.volume_velocity
        sub = np.array([abs(p.subharmonic_pressure) for p in self.points])
        data = {
            "excitation_omega": ("point", self.excitation, {"units": "sqrt(mu/rho)/A"}),
            "pressure_amplitude": (("point", "harmonic"), np.abs(P), {"units": "mu"}),
            "pressure_phase": (("point", "harmonic"), np.angle(P), {"units": "rad"}),
            "volume_velocity_amplitude": (
                ("point", "harmonic"), np.abs(U), {"units": "A^2*sqrt(mu/rho)"},
            ),
            "volume_velocity_phase": (("point", "harmonic"), np.angle(U), {"units": "rad"}),
            "thd": ("point", self.thd, {"units": "1"}),
            "subharmonic_pressure_amplitude": ("point", sub, {"units": "mu"}),
            "in_tongue": ("point", self.in_tongue.astype(int)),
            "converged": ("point", self.converged.astype(int)),
            "max_modulus": ("point", np.array([p.max_modulus for p in self.points])),
            "apex_amplitude": ("point", np.array([p.amplitude for p in self.points]), {"units": "A"}),  # noqa: E501
            "method": ("point", np.array(self.methods, dtype=str)),
            "message": ("point", np.array([p.message for p in self.points], dtype=str)),
        }  # fmt: skip
        if self.scales is not None:
            data["frequency_hz"] = ("point", self.frequency_hz, {"units": "Hz"})
            data["spl"] = (("point", "harmonic"), self.spl(), {"units": "dB"})
        k = np.arange(1, P.shape[1] + 1) if P.ndim == 2 else np.arange(1, 1)
        s = self.settings
        return xr.Dataset(
            data,
            coords={
                "omega": ("point", self.omega, {"units": "sqrt(mu/rho)/A"}),
                "harmonic": ("harmonic", k),
            },
            attrs={
                "model": s.model,
                "distance": s.distance,
                "distance_units": "A",
                "air_density": s.air_density,
                "sound_speed": s.sound_speed,
                "note": "; ".join(self.notes),
            },
        )

    def plot(self, axes=None, marks=()):
        """SPL (dB vs Hz, log axis), THD (%) and the harmonic levels, with the operating
        band shaded, the resonances and tongue points marked; `marks`: (frequency,
        label) pairs to draw as well (e.g. the paper's Fig. 13 frequencies)."""
        from ..plotting.acoustic import plot_acoustic

        return plot_acoustic(self, axes=axes, marks=marks)
