"""Pseudo-arclength tracing of a plane curve g(u, v) = 0.  No physics here.

From a point on the curve, predict along the unit tangent, then correct along the normal
by secant Newton.  The first tangent is perpendicular to a finite-difference gradient; later
ones are secants through the last two points, and the normal derivative of g is refined by
the corrector's secants, so a point costs two or three evaluations of g.  Coordinates are
scaled by `scale` so that both directions count alike.  g may raise any of `failures` where
it cannot be evaluated; the step is then halved.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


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
) -> tuple[np.ndarray, str]:
    """Points of the curve g = 0 from `start` (on it), heading along `direction` (u, v).

    `stop(u, v)` returns a reason string to end the trace after that point, or "".
    Steps are in scaled units (|Δu/scale_u, Δv/scale_v|).  Returns (points (k, 2), reason).
    """
    scale = np.asarray(scale, float)
    p = np.asarray(start, float)
    try:
        g0 = g(*p)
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
        q_pred = p / scale + h * t
        s = 0.0
        ok = False
        try:
            val = g(*(q_pred * scale))
            for _ in range(8):
                ds = -val / dg
                s += ds
                if abs(ds) < 1e-7:
                    ok = True
                    break
                new = g(*((q_pred + s * nrm) * scale))
                if new != val:
                    dg = (new - val) / ds
                val = new
        except failures:
            ok = False
        if not ok:
            h *= 0.5
            if h < min_step:
                reason = "the trace stalled"
                break
            continue
        p_new = (q_pred + s * nrm) * scale
        t_new = (p_new - p) / scale  # secant tangent
        t_new /= np.linalg.norm(t_new)
        nrm = np.array([t_new[1], -t_new[0]])
        if nrm @ (grad / np.linalg.norm(grad)) < 0:
            nrm = -nrm
        p, t = p_new, t_new
        pts.append(p.copy())
        why = stop(*p)
        if why:
            reason = why
            break
        h = min(max_step, h * 1.4)
    return np.array(pts), reason
