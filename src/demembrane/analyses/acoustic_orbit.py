"""The acoustic output at one drive frequency: the periodic steady state, its harmonics.

At each AC frequency Ω the steady state under P and Φdc + Φac sin Ωt (eq 24) is found

* by shooting (`shooting.shoot_or_ramp`) with viscous damping or none: the orbit of one
  excitation period T_e = 2π/Ω_e, Ω_e = Ω, or 2Ω when Φdc = 0 (eq 25).  A Floquet multiplier
  beyond −1 (period doubling) puts the point inside a parametric tongue: the harmonic orbit
  is unstable there and the orbit of period 2T_e is sought from a settled run (its
  subharmonic at Ω_e/2 is then reported);
* by settled time integration (`integrate`) where shooting cannot carry the state — the
  Maxwell branches' internal variables (viscoelasticity): five times the shortest
  relaxation time (and ten decay times of mode 1 under damping) are discarded, and the
  window of the next 2T_e is analysed.

From the states over the window: the volume velocity U(t) and the normal flux
(`acoustic`), their Fourier coefficients at kΩ_e (k = 1…K) and at Ω_e/2, and the on-axis
pressure of each harmonic.  All values are normalised (docs/model.md, `acoustic`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DemembraneError
from ..membrane import Damping, MembraneSpec, Viscoelastic
from ..solvers.quadrature import fourier_coefficients, spectral_derivative
from .acoustic import normal_flux, on_axis_pressure, surface_points, volume_velocity

#: A subharmonic below this fraction of the fundamental's pressure is "not present": a
#: settled run's window holds the decaying transient at about this level (−60 dB).
SUBHARMONIC_PRESENT = 1e-3
#: Time steps per excitation period T_e = 2π/Ω_e, at least (`time_steps.STEPS_PER_PERIOD`
#: is 384 per drive period 2π/Ω): velocity Verlet's phase error (ωΔt)²/24 is then 4.5e-5
#: at the fundamental and 4.5e-3 at the 10th harmonic (19 steps per its period), a level
#: error ≤ 0.04 dB off resonance, at half the cost.
ACOUSTIC_STEPS_PER_PERIOD = 192
#: Decay times 1/(ζ1ω1) of mode 1 a settled run discards under viscous damping: the
#: transient from rest is then e⁻¹⁰ ≈ 5e-5 of its start (five, `response.auto_settle`'s
#: rule, left 3% in the harmonics, tests/verification/test_acoustic.py).
SETTLE_DECAYS = 10.0
#: Samples per excitation period kept by a settled run (harmonics up to 31 of Ω_e).
SAMPLES_PER_PERIOD = 64


@dataclass(frozen=True)
class AcousticSettings:
    """What every drive frequency shares (normalised, docs/model.md): the membrane, the
    loads P, φdc, φac, the dissipation, the listening distance d (A), the air's density
    ρ₀/ρ and sound speed c/√(μ/ρ), the radiation model and the number of harmonics K."""

    membrane: MembraneSpec
    pressure: float
    voltage: float
    ac: float
    distance: float
    air_density: float
    sound_speed: float
    model: str = "infinite_baffle"
    harmonics: int = 10
    damping: Damping | None = None
    viscoelastic: Viscoelastic | None = None
    steps_per_period: int = ACOUSTIC_STEPS_PER_PERIOD

    @property
    def method(self) -> str:
        """How the steady states are found: "shooting" or "time integration"."""
        return "time integration" if self.viscoelastic is not None else "shooting"


@dataclass(frozen=True, eq=False)
class AcousticPoint:
    """The output at one AC frequency Ω (normalised).

    excitation : Ω_e; method : how the steady state was found ("shooting", "shooting
    (period 2)", "time integration"); converged : False if none was found (`message` says
    why; the numbers are NaN).  volume_velocity, pressure : complex amplitudes at kΩ_e,
    k = 1…K (peak values, A³ per unit time and μ); subharmonic_* : at Ω_e/2 (NaN when not
    present); in_tongue : inside a parametric tongue (a multiplier beyond −1, or a
    subharmonic present); max_modulus : the largest Floquet multiplier (NaN for a settled
    run); stable : the orbit's stability (shooting only).
    """

    omega: float
    excitation: float
    method: str
    converged: bool
    volume_velocity: np.ndarray = field(repr=False)
    pressure: np.ndarray = field(repr=False)
    subharmonic_volume_velocity: complex = complex(np.nan, np.nan)
    subharmonic_pressure: complex = complex(np.nan, np.nan)
    in_tongue: bool = False
    max_modulus: float = np.nan
    stable: bool = True
    amplitude: float = np.nan
    message: str = ""

    @property
    def thd(self) -> float:
        """THD = √(Σ_{k≥2}|p_k|²)/|p_1|."""
        p = np.abs(self.pressure)
        return float(np.sqrt(np.sum(p[1:] ** 2)) / p[0]) if self.converged else np.nan


def failed_point(s: AcousticSettings, omega: float, message: str) -> AcousticPoint:
    nan = np.full(s.harmonics, complex(np.nan, np.nan))
    return AcousticPoint(
        float(omega), _excitation(s, omega), "", False, nan, nan.copy(), message=message
    )


def _excitation(s: AcousticSettings, omega: float) -> float:
    return 2.0 * omega if s.voltage == 0.0 else float(omega)


def window_harmonics(m, s: AcousticSettings, xs, vs, window: float, periods: int):
    """(U_k, p_k for k = 1…K, U and p at Ω_e/2 or NaN) from the states `xs` (and
    velocities `vs`, None: the spectral derivative of the periodic `xs`) at N equal steps
    over [0, `window`), `window` = `periods`·T_e."""
    xs = np.asarray(xs, float)
    vs = spectral_derivative(xs, window) if vs is None else np.asarray(vs, float)
    orders = [periods * k for k in range(1, s.harmonics + 1)]
    if periods == 2:
        orders.append(1)
    w = 2 * np.pi / window * np.array(orders, float)
    U = fourier_coefficients(volume_velocity(m, xs, vs), orders)
    q = fourier_coefficients(normal_flux(m, xs, vs), orders)
    pts = surface_points(m, xs)
    p = on_axis_pressure(
        pts["r"].mean(axis=0), pts["z"].mean(axis=0), q, w, s.distance, s.air_density,
        s.sound_speed, s.model,
    )  # fmt: skip
    K = s.harmonics
    nan = complex(np.nan, np.nan)
    return U[:K], p[:K], (U[K] if periods == 2 else nan), (p[K] if periods == 2 else nan)


def run_point(s: AcousticSettings, omega: float) -> AcousticPoint:
    """The `AcousticPoint` at the AC frequency `omega` (a worker's task); a point whose
    steady state is not found is returned unconverged, with the reason."""
    try:
        if s.viscoelastic is not None:
            return _settled(s, float(omega))
        return _shot(s, float(omega))
    except DemembraneError as exc:
        return failed_point(s, omega, str(exc).splitlines()[0])


def _shot(s: AcousticSettings, omega: float) -> AcousticPoint:
    from .period_map import PeriodMap
    from .periodic import classify_multipliers
    from .shooting import shoot_or_ramp

    m = s.membrane.build()
    spp = s.steps_per_period * (2 if s.voltage == 0.0 else 1)  # PeriodMap's are per 2π/Ω
    pm = PeriodMap(
        m, s.pressure, s.voltage, damping=s.damping, omega_min=omega, steps_per_period=spp
    )
    y, mon, _, _ = shoot_or_ramp(pm, omega, s.ac, guess=linear_guess(pm, s, omega))
    mu = np.linalg.eigvals(np.asarray(mon))
    stable, loss = classify_multipliers(mu)
    tongue = loss == "period doubling"
    method, periods, note = "shooting", 1, ""
    if tongue:
        note = (
            "inside a tongue: the harmonic orbit (shown) is unstable and no subharmonic orbit "
            "was found: without damping it grows without bound"
        )
    if tongue and s.damping is not None:
        pm2, y2, note = _subharmonic_orbit(s, m, pm, omega, y, mon)
        if y2 is not None:
            pm, y, periods, method = pm2, y2, 2, "shooting (period 2)"
    _, _, apex, xs = pm(y, omega, s.ac, tangent=False, states=True, strict=True)
    U, p, Uh, ph = window_harmonics(m, s, xs[:-1], None, pm.period(omega), periods)
    return AcousticPoint(
        omega, _excitation(s, omega), method, True, U, p, Uh, ph, bool(tongue),
        float(np.abs(mu).max()), bool(stable), float(apex.max() - apex.min()), note,
    )  # fmt: skip


#: The most maps of 2T_e of the run that lets the subharmonic grow inside a tongue: near
#: the tongue's edge |μ| − 1 is small and growth from 1e-3 takes ~ln(1e3)/(|μ| − 1) periods.
SUBHARMONIC_MAPS = 4000


def linear_guess(pm, s: AcousticSettings, omega: float) -> np.ndarray:
    """The state (x, v) at t = 0 of the linear response about the static state: Newton's
    start.  The force is taken linear in Φ² (exact for the ideal dielectric), G = ∂F/∂Φ²,
    so Φ² − Φdc² = 2ΦdcΦac sin Ωt + ½Φac²(1 − cos 2Ωt) (eq 25) drives a static shift and
    the responses (K − ω²M + iωC)X = f at Ω and 2Ω."""
    m, x0 = pm.membrane, pm.static.x
    h = 1e-4
    G = (
        m.residual(x0, s.pressure, np.sqrt(s.voltage**2 + h))
        - m.residual(x0, s.pressure, s.voltage)
    ) / h
    M, K = pm.mass, pm.stiffness
    C = np.zeros_like(M)
    if pm.damping is not None:
        alpha, beta = pm.damping.coefficients(pm.natural)
        C = alpha * M + beta * K
    half = 0.5 * s.ac**2
    x = x0 + np.linalg.solve(K, -G * half)
    v = np.zeros_like(x)
    # sin Ωt = Re(−i e^{iΩt}); −cos 2Ωt = Re(−e^{2iΩt})
    for w, amp in ((omega, -2j * s.voltage * s.ac), (2 * omega, -half)):
        X = np.linalg.solve(K - w * w * M + 1j * w * C, -G * amp)
        x, v = x + X.real, v + (1j * w * X).real
    return np.concatenate([x, v])


def _subharmonic_orbit(s, m, pm, omega, y, mon):
    """(period map of 2T_e, its fixed point, "") of the subharmonic orbit, or (None, None,
    why not): a subharmonic that grows until the motion leaves the material's domain (the
    membrane would snap), or a settled state that is the harmonic orbit again.

    The harmonic orbit `y` is perturbed along the eigenvector of its period-doubling
    multiplier (of the monodromy `mon`), the map of 2T_e iterated until the state settles
    (at most `SUBHARMONIC_MAPS` times), and Newton finishes the orbit."""
    from ..errors import NumericalError
    from .period_map import PeriodMap
    from .shooting import shoot

    mu, vec = np.linalg.eig(np.asarray(mon))
    k = int(np.argmin(np.where(mu.real < 0, -np.abs(mu), np.inf)))
    v = vec[:, k].real
    pm2 = PeriodMap(m, s.pressure, s.voltage, damping=s.damping, periods=2, steps=2 * pm.steps)
    z = y + 1e-3 * (1.0 + np.linalg.norm(y)) * v / np.linalg.norm(v)
    unstable = "inside a tongue: the harmonic orbit (shown) is unstable and "
    try:
        for _ in range(SUBHARMONIC_MAPS):
            z1 = pm2(z, omega, s.ac, tangent=False)[0]
            done = np.linalg.norm(z1 - z) <= 1e-7 * (1 + np.linalg.norm(z))
            z = z1
            if done:
                break
        y2, _, _, _ = shoot(pm2, omega, s.ac, z)
    except NumericalError:
        return None, None, unstable + "the subharmonic grows until the motion is inadmissible"
    y1 = pm(y2, omega, s.ac, tangent=False)[0]
    if np.linalg.norm(y1 - y2) <= 1e-6 * (1 + np.linalg.norm(y2)):
        return None, None, unstable + "no subharmonic orbit was found"
    return pm2, y2, ""


def _settled(s: AcousticSettings, omega: float) -> AcousticPoint:
    """The window of 2T_e after a settled run of `integrate` (viscoelastic branches)."""
    from .integrate import integrate
    from .load_history import LoadHistory
    from .solve import solve_equilibrium
    from .time_steps import stable_time_step

    m = s.membrane.build()
    ve = s.viscoelastic
    exc = _excitation(s, omega)
    Te = 2 * np.pi / exc
    eq = solve_equilibrium(m, s.pressure, s.voltage)
    dt_s, _ = stable_time_step(m, eq.x, s.pressure, s.voltage, 0.5)
    dt_s /= np.sqrt(max(ve.instantaneous_factor, 1.0))
    n = max(np.ceil(Te / dt_s), s.steps_per_period)  # steps per T_e
    n = int(SAMPLES_PER_PERIOD * np.ceil(n / SAMPLES_PER_PERIOD))
    settle = 5.0 * min(ve.times)
    if s.damping is not None and s.damping.ratio > 0:
        from .modes import natural_modes

        w1 = float(natural_modes(eq, count=1).omega[0])
        settle = max(settle, SETTLE_DECAYS / (s.damping.ratio * w1))
    periods = int(np.ceil(settle / Te)) + 2
    tr = integrate(
        m, LoadHistory.sinusoidal(s.pressure, s.voltage, s.ac, omega), periods * Te,
        dt=Te / n * (1 + 1e-9), sample_every=n // SAMPLES_PER_PERIOD, damping=s.damping,
        viscoelastic=ve,
    )  # fmt: skip
    keep = 2 * SAMPLES_PER_PERIOD
    xs, vs = tr.samples[-keep - 1 : -1], tr.velocities[-keep - 1 : -1]
    U, p, Uh, ph = window_harmonics(m, s, xs, vs, 2 * Te, 2)
    present = abs(ph) > SUBHARMONIC_PRESENT * abs(p[0])
    nan = complex(np.nan, np.nan)
    apex = tr.apex_height[-2 * n - 1 :]
    return AcousticPoint(
        omega, exc, "time integration", True, U, p, Uh if present else nan,
        ph if present else nan, bool(present), amplitude=float(apex.max() - apex.min()),
    )  # fmt: skip
