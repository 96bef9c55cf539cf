"""Past a stall of a tongue's boundary trace: the boundary solved at fixed levels.  No physics.

Where the trace of the boundary g(u, v) = 0 stalls (`solvers.curve.trace_curve` cannot
follow g: it fails, or it is ambiguous there), the boundary is solved at levels v beyond
the stall, every `FILL_STEP`·top, by `root_near` in u from the linear prediction through
the last points (after three misses on the way down, once more from the interior found at
that level) until a level is clear.  The stretch between the last unresolved level and the
first clear one is then bisected twice, the solved stretch refined until its chords miss
the boundary by at most `CHORD_TOL`·tip, and the trace goes on from the first clear
solution.  A level where no clear root is found lies on the chord between its neighbours,
flagged.  `bridge` is called by the tracer of `solvers.tongue`, whose state it reads.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .curve import root_near

#: Spacing, relative to the top level, of the levels at which a boundary is solved at fixed
#: v past a stall of its trace: about the trace's own step, so that the filled stretch has
#: the chord error of a traced one.
FILL_STEP = 0.05
#: Between two such levels solved, the midpoint is solved too, and the interval halved
#: while the chord misses it by more than this fraction of the tip u.
CHORD_TOL = 1e-5

#: Why a level is not resolved, where g itself gave no reason.
NOT_EVALUATED = "g could not be evaluated"
NO_SIGN_CHANGE = "g has no sign change near the prediction"


@dataclass
class _Fill:
    """The levels solved past one stall, on one side of the tongue.

    tracer : the tongue tracer (its g, tip, top, floor, scale, failures and search).
    side : −1 for the left boundary, +1 for the right (g < 0 towards the interior).
    ref : v → u of the known boundary points (the trace's last three, then each root),
        for the predictions.
    levels : v → (u or None, clear) of each level solved.
    why : v → why the level is not resolved.
    """

    tracer: object
    side: int
    ref: dict
    levels: dict = field(default_factory=dict)
    why: dict = field(default_factory=dict)

    def predict(self, lv):
        """u at level lv, interpolated or extrapolated linearly from the known points."""
        ref = self.ref
        vs = sorted(ref)
        if len(vs) == 1:
            return ref[vs[0]]
        if vs[0] <= lv <= vs[-1]:
            return float(np.interp(lv, vs, [ref[v] for v in vs]))
        a, b = (vs[0], vs[1]) if lv < vs[0] else (vs[-2], vs[-1])
        return ref[b] + (lv - b) * (ref[b] - ref[a]) / (b - a)

    def attempt(self, lv, u=None):
        """Solve at v = lv (or take the root u found there); True if clear."""
        tr = self.tracer
        failures = tr.failures + (ValueError,)
        raised = []

        def f(w):
            try:
                return tr.g(w, lv)
            except failures:
                raised.append(True)
                raise

        if u is None:
            u = root_near(
                f,
                self.predict(lv),
                1e-3 * tr.scale[0],
                -self.side,
                doublings=6,
                xtol=1e-9 * tr.tip,
                failures=failures,
            )
        ok = u is not None and tr.clear()
        self.levels[lv] = (u, ok)
        if not ok:
            self.why[lv] = (
                tr.wording.ambiguous
                if u is not None
                else NOT_EVALUATED
                if raised
                else NO_SIGN_CHANGE
            )
        if u is not None:
            self.ref[lv] = u
        return ok

    def from_interior(self, lv):
        """Solve at v = lv from the interior found at that level (the predictions may be
        off); True if clear."""
        tr = self.tracer
        try:
            r = tr.interior(lv)
            u = tr.root(self.side, r.x, lv, r.fun) if r.fun < 0 else None
            if u is not None and self.attempt(lv, u):
                return True
        except (*tr.failures, ValueError):
            pass
        return False

    def walk(self, start, unresolved, heading):
        """Solve level after level from `start` (the stall; `unresolved` if its point was
        not clear) in the direction `heading` of v until one is clear; then narrow the
        unresolved stretch before it.  Returns the clear level, or None."""
        tr = self.tracer
        dv = FILL_STEP * tr.top
        if heading < 0:
            beyond = lambda v: v > tr.floor  # noqa: E731
        else:
            beyond = lambda v: v < tr.top  # noqa: E731
        resume, upper = None, (start if unresolved else None)  # upper: the last unresolved
        lv, misses = start + heading * dv, 0
        while beyond(lv):
            if self.attempt(lv):
                resume = lv
                break
            misses += 1
            if misses == 3 and heading < 0 and lv > 0.2 * tr.top and self.from_interior(lv):
                resume = lv
                break
            upper, lv = lv, lv + heading * dv
        if resume is not None and upper is not None:
            self.narrow(resume, upper)
        return resume

    def narrow(self, lower, upper):
        """Bisect twice between the clear level `lower` and the unresolved `upper`."""
        for _ in range(2):
            mid = 0.5 * (lower + upper)
            if self.attempt(mid):
                lower = mid
            else:
                upper = mid

    def refine(self, a, b, depth=2):
        """Halve [a, b] (clear levels) while the chord misses the boundary's midpoint."""
        ref, tip = self.ref, self.tracer.tip
        mid = 0.5 * (a + b)
        chord = ref[a] + (mid - a) * (ref[b] - ref[a]) / (b - a)
        if self.attempt(mid) and abs(ref[mid] - chord) > CHORD_TOL * tip and depth > 1:
            self.refine(a, mid, depth - 1)
            self.refine(mid, b, depth - 1)

    def points(self, resume, heading):
        """The levels solved, but the resume level, in the order of the trace: (points
        (u, v), flags).  A level with no root lies on the chord between its positioned
        neighbours (nothing lies past the last positioned one)."""
        new, ref = self.levels, self.ref
        vs = sorted(ref)
        known = [ref[v] for v in vs]
        order = sorted(
            (v for v in new if v != resume and vs[0] <= v <= vs[-1]), key=lambda v: heading * v
        )
        points = np.array(
            [[new[v][0] if new[v][0] is not None else np.interp(v, vs, known), v] for v in order]
        )
        return points, [not new[v][1] for v in order]

    def note(self, stall, resume):
        """What was done past the stall at v = `stall`."""
        lvl = self.tracer.wording.level
        solved = sorted(v for v in self.levels if self.levels[v][1])
        unresolved = sorted(v for v in self.levels if not self.levels[v][1])
        name = "left" if self.side < 0 else "right"
        text = f"{name} boundary stalled at {lvl} = {stall:.4g}"
        if solved:
            text += f"; solved at fixed {lvl} = " + ", ".join(f"{v:.4g}" for v in solved)
        for reason in dict.fromkeys(self.why[v] for v in unresolved):
            text += f"; {reason} at {lvl} = " + ", ".join(
                f"{v:.4g}" for v in unresolved if self.why[v] == reason
            )
        if resume is not None:
            return text + f"; traced on from {lvl} = {resume:.4g}"
        return text + "; not resumed"


def bridge(tracer, pts, flags, side, heading):
    """Past a stall at the last of `pts` (flags: each point's, True where not clear) on
    `side`'s boundary: the boundary solved at fixed levels beyond it, in the direction
    `heading` (±1) of v.  Returns (the points between the stall and the resume point, their
    flags, the resume point (u, v) or None); notes what it did in `tracer.notes`."""
    stall = float(pts[-1, 1])
    fill = _Fill(tracer, side, {float(v): float(u) for u, v in pts[-3:]})
    resume = fill.walk(stall, flags[-1], heading)
    done = sorted(v for v in fill.levels if fill.levels[v][1])
    for a, b in zip(done, done[1:]):
        fill.refine(a, b)
    points, out_flags = fill.points(resume, heading)
    tracer.notes.append(fill.note(stall, resume))
    if resume is None:
        return points, out_flags, None
    return points, out_flags, (fill.ref[resume], resume)
