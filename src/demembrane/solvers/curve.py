"""Pseudo-arclength tracing of a plane curve g(u, v) = 0.  No physics here.

From a point on the curve, predict along the unit tangent, then correct along the normal
by secant Newton.  The first tangent is perpendicular to a finite-difference gradient; later
ones are secants through the last two points, and the normal derivative of g is refined by
the corrector's secants, so a point costs two or three evaluations of g.  Coordinates are
scaled by `scale` so that both directions count alike.  g may raise any of `failures` where
it cannot be evaluated; the step is then halved.

`root_near` solves g(u) = 0 in one variable (a level of the curve) from a prediction, by
a bracket search in doubling steps and Brent's method; `brent_between` from a bracket.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

#: Brent's bracket has shrunk `JUMP_SHRINK` times yet g at both its ends has shrunk less
#: than `JUMP` times (from the larger of its first two): g jumps there.  A smooth g shrinks
#: with the bracket, ≈ its slope × width, so 1e4 times against 1e2 leaves a factor 100 of
#: room for its curvature.
JUMP_SHRINK = 1e4
JUMP = 100.0


def gradient(g, p, scale, h=1e-4, g0=None):
    """Forward-difference gradient of g in scaled coordinates at p."""
    g0 = g(*p) if g0 is None else g0
    out = np.empty(2)
    for k in range(2):
        q = np.array(p, float)
        q[k] += h * scale[k]
        out[k] = (g(*q) - g0) / h
    return out


def trace_curve(
    g: Callable,
    start,
    direction,
    scale,
    stop: Callable,
    *,
    step: float = 0.03,
    max_step: float = 0.08,
    min_step: float = 1e-4,
    max_points: int = 80,
    failures: tuple = (ArithmeticError,),
    on_point: Callable | None = None,
) -> tuple[np.ndarray, str]:
    """Points of the curve g = 0 from `start` (on it), heading along `direction` (u, v).

    `stop(u, v)` returns a reason string to end the trace after that point, or "".
    Steps are in scaled units (|Δu/scale_u, Δv/scale_v|); a step whose correction fails is
    halved, and the trace stalls below `min_step`.  `on_point()` is called once per
    returned point, right after the evaluation of g that accepted it (at the start, and at
    the corrector's last iterate: within 1e-7 scaled units of the point), so that it can
    read what g recorded there.  Returns (points (k, 2), reason).
    """
    scale = np.asarray(scale, float)
    p = np.asarray(start, float)
    try:
        g0 = g(*p)
        if on_point is not None:
            on_point()
        grad = gradient(g, p, scale, g0=g0)
    except failures:
        return p[None, :], "the test function failed at the start"
    t = np.array([-grad[1], grad[0]])
    t /= np.linalg.norm(t)
    d = np.asarray(direction, float) / scale
    if t @ d < 0:
        t = -t
    pts = [p.copy()]
    h = step
    nrm = grad / np.linalg.norm(grad)
    dg = grad @ nrm  # derivative of g along the normal, refined by secants
    reason = "the point budget ran out"
    while len(pts) < max_points:
        q_pred, ahead = _predict(pts, scale, t, h)
        normal = np.array([ahead[1], -ahead[0]])
        normal = normal if normal @ nrm >= 0 else -normal
        s, dg = _correct(g, q_pred, normal, dg, scale, failures)
        if s is None:
            h *= 0.5
            if h < min_step:
                reason = "the trace stalled"
                break
            continue
        p_new = (q_pred + s * normal) * scale
        t_new = (p_new - p) / scale  # secant tangent
        t_new /= np.linalg.norm(t_new)
        nrm = np.array([t_new[1], -t_new[0]])
        if nrm @ (grad / np.linalg.norm(grad)) < 0:
            nrm = -nrm
        p, t = p_new, t_new
        pts.append(p.copy())
        if on_point is not None:
            on_point()
        why = stop(*p)
        if why:
            reason = why
            break
        h = min(max_step, h * 1.4)
    return np.array(pts), reason


#: The parabolic predictor (`_predict`) is used only where the last two chords turn by
#: less than about 11° (cos 11° = 0.98).  A smooth curve traced in steps ≤ `max_step`
#: turns less except round a sharp bend, where the secant predictor is the safer; a
#: larger turn is also what a point on a stretch where g jumps (its root offset, e.g. a
#: Krein collision of the pair) makes, and a parabola through it can throw the
#: prediction onto another branch of g = 0.
BEND = 0.98


def _predict(pts, scale, t, h):
    """(the predicted point, the unit tangent there), scaled, a step h beyond the last of
    `pts`: along the parabola through the last three points (parametrised by the lengths
    of their chords), or along the secant tangent t while there are fewer.  The parabola
    follows the curve's bend, so the corrector starts closer to it (one evaluation of g
    fewer per point, most often)."""
    q = np.asarray(pts[-3:], float) / scale
    if len(q) < 3:
        return q[-1] + h * t, t
    h1, h2 = np.linalg.norm(q[1] - q[0]), np.linalg.norm(q[2] - q[1])
    if not (h1 > 0 and h2 > 0) or (q[1] - q[0]) @ (q[2] - q[1]) < BEND * h1 * h2:
        return q[-1] + h * t, t  # a sharp bend, or a point off a g that jumps: the secant
    s0, s1, s = -(h1 + h2), -h2, h
    # Lagrange weights of the three points at s (and their derivatives), nodes s0, s1, 0
    w = np.array(
        [
            s * (s - s1) / (s0 * (s0 - s1)),
            s * (s - s0) / (s1 * (s1 - s0)),
            (s - s0) * (s - s1) / (s0 * s1),
        ]
    )
    d = np.array(
        [
            (2 * s - s1) / (s0 * (s0 - s1)),
            (2 * s - s0) / (s1 * (s1 - s0)),
            (2 * s - s0 - s1) / (s0 * s1),
        ]
    )
    ahead = d @ q
    norm = np.linalg.norm(ahead)
    if not (np.isfinite(norm) and norm > 0) or ahead @ t <= 0:
        return q[-1] + h * t, t
    return w @ q, ahead / norm


#: The corrector's first step uses the normal derivative of g carried from the last
#: point, which can be far off where g flattens along the curve (towards the cusp of a
#: tongue whose width grows as φac², where the normal derivative vanishes): a step from
#: it converges the corrector only below this (100 times below the later steps' 1e-7,
#: which use a fresh secant).  With the parabolic predictor a first step below 1e-7 is
#: common near such a tip; accepted at 1e-7, the Mathieu k = 2 tongue's last point was
#: 2e-7 off in δ (tests/verification/test_periodic.py).
FIRST_STEP = 1e-9


def _correct(g, q_pred, nrm, dg, scale, failures):
    """(s, dg): the offset s along the normal `nrm` from the scaled prediction `q_pred` to
    g = 0, by secant Newton (at most 8 steps, converged when a step is below 1e-7, the
    first one below `FIRST_STEP`), and the
    secant-refined normal derivative dg; s is None where it did not converge or g raised
    one of `failures`.  (No test of the secants' slopes for a jump of g: close to the root
    they are rounding noise, and going round the bottom of a lifted tongue their sign
    turns.)"""
    s = 0.0
    try:
        val = g(*(q_pred * scale))
        for i in range(8):
            ds = -val / dg
            s += ds
            if abs(ds) < (1e-7 if i else FIRST_STEP):
                return s, dg
            new = g(*((q_pred + s * nrm) * scale))
            if new != val:
                dg = (new - val) / ds
            val = new
    except failures:
        return None, dg
    return None, dg


def root_near(
    f: Callable,
    guess: float,
    step: float,
    inward: int,
    *,
    f0: float | None = None,
    bounds: tuple | None = None,
    doublings: int | None = 8,
    xtol: float = 1e-12,
    failures: tuple = (ArithmeticError,),
) -> float | None:
    """A root of f near `guess`, where f < 0 on the `inward` side (±1) of the root.

    From `guess` (f0 = f(guess) if known), step towards the root — inward where f > 0,
    outward where f < 0 — by `step`, 2·`step`, 4·`step`, … (offsets from `guess`, at most
    `doublings` + 1 of them, or without limit; within `bounds`) until f changes sign, then
    Brent's method on the last interval (its ends are not evaluated again), to `xtol`.
    None if no sign change was found, or f raised one of `failures`.
    """
    try:
        fa = f(guess) if f0 is None else f0
        if fa == 0:
            return float(guess)
        way = inward if fa > 0 else -inward
        a, d, k = guess, step, 0
        while doublings is None or k <= doublings:
            b = guess + way * d
            last = bounds is not None and not (bounds[0] <= b <= bounds[1])
            if last:
                b = bounds[0] if way < 0 else bounds[1]
            fb = f(b)
            if (fa > 0) != (fb > 0):
                return brent_between(f, (a, fa), (b, fb), xtol)
            if last:
                return None
            a, fa, d, k = b, fb, 2 * d, k + 1
    except failures:
        return None
    return None


def brent_between(f, end_a, end_b, xtol: float) -> float:
    """The root of f between the ends (u, f(u)) `end_a` and `end_b`, where f changes sign,
    by Brent's method to `xtol` (the ends are not evaluated again).  Raises ArithmeticError
    where f jumps across zero instead (`JUMP_SHRINK`): there is no root to converge on."""
    from scipy.optimize import brentq  # lazy: scipy's submodule is slow to import

    known = dict((end_a, end_b))  # brentq starts by evaluating the ends
    lo, hi = sorted(known)
    width, size = hi - lo, max(abs(end_a[1]), abs(end_b[1]))
    ends = {True: None, False: None}  # the latest point on each side of zero

    def value(u):
        fu = known[u] if u in known else f(u)
        ends[fu > 0] = (u, fu)
        a, b = ends[True], ends[False]
        if a is not None and b is not None and abs(a[0] - b[0]) * JUMP_SHRINK < width:
            if min(abs(a[1]), abs(b[1])) * JUMP > size:
                raise ArithmeticError(f"no root: f jumps across zero near {u:.12g}")
        return fu

    return float(brentq(value, lo, hi, xtol=xtol))
