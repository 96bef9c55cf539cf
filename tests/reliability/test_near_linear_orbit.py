"""An orbit near its linear response is not thereby the orbit from rest (second review of
the orbit check, 71ce611).

Arruda–Boyce (λm = 4), λ0 = 3, P = φdc = 0.1, the mode-2 principal tongue (tip 10.05), a
point of its traced left boundary: Ω = 9.917373, φac = 0.041757, unflagged.  The test
function's orbit there lies 0.18 of ‖y_lin − y_s‖ from its linear response (below
`LINEAR_SHARE` = 0.5), so it is taken as the orbit from rest without a check, and g = 0.
Newton in 48 or 192 equal steps of φac from rest (steps of even size: the largest ratio of
consecutive ones 1.26 in 96, no fold) and `_ramp` itself reach another orbit, 2.65 of it
from the linear response, with g = +3.14e-4: the boundary point is wrong, unflagged."""

import pytest

from demembrane.analyses.floquet import MembraneFloquetTest
from demembrane.analyses.stability_chart import _Test
from demembrane.materials import arruda_boyce
from demembrane.membrane import MembraneSpec

from ._orbits import orbit_from_rest

OMEGA, AC = 9.91737313875254, 0.04175728341621076


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="a near-linear coexisting orbit is accepted unchecked")
def test_a_near_linear_orbit_is_checked_where_the_orbit_from_rest_is_another():
    m = MembraneSpec(3.0, arruda_boyce(4.0), mesh="dynamics").build()
    t = _Test(m, 0.1, 0.1, mode=2, k=1, omega_min=8.0)
    g = t(OMEGA, AC)
    rest = MembraneFloquetTest(m, 0.1, 0.1, mode=2, k=1, omega_min=8.0)
    rest.y = orbit_from_rest(rest.pm, OMEGA, AC, 48)
    g_rest = rest(OMEGA, AC)
    # the same orbit gives the same g to ~1e-12 (orbits solved to 1e-10); the two
    # coexisting orbits' g differ by 3.1e-4 here: unflagged, the values must match
    assert not t.clear or abs(g - g_rest) < 1e-8, (g, g_rest)
