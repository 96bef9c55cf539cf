"""Periodic orbits, Floquet multipliers, frequency-response continuation and Arnold tongues
(issue 9), checked against time integration, analytic results and each other."""

import numpy as np
import pytest

from demembrane.analyses.floquet import MathieuTest, MembraneFloquetTest
from demembrane.analyses.frequency_response import frequency_response
from demembrane.analyses.integrate import integrate
from demembrane.analyses.load_history import LoadHistory
from demembrane.analyses.mathieu import single_mode_reduction
from demembrane.analyses.orbit_events import EventKind, find_events
from demembrane.analyses.period_map import PeriodMap
from demembrane.analyses.periodic import classify_multipliers, periodic_orbit
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.analyses.tongue import trace_tongue
from demembrane.membrane.dissipation import Damping

P, DC, AC = 0.1, 0.1, 0.01  # the paper's §6 case


@pytest.fixture(scope="module")
def mem():
    return dynamic_membrane(3.0)


@pytest.fixture(scope="module")
def principal(mem):
    """The principal (subharmonic) tongue of mode 1 of the paper's case, up to φac = 0.02."""
    w1 = PeriodMap(mem, P, DC).natural[0]
    g = MembraneFloquetTest(mem, P, DC, mode=1, k=1, omega_min=0.8 * 2 * w1)
    return w1, trace_tongue(g, 2 * w1, 0.5, 12.0, 0.02, mode=1, k=1)


def test_monodromy_is_the_derivative_of_the_period_map(mem):
    # the compiled variational equations against central differences of the map itself
    for damping in (None, Damping(0.05)):
        pm = PeriodMap(mem, P, DC, damping=damping, omega_min=2.0)
        rng = np.random.default_rng(0)
        y = pm.static_state() + 1e-3 * rng.standard_normal(2 * pm.n)
        _, mon = pm(y, 2.0, AC)
        d = rng.standard_normal(2 * pm.n)
        h = 1e-6
        fd = pm(y + h * d, 2.0, AC, tangent=False)[0] - pm(y - h * d, 2.0, AC, tangent=False)[0]
        fd /= 2 * h
        # central difference: O(h²) truncation and O(1e-16/h) rounding, both ≪ 1e-6
        assert np.linalg.norm(mon @ d - fd) <= 1e-6 * np.linalg.norm(fd)


def test_shooting_agrees_with_a_long_damped_integration(mem):
    d = Damping(0.05)
    om = 2.0
    o = periodic_orbit(mem, P, DC, AC, om, damping=d)
    assert o.stable and not o.conservative and o.residual < 1e-10
    pm = PeriodMap(mem, P, DC, damping=d, omega_min=om)
    T, N = pm.period(om), pm.steps
    # the same time step; 60 periods ≈ 20 decay times of mode 1 (ζω1T ≈ 0.36 per period)
    tr = integrate(
        mem,
        LoadHistory.sinusoidal(P, DC, AC, om),
        60 * T,
        dt=T / N * (1 + 1e-12),
        sample_every=N,
        damping=d,
    )
    assert tr.stats["steps"] == 60 * N
    n = mem.n_dof
    assert np.abs(tr.samples[-1] - o.y[:n]).max() < 1e-6
    assert np.abs(tr.velocities[-1] - o.y[n:]).max() < 1e-6
    # and the amplitude over the last period (max − min of z(0)) is the orbit's
    z = tr.apex_height[-N - 1 :]
    assert abs((z.max() - z.min()) - o.amplitude) < 1e-6


def test_conservative_multipliers_lie_on_the_unit_circle(mem):
    o = periodic_orbit(mem, P, DC, AC, 2.0)
    assert o.conservative and o.stable and o.stability.startswith("neutrally")
    # the undamped period map is symplectic: an elliptic orbit's multipliers sit on the
    # circle to rounding (observed 4e-15; 1e-9 allows for the 78×78 eigenproblem)
    assert np.abs(np.abs(o.multipliers) - 1).max() < 1e-9
    assert abs(np.prod(o.multipliers) - 1) < 1e-9  # det = 1


def test_multipliers_at_rest_are_the_natural_frequencies_and_damping(mem):
    # φac = 0: the orbit is the static state and the multipliers of mode n are
    # exp((−ζ_n ± i√(1 − ζ_n²)) ω_n T) — free vibration against the eigenfrequencies
    d = Damping(0.02)
    om = 1.7
    pm = PeriodMap(mem, P, DC, damping=d, omega_min=om)
    o = periodic_orbit(mem, P, DC, 0.0, om, damping=d)
    T = pm.period(om)
    dt = T / pm.steps
    w = pm.natural[:3]
    z = d.ratio_at(pm.natural)[:3]
    for wn, zn in zip(w, z):
        # velocity Verlet's discrete frequency is (2/dt) asin(ω dt/2) ≈ ω(1 + (ω dt)²/24):
        # the tolerance is 3 times that shift
        want = np.exp((-zn + 1j * np.sqrt(1 - zn**2)) * wn * T)
        tol = 3 * (wn * dt) ** 2 / 24 * wn * T + 1e-9
        assert np.min(np.abs(o.multipliers - want)) < tol


def test_period_doubling_at_twice_the_first_frequency(mem):
    w1 = PeriodMap(mem, P, DC).natural[0]
    o = periodic_orbit(mem, P, DC, AC, 2 * w1)
    assert not o.stable and o.loss == "period doubling"
    mu = o.multipliers[0]
    assert mu.real < -1 and abs(mu.imag) < 1e-9
    # symplectic: its partner 1/μ is a multiplier too
    assert np.min(np.abs(o.multipliers - 1 / mu)) < 1e-9


def test_subharmonic_orbit_inside_the_principal_tongue(mem):
    # ζ = 0.002 leaves the tongue's threshold (φac ≈ 4ζ/h ≈ 0.004) below φac = 0.01: the
    # harmonic orbit is unstable and the response settles on an orbit of period 2T_e
    w1 = PeriodMap(mem, P, DC).natural[0]
    d = Damping(0.002)
    h = periodic_orbit(mem, P, DC, AC, 2 * w1, damping=d)
    assert h.loss == "period doubling"
    s = periodic_orbit(
        mem, P, DC, AC, 2 * w1, periods=2, damping=d, guess="integrate", settle_periods=1000
    )
    assert s.periods == 2 and s.stable and not s.notes  # a genuine period-2 orbit
    z = s.apex[:-1] - s.apex[:-1].mean()
    spec = np.abs(np.fft.rfft(z))
    assert np.argmax(spec) == 1  # its dominant frequency is Ω/2: the subharmonic response
    # asked for period 2 from the static state, Newton finds the harmonic orbit, and says so
    o = periodic_orbit(mem, P, DC, AC, 2 * w1, periods=2, damping=d)
    assert o.periods == 1 and o.notes and o.loss == "period doubling"


def test_classify_multipliers():
    assert classify_multipliers(np.array([0.5, 0.9j, -0.9j])) == (True, "")
    assert classify_multipliers(np.array([1.2, 1 / 1.2])) == (False, "fold")
    assert classify_multipliers(np.array([-1.2, -1 / 1.2])) == (False, "period doubling")
    mu = 1.1 * np.exp(1j * np.array([0.3, -0.3]))
    assert classify_multipliers(mu) == (False, "Neimark-Sacker")


def test_events_locate_folds_and_period_doubling():
    class Orbit:  # the fields find_events reads
        def __init__(self, om, amp, mu):
            self.omega, self.amplitude, self.multipliers = om, amp, np.array(mu, complex)

    orbits = [
        Orbit(1.0, 0.1, [0.5, -0.9]),
        Orbit(1.1, 0.2, [0.5, -1.1]),  # a multiplier crosses −1
        Orbit(1.2, 0.3, [0.5, -1.1]),
        Orbit(1.15, 0.4, [0.5, -1.1]),  # dΩ/ds changes sign between 1.2 and 1.15
    ]
    ev = find_events(orbits, [1.0, 1.0, 1.0, -1.0], np.zeros(4, int))
    assert [e.kind for e in ev] == [EventKind.PERIOD_DOUBLING, EventKind.FOLD]
    assert 1.0 < ev[0].omega < 1.1


@pytest.mark.slow
def test_frequency_response_matches_shooting_and_integration(mem):
    d = Damping(0.02)
    fr = frequency_response(mem, P, DC, AC, 2.0, 2.6, 25, damping=d)
    assert fr.branch.max() == 0  # one branch through the resonance
    om = fr.omega
    assert om.min() <= 2.0 + 1e-9 and om.max() >= 2.6 - 0.03
    assert fr.stable.all() and not fr.conservative and not fr.events
    b = fr.bending()
    assert b.mode == 1 and abs(b.peak_omega - b.natural_frequency) < 0.02
    # a continued point is a periodic orbit: shoot at its Ω and compare the amplitude
    k = len(om) // 2
    o = periodic_orbit(mem, P, DC, AC, om[k], damping=d, steps=fr.stats["steps_per_orbit"])
    assert abs(o.amplitude - fr.amplitude[k]) < 1e-8
    # the peak against a long damped run at the same Ω (the sweep of the dynamics issue)
    kp = int(np.argmax(fr.amplitude))
    r = respond(mem, P, DC, AC, om[kp], 400.0, damping=d, settle=300.0)
    # the run's own step differs from the orbit's: amplitudes agree to the O(dt²) error
    assert abs(r.amplitude - fr.amplitude[kp]) < 2e-3 * fr.amplitude[kp]


def test_conservative_frequency_response_says_so(mem):
    fr = frequency_response(mem, P, DC, AC, 2.4, 2.6, 5)
    assert fr.conservative
    assert any("conservative" in n for n in fr.notes)
    assert all(o.stability.startswith("neutrally") for o in fr.orbits if o.stable)


# -- Arnold tongues ---------------------------------------------------------------------


def _expansions(k, eps):
    """Classical small-ε transition curves δ(ε) of x'' + (δ + ε cos t)x = 0, to ε⁴
    (Nayfeh & Mook 1979; Kovacic, Rand & Sah 2018), and a bound on the next term."""
    if k == 1:
        return [
            0.25 + eps / 2 - eps**2 / 8 - eps**3 / 32 - eps**4 / 384,
            0.25 - eps / 2 - eps**2 / 8 + eps**3 / 32 - eps**4 / 384,
        ], 0.01 * eps**5
    if k == 2:  # even order: no ε⁵ term; the ε⁶ term of the upper curve is ≈ 0.2ε⁶
        return [1 - eps**2 / 12 + 5 * eps**4 / 3456, 1 + 5 * eps**2 / 12 - 763 * eps**4 / 3456], (
            eps**6
        )
    return [
        9 / 4 + eps**2 / 16 + eps**3 / 32 + 13 * eps**4 / 5120,
        9 / 4 + eps**2 / 16 - eps**3 / 32 + 13 * eps**4 / 5120,
    ], 0.01 * eps**5


def _exact(k, eps):
    """The same curves from Mathieu's characteristic values: t = 2s gives
    y'' + (a − 2q cos 2s) y = 0 with a = 4δ, q = −2ε; the curves are a_k and b_k."""
    from scipy.special import mathieu_a, mathieu_b

    return [mathieu_a(k, 2 * eps) / 4, mathieu_b(k, 2 * eps) / 4]


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.slow
def test_mathieu_tongues_match_the_analytic_expansions(k):
    # q̈ + (1 + a cos Ωt) q = 0 traced in (Ω, a): δ = 1/Ω², ε = a/Ω² (min_width=0: trace
    # even the thin k = 3 tongue)
    t = trace_tongue(MathieuTest(k), 2.0 / k, 0.3, 3.0, 0.2, k=k, min_width=0.0, max_points=60)
    assert t.found and t.threshold == 0.0
    b = t.boundary[t.boundary[:, 1] > 1e-3]
    assert len(b) >= 20
    delta, eps = 1 / b[:, 0] ** 2, b[:, 1] / b[:, 0] ** 2
    exact = np.array([min(abs(d - x) for x in _exact(k, e)) for d, e in zip(delta, eps)])
    # the tracer's corrector stops at 1e-7 in scaled units (≤ 1e-8 in δ here) and the
    # monodromy is integrated to 1e-12
    assert exact.max() < 1e-8
    for d, e in zip(delta, eps):
        curves, nxt = _expansions(k, e)
        # at small amplitude the classical expansions hold to their next term
        if e < 0.3:
            assert min(abs(d - x) for x in curves) <= nxt + 1e-8


@pytest.mark.slow
def test_principal_membrane_tongue_against_its_single_mode_reduction(mem, principal):
    w1, t = principal
    red = single_mode_reduction(mem, P, DC, mode=1)
    assert abs(red.omega_n - w1) < 1e-9
    for a in (0.005, 0.01, 0.015):
        lo, hi = t.width_at(a)
        rlo, rhi = red.principal_tongue(a)
        # first-order Mathieu widths; the traced boundary is a polyline (chord error) and
        # the reduction drops O(φac²) terms: agreement to 2% of the width
        assert abs((hi - lo) - (rhi - rlo)) < 0.02 * (rhi - rlo)
        assert abs(0.5 * (lo + hi) - 0.5 * (rlo + rhi)) < 0.02 * (rhi - rlo)
    # the width grows linearly in φac: fitted slope of log width against log φac
    a = np.array([0.004, 0.008, 0.016])
    wd = [np.subtract(*t.width_at(x)[::-1]) for x in a]
    slope = np.polyfit(np.log(a), np.log(wd), 1)[0]
    assert abs(slope - 1) < 0.05


@pytest.mark.slow
def test_subharmonic_region_contains_twice_the_first_frequency(mem, principal):
    w1, t = principal
    assert t.contains(2 * w1, AC)
    lo, hi = t.width_at(AC)
    outside = hi + 0.5 * (hi - lo)
    assert not t.contains(outside, AC)
    # consistent with time integration (the dynamics issue): subharmonic at 2ω1 ...
    assert respond(mem, P, DC, AC, 2 * w1, 300.0).response == "subharmonic"
    # ... and not beside the tongue
    assert respond(mem, P, DC, AC, outside, 300.0).response != "subharmonic"


@pytest.mark.slow
def test_damped_tongue_has_the_threshold_of_its_reduction(mem):
    # with damping ζ the principal tongue lifts off the axis: q̈ + 2ζωq̇ + ω²(1 + h cos)q
    # is unstable only for h > 4ζ (to first order), i.e. φac > 4ζ/|h per unit φac|
    z = 0.002
    red = single_mode_reduction(mem, P, DC, mode=1)
    tip = 2 * red.omega_n
    g = MembraneFloquetTest(mem, P, DC, mode=1, k=1, omega_min=0.8 * tip, damping=Damping(z))
    t = trace_tongue(g, tip, 0.5, 12.0, 0.02, mode=1, k=1)
    assert "left boundary: top" in t.notes  # traced round the bottom in one piece
    want = 4 * z / red.modulation(1.0)
    # first order in h and ζ: the neglected terms are O(ζ) relative (0.2% here)
    assert abs(t.threshold / want - 1) < 0.01
    tm = trace_tongue(MathieuTest(1, zeta=z), 2.0, 0.5, 3.0, 0.05, k=1)
    assert abs(tm.threshold / (4 * z) - 1) < 0.01


def test_backbone_against_free_vibration(mem):
    from demembrane.analyses.backbone import backbone
    from demembrane.analyses.spectrum import dominant_frequency

    b = backbone(mem, P, DC, 1, 0.4, 4)
    wn = b.natural_frequency
    pm = PeriodMap(mem, P, DC, omega_min=0.8 * wn)
    dt = 2 * np.pi / b.omega[0] / pm.steps
    # zero amplitude (extrapolated from the first two, at modal amplitudes 0.1 and 0.2, with
    # ω = ω0 + k a²): the linear frequency, shifted by velocity Verlet's (ω dt)²/24
    w0 = (4 * b.omega[0] - b.omega[1]) / 3
    assert abs(w0 / wn - 1) < 1.5 * (wn * dt) ** 2 / 24
    # the largest orbit, released and left to vibrate freely for 40 periods: its dominant
    # frequency is the backbone's (the FFT peak fit resolves ~1e-4 of 2π/duration)
    from demembrane.analyses.integrate import integrate
    from demembrane.analyses.load_history import LoadHistory

    T = 2 * np.pi / b.omega[-1]
    x0 = pm.static.x + b.modal[-1] * pm.modes[:, 0]
    tr = integrate(mem, LoadHistory.constant(P, DC), 40 * T, initial=x0, dt=dt)
    assert abs(dominant_frequency(tr.t, tr.apex_height) / b.omega[-1] - 1) < 2e-3
    assert b.bending in ("nearly linear", "hardening", "softening")
