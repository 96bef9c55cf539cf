"""Dynamics: free vibration vs eigenfrequency, energy, time-step order, linear forcing."""

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import curve_fit

import demembrane as dm
from demembrane.analyses.integrate import integrate
from demembrane.analyses.load_history import LoadHistory
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.analyses.spectrum import classify, dominant_frequency
from demembrane.analyses.time_steps import stable_time_step
from demembrane.solvers.banded import to_dense

from ..conftest import fitted_order

P, PHI = 0.1, 0.1  # the paper's §4/§6 case at λ0 = 3


@pytest.fixture(scope="module")
def case():
    m = dynamic_membrane(3.0)
    eq = dm.solve_equilibrium(m, P, PHI)
    K = to_dense(eq.tangent(), m.bandwidth)
    M = to_dense(m.mass(), m.bandwidth)
    w2, V = eigh(K, M)  # all modes of the same semi-discrete system, M-orthonormal
    return m, eq, K, M, w2, V


def test_free_vibration_rings_at_eigenfrequency(case):
    m, eq, _, _, w2, V = case
    x0 = eq.x + 1e-4 * V[:, 0] / np.abs(V[0, 0])  # small displacement along mode 1
    tr = integrate(m, LoadHistory.constant(P, PHI), 120.0, initial=x0)
    z = tr.apex_height - eq.apex_height

    def f(t, a, w, ph, c):
        return a * np.cos(w * t + ph) + c

    w_fft = dominant_frequency(tr.t, z)
    (a, w, _, _), _ = curve_fit(f, tr.t, z, p0=[1e-4, w_fft, 0.0, 0.0])
    # tolerance of the issue: 1e-3; Verlet's phase error (ω dt)²/24 is ~2e-6 here
    assert w == pytest.approx(np.sqrt(w2[0]), rel=1e-3)
    assert abs(w / np.sqrt(w2[0]) - 1) < 1e-4
    # and the default-mesh eigenfrequency of the core issue to the same tolerance
    assert w == pytest.approx(2.27846589, rel=1e-3)


def test_energy_is_conserved_with_second_order_fluctuation(case):
    m, eq, _, _, _, _ = case
    x0 = dm.solve_equilibrium(m, 0.13, PHI).x  # released from a 30% larger pressure
    dt0 = stable_time_step(m, x0, P, PHI)[0]
    spread, drift = [], []
    for f in (1.0, 0.5, 0.25):
        tr = integrate(
            m, LoadHistory.constant(P, PHI), 60.0, initial=x0, dt=f * dt0, sample_every=5
        )
        E = tr.energy()
        Ev = E[0] - m.energy(eq.x, P, PHI)  # energy of the vibration itself
        spread.append(np.ptp(E) / Ev)
        half = len(E) // 2
        drift.append(abs(np.mean(E[half:]) - np.mean(E[:half])) / Ev)
    # symplectic: the energy error oscillates at O(dt²) with no secular drift
    assert fitted_order([1.0, 0.5, 0.25], spread) == pytest.approx(2.0, abs=0.15)
    assert spread[0] < 1e-3
    assert max(drift) < spread[0]


def test_observed_order_in_time_step(case):
    m, eq, _, _, _, V = case
    # a finite-amplitude start in the two lowest modes only: the stiff high modes, which
    # Verlet resolves poorly near its stability limit, stay unexcited, so the error is
    # asymptotic from the default step on
    x0 = eq.x + 0.05 * V[:, 0] / np.abs(V[0, 0]) + 0.02 * V[:, 1] / np.abs(V[:, 1]).max()
    dt0 = stable_time_step(m, x0, P, PHI)[0]
    loads = LoadHistory.sinusoidal(P, PHI, 0.01, 1.7)

    def final(f):
        tr = integrate(m, loads, 10.0, initial=x0, dt=f * dt0)
        return tr.dt, tr.apex_height[-1]

    _, ref = final(1 / 128)  # its own error is 1/64² of the finest one below
    runs = [final(h) for h in (1.0, 0.5, 0.25, 0.125)]
    hs = [r[0] for r in runs]  # the steps actually used (T/dt is rounded up)
    err = [abs(r[1] - ref) for r in runs]
    assert fitted_order(hs, err) == pytest.approx(2.0, abs=0.1)  # velocity Verlet


def test_weak_forcing_matches_linear_modal_solution(case):
    m, eq, K, M, w2, V = case
    ac, Om = 1e-5, 1.7  # off resonance
    tr = integrate(m, LoadHistory.sinusoidal(P, PHI, ac, Om), 40.0)
    h = 1e-6
    # δφ(t) = ac sin Ωt forces M δẍ + K δx = −(∂f/∂φ) δφ(t); from rest, each mode gives
    # q_n = g_n ac/(ω_n² − Ω²) (sin Ωt − (Ω/ω_n) sin ω_n t)
    g = -(m.residual(eq.x, P, PHI + h) - m.residual(eq.x, P, PHI - h)) / (2 * h)
    gn = V.T @ g
    wn = np.sqrt(w2)
    t = tr.t
    q = (gn * ac / (w2 - Om**2))[None, :] * (
        np.sin(Om * t)[:, None] - (Om / wn)[None, :] * np.sin(wn[None, :] * t[:, None])
    )
    z_lin = q @ V[0, :]
    z = tr.apex_height - eq.apex_height
    # nonlinear terms are O(ac²) relative, time-step error (ω dt)² ~1e-4 for the highest
    # modes that this forcing excites only weakly
    assert np.max(np.abs(z - z_lin)) < 2e-3 * np.max(np.abs(z_lin))


def test_resonance_peaks_of_the_paper_case(case):
    """Fig. 10: displacement peaks near ω1, ω3, ω5; stretch peak near ω2."""
    m = case[0]
    w = np.sqrt(case[4][:5])
    for n, key in ((0, "amplitude"), (2, "amplitude"), (4, "amplitude"), (1, "stretch_amplitude")):
        oms = w[n] * np.array([0.9, 0.97, 1.0, 1.03, 1.1])
        amp = [getattr(respond(m, P, PHI, 0.01, om, 150.0), key) for om in oms]
        assert np.argmax(amp) in (1, 2, 3), (n, amp)
        assert max(amp) > 3 * min(amp[0], amp[-1])


def test_superharmonic_and_subharmonic(case):
    w1 = np.sqrt(case[4][0])
    m = case[0]
    sup = respond(m, P, PHI, 0.01, w1 / 2, 300.0)
    sub = respond(m, P, PHI, 0.01, 2 * w1, 300.0)
    har = respond(m, P, PHI, 0.01, w1, 300.0)
    assert sup.response == "superharmonic" and sup.dominant_omega == pytest.approx(w1, rel=0.02)
    assert sub.response == "subharmonic" and sub.dominant_omega == pytest.approx(w1, rel=0.02)
    assert har.response == "harmonic"


def test_classify_and_spectrum():
    t = np.linspace(0, 200, 20001)
    assert dominant_frequency(t, np.sin(2.3 * t)) == pytest.approx(2.3, rel=1e-3)
    assert classify(2.0, 2.0) == "harmonic"
    assert classify(4.1, 2.0) == "superharmonic"
    assert classify(1.0, 2.0) == "subharmonic"
    assert classify(3.0, 2.0) == "other"


def test_step_and_user_loads():
    m = dynamic_membrane(3.0)
    tr = integrate(m, LoadHistory.step(P, PHI, 0.15, PHI, at=1.0), 20.0)
    eq2 = dm.solve_equilibrium(m, 0.15, PHI)
    # an undamped step response oscillates about the new equilibrium, overshooting it
    assert tr.apex_height.max() > eq2.apex_height > tr.apex_height[0]
    tr2 = integrate(m, LoadHistory.function(lambda t: P + 0 * t, lambda t: PHI + 0 * t), 5.0)
    assert np.ptp(tr2.apex_height) < 1e-10  # a static load keeps the static state


def test_bad_dynamics_input():
    m = dynamic_membrane(3.0)
    with pytest.raises(dm.InputError, match="duration"):
        integrate(m, LoadHistory.constant(P, PHI), -1.0)
    with pytest.raises(dm.InputError, match="omega"):
        respond(m, P, PHI, 0.01, 0.0, 10.0)
    with pytest.raises(dm.InputError, match="ac"):
        respond(m, P, PHI, -0.01, 1.0, 10.0)


def test_dense_and_banded_mass_solves_agree(monkeypatch):
    """Small meshes apply M⁻¹ densely, large ones by band Cholesky: same trajectory."""
    import demembrane.membrane.mass as mass

    m = dynamic_membrane(3.0)
    loads = LoadHistory.sinusoidal(P, PHI, 0.01, 2.0)
    dense = integrate(m, loads, 20.0).apex_height
    monkeypatch.setattr(mass, "DENSE_MASS_LIMIT", 0)
    band = integrate(m, loads, 20.0).apex_height
    np.testing.assert_allclose(band, dense, rtol=0, atol=1e-11)  # round-off over 2000 steps
