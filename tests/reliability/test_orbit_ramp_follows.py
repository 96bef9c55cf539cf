"""The continuation from rest that checks a tongue's orbits (`PredictedOrbits._ramp`) must
follow the orbit from rest where a plain continuation does (second review of the orbit
check, 71ce611).

Gent (Jm = 97.2), λ0 = 2, P = φdc = 0.1, the mode-2 principal tongue (tip 8.224), a point
of its traced left boundary: Ω = 8.094375, φac = 0.067297.  Newton in 48 equal steps of
φac from rest follows the orbit there without a failure (and g of it is 0 to 1e-14: the
boundary point is right).  The ramp's parabola rejects its converged orbit at φac =
0.0652 (correction above half the step, no other orbit: the chord steps land on the same
one), takes that for a fold at the smallest step (1/64 of φac), 'jumps' onto the same
orbit, restarts with the largest step from a constant prediction and fails: None, 'the
orbit from rest could not be followed', the evaluation not clear.  In the chart (workers
= 1) that evaluation was the corrector's first at this boundary point, so the note names
it and says the point is flagged; the next evaluation lay 2.7e-4 away in φac (relative:
beyond `NEARBY`) and passed a fresh check, so the point is not flagged, and the note is
false."""

import numpy as np
import pytest

from demembrane.analyses.stability_chart import _Test
from demembrane.materials import gent
from demembrane.membrane import MembraneSpec

from ._orbits import orbit_from_rest

OMEGA, AC = 8.094375184856647, 0.06729727754869984


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the ramp gives up where a plain continuation follows")
def test_the_ramp_follows_the_orbit_a_plain_continuation_follows():
    m = MembraneSpec(2.0, gent(97.2), mesh="dynamics").build()
    t = _Test(m, 0.1, 0.1, mode=2, k=1, omega_min=7.0)
    y = orbit_from_rest(t.pm, OMEGA, AC, 48)  # NumericalError where it is not followed
    ramp = t._ramp(OMEGA, AC)
    assert ramp is not None
    # the same orbit to far below the distance between coexisting ones (`SAME_ORBIT`)
    assert np.linalg.norm(ramp - y) <= 1e-6 * (1 + np.linalg.norm(y))
