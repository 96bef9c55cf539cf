"""Newton's method with a backtracking line search.  No physics here.

The problem is given as two callables: ``residual(x) -> f`` and
``residual_and_tangent(x) -> (f, K)``, and a ``solve(K, f) -> dx``.
A residual with a non-finite entry marks an inadmissible trial point, which
the line search steps back from.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def tangent_scale(x, K) -> float:
    """max(1, 10⁻³·max|K|·max(1, ‖x‖∞)): the size of the forces for a relative test.

    The residual of a state x with tangent K cannot be computed more finely
    than about ε·max|K|·‖x‖ (ε the machine precision), so a fixed absolute
    tolerance is never met near a stiffening material's lock, where K grows
    without bound.  With rtol = 1e-11 this asks for ‖f‖∞ ≲ 50 ε·max|K|·‖x‖∞,
    and for the absolute 1e-11 whenever the tangent is moderate.
    """
    return max(1.0, 1e-3 * float(np.abs(K).max()) * max(1.0, float(np.abs(x).max())))


@dataclass
class NewtonResult:
    x: np.ndarray
    converged: bool
    iterations: int
    residual_norm: float
    tangent: object = None
    reason: str = ""


def newton(
    residual,
    residual_and_tangent,
    solve,
    x0,
    *,
    rtol=1e-11,
    xtol=1e-12,
    max_iter=30,
    max_backtracks=10,
    scale=1.0,
):
    """Solve f(x) = 0 from x0.

    Converged when ‖dx‖∞ ≤ xtol·max(1, ‖x‖∞) and ‖f‖∞ ≤ rtol·scale, where
    `scale` is the size of the forces (so the test is relative): a number,
    or a callable ``scale(x, K)`` re-evaluated at every iterate (e.g. from
    the size of the tangent, whose round-off floor ~ ε‖K‖‖x‖ grows without
    bound near a stiffening material's lock).  The line search halves the
    step until ‖f‖ decreases (Armijo, c = 1e-4).
    """
    x = np.array(x0, dtype=float)
    f, K = residual_and_tangent(x)
    fn = np.linalg.norm(f, np.inf)
    scale_of = scale if callable(scale) else (lambda x, K, _s=float(scale): _s)
    if not np.isfinite(fn):
        return NewtonResult(x, False, 0, fn, None, "inadmissible starting point")
    for it in range(1, max_iter + 1):
        try:
            dx = solve(K, f)
        except (np.linalg.LinAlgError, ValueError):
            return NewtonResult(x, False, it, fn, K, "singular tangent")
        if not np.all(np.isfinite(dx)):
            return NewtonResult(x, False, it, fn, K, "singular tangent")
        f2n = np.linalg.norm(f)
        alpha = 1.0
        for _ in range(max_backtracks):
            xt = x - alpha * dx
            ft = residual(xt)
            ftn = np.linalg.norm(ft)
            if np.isfinite(ftn) and ftn <= (1 - 1e-4 * alpha) * f2n:
                break
            alpha *= 0.5
        else:
            if not (np.isfinite(ftn) and ftn < 10 * f2n):
                return NewtonResult(x, False, it, fn, K, "line search failed")
        x = xt
        f, K = residual_and_tangent(x)
        fn = np.linalg.norm(f, np.inf)
        if not np.isfinite(fn):
            return NewtonResult(x, False, it, fn, K, "inadmissible state")
        step = alpha * np.linalg.norm(dx, np.inf)
        scale = scale_of(x, K)
        if step <= xtol * max(1.0, np.linalg.norm(x, np.inf)) and fn <= rtol * scale:
            return NewtonResult(x, True, it, fn, K)
        if fn <= 1e-3 * rtol * scale:
            return NewtonResult(x, True, it, fn, K)
    return NewtonResult(x, False, max_iter, fn, K, "no convergence")
