"""Forced response of the membrane (paper §6, Figs 10–11).

`respond` integrates the motion under static P and Φ = Φdc + Φac sin Ωt (eq 24) from the
static state, at rest (`integrate`), and reads the response as the paper does
(`analyse`): amplitude = max − min of the apex height (and of the apex stretch) over the
measured part of the run, the dominant response frequency from the spectrum, and its
class relative to the actual excitation (Ω, or 2Ω when Φdc = 0, eq 25).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_finite
from ..membrane import Damping, Membrane, Viscoelastic
from ..membrane.spec import MembraneSpec, MeshSpec, as_membrane
from .display import SummaryHTML
from .integrate import integrate
from .load_history import LoadHistory
from .solve import solve_equilibrium
from .spectrum import classify, dominant_frequency, spectrum_flag
from .time_steps import (
    DEFAULT_MEMORY_LIMIT,
    STEPS_PER_PERIOD,
    TIME,
    check_step_options,
    quantity_error,
)
from .trajectory import Trajectory

#: The shortest measured part of a forced run (after `settle`), in excitation periods T_e
#: (the period of Φ², `excitation_period`): max − min over less than one cycle of the
#: forcing is not an amplitude, so a shorter run is refused (InputError).
MIN_MEASURED_PERIODS = 1


@dataclass(frozen=True, eq=False)
class Response(SummaryHTML):
    """The forced response at one excitation (paper §6).

    amplitude, stretch_amplitude : max − min of the apex height (units A) and
        of the apex stretch over the run.
    dominant_omega : frequency of the largest spectral peak of the apex height.
    response : its class relative to the excitation frequency (harmonic,
        superharmonic, subharmonic, other).
    excitation_omega : the frequency of the actual excitation Φ² (eq 25): Ω
        when Φdc ≠ 0 (the 2ΦdcΦac sin Ωt term dominates), 2Ω when Φdc = 0
        (Φ² = ½Φac²(1 − cos 2Ωt)).
    """

    omega: float
    amplitude: float
    stretch_amplitude: float
    dominant_omega: float
    response: str
    trajectory: Trajectory = field(repr=False, default=None)
    excitation_omega: float | None = None
    phase: float | None = None  # lag of z(0) behind the excitation at Ω_exc, radians
    harmonic_amplitude: float | None = None  # of z(0) at Ω_exc (single-sided), units A
    dissipated_per_cycle: float | None = None  # units 2πμHA², per excitation period
    settle: float = 0.0  # time discarded before measuring, units A√(ρ/μ)
    flags: tuple = ()  # physical limits reached during the motion (`motion_flags`)

    def _summary_fields(self) -> dict:
        return self.to_dict()

    def to_dict(self) -> dict:
        return {
            "omega": self.omega,
            "excitation_omega": self.excitation_omega,
            "phase": self.phase,
            "harmonic_amplitude": self.harmonic_amplitude,
            "dissipated_per_cycle": self.dissipated_per_cycle,
            "settle": self.settle,
            "amplitude": self.amplitude,
            "stretch_amplitude": self.stretch_amplitude,
            "dominant_omega": self.dominant_omega,
            "response": self.response,
            "flags": list(self.flags),
        }

    def to_xarray(self):
        ds = self.trajectory.to_xarray()
        d = self.to_dict()
        d["flags"] = "; ".join(d["flags"])
        ds.attrs.update(d)
        return ds

    def plot(self, axes=None):
        """Time history and spectrum of the apex height (Fig. 11 style)."""
        from ..plotting import plot_response

        return plot_response(self, axes=axes)


def analyse(
    traj: Trajectory,
    omega: float,
    excitation: float | None = None,
    settle: float = 0.0,
    breakdown_field: float | None = None,
) -> Response:
    """Amplitudes, dominant frequency, class, phase and dissipation of a trajectory.

    `omega` is the frequency Ω of the AC voltage; the class and phase are relative to
    `excitation` (default Ω), the frequency of the actual forcing.  Everything is measured
    on t ≥ `settle` (the transient discarded).  The flags (`Trajectory.flags`) cover the
    whole run, with breakdown checked if `breakdown_field` (normalised) is given; and where
    the measured part spans fewer than `SPECTRUM_PERIODS` periods of the response's lowest
    frequency (`spectrum_flag`), a flag says that the dominant frequency is not resolved.
    """
    sel = traj.t >= settle
    t, z, s = traj.t[sel], traj.apex_height[sel], traj.apex_stretch[sel]
    dom = dominant_frequency(t, z)
    exc = float(omega if excitation is None else excitation)
    # least squares z ≈ c + a cos Ωt + b sin Ωt = c + A sin(Ωt − δ):
    # b = A cos δ, a = −A sin δ
    G = np.column_stack([np.ones_like(t), np.cos(exc * t), np.sin(exc * t)])
    (_, a, b), *_ = np.linalg.lstsq(G, z, rcond=None)
    phase = float(np.arctan2(-a, b))
    dissipated = None
    if getattr(traj, "damping_band", None) is not None:
        ss = traj.sample_t >= settle
        if ss.sum() > 8:
            dissipated = float(np.mean(traj.damping_power()[ss]) * 2 * np.pi / exc)
    return Response(
        float(omega),
        float(z.max() - z.min()),
        float(s.max() - s.min()),
        dom,
        classify(dom, exc),
        traj,
        exc,
        phase,
        float(np.hypot(a, b)),
        dissipated,
        float(settle),
        tuple(traj.flags(breakdown_field)) + spectrum_flag(traj, exc, float(t[-1] - t[0])),
    )


def check_measured_time(duration: float, settle: float, excitation: float):
    """Refuse a run whose measured part (`duration` − `settle`) is shorter than
    `MIN_MEASURED_PERIODS` excitation periods 2π/`excitation`, naming the duration (and
    the settle time when that is what leaves too little) and the bound."""
    te = 2 * np.pi / excitation
    need = MIN_MEASURED_PERIODS * te
    if duration - settle >= need * (1 - 1e-12):  # (rounding of a duration given as k·T_e)
        return
    n = MIN_MEASURED_PERIODS
    span = f"{n} excitation period{'s' if n > 1 else ''}"
    if settle > 0:
        raise quantity_error(
            "duration − settle must be at least "
            f"{span} (2π/Ω_exc = {{te}}) for an amplitude, got duration {{duration}} with "
            "settle {settle}: lengthen duration or shorten settle",
            te=(TIME, te),
            duration=(TIME, duration),
            settle=(TIME, settle),
            parameter="duration",
        )
    raise quantity_error(
        f"duration must be at least {{need}} ({span} 2π/Ω_exc) for an amplitude, got {{duration}}",
        need=(TIME, need),
        duration=(TIME, duration),
        parameter="duration",
    )


def auto_settle(
    duration: float,
    damping=None,
    viscoelastic=None,
    omega1: float | None = None,
    coefficients: tuple | None = None,
    keep: float = 0.0,
):
    """Time to discard before measuring a steady state: five decay times of mode 1
    (1/(ζ1ω1)) under damping, five of the shortest branch time under viscoelasticity
    (the longer branches act quasi-statically), at most half the run and at most
    `duration` − `keep` (the measured time a run needs); 0 without either.  ζ1 is read from
    `coefficients` (α, β of C = αM + βK₀, as `integrate` used them) when given, else it is
    the damping's ratio (exact when that is given at mode 1, or for the Rayleigh kind)."""
    waits = []
    if damping is not None and damping.ratio > 0 and omega1:
        z1 = damping.ratio  # exact for mode 1 and for the Rayleigh kind
        if coefficients is not None:
            a, b = coefficients
            z1 = a / (2 * omega1) + b * omega1 / 2
        waits.append(5.0 / (max(float(z1), 1e-12) * omega1))
    if viscoelastic is not None:
        waits.append(5.0 * min(viscoelastic.times))
    if not waits:
        return 0.0
    return max(0.0, min(0.5 * duration, duration - keep, max(waits)))


def dynamic_membrane(
    prestretch: float,
    material=None,
    electrode_mass: float = 0.0,
    elements: int | None = None,
    order: int | None = None,
) -> Membrane:
    """A membrane on the dynamics mesh `MeshSpec.named("dynamics")` (coarser than the
    static default), with `elements` and/or `order` replaced if given (a new order takes
    the default quadrature rule, order + 3)."""
    from ..materials import neo_hookean

    mesh = MeshSpec.named("dynamics").refined(elements, order)
    return MembraneSpec(prestretch, material or neo_hookean(), electrode_mass, mesh).build()


def respond(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float,
    ac: float,
    omega: float,
    duration: float,
    *,
    settle: float | None = None,
    breakdown_field: float | None = None,
    damping: Damping | None = None,
    viscoelastic: Viscoelastic | None = None,
    dt: float | None = None,
    cfl: float = 0.5,
    sample_every: int | None = None,
    steps_per_period: int = STEPS_PER_PERIOD,
    memory_limit: float = DEFAULT_MEMORY_LIMIT,
) -> Response:
    """Response to static P and Φ = Φdc + Φac sin Ωt (eq 24), normalised: P = `pressure`,
    Φdc = `voltage`, Φac = `ac`, Ω = `omega`, over [0, `duration`].

    `membrane` is a `Membrane` or a `MembraneSpec`.  The response is classed against the
    actual excitation frequency: Ω, or 2Ω when Φdc = 0 (eq 25).  `damping`,
    `viscoelastic`, `dt`, `cfl`, `sample_every`, `steps_per_period` and `memory_limit` go
    to `integrate`.  `settle` is the time discarded before measuring (0 ≤ settle <
    duration; default `auto_settle`: none for the undamped model, as in the paper).  The
    result's flags name the physical limits reached during the motion: loss of tension,
    and with `breakdown_field` (the true field at breakdown, normalised by √(μ/ε)) a field
    above it.

    The measured part of the run (duration − settle) must span at least
    `MIN_MEASURED_PERIODS` excitation periods 2π/Ω_exc, or the run is refused before it
    starts (InputError naming duration and the minimum); the automatic settle time leaves
    that much.  Where it spans fewer than `SPECTRUM_PERIODS` periods of the response's
    lowest frequency (the subharmonic Ω_exc/2, or mode 1 if lower), the amplitude stands but
    the dominant frequency does not: the result carries a flag that says so.
    """
    membrane = as_membrane(membrane, "dynamics")
    pressure, voltage, ac, omega, duration = _check_loads(pressure, voltage, ac, omega, duration)
    if breakdown_field is not None and not check_finite("breakdown_field", breakdown_field) > 0:
        raise InputError(
            f"breakdown_field must be > 0, got {breakdown_field!r}", parameter="breakdown_field"
        )
    settle = _check_settle(settle, duration)
    loads = LoadHistory.sinusoidal(pressure, voltage, ac, omega)
    excitation = 2.0 * omega if voltage == 0.0 else omega
    # the run's own options first, then whether it is long enough
    check_step_options(cfl, steps_per_period, memory_limit, sample_every)
    check_measured_time(duration, settle or 0.0, excitation)
    traj = integrate(
        membrane,
        loads,
        duration,
        dt=dt,
        cfl=cfl,
        sample_every=sample_every,
        damping=damping,
        viscoelastic=viscoelastic,
        steps_per_period=steps_per_period,
        memory_limit=memory_limit,
    )
    if settle is None:
        settle = _auto_settle_of(
            traj, pressure, voltage, duration, excitation, damping, viscoelastic
        )
    return analyse(traj, omega, excitation, settle, breakdown_field)


def _check_loads(pressure, voltage, ac, omega, duration) -> tuple:
    """(P, Φdc, Φac, Ω, duration) as floats: finite, Ω > 0, Φac ≥ 0, duration > 0."""
    pressure = check_finite("pressure", pressure)
    voltage = check_finite("voltage", voltage)
    ac = check_finite("ac", ac)
    omega = check_finite("omega", omega)
    duration = check_finite("duration", duration)
    if omega <= 0:
        raise InputError(f"omega must be > 0, got {omega:g}", parameter="omega")
    if ac < 0:
        raise InputError(f"ac must be ≥ 0, got {ac:g}", parameter="ac")
    if duration <= 0:
        raise InputError(f"duration must be > 0, got {duration:g}", parameter="duration")
    return pressure, voltage, ac, omega, duration


def _check_settle(settle, duration: float) -> float | None:
    """`settle` as a float in [0, duration), or None (the automatic settle time)."""
    if settle is None:
        return None
    settle = check_finite("settle", settle)
    if not 0 <= settle < duration:
        raise InputError(
            f"settle must be in [0, duration) = [0, {duration:g}), got {settle:g}: the "
            "time discarded before measuring must leave some of the run",
            parameter="settle",
        )
    return settle


def _auto_settle_of(traj, pressure, voltage, duration, excitation, damping, viscoelastic):
    """`auto_settle` for the run `traj` at static loads (P, Φdc): ω1 at the static state
    and the Rayleigh coefficients the run used, leaving `MIN_MEASURED_PERIODS` periods."""
    w1 = None
    if damping is not None:
        from ..materials.point import vectorised_kernels
        from .modes import natural_modes

        with vectorised_kernels():  # one static solve: nothing to compile for it
            eq = solve_equilibrium(traj.membrane, pressure, voltage)
            w1 = float(natural_modes(eq, count=1).omega[0])
    st = traj.stats
    return auto_settle(
        duration,
        damping,
        viscoelastic,
        w1,
        (st["alpha"], st["beta"]) if "alpha" in st else None,
        keep=MIN_MEASURED_PERIODS * 2 * np.pi / excitation,
    )
