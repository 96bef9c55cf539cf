"""Acoustic output (issue 19): the volume velocity is the exact rate of the discrete volume,
the Rayleigh integral reproduces the baffled piston, the small-amplitude output is the
linear modal solution, and the distortion scales as the theory of eq (25) says."""

import numpy as np
import pytest
from scipy.linalg import eigh, solve

from demembrane.analyses import acoustic as ac
from demembrane.analyses.acoustic_orbit import AcousticSettings, run_point
from demembrane.analyses.acoustic_response import acoustic_response
from demembrane.analyses.period_map import PeriodMap
from demembrane.analyses.solve import solve_equilibrium
from demembrane.membrane import MembraneSpec
from demembrane.membrane.dissipation import Damping, Viscoelastic
from demembrane.solvers.quadrature import gauss_legendre

P, DC = 0.1, 0.1  # the paper's §6 case (normalised)
#: Air in the normalised units of the VHB 4905 case (ρ₀/ρ = 1.2/960, c/√(μ/ρ) = 343/5.11);
#: any positive values do for these checks.
AIR = (1.25e-3, 67.1)
DAMP = Damping(0.05)


@pytest.fixture(scope="module")
def spec():
    return MembraneSpec(3.0, mesh="dynamics")


@pytest.fixture(scope="module")
def mem(spec):
    return spec.build()


def settings(spec, ac_=0.0, dc=DC, damping=DAMP, model="infinite_baffle"):
    return AcousticSettings(spec, P, dc, ac_, 60.0, *AIR, model, 10, damping)


def test_volume_gradient_and_flux_are_the_rate_of_the_discrete_volume(mem):
    x = solve_equilibrium(mem, P, DC).x
    # the exact rule agrees with the model's own volume (its quadrature is exact to rounding
    # for this smooth state's polynomials up to 1e-12)
    assert abs(ac.enclosed_volume(mem, x)[0] - mem.volume(x)) < 1e-12 * mem.volume(x)
    rng = np.random.default_rng(1)
    xd = rng.standard_normal(x.size)
    U = ac.volume_velocity(mem, x, xd)[0]
    g = ac.volume_gradient(mem, x)
    # three forms of one exact identity: rounding only (1e-12 relative)
    assert abs(g @ xd - U) < 1e-12 * abs(U)
    assert abs(ac.normal_flux(mem, x, xd).sum() - U) < 1e-12 * abs(U)
    h = 1e-6  # central differences: error O(h²) ≈ 1e-12, well inside 1e-8
    fd = (ac.enclosed_volume(mem, x + h * xd) - ac.enclosed_volume(mem, x - h * xd)) / (2 * h)
    assert abs(fd[0] - U) < 1e-8 * abs(U)


def test_volume_velocity_integrates_to_the_change_of_volume(mem):
    # a large, smooth prescribed motion x(t) = x_s + a sin(3t) + b t² over [0, 2]
    x0 = solve_equilibrium(mem, P, DC).x
    rng = np.random.default_rng(2)
    a, b = 0.05 * rng.standard_normal((2, x0.size))

    def U(t):
        x = x0 + np.outer(np.sin(3 * t), a) + np.outer(t**2, b)
        xd = np.outer(3 * np.cos(3 * t), a) + np.outer(2 * t, b)
        return ac.volume_velocity(mem, x, xd)

    total = gauss_legendre(U, 0.0, 2.0, points=40, panels=4)
    dV = ac.enclosed_volume(mem, x0 + np.sin(6) * a + 4 * b)[0] - ac.enclosed_volume(mem, x0)[0]
    # V(x(t)) is smooth (a polynomial in sin, t): 160 Gauss points leave rounding only; 1e-10
    # as the issue asks, against volumes of order 1
    assert abs(total - dV) < 1e-10


@pytest.mark.parametrize("ka", [0.05, 0.5, 2.0, 8.0])
@pytest.mark.parametrize("d", [0.5, 3.0, 40.0])
def test_rayleigh_integral_reproduces_the_baffled_piston(mem, ka, d):
    # a rigid flat piston of radius λ0 moving with uniform velocity u: the rule's points on
    # the flat state, each with flux u dS = 2π w r r' u
    s = ac.surface_points(mem, mem.flat_state())
    u, a = 0.3, mem.prestretch
    q = 2 * np.pi * s["w"] * s["r"][0] * s["dr"][0] * u
    c = AIR[1]
    omega = ka * c / a
    p = ac.on_axis_pressure(s["r"][0], s["z"][0], q[None, :], [omega], d, AIR[0], c)
    exact = ac.piston_pressure(u, a, omega, d, AIR[0], c)
    # 5 elements × 12 Gauss points on a smooth integrand (≤ 1.3 wavelengths across the
    # radius at κa = 8): quadrature error ≪ 1e-6, the tolerance
    assert abs(abs(p[0]) - exact) < 1e-6 * exact


def test_monopole_is_half_the_baffled_far_field(mem):
    # far away and for a small κa, the baffled source radiates into 2π: twice the monopole
    s = ac.surface_points(mem, mem.flat_state())
    q = 2 * np.pi * s["w"] * s["r"][0] * s["dr"][0]
    args = (s["r"][0], s["z"][0], q[None, :], [0.01], 1e4, *AIR)
    ratio = abs(ac.on_axis_pressure(*args)[0]) / abs(ac.on_axis_pressure(*args, "monopole")[0])
    assert abs(ratio - 2) < 1e-4  # corrections O((a/d)², (κa)²) ≈ 1e-7


def linear_volume_velocity(mem, omega, phi_ac, damping):
    """U_1 of the linearised damped membrane about the static state: (K − Ω²M + iΩC)X = f,
    f = −∂F/∂φ φac (the phasor of sin Ωt is −i), U = ∂V/∂x · iΩX."""
    pm = PeriodMap(mem, P, DC, damping=damping, omega_min=omega)
    x = pm.static.x
    h = 1e-6
    dF = (mem.residual(x, P, DC + h) - mem.residual(x, P, DC - h)) / (2 * h)
    M, K = pm.mass, pm.stiffness
    w = np.sqrt(eigh(K, M, eigvals_only=True))
    alpha, beta = damping.coefficients(w)
    C = alpha * M + beta * K
    X = solve(K - omega**2 * M + 1j * omega * C, -dF * phi_ac * (-1j))
    return ac.volume_gradient(mem, x) @ (1j * omega * X)


@pytest.mark.parametrize("omega", [0.7, 3.1])
def test_small_amplitude_volume_velocity_is_the_linear_modal_solution(spec, mem, omega):
    phi_ac = 1e-5
    pt = run_point(settings(spec, phi_ac), omega)
    U_lin = linear_volume_velocity(mem, omega, phi_ac, DAMP)
    # Verlet's phase error at 192 steps per period, (2π/192)²/24 ≈ 4.5e-5, raised near the
    # modes (measured 1e-6 at Ω = 0.7, 2e-4 at 3.1), and the nonlinearity, O(φac/φdc) =
    # 1e-4 relative: within 1e-3 (the tolerance)
    assert abs(pt.volume_velocity[0] - U_lin) < 1e-3 * abs(U_lin)


def fitted_slope(x, y):
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


@pytest.fixture(scope="module")
def dc_biased(spec):
    """Points at Ω = 1.7 (below ω1 ≈ 2.3, off every resonance and tongue) for small φac."""
    acs = np.array([5e-4, 1e-3, 2e-3, 4e-3])
    return acs, [run_point(settings(spec, a), 1.7) for a in acs]


def test_thd_vanishes_linearly_in_the_ac_amplitude(dc_biased):
    acs, pts = dc_biased
    thd = np.array([p.thd for p in pts])
    assert np.all(thd < 0.05) and np.all(np.diff(thd) > 0)
    # THD ≈ |p2|/|p1| ∝ φac with relative corrections O(φac/φdc) ≤ 4%: slope 1 ± 0.05
    assert abs(fitted_slope(acs, thd) - 1.0) < 0.05


def test_second_harmonic_leads_and_grows_as_the_square(dc_biased):
    acs, pts = dc_biased
    p = np.array([np.abs(pt.pressure) for pt in pts])
    assert np.all(p[:, 1] > 10 * p[:, 2:].max(axis=1))  # k = 2 leads the distortion
    # p2 ∝ φac² (the ½φac² cos 2Ωt term of eq 25 and the quadratic part of the response);
    # relative to p1 ∝ φac it grows as φac.  Corrections O(φac/φdc): ± 0.05
    assert abs(fitted_slope(acs, p[:, 1]) - 2.0) < 0.05
    assert abs(fitted_slope(acs, p[:, 1] / p[:, 0]) - 1.0) < 0.05


def test_without_dc_the_force_is_at_twice_the_signal_frequency(spec, mem):
    x = solve_equilibrium(mem, P, 0.0).x
    F = ac.drive_harmonics(mem, x, P, 0.0, 0.05, 1.3, orders=(0, 1, 2, 3, 4))
    # Φ² = ½Φac²(1 − cos 2Ωt): only orders 0 and 2 of Ω, the others at rounding (1e-12)
    assert F[2] > 0 and abs(F[0] - F[2]) < 1e-12 * F[2]
    assert max(F[1], F[3], F[4]) < 1e-12 * F[2]
    pt = run_point(settings(spec, 0.05, dc=0.0), 0.6)
    assert pt.converged and pt.excitation == pytest.approx(1.2)
    res = acoustic_response(
        settings_setup(spec, 0.0, 0.05), [0.6], 60.0, air_density=AIR[0], sound_speed=AIR[1],
        workers=1,
    )  # fmt: skip
    assert "2Ω" in res.notes[0] and "eq 25" in res.notes[0]


def settings_setup(spec, dc, ac_):
    from demembrane.membrane.setup import Loads, Setup

    return Setup(spec, Loads(P, dc, ac_), DAMP)


def test_a_point_inside_the_principal_tongue_is_marked_with_its_subharmonic(spec, mem):
    # Ω_e = 2ω1 with φac = 0.03 at ζ = 0.01: inside the principal tongue (|μ| ≈ 1.017)
    w1 = PeriodMap(mem, P, DC).natural[0]
    s = AcousticSettings(spec, P, DC, 0.03, 60.0, *AIR, "infinite_baffle", 10, Damping(0.01))
    pt = run_point(s, 2 * w1)
    assert pt.converged and pt.in_tongue
    assert pt.method == "shooting (period 2)"
    # a grown subharmonic: far above the −60 dB of "present"
    assert abs(pt.subharmonic_pressure) > 1e-2 * abs(pt.pressure[0])


def test_settled_integration_agrees_with_shooting(spec):
    # a Maxwell branch too weak to matter (modulus 1e-9 μ) sends the point to the settled
    # time integration; with the same viscous damping it must find the shooting's orbit
    acs = 0.01
    shot = run_point(settings(spec, acs), 1.7)
    weak = Viscoelastic(1.0, (1e-9,), (1.0,))
    s = AcousticSettings(spec, P, DC, acs, 60.0, *AIR, "infinite_baffle", 10, DAMP, weak)
    settled = run_point(s, 1.7)
    assert settled.method == "time integration" and shot.method == "shooting"
    # after 10 decay times of mode 1 the transient is e⁻¹⁰ ≈ 5e-5 of its start; the two
    # runs' steps differ (Verlet's O(Δt²) ≈ 1e-4): 1e-3
    for k in range(2):
        a, b = settled.pressure[k], shot.pressure[k]
        assert abs(a - b) < 1e-3 * abs(b)
    assert abs(settled.thd - shot.thd) < 1e-3 * shot.thd
    assert not settled.in_tongue  # no subharmonic above −60 dB


def test_the_single_mode_tongue_holds_the_point_floquet_marks(spec, mem):
    from demembrane.analyses.acoustic_response import principal_tongues

    w1 = PeriodMap(mem, P, DC).natural[0]
    s = AcousticSettings(spec, P, DC, 0.03, 60.0, *AIR, "infinite_baffle", 10, Damping(0.01))
    t1 = [t for t in principal_tongues(s) if t["mode"] == 1][0]
    # the first-order Mathieu tongue straddles Ω = 2ω1, where the orbit's multiplier
    # passes −1 (test above): the two marks of a tongue agree
    assert t1["omega_low"] < 2 * w1 < t1["omega_high"]
    assert run_point(s, 2 * w1).in_tongue
    # and outside it, well clear of its edge, the harmonic orbit is stable
    assert not run_point(s, t1["omega_low"] * 0.97).in_tongue
