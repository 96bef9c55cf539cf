"""Each material's stresses and moduli against finite differences of its energy."""

import numpy as np
import pytest

import demembrane as dm
from demembrane.errors import InputError

MATERIALS = {
    "neo-hookean": dm.neo_hookean(),
    "gent": dm.gent(50.0),
    "arruda-boyce": dm.arruda_boyce(3.0),
    "mooney-rivlin": dm.mooney_rivlin(0.3),
    "expression": dm.Material.from_expression(
        "(l1**2+l2**2+l1**-2*l2**-2-3)/2 + c*(l1**-2+l2**-2+l1**2*l2**2-3)", c=0.05
    ),
}

rng = np.random.default_rng(1)
L1 = rng.uniform(0.7, 3.5, 40)
L2 = rng.uniform(0.7, 3.5, 40)


@pytest.mark.parametrize("name", MATERIALS)
@pytest.mark.parametrize("phi", [0.0, 0.07])
def test_stresses_are_derivatives_of_energy(name, phi):
    mat = MATERIALS[name]
    h = 1e-6
    s = mat.evaluate(L1, L2, phi)
    d1 = (mat.energy(L1 + h, L2, phi) - mat.energy(L1 - h, L2, phi)) / (2 * h)
    d2 = (mat.energy(L1, L2 + h, phi) - mat.energy(L1, L2 - h, phi)) / (2 * h)
    # central differences: truncation ~h²·W''' ≈ 1e-12 plus round-off ~1e-16·W/h ≈ 1e-9
    np.testing.assert_allclose(s.s1, d1, rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(s.s2, d2, rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("name", MATERIALS)
@pytest.mark.parametrize("phi", [0.0, 0.07])
def test_moduli_are_derivatives_of_stresses(name, phi):
    mat = MATERIALS[name]
    h = 1e-6
    s = mat.evaluate(L1, L2, phi)
    p1 = mat.evaluate(L1 + h, L2, phi)
    m1 = mat.evaluate(L1 - h, L2, phi)
    p2 = mat.evaluate(L1, L2 + h, phi)
    m2 = mat.evaluate(L1, L2 - h, phi)
    np.testing.assert_allclose(s.c11, (p1.s1 - m1.s1) / (2 * h), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(s.c12, (p2.s1 - m2.s1) / (2 * h), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(s.c12, (p1.s2 - m1.s2) / (2 * h), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(s.c22, (p2.s2 - m2.s2) / (2 * h), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("name", MATERIALS)
def test_symmetry_and_stress_free_reference(name):
    mat = MATERIALS[name]
    np.testing.assert_allclose(mat.energy(L1, L2, 0.1), mat.energy(L2, L1, 0.1), rtol=1e-13)
    s1, s2 = mat.nominal_stresses(1.0, 1.0, 0.0)
    assert abs(s1) < 1e-14 and abs(s2) < 1e-14
    # small-strain modulus: every built-in is normalised to shear modulus μ = 1,
    # so equibiaxial stiffness ∂s1/∂λ1 at the reference state is 1 + 3 = 4 for NH.
    c11, _, _ = mat.moduli(1.0, 1.0, 0.0)
    assert c11 > 0


@pytest.mark.parametrize("name", ["gent", "arruda-boyce", "mooney-rivlin"])
def test_small_strain_shear_modulus_is_mu(name):
    """All models reduce to neo-Hookean at small strain: same c11 at λ = 1."""
    nh = dm.neo_hookean().moduli(1.0, 1.0, 0.0)
    np.testing.assert_allclose(MATERIALS[name].moduli(1.0, 1.0, 0.0), nh, rtol=1e-12)


def test_neo_hookean_closed_form():
    """Eqs (15)-(16) with D̃ = εẼλ1²λ2², i.e. s1 = λ1 − λ1⁻³λ2⁻² − φ²λ1λ2²."""
    phi = 0.1
    s1, s2 = dm.neo_hookean().nominal_stresses(L1, L2, phi)
    np.testing.assert_allclose(s1, L1 - L1**-3 * L2**-2 - phi**2 * L1 * L2**2, rtol=1e-13)
    np.testing.assert_allclose(s2, L2 - L2**-3 * L1**-2 - phi**2 * L2 * L1**2, rtol=1e-13)
    D = dm.neo_hookean().nominal_displacement(L1, L2, phi)
    np.testing.assert_allclose(D, phi * L1**2 * L2**2, rtol=1e-14)
    sig1, _ = dm.neo_hookean().true_stresses(L1, L2, phi)
    E = dm.Material.true_field(L1, L2, phi)
    np.testing.assert_allclose(sig1, L1**2 - L1**-2 * L2**-2 - E**2, rtol=1e-12)


def test_expression_reproduces_neo_hookean_to_round_off():
    user = dm.Material.from_expression("(l1**2 + l2**2 + l1**-2*l2**-2 - 3)/2")
    a = user.evaluate_raw(L1, L2, 0.13)
    b = dm.neo_hookean().evaluate_raw(L1, L2, 0.13)
    np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-14)  # round-off only
    np.testing.assert_allclose(
        user.nominal_displacement(L1, L2, 0.13),
        dm.neo_hookean().nominal_displacement(L1, L2, 0.13),
        rtol=1e-13,
    )


def test_expression_reproduces_gent():
    user = dm.Material.from_expression("-jm/2*log(1-(l1**2+l2**2+l1**-2*l2**-2-3)/jm)", jm=50.0)
    np.testing.assert_allclose(
        user.evaluate_raw(L1, L2, 0.05), dm.gent(50.0).evaluate_raw(L1, L2, 0.05), rtol=1e-11
    )


def test_expression_errors():
    with pytest.raises(InputError, match="unknown name .k."):
        dm.Material.from_expression("l1**2 + k*l2")
    with pytest.raises(InputError, match="symmetric"):
        dm.Material.from_expression("l1**2 + 2*l2**2")
    with pytest.raises(InputError, match="not a formula"):
        dm.Material.from_expression("l1**2 +* l2")


def test_material_by_name():
    assert dm.material_by_name("gent:jm=50").params == {"jm": 50.0}
    with pytest.raises(InputError, match="unknown material"):
        dm.material_by_name("rubber")
    with pytest.raises(InputError, match="takes parameters"):
        dm.material_by_name("gent:foo=1")
    with pytest.raises(InputError):
        dm.gent(-1.0)


def test_gent_lock_is_inadmissible():
    """Beyond the Gent limit I1 − 3 = Jm the energy is inf, not NaN passed on."""
    assert np.isinf(dm.gent(2.0).energy(3.0, 3.0, 0.0))


@pytest.mark.parametrize(
    "name, parameter",
    [("gent", "jm"), ("arruda-boyce", "stretch_limit"), ("mooney-rivlin", "alpha")],
)
def test_a_model_parameter_has_no_silent_default(name, parameter):
    # issue 16: one rule for a material name and a case file — a missing Gent lock,
    # locking stretch or Mooney–Rivlin ratio is an error, never a silent default
    with pytest.raises(dm.InputError, match=f"needs {parameter}"):
        dm.material_by_name(name)
    from click.testing import CliRunner

    from demembrane.cli import main

    res = CliRunner().invoke(main, ["equilibrium", "--material", name])
    assert res.exit_code == 2 and f"needs {parameter}" in res.output
    assert len(res.output.strip().splitlines()) == 1
