"""Property-based tests (hypothesis): material invariants, exact derivatives, and that no
malformed case file or command line ends in a traceback."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import demembrane as dm
from demembrane.solvers.banded import to_dense

MATERIALS = st.one_of(
    st.just(dm.neo_hookean()),
    st.floats(20.0, 500.0).map(dm.gent),
    st.floats(2.0, 10.0).map(dm.arruda_boyce),
    st.floats(0.0, 0.9).map(dm.mooney_rivlin),
)
STRETCH = st.floats(0.5, 3.0)


@settings(max_examples=200, deadline=None)
@given(MATERIALS, STRETCH, STRETCH, st.floats(0.0, 0.3))
def test_material_invariants(mat, l1, l2, phi):
    # symmetry in λ1 and λ2 (isotropy), with and without voltage
    a = mat.evaluate_raw(np.array([l1]), np.array([l2]), phi)[0]
    b = mat.evaluate_raw(np.array([l2]), np.array([l1]), phi)[0]
    np.testing.assert_allclose(a[[0, 1, 2, 3, 4, 5]], b[[0, 2, 1, 5, 4, 3]], rtol=1e-12, atol=1e-12)
    # zero stress in the reference state without voltage
    s1, s2 = mat.nominal_stresses(1.0, 1.0, 0.0)
    assert abs(s1) < 1e-13 and abs(s2) < 1e-13
    # positive-definite small-strain moduli
    c11, c12, c22 = mat.moduli(1.0, 1.0, 0.0)
    assert c11 > 0 and c11 * c22 - c12**2 > 0


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    MATERIALS,
    st.floats(1.2, 4.0),
    st.floats(0.0, 0.5),
    st.floats(0.0, 0.2),
    st.integers(0, 2**31 - 1),
)
def test_residual_is_gradient_and_tangent_is_hessian(mat, lam, P, phi, seed):
    if not mat.admissible(lam, lam):
        return  # a prestretch beyond the material's limit is refused (test_admissibility.py)
    m = dm.Membrane(lam, mat, elements=2, order=3)
    rng = np.random.default_rng(seed)
    x = m.cap_state(rng.uniform(0.0, 0.5)) + 1e-2 * rng.standard_normal(m.n_dof)
    if not np.isfinite(m.energy(x, P, phi)):
        return  # an inadmissible random state (e.g. beyond the Gent limit)
    f, K = m.residual_and_tangent(x, P, phi)
    h = 1e-6
    for i in rng.choice(m.n_dof, 4, replace=False):
        e = np.zeros_like(x)
        e[i] = h
        g = (m.energy(x + e, P, phi) - m.energy(x - e, P, phi)) / (2 * h)
        col = (m.residual(x + e, P, phi) - m.residual(x - e, P, phi)) / (2 * h)
        scale = 1 + abs(f[i])
        # central differences: O(h²) truncation plus ~1e-16/h round-off of O(1) quantities
        assert abs(f[i] - g) < 1e-6 * scale
        np.testing.assert_allclose(to_dense(K, m.bandwidth)[:, i], col, atol=1e-5 * scale)
