"""One Arnold tongue of the (Ω, φac) plane: the result, and its trace from a test function.

A tongue is the region where a Floquet test function g(Ω, φac) (`floquet`) is negative.
`trace_tongue` traces its boundary with the physics-free tracer of `solvers.tongue` and
returns a `Tongue`: mode n, order k, tip, the boundary as a closed polygon
(`solvers.polygon`) with the points where it is not resolved flagged, and notes.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from ..errors import NumericalError
from ..solvers import polygon
from ..solvers.tongue import MIN_WIDTH, SEARCH_WIDTH, Wording, trace_tongue_boundary

#: The words of a tongue's notes (`solvers.tongue.Wording`): what its test function is.
WORDING = Wording(
    level="φac",
    failed="no harmonic orbit followed",
    ambiguous="the pair of multipliers is ambiguous (mixed with another mode's)",
    lifted="with damping its threshold is not known",
    unresolved="uncertain, dotted in the figure",
)


def predicted_orbit(history, omega: float, a: float):
    """The harmonic orbit's state y at (Ω, φac) extrapolated from `history`, the last
    orbits found as [(Ω, φac, y)], most recent last: affine in (Ω, φac) through the last
    three where they span the plane, else linear along the last step.  None with fewer
    than two orbits, or where it would extrapolate beyond `MAX_EXTRAPOLATION` steps: the
    caller then starts from the last orbit."""
    if len(history) < 2:
        return None
    w1, a1, y1 = history[-1]
    steps = [(np.array([w - w1, b - a1]), y - y1) for w, b, y in history[-3:-1]][::-1]
    d, p = np.array([s for s, _ in steps]), np.array([omega - w1, a - a1])
    scale = np.abs(np.vstack([d, p])).max(axis=0)
    scale[scale == 0] = 1.0
    d, p = d / scale, p / scale
    norms = np.linalg.norm(d, axis=1)
    if len(steps) == 2 and abs(np.linalg.det(d)) > 0.1 * norms.prod():
        c = np.linalg.solve(d.T, p)
    elif norms[0] > 0:
        c, steps = np.array([p @ d[0] / norms[0] ** 2]), steps[:1]
    else:
        return None
    if np.abs(c).max() > MAX_EXTRAPOLATION:
        return None
    return y1 + sum(ci * dy for ci, (_, dy) in zip(c, steps))


#: How far (in multiples of the spacing of the orbits it uses) `predicted_orbit` may
#: extrapolate.
MAX_EXTRAPOLATION = 4.0


#: ‖Φ(y) − y‖/(1 + ‖y‖) of an orbit found (as `shooting.shoot`'s default tolerance).
ORBIT_TOL = 1e-10
#: The most chord steps with one factorised matrix before it is refreshed.
CHORD_STEPS = 6
#: How often the chord matrix may be refreshed (a monodromy at the current iterate: one
#: Newton step) before Newton (`shooting.shoot`) takes over.
REFRESHES = 2


class PredictedOrbits:
    """Mix-in for a Floquet test function (`floquet.MembraneFloquetTest`): cheaper orbits
    along a traced boundary, the same to the shooting tolerance.

    Each orbit starts from `predicted_orbit` of the last three found (or the last one,
    where that does not extrapolate), and is corrected by chord steps: Newton's steps
    with the matrix M − I of the last orbit's monodromy M (factorised once), each costing
    one period map without its tangent vectors.  The monodromy at the orbit found — the
    one tangent pass an evaluation needs, for its multipliers — is then the only one
    computed, and the orbit meets `shooting.shoot`'s test ‖Φ(y) − y‖ ≤ `ORBIT_TOL`·(1 +
    ‖y‖) there.  Where the chord steps stall (they contract less than twofold, or
    `CHORD_STEPS` are not enough) the matrix is refreshed: the monodromy at the last
    iterate makes one Newton step and the chord steps go on with it, at most
    `REFRESHES` times (a refresh costs one tangent pass, where Newton takes one per
    step).  Past that Newton (`shooting.shoot`) goes on from the last iterate; for the
    first orbit, or where Newton fails, the test's own start (the last orbit, else the
    ramp in φac) is taken.
    """

    def orbit(self, omega, a):
        from .krylov import LinearMap, Monodromy, dense_monodromy
        from .shooting import shoot

        history = getattr(self, "history", [])
        guess = predicted_orbit(history, omega, a)
        solve = getattr(self, "chord", None)
        if guess is None:
            guess = self.y
        if not history:  # the first orbit: chord steps with the linear map, from rest
            solve = functools.partial(LinearMap(self.pm, omega).solve, sigma=1.0)
        found = None
        if solve is not None:
            try:
                found = self._chord(omega, a, guess, solve)
                found = found if len(found) == 2 else shoot(self.pm, omega, a, found[0])[:2]
            except NumericalError:
                found = None
        if found is None:
            found = super().orbit(omega, a)
        y, mon = found
        if isinstance(mon, Monodromy) and getattr(self, "dense_multipliers", True):
            # matrix-free shooting (above 60 unknowns) returns products only; the test
            # forms the whole monodromy for its multipliers anyway: formed once here, it
            # also factorises for the next orbit's chord steps (else every later orbit
            # fell back to Newton–Krylov)
            mon = dense_monodromy(mon)
        self.y, self.a = y, a
        self.history = [*history[-2:], (float(omega), float(a), y)]
        self.chord = _factor(mon)
        return y, mon

    def _chord(self, omega, a, y, solve):
        """(y, monodromy) of the orbit by chord steps y ← y − solve(Φ(y) − y) from y,
        `solve` refreshed with the monodromy at the last iterate where they stall
        (`REFRESHES`); (y,) of the last iterate where that is not enough."""
        for refresh in range(REFRESHES + 1):
            last = np.inf
            for _ in range(CHORD_STEPS):
                g = self.pm(y, omega, a, tangent=False)[0] - y
                res = _residual(g, y)
                if not res < 0.5 * last:
                    break
                if res <= ORBIT_TOL:
                    return (y, self.pm(y, omega, a)[1])
                y, last = y - solve(g), res
            if refresh == REFRESHES:
                break
            yT, mon = self.pm(y, omega, a)  # a fresh matrix: one Newton step
            if _residual(yT - y, y) <= ORBIT_TOL:
                return (y, mon)
            solve = _factor(mon)
            y = y - solve(yT - y)
        return (y,)


def _residual(g, y) -> float:
    """‖Φ(y) − y‖/(1 + ‖y‖), as `shooting.shoot` measures it."""
    return float(np.linalg.norm(g)) / (1.0 + float(np.linalg.norm(y)))


def _factor(mon):
    """r ↦ (M − I)⁻¹r by the LU factors of M − I, for the chord steps; None where M is not
    a dense matrix."""
    if not isinstance(mon, np.ndarray):
        return None
    from scipy.linalg import lu_factor, lu_solve

    return functools.partial(lu_solve, lu_factor(mon - np.eye(len(mon))))


@dataclass(frozen=True, eq=False)
class Tongue:
    """One Arnold tongue: mode n, order k, the tip Ω (AC frequency) and its boundary.

    boundary : (m, 2) points (Ω, φac) around the region, in order, closed at the top by
    φac = φac_max (and at the tip by (tip, 0) when the tongue reaches φac = 0).
    uncertain : (m,) bool, True where the boundary is not resolved: a point where the
    test function's pair is ambiguous (`MembraneFloquetTest.clear`), or a place holder on
    the chord across a stretch where no boundary point could be solved.  The segments
    next to an uncertain point (the closing one from the last point to the first
    included) are not a computed boundary.
    kind : 'period doubling' (odd k) or 'fold' (+1, even k).  threshold : the lowest φac
    on the boundary (0 without damping).  notes : how the traces ended.
    """

    mode: int
    k: int
    tip: float
    kind: str
    boundary: np.ndarray = field(repr=False)
    threshold: float | None = None
    notes: list = field(default_factory=list)
    evaluations: int = 0
    elapsed_s: float = 0.0
    uncertain: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self):
        u = self.uncertain
        u = np.zeros(len(self.boundary), bool) if u is None else np.asarray(u, bool)
        if u.shape != (len(self.boundary),):
            raise ValueError("uncertain needs one flag per boundary point")
        object.__setattr__(self, "uncertain", u)

    @property
    def found(self) -> bool:
        return self.boundary.shape[0] >= 3

    def contains(self, omega: float, ac: float) -> bool:
        if not self.found:
            return False
        from matplotlib.path import Path

        return bool(Path(self.boundary).contains_point((omega, ac)))

    def segments(self) -> list:
        """(i, j) index pairs of the boundary's segments, the closing one included."""
        return polygon.segments(len(self.boundary))

    def cuts_at(self, ac: float) -> list:
        """[(Ω, uncertain)] where the level φac cuts the boundary, by linear interpolation
        between boundary points, in Ω order; uncertain if the cut segment touches an
        uncertain point."""
        if not self.found:
            return []
        return polygon.cuts_at(self.boundary, self.uncertain, ac)

    def width_at(self, ac: float) -> tuple[float, float] | None:
        """(Ω_left, Ω_right) where the level φac cuts the boundary (None if it does not)."""
        cuts = [c for c, _ in self.cuts_at(ac)]
        if len(cuts) < 2:
            return None
        return float(min(cuts)), float(max(cuts))

    def uncertain_ranges(self) -> list:
        """[(φac_lo, φac_hi)]: the levels spanned by each run of segments that touch an
        uncertain point (the boundary not resolved there)."""
        return polygon.uncertain_ranges(self.boundary, self.uncertain)

    def to_dict(self) -> dict:
        return {
            "mode": self.mode,
            "k": self.k,
            "tip": self.tip,
            "kind": self.kind,
            "threshold": self.threshold,
            "boundary": self.boundary.tolist(),
            "uncertain": self.uncertain.tolist(),
            "uncertain_ac_ranges": [list(r) for r in self.uncertain_ranges()],
            "notes": self.notes,
            "evaluations": self.evaluations,
            "elapsed_s": self.elapsed_s,
        }


def trace_tongue(
    g,
    tip: float,
    lo: float,
    hi: float,
    ac_max: float,
    *,
    mode: int = 0,
    k: int = 1,
    width: float = SEARCH_WIDTH,
    max_points: int = 40,
    min_width: float = MIN_WIDTH,
    power: int = 1,
    damped: bool = False,
    center: float | None = None,
) -> Tongue:
    """The `Tongue` (mode, k) of test function g(Ω, φac) (negative inside) from `tip`.

    Traced by `solvers.tongue.trace_tongue_boundary` in lo ≤ Ω ≤ hi, up to φac = `ac_max`,
    searched at φac_max within ±`width`·tip of `center` (default the tip; the single-mode
    reduction predicts the lean).  A tongue narrower than `min_width`·tip at φac_max is
    drawn from its top points by the small-amplitude laws, untraced: width ∝ h^k with the
    modulation h ∝ φac^`power` (1, or 2 when Φdc = 0), centre shift ∝ φac² (the mean of Φ²
    and the orbit's mean both grow as φac²); with `damped` its threshold is unknown, and
    only its top tenth is drawn.  g may carry `clear` (`MembraneFloquetTest.clear`) and
    `evaluations`.
    """
    trace = trace_tongue_boundary(
        g,
        tip,
        lo,
        hi,
        ac_max,
        width=width,
        max_points=max_points,
        min_width=min_width,
        width_exponent=k * power,
        lifted=damped,
        center=center,
        wording=WORDING,
    )
    return Tongue(
        mode,
        k,
        tip,
        "period doubling" if k % 2 else "fold",
        trace.boundary,
        trace.threshold,
        trace.notes,
        trace.evaluations,
        trace.elapsed_s,
        trace.uncertain,
    )
