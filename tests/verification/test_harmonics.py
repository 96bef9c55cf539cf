"""The whole spectrum (every Fourier harmonic n): exact flat-membrane answers, the n = 0
problem against the paper's axisymmetric modes, and the second variation K_n against
finite differences of the full nonlinear 3D membrane energy."""

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import jn_zeros, jv, jvp

import demembrane as dm
from demembrane.analyses.mode_spectrum import mode_spectrum
from demembrane.membrane.harmonics import families, harmonic_system, layout
from demembrane.solvers import banded

FLAT_CASES = [(3.0, 0.1), (1.5, 0.3)]


def flat_wave_speeds(material, lam, phi):
    """(c_t, c_p, c_s) of the flat membrane from the material's own moduli (docs/model.md):
    c_t² = Ŵ1/λ, c_p² = Ŵ11, c_s² = (Ŵ11 − Ŵ12 + Ŵ1/λ)/2, at λ1 = λ2 = λ0."""
    _, w1, _, w11, w12, _ = material.evaluate_raw([lam], [lam], phi)[0]
    return np.sqrt(w1 / lam), np.sqrt(w11), np.sqrt((w11 - w12 + w1 / lam) / 2)


def in_plane_roots(n, cp, cs, count):
    """The first `count` roots ω of k_p k_s J_n'(k_p) J_n'(k_s) − n² J_n(k_p) J_n(k_s) = 0
    (k = ω/c), the in-plane modes of a fixed-rim disc, n ≥ 1."""

    def f(w):
        kp, ks = w / cp, w / cs
        return kp * ks * jvp(n, kp) * jvp(n, ks) - n * n * jv(n, kp) * jv(n, ks)

    grid = np.linspace(1e-3, 40.0, 40001)  # root spacing ≳ 0.3 here, so no root is skipped
    vals = f(grid)
    roots = [
        brentq(f, grid[i], grid[i + 1], xtol=1e-15, rtol=1e-15)
        for i in np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))
    ]
    return np.array(roots[:count])


@pytest.fixture(scope="module", params=FLAT_CASES, ids=lambda c: f"lam={c[0]},phi={c[1]}")
def flat_spectrum(request):
    lam, phi = request.param
    eq = dm.solve_equilibrium(dm.Membrane(lam), 0.0, phi)
    return lam, phi, mode_spectrum(eq, harmonics="0:5", count=14)


def test_flat_out_of_plane_is_ct_times_bessel_zeros(flat_spectrum):
    lam, phi, s = flat_spectrum
    ct = np.sqrt(1 - lam**-6 - phi**2 * lam**2)  # the neo-Hookean c_t (design notes §2)
    assert flat_wave_speeds(dm.neo_hookean(), lam, phi)[0] == pytest.approx(ct, rel=1e-14)
    for n in range(6):
        sel = (s.harmonic == n) & (s.kind == "out-of-plane")
        got = np.sort(s.omega[sel])[:3]
        # p-FEM 10 × 6 converges exponentially: these lowest modes are exact to ~1e-12
        np.testing.assert_allclose(got, ct * jn_zeros(n, 3), rtol=1e-10)


def test_flat_in_plane_against_the_analytic_disc(flat_spectrum):
    lam, phi, s = flat_spectrum
    _, cp, cs = flat_wave_speeds(dm.neo_hookean(), lam, phi)
    # neo-Hookean closed forms (design notes §2): c_p² = 1 + 3λ⁻⁶ − φ²λ², c_s = 1
    assert cp**2 == pytest.approx(1 + 3 * lam**-6 - phi**2 * lam**2, rel=1e-13)
    assert cs == pytest.approx(1.0, rel=1e-13)
    radial = np.sort(s.omega[(s.harmonic == 0) & (s.kind == "radial")])[:3]
    torsion = np.sort(s.omega[s.family == "torsion"])[:3]
    np.testing.assert_allclose(radial, cp * jn_zeros(1, 3), rtol=1e-10)
    np.testing.assert_allclose(torsion, cs * jn_zeros(1, 3), rtol=1e-10)
    for n in range(1, 6):
        in_plane = np.sort(s.omega[(s.harmonic == n) & (s.kind != "out-of-plane")])[:3]
        np.testing.assert_allclose(in_plane, in_plane_roots(n, cp, cs, 3), rtol=1e-10)


def test_flat_spectrum_of_a_gent_membrane_uses_its_own_moduli():
    mat = dm.gent(12.0)
    lam, phi = 2.0, 0.2
    eq = dm.solve_equilibrium(dm.Membrane(lam, material=mat), 0.0, phi)
    s = mode_spectrum(eq, harmonics=[0, 3], count=12)
    ct, cp, cs = flat_wave_speeds(mat, lam, phi)
    out = np.sort(s.omega[(s.harmonic == 3) & (s.kind == "out-of-plane")])[:3]
    np.testing.assert_allclose(out, ct * jn_zeros(3, 3), rtol=1e-10)
    inp = np.sort(s.omega[(s.harmonic == 3) & (s.kind != "out-of-plane")])[:3]
    np.testing.assert_allclose(inp, in_plane_roots(3, cp, cs, 3), rtol=1e-10)
    torsion = np.sort(s.omega[s.family == "torsion"])[:2]
    np.testing.assert_allclose(torsion, cs * jn_zeros(1, 2), rtol=1e-10)


@pytest.mark.parametrize(
    "material,lam,P,phi",
    [(dm.neo_hookean(), 3.0, 0.1, 0.1), (dm.gent(20.0), 2.5, 0.3, 0.15)],
    ids=["neo-hookean paper case", "gent"],
)
def test_n0_rz_frequencies_equal_the_axisymmetric_modes(material, lam, P, phi):
    eq = dm.solve_equilibrium(dm.Membrane(lam, material=material), P, phi)
    axi = dm.natural_modes(eq, count=10)
    s = mode_spectrum(eq, harmonics=0, count=10)
    rz = s.omega[s.family == "rz"]
    # the same matrices up to the dof order, two eigen-solvers: rounding only
    np.testing.assert_allclose(rz, axi.omega, rtol=1e-12)
    assert set(s.family) == {"rz", "torsion"}
    assert np.all(s.multiplicity == 1)


# -- the second variation against the full nonlinear 3D energy --------------------------


def energy_3d(m, x, pressure, phi, lay, q, eps, parity, n_theta):
    """Π per 2π (units 2πμHA²) of the equilibrium x perturbed by ε·q (a vector of harmonic
    layout `lay`), by quadrature in θ (trapezoid, n_theta points) and the mesh's Gauss
    points in R: ∫∫ Ŵ(λ1, λ2) R dR dθ − P V, with λ1² ≥ λ2² the eigenvalues of C = FᵀF,
    F = [∂x/∂R, ∂x/(R∂θ)], and V = ⅓∫∫ x·(x_R × x_θ) dR dθ the volume between the
    surface and the ring's plane.  Independent of the harmonic kernels: it uses only Ŵ."""
    mesh = m.mesh
    r, z = m.fields(x)
    ur, ut, uz = lay.nodal(q)
    n = lay.n
    th = np.linspace(0.0, 2 * np.pi, n_theta, endpoint=False)
    if parity == "cos":
        cu, su = np.cos(n * th), np.sin(n * th)  # (u_r cos, u_θ sin, u_z cos)
        dcu, dsu = -n * np.sin(n * th), n * np.cos(n * th)
    else:  # the other parity at n = 0: (0, u_θ, 0)
        cu, su = np.zeros_like(th), np.ones_like(th)
        dcu, dsu = np.zeros_like(th), np.zeros_like(th)

    def at(f, d=False):
        B = mesh.dNq if d else mesh.Nq[None]
        return np.einsum("eqj,ej->eq", np.broadcast_to(B, mesh.dNq.shape), f[mesh.conn])

    R = mesh.Rq[..., None]
    rq, a, zq, b = (
        at(r)[..., None],
        at(r, True)[..., None],
        at(z)[..., None],
        at(z, True)[..., None],
    )
    Ur, dUr = at(ur)[..., None], at(ur, True)[..., None]
    Ut, dUt = at(ut)[..., None], at(ut, True)[..., None]
    Uz, dUz = at(uz)[..., None], at(uz, True)[..., None]
    # components in (e_r(θ), e_θ(θ), e_z) of x and its derivatives
    X = np.stack(np.broadcast_arrays(rq + eps * Ur * cu, eps * Ut * su, zq + eps * Uz * cu))
    XR = np.stack(np.broadcast_arrays(a + eps * dUr * cu, eps * dUt * su, b + eps * dUz * cu))
    # ∂/∂θ of (X_r e_r + X_θ e_θ + X_z e_z): (∂X_r − X_θ, ∂X_θ + X_r, ∂X_z)
    dXr, dXt, dXz = eps * Ur * dcu, eps * Ut * dsu, eps * Uz * dcu
    XT = np.stack(np.broadcast_arrays(dXr - X[1], dXt + X[0], dXz))
    c11 = np.sum(XR * XR, axis=0)
    c22 = np.sum(XT * XT, axis=0) / R**2
    c12 = np.sum(XR * XT, axis=0) / R
    tr, det = c11 + c22, c11 * c22 - c12**2
    disc = np.sqrt(np.maximum(tr**2 / 4 - det, 0.0))
    l1, l2 = np.sqrt(tr / 2 + disc), np.sqrt(tr / 2 - disc)
    W = m.material.evaluate_raw(l1.ravel(), l2.ravel(), phi)[:, 0].reshape(l1.shape)
    w = mesh.wq[..., None] / n_theta  # dθ/(2π) = 1/n_theta
    elastic = np.sum(w * W * R)
    volume = np.sum(w * np.sum(X * np.cross(XR, XT, axis=0), axis=0)) * (2 * np.pi) / 3
    return elastic - pressure * volume / (2 * np.pi)


FORMULA = "2/9*(l1**3 + l2**3 + l3**3 - 3)"  # one-term Ogden, α = 3, written in l1, l2


@pytest.fixture(scope="module")
def formula_material():
    return dm.Material.from_expression(FORMULA)


@pytest.mark.parametrize("n", [0, 1, 2, 5])
@pytest.mark.parametrize("which", ["neo-hookean", "gent", "formula"])
def test_second_variation_against_finite_differences_of_the_3d_energy(n, which, formula_material):
    material, lam, P, phi = {
        "neo-hookean": (dm.neo_hookean(), 3.0, 0.1, 0.1),
        "gent": (dm.gent(20.0), 2.5, 0.3, 0.15),
        "formula": (formula_material, 2.0, 0.2, 0.1),
    }[which]
    m = dm.Membrane(lam, material=material, elements=6, order=5)
    eq = dm.solve_equilibrium(m, P, phi)
    assert eq.apex_height > 0.1  # an inflated state, so the pressure term matters
    g = m.gauss_state(eq.x, phi)
    rng = np.random.default_rng(n)
    for fam in families(n):
        lay = layout(m, n, fam)
        K, _ = harmonic_system(m, g, P, lay)
        q = rng.standard_normal(lay.n_dof)
        exact = q @ banded.matvec(K, lay.bandwidth, q)
        parity = "sin" if fam == "torsion" else "cos"
        # the θ-average of cos² nθ (and sin²) is ½ for n ≥ 1, 1 at n = 0
        factor = 1.0 if n == 0 else 0.5

        def second_difference(h, lay=lay, q=q, parity=parity):
            e = [energy_3d(m, eq.x, P, phi, lay, q, s * h, parity, 64) for s in (-1, 0, 1)]
            return (e[0] - 2 * e[1] + e[2]) / h**2

        # a random (rough) q strains the elements next to the centre most (∝ n u/R), so
        # the step is small; Richardson cancels the O(h²) error of the central
        # difference, and what remains, O(h⁴) and the rounding ~1e-16/h², is ~1e-9
        h = 5e-5 / np.sqrt(np.mean(q**2))
        fd = (4 * second_difference(h / 2) - second_difference(h)) / 3
        assert fd == pytest.approx(factor * exact, rel=1e-6), (n, fam)


# -- what the list claims: k per (n, kind), completeness -------------------------------


def test_k_counts_within_n_and_kind_so_flat_drum_modes_are_bessel_zeros():
    lam, phi = 3.0, 0.1
    s = mode_spectrum(dm.solve_equilibrium(dm.Membrane(lam), 0.0, phi), harmonics="0:3")
    ct = np.sqrt(1 - lam**-6 - phi**2 * lam**2)
    for n in range(4):
        for k in (1, 2):
            # the out-of-plane (n, k) is the drum mode c_t j_{n,k} (exact to ~1e-12)
            assert s.omega[s.select(n, k)] == pytest.approx(ct * jn_zeros(n, k)[-1], rel=1e-10)
    assert s.omega[s.select(0, 1, "torsional")] == pytest.approx(jn_zeros(1, 1)[0], rel=1e-10)
    assert s.kind[s.select(1, 1, "in")] != "out-of-plane"
    with pytest.raises(dm.InputError, match="not in the spectrum"):
        s.select(9, 1)


@pytest.mark.parametrize("harmonics", [3, [1, 3], "2:4"])
def test_complete_below_counts_the_harmonics_left_out(harmonics):
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    part = mode_spectrum(eq, harmonics=harmonics, count=4)
    whole = mode_spectrum(eq, harmonics="0:12", count=20)
    assert whole.complete_below > part.complete_below
    # every mode below the claimed level is in the partial list (same matrices: 1e-12;
    # the mode at the level itself may be the one left out, so strictly below it)
    below = whole.omega < part.complete_below * (1 - 1e-9)
    for w in whole.omega[below]:
        assert np.min(np.abs(part.omega - w)) <= 1e-10 * w


def test_a_state_that_lost_tension_claims_no_completeness():
    m = dm.Membrane(1.1, material=dm.gent(97.2))
    eq = dm.solve_equilibrium(m, 0.05, 0.62)  # the rim is in hoop compression here
    assert eq.tension_lost.any()
    s = mode_spectrum(eq, count=3)
    assert s.complete_below == 0.0 and "lost tension" in s.note
    assert s.to_dict()["note"] == s.note
    # and rightly so: a harmonic far beyond 8 is unstable (wrinkling), ω² < 0
    far = mode_spectrum(eq, harmonics=100, count=1)
    assert far.omega_squared[0] < 0 < s.omega_squared.min()
