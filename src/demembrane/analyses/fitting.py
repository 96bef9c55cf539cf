"""Fitting material parameters to measured pressure–volume data (paper §7, Fig. 12).

The model's p–v curve at each measured volume and voltage comes from volume
control (`path.solve_at_volume`), which is well posed on both sides of the
pressure peak.  The fit is least squares on the relative pressure error,
as the paper reports its "average error" (4% for μ = 25.1 kPa).  Confidence
intervals come from the Jacobian at the optimum: cov = s²(JᵀJ)⁻¹ with the
Student-t quantile for n − k degrees of freedom.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import DemembraneError, InputError, NumericalError
from ..materials import material_by_name
from ..membrane import Membrane
from .display import SummaryHTML
from .path import states_at_volumes

FITTABLE = ("shear_modulus", "relative_permittivity")


@dataclass(frozen=True)
class PVData:
    """Measured points: volume (m³), pressure (Pa), voltage (V)."""

    volume: np.ndarray
    pressure: np.ndarray
    voltage: np.ndarray

    @staticmethod
    def read_csv(path) -> PVData:
        """Columns named volume, pressure and optionally voltage, each with its unit in
        brackets, e.g. ``volume [ml],pressure [Pa],voltage [kV]``.

        The file must be UTF-8 text (a byte-order mark, as spreadsheets write, is
        accepted) of at most 1 MB, every row as long as the header, volumes and
        pressures > 0 (the fit is on the relative pressure error) and voltages ≥ 0;
        anything else is an `InputError` naming the file and line."""
        from ..cases import quantity
        from ..io import read_text_input

        path = Path(path)
        try:
            rows = list(csv.reader(read_text_input(path, str(path)).splitlines()))
        except csv.Error as exc:
            raise InputError(f"{path}: not a CSV table ({exc})") from None
        if len(rows) < 2:
            raise InputError(f"{path}: needs a header and at least one data row")
        header = [h.strip() for h in rows[0]]
        cols, units = {}, {}
        if len(set(h.partition("[")[0].strip().lower() for h in header)) < len(header):
            raise InputError(f"{path}: a column is named twice in the header")
        for i, h in enumerate(header):
            name, _, unit = h.partition("[")
            name = name.strip().lower()
            if name not in ("volume", "pressure", "voltage"):
                raise InputError(
                    f"{path}: unknown column {h!r}; use volume [unit], "
                    "pressure [unit] and optionally voltage [unit]"
                )
            if not unit.endswith("]"):
                raise InputError(
                    f"{path}: column {name!r} needs its unit in brackets, "
                    f"e.g. '{name} [{ {'volume': 'ml'}.get(name, 'Pa') }]'"
                )
            cols[name] = i
            units[name] = unit[:-1].strip()
        for need in ("volume", "pressure"):
            if need not in cols:
                raise InputError(f"{path}: missing column {need!r}")
        dims = {
            "volume": ("[length] ** 3", "m^3"),
            "pressure": ("[mass] / [length] / [time] ** 2", "Pa"),
            "voltage": ("[mass] * [length] ** 2 / [current] / [time] ** 3", "V"),
        }
        factor = {k: quantity(f"{path.name} column {k}", f"1 {units[k]}", *dims[k]) for k in cols}
        vals = {k: [] for k in cols}
        for n, row in enumerate(rows[1:], start=2):
            if not any(c.strip() for c in row):
                continue
            if len(row) != len(header):
                raise InputError(
                    f"{path}: line {n} has {len(row)} values; the header has {len(header)}"
                )
            for k, i in cols.items():
                try:
                    v = float(row[i])
                except (ValueError, IndexError):
                    raise InputError(f"{path}: line {n}: {k} is not a number") from None
                if not np.isfinite(v):
                    raise InputError(f"{path}: line {n}: {k} must be finite")
                vals[k].append(v * factor[k])
        vol = np.array(vals["volume"])
        if len(vol) == 0:
            raise InputError(f"{path}: needs at least one data row")
        if np.any(vol <= 0):
            raise InputError(f"{path}: volumes must be > 0")
        if np.any(np.array(vals["pressure"]) <= 0):
            raise InputError(
                f"{path}: pressures must be > 0 (the fit is on the relative pressure error)"
            )
        volt = np.array(vals.get("voltage", np.zeros(len(vol))))
        if np.any(volt < 0):
            raise InputError(f"{path}: voltages must be ≥ 0")
        return PVData(vol, np.array(vals["pressure"]), volt)

    def write_csv(self, path):
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["volume [ml]", "pressure [Pa]", "voltage [kV]"])
            for v, p, u in zip(self.volume, self.pressure, self.voltage):
                w.writerow([f"{v * 1e6:.8g}", f"{p:.8g}", f"{u / 1e3:.8g}"])


def model_pressure(case, volumes, voltages, elements=8, order=6):
    """p (Pa) of the case's model at the given volumes (m³) and voltages (V)."""
    s = case.scales
    m = Membrane(
        case.prestretch,
        material_by_name(case.material_spec()),
        case.electrode_mass_ratio,
        elements,
        order,
    )
    out = np.empty(len(volumes))
    for volt in np.unique(voltages):
        sel = np.flatnonzero(voltages == volt)
        order_ = sel[np.argsort(volumes[sel])]
        vhat = volumes[order_] / s.volume
        if np.any(np.diff(vhat) <= 0):
            raise InputError("each voltage's measured volumes must be distinct")
        try:
            _, Ps, _ = states_at_volumes(m, vhat, float(s.to_voltage(volt)))
        except NumericalError:
            raise NumericalError(
                f"the model has no equilibrium up to volume {volumes[order_].max() * 1e6:.4g}"
                f" ml at {volt:g} V (beyond the electromechanical localisation)"
            ) from None
        out[order_] = np.asarray(Ps) * s.pressure
    return out


@dataclass(frozen=True, eq=False)
class FitResult(SummaryHTML):
    """Fitted parameters with 95% confidence intervals and the average error."""

    names: list
    values: np.ndarray
    ci95: np.ndarray  # half widths
    average_error: float  # mean |p_model − p_data| / |p_data|
    case: object = field(repr=False)
    data: PVData = field(repr=False)
    predicted: np.ndarray = field(repr=False)
    stats: dict = field(default_factory=dict, repr=False)

    def _summary_fields(self) -> dict:
        return {
            **{n: f"{v:.6g} ± {c:.2g}" for n, v, c in zip(self.names, self.values, self.ci95)},
            "average error": self.average_error,
        }

    def to_xarray(self):
        """The data, the fitted model at the data, and the parameters as attributes."""
        import xarray as xr

        ds = xr.Dataset(
            {
                "volume": ("point", self.data.volume, {"units": "m^3"}),
                "pressure": ("point", self.data.pressure, {"units": "Pa"}),
                "voltage": ("point", self.data.voltage, {"units": "V"}),
                "model_pressure": ("point", self.predicted, {"units": "Pa"}),
            },
            coords={"point": np.arange(len(self.predicted))},
        )
        for n, v, c in zip(self.names, self.values, self.ci95):
            ds.attrs[n] = float(v)
            ds.attrs[f"{n}_ci95"] = float(c)
        ds.attrs["average_error"] = self.average_error
        return ds

    def to_dict(self) -> dict:
        units = {"shear_modulus": "Pa", "relative_permittivity": "1"}
        return {
            "parameters": {
                n: {"value": float(v), "ci95": float(c), "unit": units[n]}
                for n, v, c in zip(self.names, self.values, self.ci95)
            },
            "average_error": self.average_error,
            "points": int(len(self.predicted)),
            "stats": self.stats,
        }

    def plot(self, ax=None):
        """Data against the fitted p–v curves, in ml and Pa (Fig. 12 style)."""
        from ..plotting import plot_fit

        return plot_fit(self, ax=ax)


def fit_pv(
    case, data: PVData, fit=("shear_modulus",), elements: int = 8, order: int = 6
) -> FitResult:
    """Least-squares fit of `fit` parameters of `case` to p–v data."""
    from scipy.optimize import least_squares
    from scipy.stats import t as student_t

    fit = list(dict.fromkeys(fit))
    for name in fit:
        if name not in FITTABLE:
            raise InputError(f"--fit {name!r}: fittable parameters are {', '.join(FITTABLE)}")
    if "relative_permittivity" in fit and not np.any(data.voltage != 0):
        raise InputError("fitting relative_permittivity needs data at a non-zero voltage")
    n, k = len(data.pressure), len(fit)
    if n <= k:
        raise InputError(f"need more data points ({n}) than fitted parameters ({k})")
    x0 = np.array([getattr(case, name) for name in fit], float)

    def residual(theta):
        c = case.with_values(**{nm: float(v) for nm, v in zip(fit, theta * x0)})
        try:
            p = model_pressure(c, data.volume, data.voltage, elements, order)
        except DemembraneError:
            return np.full(n, 1e3)  # outside the admissible range: steer away
        return (p - data.pressure) / np.abs(data.pressure)

    res = least_squares(
        residual,
        np.ones(k),
        x_scale=np.ones(k),
        diff_step=1e-6,
        bounds=(1e-3, 1e3),
        xtol=1e-10,
        ftol=1e-12,
    )
    if not res.success:
        raise NumericalError(
            f"the fit did not converge ({res.message}); try another start value in the case"
        )
    # the Jacobian (and so the intervals) is meaningless where a finite-difference step
    # leaves the admissible range (the 1e3 penalty): the best fit sits on its edge
    for j in range(k):
        for sign in (1.0, -1.0):
            theta = res.x.copy()
            theta[j] *= 1.0 + sign * 1e-6
            c = case.with_values(**{nm: float(v) for nm, v in zip(fit, theta * x0)})
            try:
                model_pressure(c, data.volume, data.voltage, elements, order)
            except DemembraneError:
                raise NumericalError(
                    "the best fit lies on the edge of the model's admissible range ("
                    + ", ".join(f"{nm} = {v:.6g}" for nm, v in zip(fit, res.x * x0))
                    + f"; a slight change of {fit[j]} leaves no equilibrium at the data), so "
                    "it has no confidence interval: the data are not consistent with the "
                    "model; check their units, or fit fewer parameters"
                ) from None
    J = res.jac
    dof = n - k
    s2 = float(res.fun @ res.fun) / dof
    try:
        cov = np.linalg.inv(J.T @ J) * s2
    except np.linalg.LinAlgError:
        raise NumericalError("the fitted parameters are not identifiable from these data") from None
    half = student_t.ppf(0.975, dof) * np.sqrt(np.diag(cov)) * x0
    values = res.x * x0
    best = case.with_values(**{nm: float(v) for nm, v in zip(fit, values)})
    pred = model_pressure(best, data.volume, data.voltage, elements, order)
    err = float(np.mean(np.abs(pred - data.pressure) / np.abs(data.pressure)))
    return FitResult(
        fit,
        values,
        half,
        err,
        best,
        data,
        pred,
        {"evaluations": int(res.nfev), "cost": float(res.cost)},
    )
