"""Fitting material parameters to measured pressure–volume data (paper §7, Fig. 12).

The model's p–v curve at each measured volume and voltage comes from volume
control (`volume.solve_at_volume`), which is well posed on both sides of the
pressure peak.  The fit is least squares on the relative pressure error,
as the paper reports its "average error" (4% for μ = 25.1 kPa).  Confidence
intervals come from the Jacobian at the optimum: cov = s²(JᵀJ)⁻¹ with the
Student-t quantile for n − k degrees of freedom.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError, InputError, NumericalError
from ..materials import material_by_name
from ..membrane import Membrane
from .display import SummaryHTML
from .volume import states_at_volumes

FITTABLE = ("shear_modulus", "relative_permittivity")


@dataclass(frozen=True)
class PVData:
    """Measured points: volume (m³), pressure (Pa), voltage (V), arrays of one length.

    `cases.measurements.read_pv_csv` reads them from a CSV file with units.
    """

    volume: np.ndarray
    pressure: np.ndarray
    voltage: np.ndarray


@dataclass(frozen=True)
class ModelCurve:
    """The fitted model's p–v curve at one voltage (V): volume (m³) and pressure (Pa)."""

    voltage: float
    volume: np.ndarray
    pressure: np.ndarray


def model_pressure(case, volumes, voltages, *, elements=8, order=6):
    """p (Pa) of the case's model at the given volumes (m³) and voltages (V).

    `case` is a `cases.Case` (its scales, prestretch, material and electrode mass); the
    model is solved by volume control (`volume.states_at_volumes`) on a mesh of
    `elements` elements of order `order`.
    """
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
    """Fitted parameters with 95% confidence intervals and the average error.

    Attributes
    ----------
    names, values, ci95 : the fitted parameters (SI), their 95% half widths.
    average_error : mean |p_model − p_data| / |p_data|.
    case : the case with the fitted values.
    data : the measured points; predicted : the model's pressure at them (Pa).
    stats : evaluations and cost of the least-squares fit.
    curves : the fitted model's p–v curve at each measured voltage (`ModelCurve`), over
        the measured volumes, for plots.
    """

    names: list
    values: np.ndarray
    ci95: np.ndarray  # half widths
    average_error: float
    case: object = field(repr=False)
    data: PVData = field(repr=False)
    predicted: np.ndarray = field(repr=False)
    stats: dict = field(default_factory=dict, repr=False)
    curves: tuple = field(repr=False, default=())  # ModelCurve per measured voltage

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
    case, data: PVData, *, fit=("shear_modulus",), elements: int = 8, order: int = 6
) -> FitResult:
    """Least-squares fit of the `fit` parameters of `case` to p–v data (SI units).

    `case` is a `cases.Case`: its values start the fit, and `with_values` makes the case of
    each trial (`fit` names its attributes, from `FITTABLE`).  The model is solved on a mesh
    of `elements` elements of order `order`.  Raises `InputError` for a parameter that
    cannot be fitted or too few data, `NumericalError` when the fit does not converge or
    its best value lies on the edge of the model's admissible range.
    """
    from scipy.optimize import least_squares

    fit = _check_fit(fit, data)
    n, k = len(data.pressure), len(fit)
    x0 = np.array([getattr(case, name) for name in fit], float)

    def residual(theta):
        c = _with(case, fit, theta * x0)
        try:
            p = model_pressure(c, data.volume, data.voltage, elements=elements, order=order)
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
    _refuse_edge(case, fit, res.x, x0, data, elements, order)
    half = _half_widths(res, n, k) * x0
    values = res.x * x0
    best = _with(case, fit, values)
    pred = model_pressure(best, data.volume, data.voltage, elements=elements, order=order)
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
        model_curves(best, data, elements=elements, order=order),
    )


def model_curves(case, data: PVData, *, elements=8, order=6, points=60) -> tuple:
    """The model's p–v curve (`ModelCurve`) at each voltage of `data`, at `points` volumes
    evenly spaced over that voltage's measured range."""
    curves = []
    for volt in np.unique(data.voltage):
        sel = data.voltage == volt
        v = np.linspace(data.volume[sel].min(), data.volume[sel].max(), points)
        p = model_pressure(case, v, np.full(points, volt), elements=elements, order=order)
        curves.append(ModelCurve(float(volt), v, p))
    return tuple(curves)


def _check_fit(fit, data: PVData) -> list:
    """The names to fit, without repeats, checked against `FITTABLE` and the data."""
    fit = list(dict.fromkeys(fit))
    for name in fit:
        if name not in FITTABLE:
            raise InputError(
                f"fit {name!r}: fittable parameters are {', '.join(FITTABLE)}", parameter="fit"
            )
    if "relative_permittivity" in fit and not np.any(data.voltage != 0):
        raise InputError("fitting relative_permittivity needs data at a non-zero voltage")
    n, k = len(data.pressure), len(fit)
    if n <= k:
        raise InputError(f"need more data points ({n}) than fitted parameters ({k})")
    return fit


def _with(case, fit, values):
    """`case` with the `fit` parameters set to `values`."""
    return case.with_values(**{nm: float(v) for nm, v in zip(fit, values)})


def _refuse_edge(case, fit, theta, x0, data, elements, order) -> None:
    """Refuse a best fit on the edge of the model's admissible range.

    The Jacobian (and so the intervals) is meaningless where a finite-difference step
    leaves the admissible range (the 1e3 penalty): the best fit sits on its edge.
    """
    for j in range(len(fit)):
        for sign in (1.0, -1.0):
            t = theta.copy()
            t[j] *= 1.0 + sign * 1e-6
            c = _with(case, fit, t * x0)
            try:
                model_pressure(c, data.volume, data.voltage, elements=elements, order=order)
            except DemembraneError:
                raise NumericalError(
                    "the best fit lies on the edge of the model's admissible range ("
                    + ", ".join(f"{nm} = {v:.6g}" for nm, v in zip(fit, theta * x0))
                    + f"; a slight change of {fit[j]} leaves no equilibrium at the data), so "
                    "it has no confidence interval: the data are not consistent with the "
                    "model; check their units, or fit fewer parameters"
                ) from None


def _half_widths(res, n: int, k: int) -> np.ndarray:
    """95% half widths of the scaled parameters: t(0.975, n − k)·√diag(s²(JᵀJ)⁻¹)."""
    from scipy.stats import t as student_t

    J = res.jac
    dof = n - k
    s2 = float(res.fun @ res.fun) / dof
    try:
        cov = np.linalg.inv(J.T @ J) * s2
    except np.linalg.LinAlgError:
        raise NumericalError("the fitted parameters are not identifiable from these data") from None
    return student_t.ppf(0.975, dof) * np.sqrt(np.diag(cov))
