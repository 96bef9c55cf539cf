"""An orbit carried smoothly in Ω is not thereby the orbit from rest (review of 5b07511).

Gent (Jm = 97.2), λ0 = 3, P = φdc = 0.1, mode 2, φac = 0.05: raising φac from rest at
Ω ≥ 9.05 the orbit jumps (a fold near φac ≈ 0.01) to another orbit than the one met at
Ω ≤ 9.045.  `PredictedOrbits` accepted an orbit that continues accepted orbits smoothly
without a check, so an Ω sweep from 9.03 carried the first orbit on past 9.05, `unique`
and `clear` True, with g of the wrong sign (−1.18e-3 at Ω = 9.07, against +1.40e-3 of the
orbit from rest, which a fresh test function finds there).  Now every orbit outside its
linear response's range is checked."""

import numpy as np
import pytest

from demembrane.analyses.stability_chart import _Test
from demembrane.materials import gent
from demembrane.membrane import MembraneSpec


@pytest.mark.slow
def test_a_swept_orbit_is_checked_where_the_orbit_from_rest_switches():
    m = MembraneSpec(3.0, gent(97.2), mesh="dynamics").build()

    def new_test_function():
        return _Test(m, 0.1, 0.1, mode=2, k=1, omega_min=8.5)

    fresh = new_test_function()
    g_rest = fresh(9.07, 0.05)  # the orbit from rest (checked by continuation from rest)
    swept = new_test_function()
    for w in np.arange(9.03, 9.0651, 0.005):
        swept(w, 0.05)
    g = swept(9.07, 0.05)
    # the same orbit gives the same g to ~1e-12 (orbits solved to 1e-10); the two
    # coexisting orbits' g differ by 2.6e-3 here: unflagged, the swept value must match
    assert not swept.clear or abs(g - g_rest) < 1e-8, (g, g_rest)
