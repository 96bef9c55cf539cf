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


#: The two points of each secant step, short of the root c of ω1²(φ²) by these fractions
#: of c: far enough apart that the secant's slope is not rounding noise (two points a
#: hair apart made it so, and the iteration never settled), near enough that its bias for
#: a curved ω1²(φ²) is O(1e-6) of c times c·f''/f' (none for an ideal dielectric).
SHORT = (1e-3, 2e-3)
#: The iteration stops when a secant step moves c by less than this fraction of c.
SETTLED = 1e-11


def flat_critical_voltage(m: Membrane) -> float:
    """φ_flat, the voltage at which the flat membrane loses tension (0 when λ0 = 1).

    ω1²(φ²) of the flat state is linear for an ideal dielectric, so a secant step is
    exact; it is never evaluated at its root, where every transverse ω² is 0 (a
    degenerate cluster), but just short of it (`SHORT`), and iterated for other
    materials until settled (`SETTLED`).

    Raises `NumericalError` when ω1² does not change with the voltage or the secant
    leaves φ² > 0.
    """
    f0 = flat_omega1_sq(m, 0.0) if is_prestretched(m) else 0.0
    if f0 <= 0.0:
        # an unstretched ring has no tension to lose: any voltage slackens it
        return 0.0
    b = 0.3 * (1 - m.prestretch**-6) / m.prestretch**2
    c = _secant_root(m, (0.0, f0), (b, flat_omega1_sq(m, b**0.5)))
    for _ in range(30):
        near = [c * (1 - f) for f in SHORT]
        c_new = _secant_root(m, *((d, flat_omega1_sq(m, d**0.5)) for d in near))
        done = abs(c_new - c) < SETTLED * c
        c = c_new
        if done:
            break
    return c**0.5


def _secant_root(m: Membrane, a, b) -> float:
    """The root in φ² of the secant through (φ², ω1²) points a and b, checked: ω1² must
    change between them and the root lie at φ² > 0."""
    (sa, fa), (sb, fb) = a, b
    if fb == fa:
        raise NumericalError(
            f"the flat membrane at prestretch={m.prestretch:g} has no critical voltage "
            "(its lowest frequency does not change with the voltage)"
        )
    c = sb - fb * (sb - sa) / (fb - fa)
    if not c > 0:
        raise NumericalError("the flat membrane has no critical voltage")
    return c
