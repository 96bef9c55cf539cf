"""Damping and viscoelasticity against exact answers, energy balance, and bitwise identity
with the undamped integrator."""

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import brentq

import demembrane as dm
from demembrane.analyses.integrate import integrate
from demembrane.analyses.load_history import LoadHistory
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.membrane.dissipation import Damping, Viscoelastic
from demembrane.solvers.banded import to_dense

P, PHI = 0.1, 0.1


@pytest.fixture(scope="module")
def case():
    m = dynamic_membrane(3.0)
    eq = dm.solve_equilibrium(m, P, PHI)
    K = to_dense(eq.tangent(), m.bandwidth)
    M = to_dense(m.mass(), m.bandwidth)
    w2, V = eigh(K, M)
    h = 1e-6
    g = -(m.residual(eq.x, P, PHI + h) - m.residual(eq.x, P, PHI - h)) / (2 * h)
    return m, eq, np.sqrt(w2), V, g


@pytest.mark.parametrize("ratio_of_w1", [0.9, 1.0, 1.1])
def test_damped_forced_response_matches_modal_amplitude_and_phase(case, ratio_of_w1):
    m, eq, w, V, g = case
    ac, zeta = 1e-4, 0.05
    d = Damping(zeta, mode=1, kind="stiffness")
    Om = ratio_of_w1 * w[0]
    r = respond(m, P, PHI, ac, Om, 150.0, damping=d)
    # linear steady state: each mode q_n = g_n ac / (ω_n² − Ω² + 2iζ_nω_nΩ), ζ_n = βω_n/2
    _, beta = d.coefficients(w)
    Z = np.sum(V[0] * (V.T @ g) * ac / (w**2 - Om**2 + 1j * beta * w**2 * Om))
    # tolerances: nonlinear terms O(ac) ~ 1e-4 relative, Verlet phase error (Ωdt)² ~ 1e-4,
    # and the transient left after 5 decay times, e^-5 ≈ 0.7% of the free response
    assert r.harmonic_amplitude == pytest.approx(abs(Z), rel=1e-2)
    assert r.phase == pytest.approx(-np.angle(Z), abs=1e-2)


@pytest.mark.slow
def test_energy_balance_over_steady_periods(case):
    m, eq, w, V, g = case
    Om = 0.97 * w[0]
    period = 2 * np.pi / Om
    d = Damping(0.05, kind="rayleigh", mode=2)
    settle = 36 * period  # ≈ 100: whole periods, and 400 steps to each (1e-12: ceil exact)
    tr = integrate(
        m,
        LoadHistory.sinusoidal(P, PHI, 1e-3, Om),
        settle + 5 * period,
        damping=d,
        sample_every=1,
        dt=period / 400 * (1 + 1e-12),
    )
    sel = tr.sample_t >= tr.sample_t[-1] - 5 * period - 0.5 * tr.dt
    tt = tr.sample_t[sel]
    work_in = np.trapezoid(tr.input_power()[sel], tt)
    dissipated = np.trapezoid(tr.damping_power()[sel], tt)
    E = tr.energy()[sel]
    stored = E[-1] - E[0]  # ~0 over whole periods of a steady state
    # trapezoid error (Ω dt)² / 12 ~ 2e-5, leftover transient e^-(ζ ω1 100) ~ 1e-5
    assert work_in == pytest.approx(dissipated + stored, rel=1e-3)
    # the window is exactly 5 periods: only the leftover transient remains
    assert abs(stored) < 5e-2 * dissipated


def test_zero_damping_is_bitwise_the_undamped_integrator(case):
    m = case[0]
    loads = LoadHistory.sinusoidal(P, PHI, 0.01, 2.0)
    a = integrate(m, loads, 30.0)
    b = integrate(m, loads, 30.0, damping=Damping(0.0))
    assert np.array_equal(a.apex_height, b.apex_height)
    assert np.array_equal(a.samples, b.samples)
    ra = respond(m, P, PHI, 0.01, 2.0, 30.0)
    rb = respond(m, P, PHI, 0.01, 2.0, 30.0, damping=Damping(0.0))
    assert ra.amplitude == rb.amplitude and ra.dominant_omega == rb.dominant_omega


def _xi_analytic(t, lam, tau):
    """Equibiaxial branch at fixed stretch λ from ξ = 1: q = (ξ/λ)² obeys dq/dt = (1 − q³)/(3τ),
    so t/τ = F(q) − F(q0) with F(q) = −ln(1 − q) + ½ln(q² + q + 1) + √3 atan((2q + 1)/√3)."""

    def F(q):
        return (
            -np.log(1 - q)
            + 0.5 * np.log(q * q + q + 1)
            + np.sqrt(3) * np.arctan((2 * q + 1) / np.sqrt(3))
        )

    q0 = 1 / lam**2

    def q_at(tk):
        return brentq(lambda q: F(q) - F(q0) - tk / tau, q0, 1 - 1e-15)

    return np.array([lam * np.sqrt(q_at(tk)) for tk in t])


def test_creep_under_constant_pressure_matches_single_branch_solution():
    lam, tau, mu_b, f_eq, Pc = 2.0, 40.0, 1.0, 1.0, 2e-3
    m = dynamic_membrane(lam)
    ve = Viscoelastic(f_eq, (mu_b,), (tau,))
    # the prestretch applied at t = 0 (ξ = 1); mass-proportional damping removes the
    # inertial ringing, so the apex follows the quasi-static creep
    tr = integrate(
        m,
        LoadHistory.constant(Pc, 0.0),
        120.0,
        viscoelastic=ve,
        viscoelastic_start="unrelaxed",
        damping=Damping(0.4, kind="mass"),
        initial=m.flat_state(),
    )
    t_check = np.array([20.0, 40.0, 80.0, 120.0])
    xi = _xi_analytic(t_check, lam, tau)
    a = (lam / xi) ** 2
    s1 = f_eq * (lam - lam**-5) + mu_b * (a - a**-2) / lam  # nominal tension, per μ
    z0 = lam**3 * Pc / (4 * s1)  # small deflection under the current tension
    z = np.interp(t_check, tr.t, tr.apex_height)
    # small-deflection theory is exact to O(z0²) ~ 1e-6; the damping force lags the creep by
    # ~α/(ω1² τ) ~ 1%, so 2%
    np.testing.assert_allclose(z, z0, rtol=2e-2)
    assert z[-1] > 1.2 * z[0]  # it creeps: the tension relaxes


def test_damping_kinds_give_the_ratio_at_their_modes(case):
    w = case[2]
    for kind in ("mass", "stiffness"):
        d = Damping(0.03, mode=3, kind=kind)
        assert d.ratio_at(w)[2] == pytest.approx(0.03, rel=1e-12)
    d = Damping(0.03, mode=4, kind="rayleigh")
    np.testing.assert_allclose(d.ratio_at(w)[[0, 3]], 0.03, rtol=1e-12)
    with pytest.raises(dm.InputError):
        Damping(1.5)
