"""The time history of a dynamic run (`Trajectory`) and the physical limits reached
along a motion (`motion_flags`): loss of tension, and the breakdown field (paper §6)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..membrane import Membrane
from .display import SummaryHTML
from .load_history import LoadHistory


def motion_flags(
    membrane: Membrane, states, times, voltages, breakdown_field: float | None = None
) -> list[str]:
    """Physical limits reached along a motion, as messages (empty if none).

    Loss of tension: a compressive principal stress (σ1 or σ2 < 0) at a Gauss point — the
    membrane would wrinkle.  Breakdown, if `breakdown_field` (the true field Ẽ at
    breakdown, normalised by √(μ/ε)) is given: Ẽ = φλ1λ2 (eq 2, incompressible) above it.
    `states` are state vectors x at `times`, under the voltages φ in `voltages`.
    """
    m = membrane
    slack_t, over_t = [], []
    for x, tk, fk in zip(states, times, voltages):
        g = m.gauss_state(x, abs(fk))
        if min((g.l1.ravel() * g.hat[:, 1]).min(), (g.l2.ravel() * g.hat[:, 2]).min()) < 0:
            slack_t.append(tk)
        if breakdown_field is not None and (g.l1 * g.l2).max() * abs(fk) > breakdown_field:
            over_t.append(tk)
    n = len(times)
    out = []
    if slack_t:
        out.append(
            f"loss of tension during the motion (first at t = {slack_t[0]:.4g}, in "
            f"{len(slack_t)} of {n} checked samples): the membrane would wrinkle"
        )
    if over_t:
        out.append(
            f"true field above the breakdown field during the motion (first at "
            f"t = {over_t[0]:.4g}, in {len(over_t)} of {n} checked samples)"
        )
    return out


@dataclass(frozen=True, eq=False)
class Trajectory(SummaryHTML):
    """A time history of the membrane.

    Attributes
    ----------
    t : times of every step (units A√(ρ/μ)).
    apex_height, apex_stretch : z(0) and λ1 = λ2 at the centre, every step.
    sample_t, samples : full state vectors every `sample_every` steps.
    dt : time step; stats: steps, elapsed_s, unknowns, omega_max.
    """

    membrane: Membrane
    loads: LoadHistory
    t: np.ndarray = field(repr=False)
    apex_height: np.ndarray = field(repr=False)
    apex_stretch: np.ndarray = field(repr=False)
    sample_t: np.ndarray = field(repr=False)
    samples: np.ndarray = field(repr=False)
    velocities: np.ndarray = field(repr=False)
    dt: float = 0.0
    stats: dict = field(default_factory=dict, repr=False)

    def _summary_fields(self) -> dict:
        return {
            "loads": self.loads.description,
            "dt": self.dt,
            "steps": len(self.t) - 1,
            "apex height min": float(self.apex_height.min()),
            "apex height max": float(self.apex_height.max()),
        }

    def flags(self, breakdown_field: float | None = None, every: int = 5) -> list[str]:
        """Physical limits reached during the motion (`motion_flags` on every `every`-th
        sample): loss of tension and, if given, a true field above `breakdown_field`."""
        t = self.sample_t[::every]
        phi = np.broadcast_to(self.loads.voltage(t), t.shape)
        return motion_flags(self.membrane, self.samples[::every], t, phi, breakdown_field)

    def input_power(self, h: float = 1e-6) -> np.ndarray:
        """Power fed in by the loads, ∂Π/∂t at fixed x (units 2πμHA² per unit time), at the
        sample times.  Over a steady period its mean equals the dissipated power."""
        m = self.membrane
        out = np.empty(len(self.sample_t))
        for k, (x, tk) in enumerate(zip(self.samples, self.sample_t)):
            tp, tm = np.array([tk + h]), np.array([tk - h])
            Pp, Pm = float(self.loads.pressure(tp)[0]), float(self.loads.pressure(tm)[0])
            fp, fm = abs(float(self.loads.voltage(tp)[0])), abs(float(self.loads.voltage(tm)[0]))
            ep, em = m.energy(x, Pp, fp), m.energy(x, Pm, fm)
            out[k] = (ep - em) / (2 * h)
        return out

    def damping_power(self) -> np.ndarray:
        """Power dissipated by viscous damping, vᵀCv, at the sample times (0 if undamped)."""
        from ..solvers.banded import matvec

        C = getattr(self, "damping_band", None)
        if C is None:
            return np.zeros(len(self.sample_t))
        u = self.membrane.bandwidth
        return np.array([v @ matvec(C, u, np.ascontiguousarray(v)) for v in self.velocities])

    def energy(self) -> np.ndarray:
        """Total energy ½vᵀMv + Π(x; P(t), φ(t)) at the sample times (units 2πμHA²)."""
        from ..solvers.banded import matvec

        m = self.membrane
        M = m.mass()
        P = np.broadcast_to(self.loads.pressure(self.sample_t), self.sample_t.shape)
        phi = np.broadcast_to(self.loads.voltage(self.sample_t), self.sample_t.shape)
        return np.array(
            [
                0.5 * v @ matvec(M, m.bandwidth, np.ascontiguousarray(v)) + m.energy(x, Pk, fk)
                for x, v, Pk, fk in zip(self.samples, self.velocities, P, phi)
            ]
        )

    def to_xarray(self):
        import xarray as xr

        return xr.Dataset(
            {
                "apex_height": ("t", self.apex_height, {"units": "A"}),
                "apex_stretch": ("t", self.apex_stretch, {"units": "1"}),
            },
            coords={"t": ("t", self.t, {"units": "A*sqrt(rho/mu)"})},
            attrs={
                "loads": self.loads.description,
                "dt": self.dt,
                "prestretch": self.membrane.prestretch,
            },
        )
