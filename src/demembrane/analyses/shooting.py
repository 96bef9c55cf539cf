"""Periodic orbits as fixed points of the period map: Newton on Φ(y) − y = 0.

Newton's matrix is the monodromy ∂Φ/∂y − I (`period_map.PeriodMap`); a damped step backs
off when the full one grows the residual or leaves the material's domain.  Where Newton
fails from the static state, the orbit is continued in Φac from 0 (`shoot_or_ramp`).

On a small mesh the monodromy is formed whole (2n tangent vectors through the period, then
a dense solve); above `KRYLOV_LIMIT` unknowns the correction is found matrix-free by GMRES
on its products with vectors (`krylov.newton_krylov`), whose cost grows linearly with n,
and the monodromy returned is a `krylov.Monodromy` (products, the multipliers nearest a
target by Arnoldi, or `dense()`).
"""

from __future__ import annotations

import numpy as np

from ..errors import NumericalError
from .krylov import newton_krylov
from .period_map import PeriodMap

#: Shooting is matrix-free (Newton–Krylov) above this many unknowns; below it the dense
#: monodromy is cheaper (one pass of 2n tangent vectors with BLAS products beats the
#: GMRES products' passes; benchmarks/periodic_speed.py).
KRYLOV_LIMIT = 60


def shoot(
    pm: PeriodMap,
    omega: float,
    ac: float,
    guess=None,
    tol: float = 1e-10,
    maxiter=25,
    method: str = "auto",
):
    """Newton on Φ(y) − y = 0 from `guess` (default: the static state).

    `tol` bounds ‖Φ(y) − y‖ relative to 1 + ‖y‖.  `method`: "dense" (the whole monodromy
    each step), "krylov" (`krylov.newton_krylov`) or "auto" (krylov above `KRYLOV_LIMIT`
    unknowns).  Returns (y, monodromy at y — an array, or a `krylov.Monodromy` for
    krylov —, iterations, residual); raises NumericalError if Newton does not converge.
    """
    if method == "auto":
        method = "krylov" if pm.n > KRYLOV_LIMIT else "dense"
    if method == "krylov":
        return newton_krylov(pm, omega, ac, guess, tol, maxiter)[:4]
    y = pm.static_state() if guess is None else np.array(guess, float)
    I = np.eye(y.size)
    res = np.inf
    for it in range(maxiter + 1):
        yT, mon = pm(y, omega, ac)
        G = yT - y
        res = float(np.linalg.norm(G)) / (1.0 + float(np.linalg.norm(y)))
        if not np.isfinite(res):
            break
        if res <= tol:
            return y, mon, it, res
        dy = np.linalg.solve(mon - I, -G)
        # a damped step if the full one grows the residual (far from the orbit)
        s = 1.0
        for _ in range(6):
            try:
                y1T = pm(y + s * dy, omega, ac, tangent=False)[0]
            except NumericalError:
                s *= 0.5
                continue
            r1 = np.linalg.norm(y1T - y - s * dy) / (1.0 + np.linalg.norm(y + s * dy))
            if r1 < res or s < 0.1:
                break
            s *= 0.5
        y = y + s * dy
    raise NumericalError(
        f"shooting did not converge at Ω={omega:g}, φac={ac:g} (residual {res:.2e} after "
        f"{maxiter} Newton steps); start from a nearer orbit or continue from a smaller φac"
    )


def shoot_or_ramp(pm, omega, ac, guess=None, tol=1e-10, ramp=8, method="auto"):
    """`shoot` from `guess` (default the static state); if Newton fails there, the orbit is
    continued in φac from the static state in `ramp` steps.  Returns (y, monodromy,
    Newton iterations, residual); `method` as `shoot`."""
    try:
        return shoot(pm, omega, ac, guess, tol, method=method)
    except NumericalError:
        y, it = pm.static_state(), 0
        for j, a in enumerate(np.linspace(0.0, ac, ramp + 1)[1:], 1):
            try:
                y, mon, k, res = shoot(pm, omega, a, y, tol, method=method)
            except NumericalError as exc:  # named with the φac asked for, not the step's
                raise NumericalError(
                    f"no periodic orbit found at Ω={omega:g}, φac={ac:g}: neither shooting "
                    f"from the static state nor the continuation in φac from 0 converged (it "
                    f"failed at step {j} of {ramp}, φac={a:.4g}: {exc})"
                ) from None
            it += k
        return y, mon, it, res
