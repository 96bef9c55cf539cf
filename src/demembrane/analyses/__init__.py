"""Analyses built on the membrane and the solvers.

The statics (paper §§3–5, 7): `solve_equilibrium`, `natural_modes` (the paper's
axisymmetric r–z modes) and `mode_spectrum` (every harmonic n), the critical states
(`critical_pressure`, `critical_voltage`, `critical_curve`), equilibrium paths
(`trace_path`, `volume_path`), `snap_through`, `tune` and `fit_pv`.  Each takes the
membrane first (a `Membrane` or a `MembraneSpec`), then the loads, then keyword options;
all values are normalised (docs/model.md) except the SI fit of a case.
"""

from .critical import CriticalState, critical_pressure, critical_voltage
from .critical_curve import CriticalCurve, critical_curve
from .equilibrium import Equilibrium, SolveStats, build_equilibrium
from .fitting import FitResult, PVData, fit_pv
from .fold_search import NoLimitPointError
from .harmonic_stability import HarmonicStability, harmonic_numbers, harmonic_stability
from .mode_spectrum import ModeSpectrum, mode_spectrum
from .modes import IN_PLANE, OUT_OF_PLANE, Modes, natural_modes
from .path import LimitPoint, Path, PathEnd, trace_path
from .snap import Jump, SnapThrough, snap_through
from .solve import solve_equilibrium
from .tuning import Tuning, TuningPoint, tune
from .volume import volume_path

__all__ = [
    "IN_PLANE",
    "OUT_OF_PLANE",
    "CriticalCurve",
    "CriticalState",
    "Equilibrium",
    "FitResult",
    "Jump",
    "LimitPoint",
    "HarmonicStability",
    "ModeSpectrum",
    "Modes",
    "NoLimitPointError",
    "PVData",
    "Path",
    "PathEnd",
    "SnapThrough",
    "SolveStats",
    "Tuning",
    "TuningPoint",
    "build_equilibrium",
    "critical_curve",
    "critical_pressure",
    "critical_voltage",
    "fit_pv",
    "harmonic_numbers",
    "harmonic_stability",
    "mode_spectrum",
    "natural_modes",
    "snap_through",
    "solve_equilibrium",
    "trace_path",
    "tune",
    "volume_path",
]
