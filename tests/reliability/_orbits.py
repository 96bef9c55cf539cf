"""The harmonic orbit reached from rest, as the tongue-orbit tests define it: φac raised
from 0 at fixed Ω by Newton (`shooting.shoot`) in equal steps, each from the last orbit."""

import numpy as np

from demembrane.analyses.shooting import shoot


def orbit_from_rest(pm, omega, ac, steps):
    """The orbit y at (Ω, φac) of period map `pm` after `steps` equal steps of φac from
    rest (NumericalError where a step is not followed)."""
    y = pm.static_state()
    for b in np.linspace(0.0, ac, steps + 1)[1:]:
        y = shoot(pm, omega, b, y)[0]
    return y
