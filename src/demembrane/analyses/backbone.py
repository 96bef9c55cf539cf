"""Backbone curves: the frequency of free, undamped oscillation in one mode against its
amplitude — the nonlinear normal mode that a forced resonance bends along.

At constant P and Φdc the undamped membrane is autonomous and conservative, so its periodic
orbits come in one-parameter families.  For mode n, with ψ mass-normalised and the modal
coordinate q = ψᵀM(x − x_s), an orbit of amplitude a solves

    Φ_T(y) − y = 0,   q̇(0) = ψᵀM v(0) = 0 (phase: t = 0 at a turning point),
    q(0) = a (amplitude),

for y = (x, v) and the period T: 2n + 2 equations in 2n + 1 unknowns, consistent because
energy conservation makes one of the first 2n redundant; solved by Gauss–Newton (least
squares on the monodromy with ∂Φ/∂T by a central difference), continued in a from the
linear mode (a → 0: T = 2π/ω_n).  The backbone frequency is ω = 2π/T: falling with
amplitude is softening, rising hardening.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NumericalError
from ..membrane import Membrane, MembraneSpec, as_membrane
from .period_map import PeriodMap


@dataclass(frozen=True, eq=False)
class Backbone:
    """omega[i]: free-oscillation frequency at modal amplitude modal[i] (q at the turning
    point); amplitude[i]: max − min of the apex height over that orbit (units A)."""

    mode: int
    natural_frequency: float
    modal: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)
    notes: list = field(default_factory=list)

    @property
    def relative_shift(self) -> float:
        """(ω at the largest amplitude − ω at the smallest) / ω at the smallest: the
        nonlinear shift, free of the time step's own O(dt²) shift of the frequency."""
        if self.omega.size < 2:
            return 0.0
        return float(self.omega[-1] / self.omega[0] - 1)

    @property
    def bending(self) -> str:
        """'softening' if the frequency falls with amplitude, 'hardening' if it rises,
        'nearly linear' if it moves by less than 1e-4 relative over the range."""
        s = self.relative_shift
        if self.omega.size < 2:
            return "undetermined"
        if abs(s) < 1e-4:
            return "nearly linear"
        return "softening" if s < 0 else "hardening"

    def to_dict(self) -> dict:
        return {
            "mode": self.mode,
            "natural_frequency": self.natural_frequency,
            "modal_amplitude": self.modal.tolist(),
            "amplitude": self.amplitude.tolist(),
            "omega": self.omega.tolist(),
            "bending": self.bending,
            "relative_shift": self.relative_shift,
            "notes": self.notes,
        }


def backbone(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float,
    mode: int = 1,
    max_modal: float = 0.3,
    count: int = 12,
    *,
    steps: int | None = None,
    tol: float = 1e-10,
) -> Backbone:
    """The backbone of `mode` from the linear limit up to modal amplitude `max_modal`.

    `membrane` is a `Membrane` or a `MembraneSpec`; `pressure` P and `voltage` φdc are
    normalised (docs/model.md); `count` amplitudes from max_modal/count to max_modal;
    `steps` time steps per period (default: those of `period_map.PeriodMap`); `tol` the
    residual of the Gauss–Newton solve, relative to the state.  A family that stops
    converging ends there, with a note.
    """
    if not (isinstance(mode, (int, np.integer)) and mode >= 1):
        raise InputError(f"mode must be an integer ≥ 1, got {mode!r}", parameter="mode")
    if not (max_modal > 0 and count >= 2):
        raise InputError("backbone needs max_modal > 0 and count ≥ 2", parameter="max_modal")
    m = as_membrane(membrane, "dynamics")
    pm0 = PeriodMap(m, pressure, voltage)
    wn = float(pm0.natural[mode - 1])
    psi = pm0.modes[:, mode - 1]
    psiM = psi @ pm0.mass
    n = m.n_dof
    # the period enters the map through its "excitation frequency" (φac = 0, so the
    # forcing is absent): T = 2π/Ω, or π/Ω when φdc = 0
    c = np.pi if voltage == 0.0 else 2 * np.pi
    pm = PeriodMap(m, pressure, voltage, omega_min=0.8 * wn * c / (2 * np.pi), steps=steps)
    xs = pm.static.x
    T = 2 * np.pi / wn
    y = np.concatenate([xs + 1e-3 * max_modal * psi, np.zeros(n)])
    out_a, out_amp, out_w, notes = [], [], [], []
    for a in np.linspace(max_modal / count, max_modal, count):
        y = np.concatenate([xs + (y[:n] - xs) * (a / max(abs(psiM @ (y[:n] - xs)), 1e-300)), y[n:]])
        try:
            y, T = _solve(pm, y, T, a, xs, psiM, c, tol)
        except NumericalError as e:
            notes.append(f"stopped at modal amplitude {a:.3g}: {e}")
            break
        _, _, apex = pm(y, c / T, 0.0, tangent=False, record=True)
        out_a.append(a)
        out_amp.append(float(np.ptp(apex)))
        out_w.append(2 * np.pi / T)
    return Backbone(mode, wn, np.array(out_a), np.array(out_amp), np.array(out_w), notes)


def _solve(pm, y, T, a, xs, psiM, c, tol, maxiter=20):
    n = xs.size
    I = np.eye(2 * n)
    for _ in range(maxiter):
        om = c / T
        yT, mon = pm(y, om, 0.0)
        h = 1e-6 * T
        dT = pm(y, c / (T + h), 0.0, tangent=False)[0] - pm(y, c / (T - h), 0.0, tangent=False)[0]
        dT /= 2 * h
        R = np.concatenate([yT - y, [psiM @ y[n:], psiM @ (y[:n] - xs) - a]])
        if np.linalg.norm(R) <= tol * (1 + np.linalg.norm(y)):
            return y, T
        J = np.zeros((2 * n + 2, 2 * n + 1))
        J[: 2 * n, : 2 * n] = mon - I
        J[: 2 * n, 2 * n] = dT
        J[2 * n, n : 2 * n] = psiM
        J[2 * n + 1, :n] = psiM
        d = np.linalg.lstsq(J, -R, rcond=None)[0]
        y = y + d[: 2 * n]
        T = T + d[2 * n]
        if not (T > 0 and np.all(np.isfinite(y))):
            break
    raise NumericalError("the free periodic orbit did not converge")
