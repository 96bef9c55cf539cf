"""demembrane: nonlinear mechanics of dielectric-elastomer membranes.

Equilibrium shapes, stability, natural frequencies and resonances of a
prestretched membrane on a rigid ring, inflated by pressure and voltage
(Zhu, Cai & Suo, *Resonant behavior of a membrane of a dielectric elastomer*).

The public API is the names of this package, ``import demembrane as dm``; the
submodules are internals.  One calling convention holds throughout:

* the membrane first — a `Membrane`, or a picklable `MembraneSpec` (λ0, material,
  mₑ and a `MeshSpec`: ``MeshSpec.named("static")`` or ``"dynamics"``);
* then the loads, normalised (docs/model.md): ``pressure`` P = pA/(μH), ``voltage``
  φ = Φ/(H√(μ/ε)) (the DC part), ``ac`` φac, ``omega`` Ω in √(μ/ρ)/A,
  ``duration`` in A√(ρ/μ);
* then keyword-only options: ``damping=Damping(...)``, ``viscoelastic=Viscoelastic(...)``,
  ``breakdown_field`` (in √(μ/ε)), ``workers``, ``progress``, ….

A case in physical units (`load_case`) gives a `Setup` (``case.to_setup(mesh)``):
its membrane spec, loads, damping and viscoelasticity, all normalised; `present.si`
and `to_si` turn results back into SI.  Errors are `InputError` (exit status 2 in the
CLI: a bad input, named by its Python parameter) or `NumericalError`.

Names are loaded on first use, so ``import demembrane`` stays fast.
"""

from __future__ import annotations

import importlib

from .errors import (
    DemembraneError,
    InadmissibleStateError,
    InputError,
    NoEquilibriumError,
    NumericalError,
)
from .kernel_cache import check as _check_kernel_cache

_check_kernel_cache()  # numba's cached kernels compiled against other sources are purged

__version__ = "0.1.0"

#: public name -> the module that defines it (imported on first access)
_LAZY = {
    # materials (eqs 5–17)
    "Material": "materials",
    "neo_hookean": "materials",
    "gent": "materials",
    "arruda_boyce": "materials",
    "mooney_rivlin": "materials",
    "material_by_name": "materials",
    # the membrane and its set-up
    "Membrane": "membrane",
    "MembraneSpec": "membrane",
    "MeshSpec": "membrane",
    "Loads": "membrane",
    "Setup": "membrane",
    "Damping": "membrane",
    "Viscoelastic": "membrane",
    # statics (§§3–5)
    "solve_equilibrium": "analyses",
    "Equilibrium": "analyses",
    "natural_modes": "analyses",
    "Modes": "analyses",
    "mode_spectrum": "analyses",
    "ModeSpectrum": "analyses",
    "harmonic_stability": "analyses",
    "HarmonicStability": "analyses",
    "critical_pressure": "analyses",
    "critical_voltage": "analyses",
    "CriticalState": "analyses",
    "critical_curve": "analyses",
    "CriticalCurve": "analyses",
    "trace_path": "analyses",
    "Path": "analyses",
    "volume_path": "analyses",
    "snap_through": "analyses",
    "SnapThrough": "analyses",
    "tune": "analyses",
    "Tuning": "analyses",
    "sensitivities": "analyses.sensitivity",
    "Sensitivities": "analyses.sensitivity_result",
    "fit_pv": "analyses",
    "FitResult": "analyses",
    "PVData": "analyses",
    # dynamics (§6)
    "respond": "analyses.response",
    "Response": "analyses.response",
    "integrate": "analyses.integrate",
    "Trajectory": "analyses.trajectory",
    "LoadHistory": "analyses.load_history",
    "sweep": "analyses.sweep",
    "Sweep": "analyses.sweep_result",
    "periodic_orbit": "analyses.periodic",
    "PeriodicOrbit": "analyses.periodic",
    "frequency_response": "analyses.frequency_response",
    "FrequencyResponse": "analyses.frequency_response",
    "backbone": "analyses.backbone",
    "Backbone": "analyses.backbone",
    "stability_chart": "analyses.stability_chart",
    "StabilityChart": "analyses.stability_chart",
    # loudspeaker output (issue 19): volume velocity, sound pressure, distortion
    "acoustic_response": "analyses.acoustic_response",
    "AcousticResponse": "analyses.acoustic_result",
    # cases in physical units (§7), presentation, reports
    "load_case": "cases",
    "Case": "cases",
    "preset_names": "cases",
    "Scales": "scaling",
    "to_si": "present",
    "analyze": "case_analysis",
    "design": "analyses.design",
    "DesignResult": "analyses.design_result",
    # uncertainty (issue 18): spreads of a case's values
    "uncertainty": "analyses.uncertainty",
    "Uncertainty": "analyses.uncertainty_result",
}

__all__ = [
    "DemembraneError",
    "InadmissibleStateError",
    "InputError",
    "NoEquilibriumError",
    "NumericalError",
    "__version__",
    *_LAZY,
]


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'demembrane' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # later lookups skip this function
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
