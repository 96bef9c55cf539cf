"""One point of a frequency sweep: its settings, the run in a worker, and its record.

`SweepSettings` holds everything a point needs besides its Ω — the `MembraneSpec`, the
loads, the `Damping`/`Viscoelastic` objects and the run's options — and pickles to worker
processes or a Dask cluster, where `run_point` builds the membrane and calls `respond`.
`SweepPoint` is what a point gives back, and what the journal keeps of it
(`SweepPoint.to_record` / `from_record`).  All values are normalised (docs/model.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError
from ..materials import Material
from ..membrane import Damping, MembraneSpec, Viscoelastic
from .response import respond
from .time_steps import DEFAULT_MEMORY_LIMIT, STEPS_PER_PERIOD


@dataclass(frozen=True)
class SweepSettings:
    """What every point of a sweep shares (normalised, docs/model.md).

    membrane : λ0, material, mₑ and mesh; pressure : P; voltage : φdc; ac : φac (eq 24);
    duration : t of each run in A√(ρ/μ); cfl, steps_per_period, memory_limit : the time
    step and memory bounds of `respond`; breakdown_field : the true field at breakdown in
    √(μ/ε), or None; damping, viscoelastic : the dissipation, or None; settle : the time
    discarded before measuring, or None (`response.auto_settle`).
    """

    membrane: MembraneSpec
    pressure: float
    voltage: float
    ac: float
    duration: float
    cfl: float = 0.5
    breakdown_field: float | None = None
    damping: Damping | None = None
    viscoelastic: Viscoelastic | None = None
    settle: float | None = None
    steps_per_period: int = STEPS_PER_PERIOD
    memory_limit: float = DEFAULT_MEMORY_LIMIT

    def record(self) -> dict:
        """The settings as JSON-ready data: the sweep's `settings` in its outputs and the
        key of its journal (`memory_limit` is left out: it does not change a number)."""
        m, d, v = self.membrane, self.damping, self.viscoelastic
        out = {
            "prestretch": float(m.prestretch),
            "pressure": self.pressure,
            "voltage": self.voltage,
            "ac": self.ac,
            "duration": self.duration,
            "material": material_text(m.material),
            "electrode_mass": float(m.electrode_mass),
            "elements": int(m.mesh.elements),
            "order": int(m.mesh.order),
            "quadrature": int(m.mesh.quadrature),
            "cfl": self.cfl,
            "breakdown_field": self.breakdown_field,
            "damping": None
            if d is None
            else {"ratio": float(d.ratio), "mode": int(d.mode), "kind": d.kind},
            "viscoelastic": None
            if v is None
            else {
                "equilibrium_factor": float(v.equilibrium_factor),
                "moduli": [float(g) for g in v.moduli],
                "times": [float(t) for t in v.times],
            },
            "settle": self.settle,
        }
        if self.steps_per_period != STEPS_PER_PERIOD:  # (the journal key of a default sweep)
            out["steps_per_period"] = self.steps_per_period
        return out


def material_text(material: Material) -> str:
    """A material as text: ``"name"`` or ``"name:key=value,…"`` (as `material_by_name`
    reads it), or ``"expression <formula>:key=value,…"`` for a formula material."""
    expression = getattr(material, "expression", None)
    head = material.name if expression is None else f"expression {expression}"
    params = ",".join(f"{k}={v!r}" for k, v in sorted(material.params.items()))
    return f"{head}:{params}" if params else head


@dataclass(frozen=True)
class SweepPoint:
    """The response at one Ω: amplitude (max − min of the apex height, units A), stretch
    amplitude, dominant frequency (NaN when not measured), the response class, the flags
    of the physical limits reached, and the reason it failed (None if it did not)."""

    omega: float
    amplitude: float
    stretch_amplitude: float
    dominant_omega: float
    response: str
    error: str | None = None
    flags: list = field(default_factory=list)

    @staticmethod
    def failed(omega: float, reason: str) -> SweepPoint:
        """A point whose run failed, for `reason`."""
        return SweepPoint(omega, np.nan, np.nan, np.nan, "failed", reason, [])

    def to_record(self) -> dict:
        """JSON-ready (NaN as None), for the journal."""
        return {
            "omega": self.omega,
            "amplitude": _finite_or_none(self.amplitude),
            "stretch_amplitude": _finite_or_none(self.stretch_amplitude),
            "dominant_omega": _finite_or_none(self.dominant_omega),
            "response": self.response,
            "error": self.error,
            "flags": list(self.flags),
        }

    @staticmethod
    def from_record(record, omega: float) -> SweepPoint | None:
        """The point of a journal record, if it can stand as the result at `omega`: the
        same Ω, and the fields of a finished point (finite non-negative amplitudes) or of
        a failed one (an error message).  None for any other entry (a damaged or edited
        journal): that point is computed again."""
        r = record
        if not isinstance(r, dict) or r.get("omega") != omega:
            return None
        flags = r.get("flags", [])
        if not isinstance(r.get("response"), str) or not (
            isinstance(flags, list) and all(isinstance(f, str) for f in flags)
        ):
            return None
        err = r.get("error")
        if err is None:
            ok = (
                _number(r.get("amplitude"), 0.0)
                and _number(r.get("stretch_amplitude"), 0.0)
                and (r.get("dominant_omega") is None or _number(r["dominant_omega"], 0.0))
            )
        else:
            ok = isinstance(err, str) and r["response"] == "failed"
        if not ok:
            return None
        values = [np.nan if r.get(k) is None else r[k] for k in _MEASURED]
        return SweepPoint(omega, *values, r["response"], err, flags)


#: The measured values of a point, which a record holds as numbers or None (NaN).
_MEASURED = ("amplitude", "stretch_amplitude", "dominant_omega")


def _finite_or_none(v):
    if v is None or not np.isfinite(v):
        return None
    return float(v) + 0.0  # + 0.0: no "-0.0" written


def _number(v, lo: float = -np.inf) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and lo <= v < np.inf


def run_point(settings: SweepSettings, omega: float) -> SweepPoint:
    """One sweep point: `respond` at Ω (top level, so that it pickles to worker processes);
    a run that fails keeps its reason."""
    s = settings
    extra = {}
    if s.damping is not None:
        extra["damping"] = s.damping
    if s.viscoelastic is not None:
        extra["viscoelastic"] = s.viscoelastic
    if s.settle is not None:
        extra["settle"] = s.settle
    try:
        r = respond(
            s.membrane.build(),
            s.pressure,
            s.voltage,
            s.ac,
            omega,
            s.duration,
            cfl=s.cfl,
            breakdown_field=s.breakdown_field,
            steps_per_period=s.steps_per_period,
            memory_limit=s.memory_limit,
            **extra,
        )
    except DemembraneError as exc:
        return SweepPoint.failed(omega, str(exc))
    return SweepPoint(
        r.omega,
        r.amplitude,
        r.stretch_amplitude,
        r.dominant_omega,
        r.response,
        None,
        list(r.flags),
    )
