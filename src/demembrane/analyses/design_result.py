"""The result of an inverse design (`design`): the design, its targets and its margins."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .design_margins import margin
from .display import SummaryHTML


@dataclass(frozen=True, eq=False)
class DesignResult(SummaryHTML):
    """The feasible design that meets the targets with the largest worst-case margin (SI).

    Attributes
    ----------
    case : the designed case (`Case`, SI): the given case with the free variables set.
    variables, units, low, high, values : each free variable's name, SI unit ("" for a
        pure number), bounds and designed value.
    targets, requested, achieved : each target's name ("f1", "f2/f1"), requested and
        achieved value (Hz, or a ratio).
    constraints, margins, required : each constraint's name, margin g at the design and
        least margin m (fractions; `design_margins` defines each).
    worst : min(g − m), the worst-case slack the design maximises (≥ 0: feasible).
    binding : the constraint with the smallest slack.
    quantities : the raw quantities at the design (SI: "f1" Hz, "p_c" Pa, "phi_c" V,
        "field" V/m, "tension", "tongue<j>_low/high" Hz).
    gradients : how the gradients were computed.
    stats : evaluations, starts, iterations, slsqp_runs, solver_failures, elapsed_s.
    certified : whether the optimum is certified: the SLSQP run it comes from reported
        success with no failed forward evaluation, and no start failed
        (`design_search`).  notes : when not, the sentence saying exactly why.
    """

    case: object
    variables: tuple
    units: tuple
    low: np.ndarray
    high: np.ndarray
    values: np.ndarray
    targets: tuple
    requested: np.ndarray
    achieved: np.ndarray
    constraints: tuple
    margins: np.ndarray
    required: np.ndarray
    quantities: dict = field(default_factory=dict)
    gradients: str = ""
    stats: dict = field(default_factory=dict)
    certified: bool = True
    notes: tuple = ()

    @classmethod
    def build(cls, pb, u, stats, certified: bool = True, notes=()) -> DesignResult:
        """The result of the problem `pb` (`design._Problem`) at its design `u`."""
        raw, _ = pb.evaluate(u)
        at = pb.at(u)
        how = (
            "exact sensitivities for the frequencies and critical loads; central "
            "differences for the peak field, the tension and the tongue edges"
        )
        return cls(
            case=at.case,
            variables=tuple(f.name for f in pb.free),
            units=tuple(f.variable.unit for f in pb.free),
            low=np.array([f.low for f in pb.free]),
            high=np.array([f.high for f in pb.free]),
            values=pb.x(u),
            targets=tuple(t.name for t in pb.targets),
            requested=np.array([t.value for t in pb.targets]),
            achieved=np.array([t.of(raw.values) for t in pb.targets]),
            constraints=tuple(c.name for c in pb.cons),
            margins=np.array([margin(c, at, raw)[0] for c in pb.cons]),
            required=np.array([c.required for c in pb.cons]),
            quantities={k: float(v) for k, v in raw.values.items()},
            gradients=how,
            stats=dict(stats),
            certified=bool(certified),
            notes=tuple(notes),
        )

    @property
    def slack(self) -> np.ndarray:
        return self.margins - self.required

    @property
    def worst(self) -> float:
        return float(self.slack.min())

    @property
    def binding(self) -> str:
        return self.constraints[int(self.slack.argmin())]

    @property
    def design(self) -> dict:
        """The designed values by variable name (SI)."""
        return {n: float(v) for n, v in zip(self.variables, self.values)}

    def _summary_fields(self) -> dict:
        d = {f"{n} ({u or '1'})": v for n, u, v in zip(self.variables, self.units, self.values)}
        d |= {f"{n} achieved": v for n, v in zip(self.targets, self.achieved)}
        d |= {f"{n} margin": m for n, m in zip(self.constraints, self.margins)}
        d |= {"worst slack": self.worst, "binding": self.binding}
        d["certified"] = self.certified
        return d | ({"warning": "; ".join(self.notes)} if self.notes else {})

    def to_dict(self) -> dict:
        """Plain numbers and words (SI), for JSON."""
        return {
            "case": self.case.name,
            "design": self.design,
            "units": dict(zip(self.variables, self.units)),
            "bounds": {
                n: [float(a), float(b)] for n, a, b in zip(self.variables, self.low, self.high)
            },
            "targets": {
                n: {"requested": float(r), "achieved": float(a)}
                for n, r, a in zip(self.targets, self.requested, self.achieved)
            },
            "constraints": {
                n: {"margin": float(m), "required": float(q)}
                for n, m, q in zip(self.constraints, self.margins, self.required)
            },
            "worst_slack": self.worst,
            "binding": self.binding,
            "certified": self.certified,
            "notes": list(self.notes),
            "quantities": self.quantities,
            "gradients": self.gradients,
            "stats": self.stats,
        }

    def to_xarray(self):
        """The design, targets and margins as a Dataset (SI; units in attributes)."""
        import xarray as xr

        ds = xr.Dataset(
            {
                "value": ("variable", self.values, {"long_name": "designed value"}),
                "low": ("variable", self.low, {"long_name": "lower bound"}),
                "high": ("variable", self.high, {"long_name": "upper bound"}),
                "unit": ("variable", [u or "1" for u in self.units]),
                "requested": ("target", self.requested, {"long_name": "requested value"}),
                "achieved": ("target", self.achieved, {"long_name": "achieved value"}),
                "margin": ("constraint", self.margins, {"units": "1", "long_name": "margin"}),
                "required": ("constraint", self.required, {"units": "1"}),
            },
            coords={
                "variable": list(self.variables),
                "target": list(self.targets),
                "constraint": list(self.constraints),
            },
        )
        ds.attrs |= {
            "worst_slack": self.worst,
            "binding": self.binding,
            "certified": int(self.certified),
            "notes": "; ".join(self.notes),
            "gradients": self.gradients,
        }
        return ds

    def plot(self, ax=None):
        """Bars: each constraint's margin (%), its least value marked; and, with `ax` None
        or a pair of axes, each free variable's place within its bounds.  Returns the axes."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(1, 2, figsize=(11, 0.45 * len(self.constraints) + 2.4))
        if np.ndim(ax) == 1:
            axes, (ax, bx) = ax, ax
        else:
            axes, bx = ax, None
        y = np.arange(len(self.constraints))
        b = int(self.slack.argmin())
        colors = ["tab:orange" if i == b else "tab:green" for i in range(len(y))]
        ax.barh(y, 100 * self.margins, color=colors, alpha=0.7)
        ax.scatter(100 * self.required, y, marker="|", s=400, color="k", zorder=3)
        ax.set_yticks(y, list(self.constraints))
        ax.set_xlabel("margin (%)")
        title = f"margins (bars; |: least margin; orange: binding, {self.binding})"
        if not self.certified:
            title += "\nwarning: the optimum is not certified (see the notes)"
        ax.set_title(title, fontsize="small", color="k" if self.certified else "tab:red")
        if bx is not None:
            frac = (self.values - self.low) / (self.high - self.low)
            yv = np.arange(len(self.variables))
            bx.barh(yv, np.ones_like(frac), color="0.9")
            bx.scatter(frac, yv, color="tab:blue", zorder=3)
            labels = [
                f"{n} = {v:.4g} {u}".strip() + f"\n[{a:.3g}, {b:.3g}]"
                for n, u, v, a, b in zip(
                    self.variables, self.units, self.values, self.low, self.high
                )
            ]
            bx.set_yticks(yv, labels, fontsize="small")
            bx.set_xlim(-0.05, 1.05)
            bx.set_xlabel("place within the bounds (low = 0, high = 1)")
            bx.set_title("design", fontsize="small")
        return axes
