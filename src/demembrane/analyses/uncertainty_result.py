"""The result of `uncertainty`: sampled statistics, Sobol indices, the first-order
estimate, and the failed points with their reasons."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .display import html_summary

#: The quantiles reported (probabilities).
QUANTILES = (0.05, 0.5, 0.95)
#: The statistics of `Uncertainty.statistics` besides n.
STATISTICS = ("p_exceed", "p_exceed_se", "mean", "sd", "sem", "q05", "q50", "q95")


@dataclass(frozen=True, eq=False)
class Uncertainty:
    """The spread of a case's quantities (SI units: Hz, Pa, V, m).

    Attributes
    ----------
    case : the case's name.  spreads : its `cases.uncertainty.Spread`s (d of them).
    quantities, units : the quantities reported and the SI unit of each.
    inputs : (d + 2, N, d) the values of the spreads at every point of Saltelli's design
        (A, B, AB_1 … AB_d), each in its key's unit (`Spread.unit`).
    values : (d + 2, N, q) every quantity at every point; NaN where the point lacks it (a
        point beyond a critical load keeps its critical loads and margins).
    status : (d + 2, N) "ok" or the reason a point failed.
    nominal : q → its value at the nominal case.
    sobol : q → `solvers.sobol.SobolIndices` (first order, total, intervals).
    linear : q → (mean, sd) of the first-order estimate ({} when not computed).
    failures : reason → how many points failed for it.  failure_examples : a few messages.
    notes : sentences (e.g. why no first-order estimate), the warnings among them.
    warnings : sentences on unreliable Sobol indices (too few rows, outside [−0.1, 1.1]).
    stats : elapsed_s, rows N,
        solves, workers, seed, level.
    """

    case: str
    spreads: tuple
    quantities: tuple
    units: dict
    inputs: np.ndarray = field(repr=False)
    values: np.ndarray = field(repr=False)
    status: np.ndarray = field(repr=False)
    nominal: dict = field(default_factory=dict)
    sobol: dict = field(default_factory=dict, repr=False)
    linear: dict = field(default_factory=dict)
    failures: dict = field(default_factory=dict)
    failure_examples: tuple = ()
    notes: tuple = ()
    warnings: tuple = ()
    stats: dict = field(default_factory=dict, repr=False)

    @property
    def parameters(self) -> tuple:
        """The keys that carry the spreads ("material.shear_modulus", …)."""
        return tuple(s.key for s in self.spreads)

    @property
    def failed(self) -> int:
        """How many points failed (of `stats["solves"]`)."""
        return int(sum(self.failures.values()))

    def sample(self, q: str) -> np.ndarray:
        """The finite values of q over the 2N points of A and B (the sample of the joint
        distribution every statistic uses)."""
        v = self.values[:2, :, self.quantities.index(q)].ravel()
        return v[np.isfinite(v)]

    def statistics(self, q: str) -> dict:
        """mean, sd, standard error of the mean, q05, q50, q95 and n of q (see `sample`);
        for a margin, p_exceed, the probability of exceeding its critical load (the share
        of negative margins), and p_exceed_se, its sampling error √(p(1 − p)/n)."""
        v = self.sample(q)
        n = v.size
        if n < 2:
            return dict.fromkeys(STATISTICS, np.nan) | {"n": n}
        q05, q50, q95 = np.quantile(v, QUANTILES)
        sd = float(np.std(v, ddof=1))
        p = float(np.mean(v < 0)) if q.endswith("_margin") else np.nan
        return {
            "p_exceed": p,
            "p_exceed_se": float(np.sqrt(p * (1 - p) / n)) if q.endswith("_margin") else np.nan,
            "mean": float(np.mean(v)),
            "sd": sd,
            "sem": sd / np.sqrt(n),
            "q05": float(q05),
            "q50": float(q50),
            "q95": float(q95),
            "n": int(n),
        }

    def rows(self) -> list[dict]:
        """One dict per quantity: statistics, nominal, first-order estimate, unit."""
        out = []
        for q in self.quantities:
            lin = self.linear.get(q, (np.nan, np.nan))
            out.append(
                {
                    "quantity": q,
                    "unit": self.units[q],
                    "nominal": self.nominal[q],
                    **self.statistics(q),
                    "linear_mean": lin[0],
                    "linear_sd": lin[1],
                }
            )
        return out

    def sobol_rows(self) -> list[dict]:
        """One dict per (quantity, parameter): S_i, S_Ti and their intervals."""
        out = []
        for q in self.quantities:
            s = self.sobol[q]
            for i, p in enumerate(self.parameters):
                out.append(
                    {
                        "quantity": q,
                        "parameter": p,
                        "first": float(s.first[i]),
                        "first_low": float(s.first_ci[i, 0]),
                        "first_high": float(s.first_ci[i, 1]),
                        "total": float(s.total[i]),
                        "total_low": float(s.total_ci[i, 0]),
                        "total_high": float(s.total_ci[i, 1]),
                        "rows": s.n,
                    }
                )
        return out

    def to_dict(self) -> dict:
        """JSON-ready: spreads, statistics, Sobol indices, failures (NaN → None)."""

        def clean(v):
            if isinstance(v, dict):
                return {k: clean(x) for k, x in v.items()}
            if isinstance(v, (list, tuple)):
                return [clean(x) for x in v]
            if isinstance(v, (float, np.floating)):
                return float(v) if np.isfinite(v) else None
            return v

        return clean(
            {
                "case": self.case,
                "spreads": [s.describe() for s in self.spreads],
                "samples": self.stats.get("solves"),
                "rows": self.stats.get("rows"),
                "seed": self.stats.get("seed"),
                "failed": self.failed,
                "failures": self.failures,
                "failure_examples": list(self.failure_examples),
                "quantities": self.rows(),
                "sobol": self.sobol_rows(),
                "sobol_level": self.stats.get("level"),
                "notes": list(self.notes),
                "stats": dict(self.stats),
            }
        )

    def to_xarray(self):
        """A Dataset: the samples over (point, quantity) and (point, parameter) with the
        status of each point, the statistics over quantity, the Sobol indices over
        (quantity, parameter); units in attributes."""
        import xarray as xr

        qs, ps = list(self.quantities), list(self.parameters)
        npt = self.values.shape[0] * self.values.shape[1]
        block = np.repeat(
            ["A", "B", *(f"AB_{i + 1}" for i in range(len(ps)))], self.values.shape[1]
        )
        rows = self.rows()
        sob = {
            k: np.array([[r[k] for r in self.sobol_rows() if r["quantity"] == q] for q in qs])
            for k in ("first", "first_low", "first_high", "total", "total_low", "total_high")
        }
        data = {
            "value": (("point", "quantity"), self.values.reshape(npt, len(qs))),
            "input": (("point", "parameter"), self.inputs.reshape(npt, len(ps))),
            "status": ("point", self.status.ravel().astype(str)),
            "block": ("point", block),
            "unit": ("quantity", [self.units[q] for q in qs]),
            "parameter_unit": ("parameter", [s.unit or "1" for s in self.spreads]),
            "distribution": ("parameter", [s.describe() for s in self.spreads]),
        }
        for k in ("nominal", *STATISTICS, "linear_mean", "linear_sd"):
            data[k] = ("quantity", np.array([r[k] for r in rows], float))
        data["samples_used"] = ("quantity", np.array([r["n"] for r in rows], int))
        for k, v in sob.items():
            data[f"sobol_{k}"] = (("quantity", "parameter"), v, {"units": "1"})
        ds = xr.Dataset(data, coords={"quantity": qs, "parameter": ps, "point": np.arange(npt)})
        ds.attrs |= {
            "case": self.case,
            "units_system": "SI",
            "failed": self.failed,
            "rows": int(self.stats.get("rows", 0)),
            "seed": int(self.stats.get("seed", 0)),
            "sobol_level": float(self.stats.get("level", 0.95)),
            "notes": "; ".join(self.notes),
            "statistics": "over the 2N points of A and B; Sobol over all N(d+2)",
        }
        return ds

    def samples_xarray(self):
        """Every point of Saltelli's design over the dimension ``sample`` (the .nc of the
        command beside its tables): ``sample_block`` (A, B, AB_i), ``sample_status``,
        ``sample_<q>`` each quantity (its SI unit; NaN where the point failed) and
        ``input_<p>`` each spread's value (its unit: ``units`` where it is one of
        `scaling.SI_UNITS`, else named in ``long_name``)."""
        import xarray as xr

        from ..scaling import SI_UNITS

        npt = self.values.shape[0] * self.values.shape[1]
        block = np.repeat(
            ["A", "B", *(f"AB_{i + 1}" for i in range(len(self.spreads)))], self.values.shape[1]
        )
        data = {
            "sample_block": ("sample", block, {"long_name": "block of Saltelli's design"}),
            "sample_status": ("sample", self.status.ravel().astype(str), {"long_name": "status"}),
        }
        values = self.values.reshape(npt, len(self.quantities))
        for j, q in enumerate(self.quantities):
            attrs = {"units": self.units[q], "long_name": f"{q} at the sample"}
            data[f"sample_{_name(q)}"] = ("sample", values[:, j], attrs)
        inputs = self.inputs.reshape(npt, len(self.spreads))
        for j, sp in enumerate(self.spreads):
            unit = sp.unit or "1"
            attrs = {"long_name": f"{sp.key} at the sample"}
            if unit in SI_UNITS:
                attrs["units"] = unit
            else:
                attrs["long_name"] += f" ({unit})"
            data[f"input_{_name(sp.key.split('.')[-1])}"] = ("sample", inputs[:, j], attrs)
        return xr.Dataset(data, coords={"sample": np.arange(npt)})

    def plot(self, ax=None):
        """Violins of each quantity relative to its nominal value, with the 5/50/95 %
        quantiles and the first-order ±2σ band; returns the axes."""
        from ..plotting.uncertainty import plot_uncertainty

        return plot_uncertainty(self, ax=ax)

    def _summary_fields(self) -> dict:
        out = {
            "case": self.case,
            "spreads": "; ".join(s.describe() for s in self.spreads),
            "solves": self.stats.get("solves"),
            "failed": self.failed,
        }
        for r in self.rows():
            u = r["unit"]
            exceed = (
                f"; P(beyond the critical load) {100 * r['p_exceed']:.3g} ± "
                f"{100 * r['p_exceed_se']:.2g}%"
                if np.isfinite(r["p_exceed"])
                else ""
            )
            out[r["quantity"]] = (
                f"n = {r['n']}: median {r['q50']:.5g} {u} (5–95%: {r['q05']:.5g}–{r['q95']:.5g}); "
                f"mean {r['mean']:.5g} ± sd {r['sd']:.3g}; first-order {r['linear_mean']:.5g}"
                f" ± {r['linear_sd']:.3g}{exceed}"
            )
        return out

    def _repr_html_(self) -> str:
        return html_summary("Uncertainty", self._summary_fields())


def _name(text: str) -> str:
    """`text` as a netCDF variable name: letters, digits and _ ("f(2,1)" → "f_2_1_")."""
    import re

    return re.sub(r"[^A-Za-z0-9_]", "_", text)
