"""Pseudo-arclength continuation of F(x, μ) = 0 (Keller).  No physics here.

The problem supplies ``residual_and_tangent(x, mu) -> (F, K band)`` and
``dF_dmu(x, mu)``.  Unknowns y = (x, μ); the arclength condition
t·(y − y_pred) = 0 closes the system, whose bordered Jacobian
[[K, F_μ], [t_xᵀ, t_μ]] stays regular through limit points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bordered import solve_bordered
from .newton import tangent_scale


@dataclass
class ContinuationStep:
    x: np.ndarray
    mu: float
    tangent: np.ndarray  # (t_x, t_mu), unit length
    iterations: int


def _metric(t, xw):
    """W t with W = diag(xw², …, xw², 1): the weighted arclength metric."""
    wt = t * xw**2
    wt[-1] = t[-1]
    return wt


def tangent_at(K, u, Fmu, previous=None, xw=1.0):
    """Unit tangent (t_x, t_μ) in the metric diag(xw², 1), oriented like `previous`."""
    n = K.shape[1]
    if previous is None:
        previous = np.zeros(n + 1)
        previous[-1] = 1.0
    wp = _metric(previous, xw)
    # [[K, F_μ], [(W prev)ᵀ]] t = [0; 1]
    tx, tmu = solve_bordered(K, u, Fmu, wp[:-1], wp[-1], np.zeros(n), 1.0)
    t = np.append(tx, tmu)
    t /= np.sqrt(t @ _metric(t, xw))
    return t if t @ wp >= 0 else -t


def corrector(fun, dfun, u, y_pred, t, *, xw=1.0, tol=1e-10, max_iter=12):
    """Newton on [F(x, μ) = 0, t·(y − y_pred) = 0] from the predictor.

    ‖F‖∞ is tested relative to `newton.tangent_scale` (the round-off floor of
    F grows with the tangent near a stiffening material's lock).
    """
    y = y_pred.copy()
    for it in range(1, max_iter + 1):
        x, mu = y[:-1], y[-1]
        F, K = fun(x, mu)
        if not (np.all(np.isfinite(F)) and np.all(np.isfinite(K))):
            return None, it
        wt = _metric(t, xw)
        g = wt @ (y - y_pred)
        if np.linalg.norm(F, np.inf) < tol * tangent_scale(x, K) and abs(g) < tol:
            return y, it
        Fmu = dfun(x, mu)
        try:
            dx, dmu = solve_bordered(K, u, Fmu, wt[:-1], wt[-1], -F, -g)
        except np.linalg.LinAlgError:
            return None, it
        y = y + np.append(dx, dmu)
        if np.linalg.norm(dx, np.inf) + abs(dmu) < 1e-13 * (1 + np.linalg.norm(y, np.inf)):
            return y, it
    return None, max_iter


#: The angle (rad) below which a chord's deviation from its tangents' bisector is round-off
#: or a step too short to matter (the corrector's own tolerance is 1e-10).
CHORD_FLOOR = 1e-3


def _angle(u, v, xw) -> float:
    """The angle between u and v in the arclength metric."""
    c = (u @ _metric(v, xw)) / np.sqrt((u @ _metric(u, xw)) * (v @ _metric(v, xw)))
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def _smooth_step(t, t_new, secant, xw) -> bool:
    """Whether a step from tangent t to t_new along `secant` is one smooth arc.

    The tangent may turn by at most ~60° (at a sharp fold a long step can land on the path
    behind and retrace it).  And the chord of an arc lies along the bisector of its end
    tangents (to O(Δκ/κ) of the turn): a chord further from it than the tangents turn
    joins two branches, not one arc — the predictor overshot a sharp fold and the
    corrector found another branch with a like tangent (measured: ~0.1 rad off for a
    0.06 rad turn there, where the steps of one branch stay under 0.4 of their turn).
    """
    if t_new @ _metric(t, xw) <= 0.5:
        return False
    return _angle(secant, t + t_new, xw) <= max(_angle(t, t_new, xw), CHORD_FLOOR)


def continue_path(
    fun,
    dfun,
    u,
    x0,
    mu0,
    ds,
    *,
    max_steps=200,
    ds_min=1e-8,
    ds_max=None,
    stop=None,
    direction=1.0,
    xw=None,
):
    """Trace the solution curve from (x0, μ0), yielding `ContinuationStep`s.

    Parameters
    ----------
    fun : (x, μ) -> (F, K band);  dfun : (x, μ) -> ∂F/∂μ.
    ds : initial arclength step; halved on failure, grown after easy steps.
    stop : callable(step) -> bool, ends the path when true.
    direction : sign of the initial dμ/ds.
    xw : weight of x in the arclength metric; default 1/√n, so that ds
        measures an RMS change of x and a change of μ alike.
    """
    ds_max = ds_max or 8 * ds
    xw = 1.0 / np.sqrt(len(x0)) if xw is None else xw
    F, K = fun(x0, mu0)
    t = tangent_at(K, u, dfun(x0, mu0), xw=xw)
    if t[-1] * direction < 0:
        t = -t
    y = np.append(x0, mu0)
    yield ContinuationStep(x0.copy(), mu0, t, 0)
    for _ in range(max_steps):
        while True:
            y_new, its = corrector(fun, dfun, u, y + ds * t, t, xw=xw)
            if y_new is not None:
                F, K = fun(y_new[:-1], y_new[-1])
                # orient the new tangent along the step actually taken (the secant), and
                # refuse a step that is not one smooth arc (`_smooth_step`)
                secant = y_new - y
                try:
                    t_new = tangent_at(K, u, dfun(y_new[:-1], y_new[-1]), secant, xw)
                except np.linalg.LinAlgError:
                    t_new = None
                if t_new is not None and _smooth_step(t, t_new, secant, xw):
                    break
            ds *= 0.5
            if ds < ds_min:
                return
        t = t_new
        y = y_new
        step = ContinuationStep(y[:-1].copy(), float(y[-1]), t, its)
        yield step
        if stop is not None and stop(step):
            return
        if its <= 3:
            ds = min(ds * 1.5, ds_max)
        elif its > 6:
            ds *= 0.7
