"""Maps of parametric resonance: the Arnold tongues of the (Ω, φac) plane.

Φ = Φdc + Φac sin Ωt (eq 24 of the paper, docs/model.md) modulates the stiffness of the
membrane, so its harmonic response loses stability in tongues that grow from the tips
Ω_e ≈ 2ω_n/k (Ω_e the excitation frequency: Ω, or 2Ω when Φdc = 0; `tongue_tips`):
period doubling for odd k.  The principal tongue k = 1 is the subharmonic resonance of
the paper's Fig. 11d.

Each tongue is the region where a Floquet test function (`floquet.MembraneFloquetTest`)
is negative; its boundary is traced by `solvers.tongue` (`trace_tongue` here turns the
trace into a `Tongue`), from where the single-mode reduction (`mathieu`) predicts the
tongue to lie at φac_max, and continued down to the tip (no damping: the tongue reaches
φac = 0) or round the bottom of the tongue (damping: a threshold φac).  Where a Krein
collision mixes the test function's pair the trace stalls; the boundary is then solved at
fixed φac, and what stays ambiguous is flagged `Tongue.uncertain` (dotted in the figure, a
variable of the dataset, notes), never drawn as a computed boundary.

Even-k tongues of the static state coincide, for a forced membrane, with its harmonic and
superharmonic resonances, where the harmonic orbit itself folds; they are shown by the
frequency-response curves (`frequency_response`), and traced here only for the Mathieu
equation (`floquet.MathieuTest`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_finite
from ..membrane import Damping, Membrane, MembraneSpec, as_membrane, as_spec
from ..solvers.tongue import SEARCH_WIDTH
from .display import SummaryHTML
from .floquet import MembraneFloquetTest
from .mathieu import single_mode_reduction
from .period_map import PeriodMap, excitation_period
from .tongue import Tongue, trace_tongue
from .tongue_orbits import PredictedOrbits


@dataclass(frozen=True, eq=False)
class StabilityChart(SummaryHTML):
    """The Arnold tongues of the membrane's harmonic response in the (Ω, φac) plane.

    Ω is the AC frequency (normalised); φac the AC amplitude (normalised like φdc).
    tongues : the `Tongue`s, by tip.  natural_frequencies : ω_n at (P, Φdc).
    pressure, voltage : P and Φdc (normalised; "dc" in `to_dict` and `to_xarray`).
    conservative : True without damping.  reductions : mode n → its `MathieuReduction`
    (principal tongues only).  stats : timings and counts.
    """

    tongues: list
    omega_range: tuple
    ac_max: float
    natural_frequencies: np.ndarray = field(repr=False)
    pressure: float = 0.0
    voltage: float = 0.0
    conservative: bool = True
    stats: dict = field(default_factory=dict, repr=False)
    reductions: dict = field(default_factory=dict, repr=False)  # mode -> MathieuReduction

    def reduction_boundaries(self, mode: int, points: int = 30) -> np.ndarray | None:
        """First-order boundaries of mode `mode`'s principal tongue from its single-mode
        reduction (undamped): (points, 3) rows (φac, Ω_left, Ω_right); None if absent."""
        red = self.reductions.get(mode)
        if red is None:
            return None
        a = np.linspace(0.0, self.ac_max, points)
        if red.zeta > 0:  # start at the threshold
            a0 = 4 * red.zeta / max(red.modulation(1.0), 1e-300)
            if red.voltage == 0.0:
                a0 = np.sqrt(a0)
            if a0 >= self.ac_max:
                return None
            a = a0 + (self.ac_max - a0) * np.linspace(0, 1, points) ** 2
        rows = [(x, *b) for x in a if (b := red.principal_tongue(x)) is not None]
        return np.array(rows) if rows else None

    def regions_at(self, omega: float, ac: float) -> list:
        """The tongues (mode, k) that contain (Ω, φac) (see `unresolved_at` for the
        tongues that say nothing at φac)."""
        return [(t.mode, t.k) for t in self.tongues if t.contains(omega, ac)]

    def unresolved_at(self, ac: float) -> list:
        """The tongues (mode, k) not traced at φac (`Tongue.unresolved`): whether (Ω, φac)
        lies in them is not known."""
        return [(t.mode, t.k) for t in self.tongues if not t.resolved_at(ac)]

    def tongue(self, mode: int, k: int = 1) -> Tongue:
        for t in self.tongues:
            if t.mode == mode and t.k == k:
                return t
        raise KeyError(f"no tongue for mode {mode}, k = {k} in the chart")

    def _summary_fields(self) -> dict:
        return {
            "tongues": len(self.tongues),
            "found": sum(t.found for t in self.tongues),
            "omega range": self.omega_range,
            "ac max": self.ac_max,
            "conservative": self.conservative,
        }

    def to_dict(self) -> dict:
        return {
            "omega_range": list(self.omega_range),
            "ac_max": self.ac_max,
            "pressure": self.pressure,
            "dc": self.voltage,
            "conservative": self.conservative,
            "natural_frequencies": self.natural_frequencies.tolist(),
            "tongues": [t.to_dict() for t in self.tongues],
            "reductions": {
                str(n): {
                    "omega_n": r.omega_n,
                    "depth": r.depth,
                    "mean_depth": r.mean_depth,
                    "zeta": r.zeta,
                }
                for n, r in self.reductions.items()
            },
            "stats": self.stats,
        }

    def to_xarray(self):
        import xarray as xr

        rows = [(i, *p) for i, t in enumerate(self.tongues) for p in t.boundary]
        arr = np.array(rows) if rows else np.zeros((0, 3))
        unsure = np.concatenate([t.uncertain for t in self.tongues] + [np.zeros(0, bool)])
        ds = xr.Dataset(
            {
                "omega": ("point", arr[:, 1]),
                "ac": ("point", arr[:, 2]),
                "tongue": ("point", arr[:, 0].astype(int)),
                "uncertain": ("point", unsure),
                "tongue_mode": ("tongue_index", [t.mode for t in self.tongues]),
                "tongue_k": ("tongue_index", [t.k for t in self.tongues]),
                "tongue_tip": ("tongue_index", [t.tip for t in self.tongues]),
                "tongue_notes": ("tongue_index", ["; ".join(t.notes) for t in self.tongues]),
                # the band of φac above the level a tongue was traced from (NaN: none)
                "tongue_unresolved_low": ("tongue_index", [_band(t, 0) for t in self.tongues]),
                "tongue_unresolved_high": ("tongue_index", [_band(t, 1) for t in self.tongues]),
            },
            attrs={
                "pressure": self.pressure,
                "dc": self.voltage,
                "ac_max": self.ac_max,
                "conservative": int(self.conservative),
            },
        )
        for name in ("omega", "tongue_tip"):
            ds[name].attrs["units"] = "sqrt(mu/rho)/A"
        for name in ("ac", "tongue_unresolved_low", "tongue_unresolved_high"):
            ds[name].attrs["units"] = "H*sqrt(mu/epsilon)"
        ds["uncertain"].attrs["description"] = (
            "the boundary is not resolved at this point (see Tongue.uncertain and the notes)"
        )
        return ds

    def plot(self, ax=None, marks=None, omega_scale=1.0, ac_scale=1.0, units=None):
        from ..plotting import plot_stability_chart

        return plot_stability_chart(
            self, ax=ax, marks=marks, omega_scale=omega_scale, ac_scale=ac_scale, units=units
        )


class _Test(PredictedOrbits, MembraneFloquetTest):
    """The Floquet test function of a tongue, each orbit shot from the extrapolation of
    the last ones found (`tongue_orbits.PredictedOrbits`)."""


@dataclass(frozen=True)
class _TongueJob:
    """One tongue to trace, as a worker process receives it."""

    membrane: MembraneSpec
    pressure: float
    voltage: float
    damping: Damping | None
    mode: int
    k: int
    tip: float
    omega_range: tuple
    ac_max: float


def _tongue_job(job: _TongueJob) -> Tongue:
    """One tongue, in a worker process.  BLAS runs single-threaded there: the products are
    small (2n × n), and a threaded BLAS in every worker oversubscribes the cores (measured:
    the paper's map took 2.4 times as long)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return _tongue(job)


def _tongue(job: _TongueJob) -> Tongue:
    """Trace the tongue of `job`, searched where its single-mode reduction predicts it."""
    membrane = job.membrane.build()
    n, k, tip, ac_max = job.mode, job.k, job.tip, job.ac_max
    lo, hi = job.omega_range
    # the reduction predicts where the tongue leans to at φac_max (the mean of Φ² moves ω_n:
    # first order in the modulation when Φdc = 0) and, for k = 1, how wide it is there
    red = single_mode_reduction(membrane, job.pressure, job.voltage, mode=n, damping=job.damping)
    shift = np.sqrt(max(1.0 + red.mean_depth * 0.5 * ac_max**2, 0.25))
    center = tip * shift
    width = SEARCH_WIDTH
    pt = red.principal_tongue(ac_max) if k == 1 else None
    if pt is not None:
        width = max(width, 0.75 * (pt[1] - pt[0]) / tip + 0.02)
    g = _Test(
        membrane,
        job.pressure,
        job.voltage,
        mode=n,
        k=k,
        omega_min=max(lo, 0.95 * (min(center, tip) - width * tip), 1e-3 * tip),
        damping=job.damping,
    )
    return trace_tongue(
        g,
        tip,
        lo,
        hi,
        ac_max,
        mode=n,
        k=k,
        power=2 if job.voltage == 0.0 else 1,
        damped=job.damping is not None,
        center=center,
        width=width,
    )


def tongue_tips(natural, voltage, lo, hi, modes=7, orders=(1, 3)):
    """[(n, k, Ω_tip)]: AC frequencies where 2ω_n/k = Ω_e lies in [lo, hi], each (n, k)
    once (an order repeated in `orders` counts once), for the natural frequencies ω_n
    `natural` at Φdc = `voltage`."""
    f = 1.0 if voltage != 0.0 else 0.5  # Ω = Ω_e, or Ω_e/2 when Φdc = 0
    out = []
    for n in range(1, min(modes, len(natural)) + 1):
        for k in sorted(set(orders)):
            tip = 2 * natural[n - 1] / k * f
            if lo < tip < hi:
                out.append((n, k, float(tip)))
    return sorted(out, key=lambda r: r[2])


def _check_chart(membrane: Membrane, omega_range, ac_max, modes, orders) -> tuple:
    """(lo, hi, ac_max, orders) checked: 0 < lo < hi, ac_max > 0, 1 ≤ modes ≤ the mesh's
    unknowns, orders odd integers ≥ 1 (each once, sorted)."""
    try:
        lo, hi = omega_range
    except (TypeError, ValueError):
        raise InputError(
            f"omega_range must be (start, stop), got {omega_range!r}", parameter="omega_range"
        ) from None
    lo, hi = check_finite("omega_range start", lo), check_finite("omega_range stop", hi)
    ac_max = check_finite("ac_max", ac_max)
    if not 0 < lo < hi:
        raise InputError(
            f"omega_range must satisfy 0 < start < stop, got {lo:g}:{hi:g}",
            parameter="omega_range",
        )
    if not ac_max > 0:
        raise InputError(f"ac_max must be above 0, got {ac_max:g}", parameter="ac_max")
    if isinstance(modes, bool) or not isinstance(modes, (int, np.integer)) or modes < 1:
        raise InputError(f"modes must be an integer ≥ 1, got {modes!r}", parameter="modes")
    if modes > membrane.n_dof:  # a tongue per mode: the mesh has n_dof of them
        raise InputError(
            f"modes must be in 1…{membrane.n_dof} (the natural frequencies of this mesh, "
            f"{membrane.mesh.elements} elements of order {membrane.order}), got {modes}",
            parameter="modes",
        )
    try:
        ks = sorted(set(orders))
    except TypeError:
        raise InputError(
            f"orders must be a list of odd integers ≥ 1, got {orders!r}", parameter="orders"
        ) from None
    if not ks or any(
        isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k % 2 == 0 or k < 1
        for k in ks
    ):
        raise InputError(
            f"orders must be odd integers ≥ 1 (period doubling), got {orders!r}",
            parameter="orders",
        )
    return lo, hi, ac_max, tuple(int(k) for k in ks)


def stability_chart(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float,
    omega_range: tuple,
    ac_max: float,
    *,
    damping: Damping | None = None,
    modes: int = 7,
    orders=(1, 3),
    workers: int | None = None,
    progress: bool = False,
) -> StabilityChart:
    """The period-doubling tongues of the membrane's harmonic response.

    Parameters
    ----------
    membrane : Membrane or MembraneSpec (the dynamics mesh, `MeshSpec.named("dynamics")`).
    pressure, voltage : P and the DC part Φdc of Φ = Φdc + Φac sin Ωt (normalised,
        docs/model.md, eq 24).
    omega_range : (start, stop) of the AC frequency Ω (normalised): the tongues whose tips
        fall inside are traced.
    ac_max : the highest AC amplitude φac (normalised like Φdc).
    damping : optional `Damping` (tongues then lift off the axis at a threshold).
    modes : modes 1…`modes`.  orders : the orders k (odd; each once, however often it is
        listed).  workers : processes (None: every core; the tongues run in parallel).
    """
    from ..parallel import map_points

    m = as_membrane(membrane, "dynamics")
    lo, hi, ac_max, orders = _check_chart(m, omega_range, ac_max, modes, orders)
    t0 = time.perf_counter()
    pm = PeriodMap(m, pressure, voltage, damping=damping, omega_min=lo)
    tips = tongue_tips(pm.natural, voltage, lo, hi, modes, orders)
    spec = as_spec(membrane)
    jobs = [
        _TongueJob(spec, pressure, voltage, damping, n, k, tip, (lo, hi), ac_max)
        for n, k, tip in tips
    ]
    # the principal tongues (k = 1) first: they are traced, the narrower ones mostly drawn
    # from their tops, and the longest jobs first keep both workers busy to the end
    # (measured on the paper's case: 7.6, 6.1 and 3.5 s against ≤ 1 s for each k = 3 one)
    order = sorted(range(len(jobs)), key=lambda i: (jobs[i].k, i))
    found = map_points(
        _tongue_job, [jobs[i] for i in order], workers=workers, progress=progress, desc="tongues"
    )
    tongues = [t for _, t in sorted(zip(order, found), key=lambda p: p[0])]
    reductions = {
        n: single_mode_reduction(m, pressure, voltage, mode=n, damping=damping)
        for n, k, _ in tips
        if k == 1
    }
    stats = {
        "elapsed_s": time.perf_counter() - t0,
        "tongues": len(tongues),
        "uncertain_points": int(sum(t.uncertain.sum() for t in tongues)),
        "excitation_period_at_tip": [excitation_period(t[2], voltage) for t in tips],
    }
    return StabilityChart(
        tongues,
        (lo, hi),
        ac_max,
        pm.natural,
        float(pressure),
        float(voltage),
        pm.conservative,
        stats,
        reductions,
    )


def _band(t: Tongue, i: int) -> float:
    """End i (0: low, 1: high) of tongue t's band not traced, or NaN."""
    return float("nan") if t.unresolved is None else float(t.unresolved[i])
