"""The harmonic orbits along a traced tongue boundary: each from the extrapolation of the
last ones found, corrected by chord steps (`PredictedOrbits`), and checked to be the orbit
continued from rest.

The harmonic orbit at (Ω, φac) is the periodic response reached from rest by raising the
AC amplitude from 0 to φac at fixed Ω (as `shooting.shoot_or_ramp` does).  Where the
response is strongly nonlinear — near a primary resonance of another mode, say — more than
one harmonic orbit coexists, and the orbit carried along the boundary can land on another
one (a Newton jump across a fold).  Its multipliers then give a boundary for an orbit the
membrane does not follow from rest.  Seen (issue 17's review): Gent (Jm = 97.2), λ0 = 3,
P = φdc = 0.1, the mode-2 principal tongue near ω5 = 9.04; the traced right boundary there
was 2–3e-3 in φac off the one of the orbit from rest, unflagged.  So each orbit is checked
(`PredictedOrbits.unique`): it is accepted as the orbit from rest where it is close to its
linear response; otherwise the continuation in φac from rest at its Ω is computed and
compared (a smooth continuation of checked orbits is not trusted: it can cross the line
where the orbit from rest jumps).  Where they differ the orbit from rest is taken; where
that continuation cannot be followed the orbit is kept; either way the point is not
`clear`, and the tracer flags it.
"""

from __future__ import annotations

import functools

import numpy as np

from ..errors import NumericalError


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


#: An orbit y is taken as the one continued from rest where ‖y − y_lin‖ ≤ LINEAR_SHARE ·
#: ‖y_lin − y_s‖, y_lin its linear response (`linear_response`) and y_s the static state:
#: the nonlinear part is then a perturbation of the unique linear orbit.  Measured on the
#: paper's chart (λ0 = 3, P = φdc = 0.1, φac ≤ 0.05): the share is ≤ 0.07 on mode 1's
#: principal tongue and up to 1.0 on mode 2's (near the primary resonance of mode 4); on
#: the Gent case of the module doc 1.8.
LINEAR_SHARE = 0.5
#: A check speaks for an orbit within SMOOTH_SHARE · ‖y − y_s‖ of the one it checked (two
#: coexisting orbits lay 0.8–2.2 of it apart in the Gent case).
SMOOTH_SHARE = 0.05
#: The continuation in φac from rest that checks an orbit: at least RAMP_STEPS steps (as
#: `shoot_or_ramp`), none shorter than RAMP_MIN_STEP of the way.
RAMP_STEPS = 8
RAMP_MIN_STEP = 1.0 / 64
#: The most jumps the ramp makes past folds or narrow resonances (`PredictedOrbits._ramp`).
RAMP_JUMPS = 4
#: The checks kept (`PredictedOrbits._verdict`), and how close in Ω and in φac (relative)
#: a kept check must be to speak for an orbit: the evaluations of one boundary point lie
#: closer (its corrector's steps: ≤ 1e-5 of Ω, up to 3e-4 of φac); 1e-3 in Ω let a check
#: speak across the line where the orbit from rest jumps (a review: the Gent case, Ω
#: 9.048 → 9.053–9.056 at φac = 0.05).  An orbit checked must also be near
#: (`SMOOTH_SHARE`).
VERDICTS = 8
NEARBY = (1e-5, 1e-3)
#: Two orbits are the same where ‖y1 − y2‖ ≤ SAME_ORBIT · (1 + ‖y1‖): far above the
#: shooting tolerance (`ORBIT_TOL`), far below the distance between coexisting orbits.
SAME_ORBIT = 1e-6


def linear_response(pm, omega: float, a: float) -> np.ndarray:
    """y_lin = y_s − (Φ_lin − I)⁻¹(Φ(y_s) − y_s): the fixed point of the period map
    linearised about the static state y_s, forced as at (Ω, φac) (one period map and a
    modal solve, `krylov.LinearMap`)."""
    from .krylov import LinearMap

    ys = pm.static_state()
    r = pm(ys, omega, a, tangent=False)[0] - ys
    return ys - LinearMap(pm, omega).solve(r, sigma=1.0)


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
        predicted = predicted_orbit(history, omega, a)
        solve = getattr(self, "chord", None)
        guess = self.y if predicted is None else predicted
        if not history:  # the first orbit: chord steps with the linear map, from rest
            solve = functools.partial(LinearMap(self.pm, omega).solve, sigma=1.0)
        found = None
        if solve is not None:
            try:
                y, mon, done, _ = self._chord(omega, a, guess, solve)
                found = (y, mon) if done else shoot(self.pm, omega, a, y)[:2]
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
        y2, mon = self._from_rest(omega, a, y, mon)
        if y2 is not y:  # the orbit from rest replaces it: extrapolate from that one on
            history = []
        self.y, self.a = y2, a
        self.history = [*history[-2:], (float(omega), float(a), y2)]
        self.chord = _factor(mon)
        return y2, mon

    def _from_rest(self, omega, a, y, mon):
        """(y, monodromy) of the orbit to use at (Ω, φac), given the orbit y found there,
        and `unique` set: whether y is known to be the orbit from rest.

        It is where it lies near its linear response (`LINEAR_SHARE`).  Else a recent
        check at the same point decides (`_verdict`; where it said "another orbit" the one
        found is kept, flagged), or the continuation in φac from rest
        at Ω (`_ramp`; `checked` counts them): the same orbit (unique); another one, which
        replaces y (not unique: two orbits coexist, noted in `not_unique`); or none
        followed to φac (not unique: unknown, noted in `unfollowed`).  A smooth
        continuation of checked orbits is not trusted: it can cross the line in (Ω, φac)
        where the orbit from rest jumps at a fold (the review of this check: Gent, mode 2,
        φac = 0.05, swept in Ω past 9.05)."""
        self.unique = True
        ys = self.pm.static_state()
        lin = linear_response(self.pm, omega, a)
        if np.linalg.norm(y - lin) <= LINEAR_SHARE * np.linalg.norm(lin - ys):
            return y, mon
        away = float(np.linalg.norm(y - ys))
        ramp, said = None, self._verdict(omega, a, y, away)
        known = said[0] if said else None
        if not said:
            self.checked = getattr(self, "checked", 0) + 1
            ramp = self._ramp(omega, a)
            if ramp is not None:
                known = bool(np.linalg.norm(ramp - y) <= SAME_ORBIT * (1 + away))
            kept = [(omega, a, y, known)] + (
                [] if known or ramp is None else [(omega, a, ramp, True)]
            )
            self.verdicts = [*getattr(self, "verdicts", []), *kept][-VERDICTS:]
        if known:
            return y, mon
        self.unique = False
        where = "unfollowed" if known is None else "not_unique"
        setattr(self, where, [*getattr(self, where, []), (float(omega), float(a))])
        if ramp is None or known is None:  # kept: no orbit from rest computed here
            return y, mon
        return ramp, self.pm(ramp, omega, a)[1]  # its monodromy, for the multipliers

    def _verdict(self, omega, a, y, away):
        """(what,) a recent check at (Ω', φac') within `NEARBY` of (Ω, φac) said of an
        orbit y' near y (‖y − y'‖ ≤ `SMOOTH_SHARE`·‖y − y_s‖): True (the orbit from rest),
        False (another one) or None (not followed); () where there is no such check.  The
        tracer evaluates g several times per boundary point, at points closer than that."""
        for w, b, y1, ok in getattr(self, "verdicts", [])[::-1]:
            near = abs(w - omega) <= NEARBY[0] * omega and abs(b - a) <= NEARBY[1] * max(a, b)
            if near and np.linalg.norm(y - y1) <= SMOOTH_SHARE * away:
                return (ok,)
        return ()

    def _ramp(self, omega, a):
        """The orbit y reached from rest by raising φac to `a` at Ω, or None where it
        cannot be followed.

        Steps of at most φac/`RAMP_STEPS` (`_step`); a step that fails is halved.  Below
        φac·`RAMP_MIN_STEP` the orbit has met a fold or a narrow resonance (an undamped
        high mode's multipliers passing +1): the ramp jumps past it, as the membrane would,
        from the last orbit (chord steps, else Newton), at most `RAMP_JUMPS` times.  Seen:
        the paper's chart, mode 2 at Ω = 7.075, a fold at φac ≈ 0.0429; VHB 4905, mode 1
        at Ω = 0.969, a resonance at φac ≈ 0.132."""
        from .krylov import LinearMap, Monodromy, dense_monodromy
        from .shooting import shoot

        solve = functools.partial(LinearMap(self.pm, omega).solve, sigma=1.0)
        path, h, jumps = [(0.0, self.pm.static_state())], a / RAMP_STEPS, 0
        last = h
        while path[-1][0] < a:
            b0, y0 = path[-1]
            b = a if b0 + h >= a * (1 - 1e-12) else b0 + h
            found = self._step(omega, b, path, solve)
            if found is not None:
                y, solve = found
                path.append((b, y))
                last = b - b0
                h = min(2 * last, a / RAMP_STEPS)
                continue
            h = 0.5 * (b - b0)
            if h >= RAMP_MIN_STEP * a:
                continue
            jumps += 1
            if jumps > RAMP_JUMPS:
                return None
            b = min(a, b0 + 2 * RAMP_MIN_STEP * a)
            try:  # chord steps from the last orbit, else Newton
                y, _, done, solve = self._chord(omega, b, y0, solve, monodromy=False)
                if not done:
                    y, mon = shoot(self.pm, omega, b, y0)[:2]
                    mon = dense_monodromy(mon) if isinstance(mon, Monodromy) else mon
                    solve = _factor(mon) or solve
            except NumericalError:
                return None
            # extrapolate afresh past the jump, with the last step that was followed
            path, h = [(b, y)], last
        return y

    def _step(self, omega, b, path, solve):
        """(y, chord solve) of the ramp's orbit at φac = b by chord
        steps from a prediction: the parabola through the last three of `path` [(φac, y)]
        (exact where y grows as φac², as without Φdc), else the line through the last two;
        from rest, the linear response.  None where the chord steps do not converge, or
        (from a parabola) their correction exceeds half the step: a jump to another
        orbit."""
        b0, y0 = path[-1]
        if len(path) >= 3:
            (b2, y2), (b1, y1) = path[-3], path[-2]
            l2 = (b - b1) * (b - b0) / ((b2 - b1) * (b2 - b0))
            l1 = (b - b2) * (b - b0) / ((b1 - b2) * (b1 - b0))
            guess = l2 * y2 + l1 * y1 + (1 - l2 - l1) * y0
        elif len(path) == 2:
            (b1, y1) = path[0]
            guess = y0 + (y0 - y1) * ((b - b0) / (b0 - b1))
        else:
            guess = linear_response(self.pm, omega, b) if b0 == 0.0 else y0
        try:
            y, _, done, solve = self._chord(omega, b, guess, solve, monodromy=False, refreshes=1)
        except NumericalError:
            return None
        if not done or (
            len(path) >= 3 and np.linalg.norm(y - guess) > 0.5 * np.linalg.norm(y - y0)
        ):
            return None
        return y, solve

    def _chord(self, omega, a, y, solve, monodromy=True, refreshes=REFRESHES):
        """(y, monodromy, converged, solve) by chord steps y ← y − solve(Φ(y) − y) from
        y, `solve` refreshed with the monodromy at the last iterate where they stall (at
        most `refreshes` times).  Not converged: y is the last iterate.  The monodromy is None
        where not converged, or not asked for (`monodromy` False) and not computed."""
        for refresh in range(refreshes + 1):
            last = np.inf
            for _ in range(CHORD_STEPS):
                g = self.pm(y, omega, a, tangent=False)[0] - y
                res = _residual(g, y)
                if not res < 0.5 * last:
                    break
                if res <= ORBIT_TOL:
                    return y, (self.pm(y, omega, a)[1] if monodromy else None), True, solve
                y, last = y - solve(g), res
            if refresh == refreshes:
                break
            yT, mon = self.pm(y, omega, a)  # a fresh matrix: one Newton step
            if _residual(yT - y, y) <= ORBIT_TOL:
                return y, mon, True, solve
            solve = _factor(mon)
            y = y - solve(yT - y)
        return y, None, False, solve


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
