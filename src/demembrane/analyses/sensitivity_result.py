"""`Sensitivities`: the result of `sensitivities` (issue 18, item 1)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def derivative_unit(q_unit: str, p_unit: str) -> str:
    """The unit of d q/d p: "Hz/Pa", "Hz" for a dimensionless p, "m/(kg/m^3)"."""
    if p_unit == "1":
        return q_unit
    if q_unit == "1":
        return f"1/{_grouped(p_unit)}"
    return f"{q_unit}/{_grouped(p_unit)}"


def _grouped(unit: str) -> str:
    return f"({unit})" if any(c in unit for c in "/*") else unit


@dataclass(frozen=True, eq=False)
class Sensitivities:
    """How each quantity changes with each parameter (`sensitivities`).

    Attributes
    ----------
    quantities, parameters : the names, in order.
    values : q → its value (SI with a case: Hz, Pa, V, m; normalised without: ω in
        √(μ/ρ)/A, P, φ, lengths in A).
    si : q → p → d q/d p, in SI with a case (`derivative_units`), else per unit of the
        parameter's normalised unit.
    elasticity : q → p → d ln q/d ln p (dimensionless); NaN where p or q is 0.
    units : q → the unit of its value.
    parameter_values, parameter_units : p → its value and unit.
    case : the case's name (None for a `Setup`); scales : its `Scales` (None).
    notes : sentences (e.g. a critical state that is a bifurcation, not a fold).
    stats : elapsed_s, unknowns.
    """

    quantities: tuple
    parameters: tuple
    values: dict
    si: dict
    elasticity: dict
    units: dict
    parameter_values: dict
    parameter_units: dict
    case: str | None = None
    scales: object = None
    notes: tuple = ()
    stats: dict = field(default_factory=dict, repr=False)

    def derivative_units(self, q: str, p: str) -> str:
        """The unit of ``si[q][p]``."""
        return derivative_unit(self.units[q], self.parameter_units[p])

    def rows(self) -> list[dict]:
        """One dict per (quantity, parameter): names, values, elasticity, derivative, units."""
        return [
            {
                "quantity": q,
                "parameter": p,
                "value": self.values[q],
                "unit": self.units[q],
                "parameter_value": self.parameter_values[p],
                "parameter_unit": self.parameter_units[p],
                "elasticity": self.elasticity[q][p],
                "derivative": self.si[q][p],
                "derivative_unit": self.derivative_units(q, p),
            }
            for q in self.quantities
            for p in self.parameters
        ]

    def matrix(self, what: str = "elasticity") -> np.ndarray:
        """(quantities × parameters) array of the elasticities or (`what="si"`) derivatives."""
        table = self.elasticity if what == "elasticity" else self.si
        return np.array([[table[q][p] for p in self.parameters] for q in self.quantities])

    def to_xarray(self):
        """A Dataset over (quantity, parameter): elasticity, derivative (with its unit per
        entry in ``derivative_unit``), the quantities' values and the parameters' values."""
        import xarray as xr

        qs, ps = list(self.quantities), list(self.parameters)
        units = np.array([[self.derivative_units(q, p) for p in ps] for q in qs])
        ds = xr.Dataset(
            {
                "elasticity": (("quantity", "parameter"), self.matrix(), {"units": "1"}),
                "derivative": (("quantity", "parameter"), self.matrix("si")),
                "derivative_unit": (("quantity", "parameter"), units),
                "value": ("quantity", [self.values[q] for q in qs]),
                "value_unit": ("quantity", [self.units[q] for q in qs]),
                "parameter_value": ("parameter", [self.parameter_values[p] for p in ps]),
                "parameter_unit": ("parameter", [self.parameter_units[p] for p in ps]),
            },
            coords={"quantity": qs, "parameter": ps},
        )
        ds["elasticity"].attrs["long_name"] = "d ln q / d ln p"
        ds["derivative"].attrs["long_name"] = "d q / d p (unit: derivative_unit)"
        ds.attrs |= {
            "case": self.case or "",
            "units_system": "SI" if self.scales is not None else "normalised",
            "notes": "; ".join(self.notes),
        }
        return ds

    def plot(self, ax=None):
        """The elasticities as a heat map (quantity × parameter, annotated); returns the axes."""
        from ..plotting.sensitivity import plot_elasticities

        return plot_elasticities(self, ax=ax)

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{p}</th>" for p in self.parameters)
        rows = []
        for q in self.quantities:
            cells = "".join(
                f"<td>{self.elasticity[q][p]:.4g}<br><small>{self.si[q][p]:.4g} "
                f"{self.derivative_units(q, p)}</small></td>"
                for p in self.parameters
            )
            rows.append(f"<tr><th>{q} = {self.values[q]:.6g} {self.units[q]}</th>{cells}</tr>")
        return (
            "<table><caption>Sensitivities: d ln q / d ln p (d q / d p)</caption>"
            f"<tr><th></th>{head}</tr>{''.join(rows)}</table>"
        )
