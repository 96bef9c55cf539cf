"""Pseudo-arclength continuation of periodic orbits in the AC frequency Ω: one branch.

The unknowns are the orbit's start state y and Ω; the equations are Φ(y; Ω) − y = 0
(`period_map.PeriodMap`) and the arclength condition, whose bordered Jacobian
[[∂Φ/∂y − I, ∂Φ/∂Ω], [tᵀ]] stays regular at folds, so the curve is followed through them.
∂Φ/∂Ω is a central difference of the period map (two plain integrations, cheap beside the
monodromy).

The arclength metric weighs Ω against the orbit state through `STATE_SCALE`: an RMS change
of STATE_SCALE in the components of y counts as much as a unit change of Ω.
"""

from __future__ import annotations

import numpy as np

from ..errors import NumericalError

#: The state change (RMS over the components of y, units A and A/time) that the arclength
#: metric equates with a unit change of Ω.
STATE_SCALE = 1.0

#: Newton steps of the corrector before the arclength step is halved.
CORRECTOR_STEPS = 6


def _linearised(pm, y, om, ac):
    """(Φ(y; Ω) − y, the monodromy ∂Φ/∂y, ∂Φ/∂Ω by a central difference)."""
    F, mon = pm(y, om, ac)
    e = 1e-6 * om
    Fom = (pm(y, om + e, ac, tangent=False)[0] - pm(y, om - e, ac, tangent=False)[0]) / (2 * e)
    return F - y, mon, Fom


def _bordered(mon, Fom, row_y, row_om):
    """The bordered Jacobian [[∂Φ/∂y − I, ∂Φ/∂Ω], [row_y, row_om]]."""
    n2 = Fom.size
    J = np.zeros((n2 + 1, n2 + 1))
    J[:n2, :n2] = mon - np.eye(n2)
    J[:n2, n2] = Fom
    J[n2, :n2] = row_y
    J[n2, n2] = row_om
    return J


def _tangent(mon, Fom, prev, w):
    """The unit tangent (in the metric of weight `w` on y) on the side of `prev`."""
    n2 = Fom.size
    rhs = np.zeros(n2 + 1)
    rhs[n2] = 1.0
    t = np.linalg.solve(_bordered(mon, Fom, prev[:n2], prev[n2]), rhs)
    t /= np.sqrt(w**2 * t[:n2] @ t[:n2] + t[n2] ** 2)
    return t if t @ prev > 0 else -t


def _correct(pm, ac, Yp, t, w, tol):
    """Newton's method on [Φ(y; Ω) − y, the arclength condition] from the predictor Yp.

    Returns ((Y, monodromy, ∂Φ/∂Ω) at the solution, or None if it did not converge,
    the number of Newton steps taken).
    """
    n2 = Yp.size - 1
    Y = Yp.copy()
    its = 0
    for its in range(CORRECTOR_STEPS):  # noqa: B007  (its is returned)
        yy, oo = Y[:n2], Y[n2]
        if oo <= 0:
            return None, its
        try:
            G, mon, Fom = _linearised(pm, yy, oo, ac)
        except NumericalError:
            return None, its
        R = np.concatenate([G, [(w**2 * t[:n2]) @ (Y[:n2] - Yp[:n2]) + t[n2] * (oo - Yp[n2])]])
        if np.linalg.norm(G) / (1 + np.linalg.norm(yy)) < tol and abs(R[-1]) < 1e-9:
            return (Y, mon, Fom), its
        Y = Y + np.linalg.solve(_bordered(mon, Fom, w**2 * t[:n2], t[n2]), -R)
    return None, its


def continue_branch(
    pm, ac, y, om, direction, lo, hi, hmax, max_points, max_amplitude, tol=1e-9, progress=None
):
    """One branch from the orbit (y, Ω) in the direction of sign(dΩ) = `direction`.

    The arclength step starts at hmax/2, grows (at most to `hmax`) after quick corrector
    convergence and halves after a failed one.  The branch ends when Ω leaves [lo, hi],
    the amplitude (max − min of the apex height, units A) passes `max_amplitude`, the step
    falls below 1e-5·hmax, or `max_points` orbits are reached.  Returns the points
    [(y, Ω, monodromy, dΩ/ds)] and why it ended ("range" when Ω left the range).
    `progress`, if given, is called with Ω after each orbit found.
    """
    n2 = y.size
    w = 1.0 / (STATE_SCALE * np.sqrt(n2))  # metric weight of the state components
    _, mon, Fom = _linearised(pm, y, om, ac)
    prev = np.zeros(n2 + 1)
    prev[n2] = direction
    t = _tangent(mon, Fom, prev, w)
    pts = [(y.copy(), om, mon, t[n2])]
    h = 0.5 * hmax
    reason = "range"
    while len(pts) < max_points:
        found, its = _correct(pm, ac, np.concatenate([y, [om]]) + h * t, t, w, tol)
        if found is None:
            h *= 0.5
            if h < 1e-5 * hmax:
                reason = "the continuation stalled (the orbit may lose admissibility)"
                break
            continue
        Y, mon, Fom = found
        y, om = Y[:n2].copy(), float(Y[n2])
        t = _tangent(mon, Fom, t, w)
        pts.append((y.copy(), om, mon, t[n2]))
        if progress is not None:
            progress(om)
        if not (lo <= om <= hi):
            break
        if np.ptp(pm(y, om, ac, tangent=False, record=True)[2]) > max_amplitude:
            reason = f"the amplitude passed max_amplitude = {max_amplitude:g} A"
            break
        h = min(hmax, h * (1.5 if its <= 2 else (1.0 if its <= 3 else 0.6)))
    else:
        reason = "the point budget ran out"
    return pts, reason
