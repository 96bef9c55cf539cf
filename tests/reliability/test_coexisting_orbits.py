"""Where more than one harmonic orbit coexists, a tongue's boundary must be that of the
orbit reached from rest, or flagged (issue 17's review: Gent, Jm = 97.2, λ0 = 3,
P = φdc = 0.1, the mode-2 principal tongue near the primary resonance of mode 5, ω5 =
9.04).  Before `tongue_orbits` checked its orbits, four points of the traced right
boundary at φac = 0.040–0.049 were those of another orbit: there g of the orbit from rest
was −4.7e-4…−1.4e-3, not 0, and nothing was flagged."""

import numpy as np
import pytest

from demembrane.analyses.floquet import MembraneFloquetTest
from demembrane.analyses.shooting import shoot
from demembrane.analyses.stability_chart import _Test, stability_chart
from demembrane.analyses.tongue_orbits import linear_response
from demembrane.materials import gent
from demembrane.membrane import MembraneSpec

from ._orbits import orbit_from_rest

P = PHI = 0.1
TOP = 0.05


def g_from_rest(m, omega, ac, steps=16):
    """g of the orbit raised from rest in φac at fixed Ω, by Newton in `steps` steps."""
    g = MembraneFloquetTest(m, P, PHI, mode=2, k=1, omega_min=0.9 * omega)
    g.y = orbit_from_rest(g.pm, omega, ac, steps)
    return g(omega, ac)


@pytest.mark.slow
def test_each_unflagged_boundary_point_is_one_of_the_orbit_from_rest():
    spec = MembraneSpec(3.0, gent(97.2), mesh="dynamics")
    chart = stability_chart(spec, P, PHI, (0.5, 12.0), TOP, modes=2, orders=(1,), workers=1)
    (t,) = [t for t in chart.tongues if t.mode == 2]
    assert any("another harmonic orbit coexists" in n for n in t.notes)
    m = spec.build()
    checked = 0
    for (omega, ac), uncertain in zip(t.boundary, t.uncertain):
        # the upper half, where the orbits are far from linear (the wrong points were at
        # φac = 0.040–0.049); below, each is near its linear response, which is unique
        if uncertain or not 0.5 * TOP < ac < TOP:
            continue
        # on the boundary g ≈ 0: its points are solved to 1e-10·tip in Ω, where g changes
        # by ~1e-8; the other orbit's g was ≥ 4.7e-4 in size
        assert abs(g_from_rest(m, omega, ac)) < 1e-6, (omega, ac)
        checked += 1
    assert checked >= 10  # most of the upper half is resolved


def test_the_linear_response_is_the_small_amplitude_orbit():
    m = MembraneSpec(3.0, mesh="dynamics").build()
    g = _Test(m, P, PHI, mode=1, k=1, omega_min=4.0)
    ys = g.pm.static_state()
    for ac in (1e-4, 1e-3):
        y = shoot(g.pm, 4.5, ac, ys)[0]
        lin = linear_response(g.pm, 4.5, ac)
        # the nonlinear part is second order: ∝ φac/(2φdc) of the linear one (Φ² holds
        # 2φdcφac sin Ωt and φac² sin² Ωt), 5e-4 and 5e-3 here, up to the factor of the
        # structural nonlinearity
        assert np.linalg.norm(y - lin) <= 2 * ac / (2 * PHI) * np.linalg.norm(lin - ys)
        # and the test takes it as the orbit from rest without a continuation
        g.history, g.accepted, g.y = [], [], ys
        g(4.5, ac)
        assert g.unique and getattr(g, "checked", 0) == 0
