"""One Arnold tongue of the (Ω, φac) plane: the result, and its trace from a test function.

A tongue is the region where a Floquet test function g(Ω, φac) (`floquet`) is negative.
`trace_tongue` traces its boundary with the physics-free tracer of `solvers.tongue` and
returns a `Tongue`: mode n, order k, tip, the boundary as a closed polygon
(`solvers.polygon`) with the points where it is not resolved flagged, and notes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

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
    on the boundary (0 without damping).  notes : how the traces ended.  unresolved :
    (φac_lo, φac_hi), the band above the level the tongue was traced from where it could
    not be traced from φac_max (`resolved_at`), or None.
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
    unresolved: tuple | None = None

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

    def resolved_at(self, ac: float) -> bool:
        """False where φac lies in the band `unresolved` above the level the tongue was
        traced from: there the polygon says nothing (it ends below)."""
        return self.unresolved is None or not self.unresolved[0] < ac <= self.unresolved[1]

    def width_at(self, ac: float) -> tuple[float, float] | None:
        """(Ω_left, Ω_right) where the level φac cuts the boundary (None if it does not)."""
        cuts = [c for c, _ in self.cuts_at(ac)]
        if len(cuts) < 2:
            return None
        return float(min(cuts)), float(max(cuts))

    def uncertain_ranges(self) -> list:
        """[(φac_lo, φac_hi)]: the levels spanned by each run of segments that touch an
        uncertain point (the boundary not resolved there), and the band `unresolved`."""
        runs = polygon.uncertain_ranges(self.boundary, self.uncertain)
        return runs + ([] if self.unresolved is None else [tuple(self.unresolved)])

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
            "unresolved_ac": None if self.unresolved is None else list(self.unresolved),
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
    `evaluations`, and `not_unique` and `unfollowed`: the (Ω, φac) where another harmonic
    orbit coexists with the one from rest, or the orbit from rest could not be followed
    (`tongue_orbits.PredictedOrbits`), which the notes then name.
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
    notes = list(trace.notes)
    for name, what in (
        ("not_unique", "another harmonic orbit coexists with the one from rest (which is taken)"),
        ("unfollowed", "the orbit from rest could not be followed to the orbit found"),
    ):
        if getattr(g, name, None):
            w = np.array(getattr(g, name))[:, 0]
            notes.append(
                f"{what} at {len(w)} evaluations of g near Ω = {w.min():.5g}, {w.max():.5g}; "
                "a boundary point whose last evaluation was one of them is flagged"
            )
    return Tongue(
        mode,
        k,
        tip,
        "period doubling" if k % 2 else "fold",
        trace.boundary,
        trace.threshold,
        notes,
        trace.evaluations,
        trace.elapsed_s,
        trace.uncertain,
        trace.unresolved,
    )
