"""Time-dependent loads P(t), φ(t) of a dynamic run (paper §6, eq 24).

`LoadHistory` is what `integrate` samples at every time step; the static and AC loads
of a `Setup` are `demembrane.membrane.Loads`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class LoadHistory:
    """Time-dependent loads P(t), φ(t) (normalised), vectorised in t.

    Use `LoadHistory.constant`, `LoadHistory.sinusoidal` (eq 24), `LoadHistory.step` or
    `LoadHistory.function`.
    """

    pressure: Callable
    voltage: Callable
    description: str = ""
    omega: float | None = None  # excitation frequency Ω when periodic

    @staticmethod
    def constant(pressure: float, voltage: float) -> LoadHistory:
        return LoadHistory(
            lambda t: np.full_like(t, pressure, dtype=float),
            lambda t: np.full_like(t, voltage, dtype=float),
            f"constant P={pressure:g}, phi={voltage:g}",
        )

    @staticmethod
    def sinusoidal(pressure: float, voltage: float, ac: float, omega: float) -> LoadHistory:
        """Static P and Φ(t) = Φdc + Φac sin Ωt (eq 24), normalised: Φdc = `voltage`."""
        if not omega > 0:
            raise InputError(f"omega must be > 0, got {omega!r}", parameter="omega")
        return LoadHistory(
            lambda t: np.full_like(t, pressure, dtype=float),
            lambda t: voltage + ac * np.sin(omega * t),
            f"P={pressure:g}, phi={voltage:g} + {ac:g} sin({omega:g} t)",
            float(omega),
        )

    @staticmethod
    def step(
        pressure: float,
        voltage: float,
        pressure_after: float,
        voltage_after: float,
        at: float = 0.0,
    ) -> LoadHistory:
        """Loads that jump from (P, φ) to (P', φ') at t = `at` (> 0 for a rest start)."""
        return LoadHistory(
            lambda t: np.where(t < at, pressure, pressure_after).astype(float),
            lambda t: np.where(t < at, voltage, voltage_after).astype(float),
            f"step at t={at:g}: ({pressure:g}, {voltage:g}) -> "
            f"({pressure_after:g}, {voltage_after:g})",
        )

    @staticmethod
    def function(pressure: Callable, voltage: Callable, omega: float | None = None) -> LoadHistory:
        """User functions of t (arrays in, arrays out)."""
        return LoadHistory(pressure, voltage, "user functions", omega)
