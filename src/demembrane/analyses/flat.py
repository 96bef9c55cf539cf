"""The flat prestretched membrane under voltage: where it loses tension (paper §3).

At P = 0 the membrane stays flat, stretched equibiaxially to λ0, and the voltage only
thins it.  It loses tension, and with it all transverse stiffness, where the lowest
frequency of the flat state vanishes: 1 − λ0⁻⁶ − φ²λ0² = 0 for the neo-Hookean ideal
dielectric (docs/model.md, Exact solutions used as checks), found numerically for any
material as the zero of ω1²(φ) of the flat state.
"""

from __future__ import annotations

from ..errors import NumericalError
from ..membrane import Membrane
from ..solvers.eigen import lowest_eigenpairs


def is_prestretched(m: Membrane) -> bool:
    """Whether the ring is stretched (λ0 > 1): an unstretched flat membrane has no tension."""
    return m.prestretch > 1.0 + 1e-6


def flat_omega1_sq(m: Membrane, phi: float) -> float:
    """ω1² of the flat state at voltage φ (units μ/(ρA²))."""
    x = m.flat_state()
    _, K = m.residual_and_tangent(x, 0.0, phi)
    return float(lowest_eigenpairs(K, m.mass(), m.bandwidth, 1)[0][0])


def flat_critical_voltage(m: Membrane) -> float:
    """φ_flat, the voltage at which the flat membrane loses tension (0 when λ0 = 1).

    ω1²(φ²) of the flat state is linear for an ideal dielectric, so a secant step is
    exact; it is never evaluated at its root, where every transverse ω² is 0 (a
    degenerate cluster), but just short of it, and iterated for other materials.

    Raises `NumericalError` when ω1² does not change with the voltage or the secant
    leaves φ² > 0.
    """
    if not is_prestretched(m) or flat_omega1_sq(m, 0.0) <= 0.0:
        # an unstretched ring has no tension to lose: any voltage slackens it
        return 0.0
    a = 0.0
    b = 0.3 * (1 - m.prestretch**-6) / m.prestretch**2
    fa, fb = flat_omega1_sq(m, a), flat_omega1_sq(m, b**0.5)
    if fb == fa:
        raise NumericalError(
            f"the flat membrane at prestretch={m.prestretch:g} has no critical voltage "
            "(its lowest frequency does not change with the voltage)"
        )
    c = b - fb * (b - a) / (fb - fa)
    for _ in range(30):
        if not c > 0:
            raise NumericalError("the flat membrane has no critical voltage")
        d = c * (1 - 1e-3)
        a, fa, b, fb = b, fb, d, flat_omega1_sq(m, d**0.5)
        if fb == fa:
            break
        c_new = b - fb * (b - a) / (fb - fa)
        done = abs(c_new - c) < 1e-13 * c
        c = c_new
        if done:
            break
    return c**0.5
