"""A formula material must have a stable, stress-free reference state with modulus ≈ 1 (in μ).

Review finding on issue 13: ``0*I1``, ``-(I1-3)`` and ``1e-300*(I1-3)`` were accepted and failed
only later ("try a finer mesh", RuntimeWarnings).
"""

from __future__ import annotations

import pytest

import demembrane as dm
from demembrane.errors import InputError


@pytest.mark.parametrize(
    "expression, params, phrase",
    [
        ("0*I1", {}, "not positive definite"),
        ("-(I1-3)", {}, "not positive definite"),
        ("x*(I1-3)/2", {"x": -1.0}, "not positive definite"),
        ("x*(I1-3)/2", {"x": 0.0}, "not positive definite"),
        ("1e-300*(I1-3)", {}, "shear modulus"),
        ("1e300*(I1-3)", {}, "shear modulus"),
        ("2000*(I1-3)", {}, "shear modulus"),
        ("(I1-3)/2 + (l1+l2)", {}, "stress-free"),
        ("(I1-3)/2 - 0.1*(l1+l2)", {}, "stress-free"),
    ],
)
def test_reference_state_without_stiffness_or_with_stress_is_refused(expression, params, phrase):
    with pytest.raises(InputError, match=phrase) as exc:
        dm.Material.from_expression(expression, **params)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize(
    "expression, params",
    [
        ("(I1-3)/2", {}),  # neo-Hookean: modulus exactly 1
        ("-jm/2*log(1-(I1-3)/jm)", {"jm": 3.0}),  # Gent: same small-strain modulus
        ("(1-a)/2*(I1-3) + a/2*(I2-3)", {"a": 0.3}),  # Mooney–Rivlin
        ("x*(I1-3)/2", {"x": 5.0}),  # a modulus of 5 μ is within the accepted factor
    ],
)
def test_formulas_with_a_sound_reference_are_accepted(expression, params):
    mat = dm.Material.from_expression(expression, **params)
    s = mat.evaluate(1.0, 1.0, 0.0)
    # (c11 + c12)/6 is the small-strain shear modulus of an isotropic incompressible sheet
    assert (s.c11 + s.c12) / 6 == pytest.approx(params.get("x", 1.0), rel=1e-12)
