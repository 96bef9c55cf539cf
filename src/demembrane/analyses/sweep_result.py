"""The result of a frequency sweep (`sweep.sweep`): response amplitudes over Ω (Fig. 10)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .display import SummaryHTML
from .sweep_points import SweepPoint, SweepSettings


@dataclass(frozen=True, eq=False)
class Sweep(SummaryHTML):
    """Response amplitudes over excitation frequencies (Fig. 10), normalised.

    settings : what every point shared; omega : Ω of each point (units √(μ/ρ)/A);
    amplitude : max − min of the apex height (units A); stretch_amplitude : of the apex
    stretch; dominant_omega : the largest spectral peak; response : the class of each point
    (harmonic, superharmonic, subharmonic, …, or "failed"); errors : why a point failed,
    or None; natural_frequencies, natural_kinds : ω_n of the static state and their kinds;
    stats : elapsed_s, points, resumed (points read back from the journal); flags : per
    point, the physical limits reached.
    """

    settings: SweepSettings
    omega: np.ndarray
    amplitude: np.ndarray
    stretch_amplitude: np.ndarray
    dominant_omega: np.ndarray
    response: list
    errors: list
    natural_frequencies: np.ndarray
    natural_kinds: list
    stats: dict = field(default_factory=dict, repr=False)
    flags: list = field(default_factory=list)  # per point: physical limits reached

    @staticmethod
    def of(settings: SweepSettings, omegas, points: list[SweepPoint], modes, stats) -> Sweep:
        """The sweep of `points` (one per Ω of `omegas`), with the natural `modes`."""
        col = {
            k: np.array([getattr(p, k) for p in points], float)
            for k in ("amplitude", "stretch_amplitude", "dominant_omega")
        }
        return Sweep(
            settings,
            omegas,
            col["amplitude"],
            col["stretch_amplitude"],
            col["dominant_omega"],
            [p.response for p in points],
            [p.error for p in points],
            modes.omega,
            modes.kind,
            stats,
            [p.flags for p in points],
        )

    @property
    def failed(self) -> int:
        """The number of points that failed (their reasons are in `errors`)."""
        return sum(e is not None for e in self.errors)

    def failure_summary(self) -> str | None:
        """'k of n points failed (first at Ω = …: reason)', or None if none failed."""
        bad = [i for i, e in enumerate(self.errors) if e is not None]
        if not bad:
            return None
        i = bad[0]
        return (
            f"{len(bad)} of {len(self.errors)} sweep points failed (first at "
            f"omega = {self.omega[i]:g}: {self.errors[i]})"
        )

    def _summary_fields(self) -> dict:
        k = int(np.nanargmax(self.amplitude)) if np.any(np.isfinite(self.amplitude)) else 0
        return {
            "points": len(self.omega),
            "omega": self.omega,
            "largest amplitude": float(self.amplitude[k]),
            "at omega": float(self.omega[k]),
            "natural frequencies": self.natural_frequencies,
        }

    def to_dict(self) -> dict:
        return {
            "omega": self.omega.tolist(),
            "amplitude": _nan_none(self.amplitude),
            "stretch_amplitude": _nan_none(self.stretch_amplitude),
            "dominant_omega": _nan_none(self.dominant_omega),
            "response": self.response,
            "natural_frequencies": self.natural_frequencies.tolist(),
            "natural_kinds": self.natural_kinds,
            "settings": self.settings.record(),
            "errors": self.errors,
            "failed": self.failed,
            "flags": self.flags,
        }

    def to_xarray(self):
        import xarray as xr

        ds = xr.Dataset(
            {
                "amplitude": ("omega", self.amplitude, {"units": "A"}),
                "stretch_amplitude": ("omega", self.stretch_amplitude, {"units": "1"}),
                "dominant_omega": ("omega", self.dominant_omega, {"units": "sqrt(mu/rho)/A"}),
                "response": ("omega", np.array(self.response, dtype=str)),
                "error": ("omega", np.array([e or "" for e in self.errors], dtype=str)),
                "flags": ("omega", np.array(["; ".join(f) for f in self.flags], dtype=str)),
                "natural_frequency": (
                    "mode",
                    self.natural_frequencies,
                    {"units": "sqrt(mu/rho)/A"},
                ),
            },
            coords={
                "omega": ("omega", self.omega, {"units": "sqrt(mu/rho)/A"}),
                "mode": np.arange(1, len(self.natural_frequencies) + 1),
            },
        )
        ds.attrs.update({k: v for k, v in self.settings.record().items() if v is not None})
        ds.attrs["failed"] = self.failed
        return ds

    def plot(self, axes=None):
        """Displacement and stretch amplitude against Ω, ω_n marked (Fig. 10)."""
        from ..plotting import plot_sweep

        return plot_sweep(self, axes=axes)


def _nan_none(a):
    return [None if not np.isfinite(v) else float(v) for v in a]
