"""The boundary of a tongue: a region of the (u, v) plane growing from (tip, 0), traced.

No physics here.  g(u, v) is a scalar test function, negative inside the region; the
region is a tongue: at each level v ≥ 0 it spans an interval of u that shrinks to the tip
as v → 0 (or, where it lifts off the axis, closes at a lowest level, its threshold).  Its
boundary g = 0 is traced by continuation (`solvers.curve.trace_curve`), not by sampling a
grid: at the top level the minimum of g over u near the tip is found (the interior), the
boundary points on either side of it are bracketed, and each is continued down to the tip
or round the bottom of the region and up the other side.

Where a trace stalls (g cannot be followed: it fails, or it says it is ambiguous through
an attribute `clear`), the boundary is solved at fixed levels past the stall
(`solvers.tongue_stall`) and the trace goes on from the first clear solution.  Points that
are not resolved are flagged, never passed off as a computed boundary.  A region narrower
than `min_width`·tip at the top is drawn as a wedge from its top points, not traced.

The result, `TongueTrace`, holds the boundary as a closed polygon (`solvers.polygon`) with
its flags, the threshold and notes of how the traces ended.  The notes name the levels
with `Wording.level` and say what g is in the caller's words (`Wording`).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..errors import NumericalError
from .curve import brent_between, root_near, trace_curve
from .polygon import clip_top, lowest_level, uncertain_ranges
from .tongue_stall import bridge

#: Half-width, relative to the tip, of the u interval searched for a tongue's interior.
SEARCH_WIDTH = 0.1
#: Tongues narrower than this fraction of their tip at the top are drawn, not traced.
MIN_WIDTH = 2e-3
#: A trace stalls after this many points in a row where g is not clear (they are flagged
#: anyway): past them the boundary is solved at fixed levels (`solvers.tongue_stall`),
#: which costs fewer evaluations of g than a trace creeping through the unclear stretch in
#: ever smaller steps (measured on the paper's principal tongue of mode 1: 371 evaluations
#: before, see the note of issue 17).
UNCLEAR_RUN = 2
#: `trace_curve`'s reason for a trace that could not go on.
STALLED = "the trace stalled"


@dataclass(frozen=True)
class Wording:
    """The caller's words for what the notes of a trace describe.

    level : the name of v.  failed : what could not be done where g raised at a level
    searched for the interior.  ambiguous : why a root where g is not clear is not
    resolved.  lifted : why only the top of a narrow tongue that lifts off the axis is
    drawn.  unresolved : what the flagged stretches are, in the final note.
    """

    level: str = "v"
    failed: str = "g could not be evaluated"
    ambiguous: str = "g is ambiguous there"
    lifted: str = "its threshold is not known"
    unresolved: str = "uncertain"


@dataclass(frozen=True, eq=False)
class TongueTrace:
    """What the tracer found.

    boundary : (m, 2) points (u, v) around the region, in order, a closed polygon (empty
    when no region was found).  uncertain : (m,) bool, True where the boundary is not
    resolved (`solvers.polygon`).  threshold : the lowest v on the boundary (0 where it
    reaches the tip; None if unknown).  notes : how the traces ended.  evaluations : of g,
    as g counts them (its attribute `evaluations`, else 0).  unresolved : (v_lo, v_hi),
    the band of levels not traced where the trace started below the top asked for (g
    could not be followed there), else None.
    """

    boundary: np.ndarray
    uncertain: np.ndarray
    threshold: float | None
    notes: list
    evaluations: int
    elapsed_s: float
    unresolved: tuple | None = None


class Side(NamedTuple):
    """One boundary's trace: its points (k, 2), their flags (True: not clear) and why it
    ended (a reason of `trace_curve`, or "top", "tip", "range")."""

    points: np.ndarray
    flags: list
    end: str


@dataclass
class _Tracer:
    """The state of one tongue's trace: g, where to look (`bounds` in u), the levels
    (`top`, `floor`), the scale of the plane and the notes so far."""

    g: Callable
    tip: float
    lo: float
    hi: float
    bounds: tuple
    max_points: int
    wording: Wording
    failures: tuple = (NumericalError, ArithmeticError)
    notes: list = field(default_factory=list)
    top: float = 0.0
    floor: float = 0.0
    scale: tuple = (1.0, 1.0)
    top_clear: bool = True  # g was clear at both boundary points found at the top
    failed_top: bool = False  # g could not be followed at a level searched for the interior
    below: float = 0.0  # the level the search ended at (the levels above not resolved)

    def evaluations(self) -> int:
        return getattr(self.g, "evaluations", 0)

    def clear(self) -> bool:
        return bool(getattr(self.g, "clear", True))

    def root(self, side, c, lv, fc, samples=()):
        """The boundary at v = lv on `side` of the interior point u = c (g = fc < 0): by
        Brent's method between the nearest of the `samples` [(u, g)] at that level where
        g > 0 and the farthest on the way to it where g < 0, if there is one on that side;
        else from c, by a bracket search in doubling steps.  Where the samples predict the
        root (`_edge_guess`), g there is sampled first: it narrows the bracket, or starts
        the search near the root."""
        guess = _edge_guess(side, c, samples)
        if guess is not None and not self.bounds[0] <= guess <= self.bounds[1]:
            guess = None  # the parabola reaches out of the search interval: not trusted
        step = 1e-5 * self.tip
        if guess is not None:
            fg = self.g(guess, lv)
            samples = [*samples, (guess, fg)]
            if fg < 0:  # inside: search on from there, in steps of a tenth of the way
                c, fc, step = guess, fg, max(0.1 * abs(guess - c), step)
        ahead = sorted(((u, f) for u, f in samples if (u - c) * side > 0), key=lambda p: p[0])
        outside = [p for p in ahead[::side] if p[1] > 0][:1]
        if outside:
            b = outside[0]
            inside = [(u, f) for u, f in ahead if f < 0 and (b[0] - u) * side > 0]
            a = max(inside, key=lambda p: p[0] * side) if inside else (c, fc)
            return brent_between(lambda u: self.g(u, lv), a, b, 1e-10 * self.tip)
        return root_near(
            lambda u: self.g(u, lv),
            c,
            step,
            -side,
            f0=fc,
            bounds=self.bounds,
            doublings=None,
            xtol=1e-10 * self.tip,
            failures=(),
        )

    def interior(self, lv, samples=None):
        """The minimum of g over u in `bounds` at v = lv (scipy's OptimizeResult); each
        (u, g) evaluated is appended to the list `samples` if given."""
        from scipy.optimize import minimize_scalar  # lazy: scipy's submodule is slow to import

        def g(u):
            val = self.g(u, lv)
            if samples is not None:
                samples.append((float(u), val))
            return val

        return minimize_scalar(
            g,
            bounds=self.bounds,
            method="bounded",
            options={"xatol": 1e-5 * self.tip},
        )

    def stop(self, u, v):
        if v > self.top:
            return "top"
        if v < self.floor:
            return "tip"
        if not (self.lo <= u <= self.hi):
            return "range"
        return ""

    def trace(self, om, lv, heading) -> Side:
        """The boundary traced from (u, v) = (om, lv) heading down (−1) or up (+1) in v;
        stalled after `UNCLEAR_RUN` points in a row where g is not clear."""
        flags = []

        def stop(u, v):
            if len(flags) >= UNCLEAR_RUN and all(flags[-UNCLEAR_RUN:]):
                return STALLED
            return self.stop(u, v)

        pts, why = trace_curve(
            self.g,
            (om, lv),
            (0.0, float(heading)),
            self.scale,
            stop,
            max_points=self.max_points,
            failures=self.failures,
            on_point=lambda: flags.append(not self.clear()),
        )
        flags += [True] * (len(pts) - len(flags))  # a start where g failed
        return Side(pts, flags[: len(pts)], why)

    def down(self, om, side, lv, heading=-1) -> Side:
        """Trace from (om, lv) on `side`'s boundary; past a stall, solve at fixed levels and
        go on from the first clear solution."""
        pts, flags, why = self.trace(om, lv, heading)
        if why != STALLED:
            return Side(pts, flags, why)
        # the direction at the stall: a trace that went round the bottom of a lifted
        # tongue heads up the other side
        if len(pts) > 1 and pts[-1, 1] != pts[-2, 1]:
            heading = 1 if pts[-1, 1] > pts[-2, 1] else -1
        now = side if heading < 0 else -side
        more, more_flags, resume = bridge(self, pts, flags, now, heading)
        pts, flags = np.vstack([pts, more.reshape(-1, 2)]), flags + more_flags
        if resume is None:
            return Side(pts, flags, why)
        rest = self.down(resume[0], now, resume[1], heading)
        return Side(np.vstack([pts, rest.points]), flags + rest.flags, rest.end)

    def find_interior(self, top, width):
        """(level, interior u, left, right): the interior and its two boundary points at
        v = `top`, or where g cannot be followed there at 0.7 or 0.5 of it; None (noted)
        if none was found."""
        lvl = self.wording.level
        for level in (top, 0.7 * top, 0.5 * top):
            samples = []  # the minimiser's (u, g): they bracket the boundary points
            self.below = level  # the levels above this one, if any, were not resolved
            try:
                r = self.interior(level, samples)
                if r.fun >= 0:
                    self.notes.append(
                        f"no instability up to {lvl} = {level:g} within ±{width:.0%} of the tip"
                    )
                    return None
                center = r.x
                left = self.root(-1, center, level, r.fun, samples)
                clear = self.clear()  # of g at the last evaluation, near the root
                right = self.root(+1, center, level, r.fun, samples)
                self.top_clear = clear and self.clear()
                break
            except NumericalError as e:
                self.notes.append(f"{self.wording.failed} at {lvl} = {level:g}: {e}")
                self.failed_top = True
            except ArithmeticError as e:  # g jumps across zero (`curve.brent_between`)
                self.notes.append(f"the boundary at {lvl} = {level:g} is not resolved: {e}")
                self.failed_top = True
        else:
            self.below = 0.0
            return None
        if left is None or right is None:
            self.notes.append("the tongue is wider than the search interval")
            return None
        return level, center, left, right

    def result(self, boundary, threshold, t0, uncertain=None) -> TongueTrace:
        if uncertain is None:
            uncertain = np.zeros(len(boundary), bool)
        return TongueTrace(
            boundary,
            uncertain,
            threshold,
            self.notes,
            self.evaluations(),
            time.perf_counter() - t0,
        )


def trace_tongue_boundary(
    g: Callable,
    tip: float,
    lo: float,
    hi: float,
    top: float,
    *,
    width: float = SEARCH_WIDTH,
    max_points: int = 40,
    min_width: float = MIN_WIDTH,
    width_exponent: int = 1,
    lifted: bool = False,
    center: float | None = None,
    wording: Wording = Wording(),
) -> TongueTrace:
    """Trace the tongue of test function g (negative inside) growing from (`tip`, 0).

    At v = `top`: the minimum of g over u within ±`width`·tip of `center` (default the
    tip; where the region is expected to lean to at the top), clipped to [lo, hi], then
    the boundary on either side of it; each is continued down to the tip or round the
    bottom of the region and up the other side (one closed curve), within lo ≤ u ≤ hi.
    A tongue narrower than `min_width`·tip at the top is drawn as a wedge from its top
    points: half-width ∝ v^`width_exponent`, lean ∝ v²; with `lifted` (it lifts off the
    axis at an unknown threshold) only its top tenth.

    g may carry the attributes `evaluations` (counted) and `clear` (False where its last
    value was ambiguous).  Past a stall see `solvers.tongue_stall`.  A point found where
    g is not clear, a level where no clear root is found and a chord joining traces that
    did not meet are flagged in `TongueTrace.uncertain`.
    """
    t0 = time.perf_counter()
    c0 = tip if center is None else center  # where the tongue is expected at the top
    bounds = (max(lo, c0 - width * tip), min(hi, c0 + width * tip))
    tr = _Tracer(g, tip, lo, hi, bounds, max_points, wording)
    asked, start = top, tr.find_interior(top, width)
    band = (float(tr.below), float(asked)) if tr.failed_top else None
    if start is None:  # nothing found, but where g failed above, nothing is known there
        return _unresolved(tr, tr.result(np.zeros((0, 2)), None, t0), band)
    top, center, left, right = start
    tr.top = top
    if right - left < min_width * tip:
        wedge = _wedge(tip, left, right, top, width_exponent, lifted)
        tr.notes.append(
            f"narrower than {min_width:g}·tip (width {right - left:.3g} at {wording.level} = "
            f"{top:g}): not traced; drawn from its top with width ∝ {wording.level}^"
            f"{width_exponent} and lean ∝ {wording.level}²"
            + (f" (top tenth only: {wording.lifted})" if lifted else "")
        )
        # drawn from its top points alone: all uncertain where g was not clear at them,
        # or where it was drawn from below the top asked for
        flags = None if tr.top_clear and band is None else np.ones(len(wedge), bool)
        return _unresolved(tr, tr.result(wedge, None if lifted else 0.0, t0, flags), band)
    # u scaled by the larger of the width at the top and the lean of the tongue from its
    # tip, so that both directions count alike
    tr.scale = (max(right - left, abs(center - tip)), top)
    tr.floor = 1e-3 * top
    left_side = tr.down(left, -1, top)
    tr.notes.append(f"left boundary: {left_side.end}")
    if left_side.end == "top":  # round the bottom and up the other side: one closed curve
        boundary, flags = left_side.points, left_side.flags
    else:
        right_side = tr.down(right, +1, top)
        tr.notes.append(f"right boundary: {right_side.end}")
        boundary, flags = _join(tr, left_side, right_side)
    boundary, flags = clip_top(boundary, np.asarray(flags, bool), top)
    if top < asked:  # traced from a lower level: the region above it is not resolved
        flags = flags | (boundary[:, 1] >= top)
    trace = tr.result(boundary, lowest_level(boundary, tr.floor), t0, flags)
    runs = uncertain_ranges(boundary, flags)
    if runs:
        tr.notes.append(
            f"boundary not resolved ({wording.unresolved}) at {wording.level} "
            + ", ".join(f"{a:.4g}–{b:.4g}" for a, b in runs)
        )
    return _unresolved(tr, trace, band)


def _unresolved(tr, trace, band):
    """`trace` with its band of levels `band` = (v_lo, v_hi) not resolved (None: all
    were), and a note naming it."""
    if band is None:
        return trace
    tr.notes.append(
        f"not traced from {tr.wording.level} = {band[0]:.4g} up to {band[1]:.4g} "
        f"({tr.wording.unresolved}): g could not be followed there"
    )
    return dataclasses.replace(trace, unresolved=band, notes=tr.notes)


def _edge_guess(side, c, samples):
    """Where g = 0 on `side` (±1) of the interior point u = c, by the parabola
    through the three lowest samples [(u, g)] (near a minimum of g, as the minimiser leaves
    them): None where they do not bend upwards or the root would not lie on that side."""
    low = sorted(samples, key=lambda p: p[1])[:3]
    if len(low) < 3 or len({u for u, _ in low}) < 3:
        return None
    u, f = np.array(low).T
    a, b, f0 = np.polyfit(u - c, f, 2)
    disc = b * b - 4 * a * f0
    if not (a > 0 and disc > 0):
        return None
    x = (-b + side * np.sqrt(disc)) / (2 * a)
    return float(c + x) if x * side > 0 else None


def _wedge(tip, left, right, top, width_exponent, lifted):
    """A narrow tongue from its top points (left, right) at v = top by the small-amplitude
    laws: half-width ∝ v^width_exponent, centre shift ∝ v²; from 0.9·top if `lifted`."""
    s = np.linspace(0.9 if lifted else 0.0, 1.0, 21)
    mid = tip + (0.5 * (left + right) - tip) * s**2
    half = 0.5 * (right - left) * s**width_exponent
    return np.vstack(
        [np.column_stack([mid - half, s * top]), np.column_stack([mid + half, s * top])[::-1]]
    )


def _join(tr, left: Side, right: Side):
    """The closed boundary from the left trace (downwards) and the right one: through the
    tip where both close in on it (a trace that stalls low down is where the boundaries
    close in), else across the bottom.  A chord that no trace followed (to the tip, or
    across the bottom) carries an uncertain place holder at its middle."""
    closes = all(s.end == "tip" or s.points[-1, 1] < 0.25 * tr.top for s in (left, right))
    if not closes:
        tr.notes.append("the boundaries were not followed to the bottom of the tongue")
    pl, pr = left.points[::-1], right.points
    if closes:
        t = np.array([tr.tip, 0.0])
        parts = [[t]] + ([[0.5 * (t + pl[0])]] if left.end != "tip" else []) + [pl, pr]
        fparts = [[False]] + ([[True]] if left.end != "tip" else []) + [left.flags[::-1]]
        fparts.append(right.flags)
        if right.end != "tip":
            parts.append([0.5 * (pr[-1] + t)])
            fparts.append([True])
    else:
        parts = [pl, pr, [0.5 * (pr[-1] + pl[0])]]
        fparts = [left.flags[::-1], right.flags, [True]]
    return np.vstack(parts), [f for part in fparts for f in part]
