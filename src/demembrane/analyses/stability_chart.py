"""Maps of parametric resonance: the Arnold tongues of the (Ω, φac) plane.

Φ = Φdc + Φac sin Ωt (eq 24), so Φ² = Φdc² + 2ΦdcΦac sin Ωt + … (eq 25) modulates the
stiffness of the membrane, so the harmonic response (period T_e, `periodic`) loses
stability in tongues that grow from the tips Ω_e ≈ 2ω_n/k (Ω_e the excitation frequency:
Ω, or 2Ω when Φdc = 0): through a multiplier −1 (period doubling, a response at kΩ_e/2
grows) for odd k, through +1 for even k.  The principal tongue k = 1 is the subharmonic
resonance of the paper's Fig. 11d.

Each tongue is traced by continuation of its boundary (`solvers.curve.trace_curve`), not by
sampling a grid.  On the boundary g(Ω, φac) = (μ1 ∓ 1)(μ2 ∓ 1) = 0, where μ1, μ2 are the two
Floquet multipliers of the harmonic orbit whose eigenvectors carry most of mode n (a
complex pair on the unit circle outside, or damped inside it: g > 0; a real pair straddling
∓1 inside the tongue: g < 0).  The harmonic orbit is carried along the boundary by
shooting from the previous point.  A trace starts inside the tongue: at a level of φac the
minimum of g over Ω near the tip is found, the boundary points on either side of it are
bracketed, and each is continued up to φac_max and down to the tip (no damping: the tongue
reaches φac = 0) or round the bottom of the tongue (damping: a threshold φac).

Where another mode's multipliers meet the pair (a Krein collision: here the boundary of a
tongue crosses a thin tongue of another mode, e.g. the k = 3 tongue of mode 4 on the left
boundary of mode 1's principal tongue in the paper's case), their eigenvectors mix: the
pair, hence g, is not defined, and the trace stalls.  Past a stall the boundary is solved
at fixed φac (a bracket search in Ω and Brent's method) and the trace goes on from the
first clear solution; the levels and points where the pair is ambiguous or no root is
found are flagged `Tongue.uncertain` (dotted in the figure, a variable of the dataset,
notes), never drawn as a computed boundary.

Even-k tongues of the static state coincide, for a forced membrane, with its harmonic and
superharmonic resonances, where the harmonic orbit itself folds; they are shown by the
frequency-response curves (`frequency_response`), and traced here only for the Mathieu
equation.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from ..errors import InputError, NumericalError, check_finite
from ..membrane import Membrane
from ..solvers.curve import root_near, trace_curve
from .display import SummaryHTML
from .periodic import PeriodMap, excitation_period, shoot_or_ramp

#: Half-width, relative to the tip, of the Ω interval searched for a tongue's interior.
SEARCH_WIDTH = 0.1


def pair_test(mu, weight, target):
    """(μ1 − target)(μ2 − target) for the two multipliers of largest `weight`."""
    k = np.argsort(-weight)[:2]
    return float(((mu[k[0]] - target) * (mu[k[1]] - target)).real)


class MembraneFloquetTest:
    """g(Ω, φac) for tongue (n, k) of the membrane's harmonic response (see module doc).

    After each evaluation `clear` says whether the pair is unambiguous: mode n carries
    more than half of the modal energy ω_j²|q_j|² + |q̇_j|² of the eigenvectors of exactly
    two multipliers.  Where another mode's multipliers collide with the pair (a Krein
    collision: a combination resonance crossing the tongue) the eigenvectors mix, the pair
    is not defined, and neither is the boundary g = 0.
    """

    def __init__(self, membrane, pressure, dc, mode, k, omega_min, damping=None):
        self.pm = PeriodMap(membrane, pressure, dc, damping=damping, omega_min=omega_min)
        pm = self.pm
        self.omega_n = pm.natural
        self.psiM = pm.modes.T @ pm._M  # modal coordinates q = Ψᵀ M x
        self.mode = mode
        self.target = -1.0 if k % 2 else 1.0
        self.y = pm.static_state()
        self.a = 0.0
        self.evaluations = 0
        self.clear = True

    def orbit(self, omega, a):
        y, mon, _, _ = shoot_or_ramp(self.pm, omega, a, self.y)
        self.y, self.a = y, a
        return y, mon

    def __call__(self, omega, a):
        if a < 0 or omega <= 0:
            raise NumericalError("outside the chart")
        self.evaluations += 1
        _, mon = self.orbit(omega, a)
        mu, vec = np.linalg.eig(mon)
        n = self.pm.n
        q = self.psiM @ vec[:n]
        qd = self.psiM @ vec[n:]
        energy = (self.omega_n[:, None] ** 2) * np.abs(q) ** 2 + np.abs(qd) ** 2
        share = energy[self.mode - 1] / energy.sum(axis=0)
        s = np.sort(share)[::-1]
        self.clear = bool(s[1] > 0.5 > s[2])
        return pair_test(mu, share, self.target)


class MathieuTest:
    """g(Ω, a) for the Mathieu equation q̈ + 2ζω_n q̇ + ω_n²(1 + h·a cos Ωt) q = 0.

    With ω_n = h = 1, in Mathieu's form x'' + (δ + ε cos τ) x = 0 (τ = Ωt): δ = 1/Ω²,
    ε = a/Ω².  The monodromy is integrated to 1e-12 (DOP853); g = (μ1 ∓ 1)(μ2 ∓ 1) =
    1 ± tr M + det M for the ∓1 tongues (k odd / even).
    """

    def __init__(self, k, zeta=0.0, omega_n=1.0, depth=1.0):
        self.target = -1.0 if k % 2 else 1.0
        self.zeta, self.omega_n, self.depth = zeta, omega_n, depth

    def monodromy(self, omega, a):
        z, w, h = self.zeta, self.omega_n, self.depth

        def rhs(t, y):
            q, qd, p, pd = y
            c = w * w * (1.0 + h * a * np.cos(omega * t))
            return [qd, -2 * z * w * qd - c * q, pd, -2 * z * w * pd - c * p]

        s = solve_ivp(rhs, (0, 2 * np.pi / omega), [1, 0, 0, 1], "DOP853", rtol=1e-12, atol=1e-14)
        y = s.y[:, -1]
        return np.array([[y[0], y[2]], [y[1], y[3]]])

    def __call__(self, omega, a):
        mu = np.linalg.eigvals(self.monodromy(omega, a))
        return pair_test(mu, np.ones(2), self.target)


@dataclass(frozen=True)
class MathieuReduction:
    """The single-mode reduction of the membrane about its static state (P, Φdc).

    Mode n, mass-normalised ψ: q̈ + ω_n²(1 + h(φac) sin Ω_e t) q = 0, with the stiffness
    modulation h = ψᵀ(∂K/∂s + ∂K/∂x·X_s)ψ/ω_n² · Δs, s = φ²: the direct part through the
    dielectric term and the part from the harmonic orbit X_s = −(K − Ω_e²M)⁻¹ ∂f/∂s (at the
    tip Ω_e = 2ω_n) it rides on.  Δs = 2Φdc·φac (the amplitude of Φ² at Ω), or φac²/2
    when Φdc = 0 (at 2Ω).  `depth` is h per unit Δs.  The mean of Φ² also rises by
    φac²/2, which moves ω_n² by `mean_depth`·ω_n² per unit s (the static X = −K⁻¹∂f/∂s):
    first order in the modulation when Φdc = 0, second order otherwise.
    """

    mode: int
    omega_n: float
    depth: float
    dc: float
    mean_depth: float = 0.0
    zeta: float = 0.0  # the mode's viscous damping ratio

    def modulation(self, ac: float) -> float:
        ds = 2 * self.dc * ac if self.dc != 0.0 else 0.5 * ac * ac
        return abs(self.depth * ds)

    def principal_tongue(self, ac: float) -> tuple[float, float] | None:
        """First-order boundaries (Ω_left, Ω_right) of the principal tongue, AC frequency:
        Ω_e = 2ω_n(1 ∓ ¼√(h² − 16ζ²)) (Mathieu: δ = ¼ ± ε/2 without damping); None below
        the threshold h = 4ζ."""
        h = self.modulation(ac)
        if h < 4 * self.zeta:
            return None
        d = 0.25 * np.sqrt(h * h - 16 * self.zeta**2)
        f = 1.0 if self.dc != 0.0 else 0.5
        w = self.omega_n * np.sqrt(max(1.0 + self.mean_depth * 0.5 * ac * ac, 0.0))
        return float(2 * w * (1 - d) * f), float(2 * w * (1 + d) * f)


def single_mode_reduction(
    membrane: Membrane, pressure: float, dc: float, mode: int = 1, damping=None
):
    """The `MathieuReduction` of `mode` (derivatives by central differences); with
    `damping`, the mode's damping ratio too."""
    from ..solvers import banded

    m, u = membrane, membrane.bandwidth
    pm = PeriodMap(m, pressure, dc)
    x, M, K0 = pm.static.x, pm._M, pm.stiffness

    def K(x, s):
        return banded.to_dense(m.residual_and_tangent(x, pressure, np.sqrt(s))[1], u)

    s0 = dc * dc
    e = 1e-4 * max(s0, 1e-2)  # a relative step in s = φ² (s0 ± e stays ≥ 0)
    psi, wn = pm.modes[:, mode - 1], float(pm.natural[mode - 1])
    lo = max(s0 - e, 0.0)
    Ks = (K(x, s0 + e) - K(x, lo)) / (s0 + e - lo)
    fs = (m.residual(x, pressure, np.sqrt(s0 + e)) - m.residual(x, pressure, np.sqrt(lo))) / (
        s0 + e - lo
    )
    X = -np.linalg.solve(K0 - (2 * wn) ** 2 * M, fs)
    h = 1e-6 / max(np.abs(X).max(), 1e-300)
    DK = (K(x + h * X, s0) - K(x - h * X, s0)) / (2 * h)
    depth = float(psi @ (Ks + DK) @ psi) / wn**2
    X0 = -np.linalg.solve(K0, fs)
    h0 = 1e-6 / max(np.abs(X0).max(), 1e-300)
    DK0 = (K(x + h0 * X0, s0) - K(x - h0 * X0, s0)) / (2 * h0)
    mean = float(psi @ (Ks + DK0) @ psi) / wn**2
    zeta = 0.0
    if damping is not None and damping.ratio > 0:
        zeta = float(damping.ratio_at(pm.natural)[mode - 1])
    return MathieuReduction(mode, wn, depth, float(dc), mean, zeta)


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
    on the boundary (0 without damping).  notes : how the traces ended.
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
        m = len(self.boundary)
        return [(i, (i + 1) % m) for i in range(m if m >= 3 else m - 1)]

    def cuts_at(self, ac: float) -> list:
        """[(Ω, uncertain)] where the level φac cuts the boundary, by linear interpolation
        between boundary points, in Ω order; uncertain if the cut segment touches an
        uncertain point."""
        if not self.found:
            return []
        b, u = self.boundary, self.uncertain
        cuts = []
        for i, j in self.segments():
            (u0, v0), (u1, v1) = b[i], b[j]
            if (v0 - ac) * (v1 - ac) <= 0 and v0 != v1:
                cuts.append((u0 + (ac - v0) / (v1 - v0) * (u1 - u0), bool(u[i] or u[j])))
        return sorted(cuts)

    def width_at(self, ac: float) -> tuple[float, float] | None:
        """(Ω_left, Ω_right) where the level φac cuts the boundary (None if it does not)."""
        cuts = [c for c, _ in self.cuts_at(ac)]
        if len(cuts) < 2:
            return None
        return float(min(cuts)), float(max(cuts))

    def uncertain_ranges(self) -> list:
        """[(φac_lo, φac_hi)]: the levels spanned by each run of segments that touch an
        uncertain point (the boundary not resolved there)."""
        b, u = self.boundary, self.uncertain
        runs, cur = [], None
        for i, j in self.segments():
            if u[i] or u[j]:
                lo, hi = sorted((b[i, 1], b[j, 1]))
                cur = (lo, hi) if cur is None else (min(cur[0], lo), max(cur[1], hi))
            elif cur is not None:
                runs.append(cur)
                cur = None
        if cur is not None:
            if runs and u[0]:  # the run through the closing segment continues the first
                runs[0] = (min(runs[0][0], cur[0]), max(runs[0][1], cur[1]))
            else:
                runs.append(cur)
        return [(float(lo), float(hi)) for lo, hi in runs]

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
            "notes": self.notes,
            "evaluations": self.evaluations,
            "elapsed_s": self.elapsed_s,
        }


#: Tongues narrower than this fraction of their tip at φac_max are reported, not traced
#: (the k = 3 tongues of a weakly modulated membrane: their width grows as φac³).
MIN_WIDTH = 2e-3


#: Spacing, relative to φac_max, of the levels at which a boundary is solved at fixed φac
#: past a stall of its trace: about the trace's own step, so that the filled stretch has
#: the chord error of a traced one.
FILL_STEP = 0.05
#: Between two such levels solved, the midpoint is solved too, and the interval halved
#: while the chord misses it by more than this fraction of the tip Ω.
CHORD_TOL = 1e-5


def trace_tongue(
    g,
    tip,
    lo,
    hi,
    ac_max,
    *,
    mode=0,
    k=1,
    width=SEARCH_WIDTH,
    max_points=40,
    min_width=MIN_WIDTH,
    power=1,
    damped=False,
    center=None,
):
    """Trace the tongue of test function g (negative inside) growing from `tip`.

    At φac_max: the minimum of g over Ω within ±`width` of the tip (the tongue's interior),
    then the boundary on either side of it; each is continued down to the tip (no
    damping: the tongue reaches φac = 0) or round the bottom of the tongue and up the other
    side (damping: a threshold).  A tongue narrower than `min_width`·tip at φac_max is
    drawn from its top points by the small-amplitude laws, untraced (`power`: the
    modulation grows as φac^power — 1, or 2 when Φdc = 0); with `damped` such a tongue
    has an unknown threshold, and only its top is drawn.  `center`: where to search at
    φac_max (default the tip; the single-mode reduction predicts the lean).

    Where a trace stalls (g cannot be followed: typically another mode's multipliers
    collide with the pair and mix it), the boundary is solved at fixed levels past the
    stall, every `FILL_STEP`·φac_max (`root_near` in Ω from the linear prediction; after
    three misses, once, from the interior found at that level) until one is clear, the
    stretch between the last unresolved level and the first clear solution is bisected
    twice, the solved stretch refined to `CHORD_TOL`, and the trace goes on from the first
    solution.  g may carry an attribute `clear` (False where its last value was ambiguous:
    `MembraneFloquetTest.clear`).  A point found where g is not clear, a level where no
    clear root is found (placed on the chord between its neighbours) and a chord joining
    traces that did not meet are flagged in `Tongue.uncertain`.  Returns a `Tongue`.
    """
    t0 = time.perf_counter()
    kind = "period doubling" if k % 2 else "fold"
    c0 = tip if center is None else center  # where the tongue is expected at φac_max
    bounds = (max(lo, c0 - width * tip), min(hi, c0 + width * tip))
    top = ac_max
    evaluations = lambda: getattr(g, "evaluations", 0)  # noqa: E731
    clear = lambda: bool(getattr(g, "clear", True))  # noqa: E731
    failures = (NumericalError, ArithmeticError)

    def result(boundary, threshold, notes, uncertain=None):
        return Tongue(
            mode,
            k,
            tip,
            kind,
            boundary,
            threshold,
            notes,
            evaluations(),
            time.perf_counter() - t0,
            uncertain,
        )

    def root(side, c, lv, fc):
        """The boundary at φac = lv on `side` of the interior point Ω = c (g = fc < 0)."""
        return root_near(
            lambda u: g(u, lv),
            c,
            1e-5 * tip,
            -side,
            f0=fc,
            bounds=bounds,
            doublings=None,
            xtol=1e-10 * tip,
            failures=(),
        )

    def interior(lv):
        return minimize_scalar(
            lambda om: g(om, lv),
            bounds=bounds,
            method="bounded",
            options={"xatol": 1e-7 * tip},
        )

    # the interior and its two boundary points at the top; if the harmonic orbit cannot be
    # followed there (a large, near-resonant response), at a lower level
    notes, failure = [], None
    for level in (ac_max, 0.7 * ac_max, 0.5 * ac_max):
        try:
            r = interior(level)
            if r.fun >= 0:
                return result(
                    np.zeros((0, 2)),
                    None,
                    notes
                    + [f"no instability up to φac = {level:g} within ±{width:.0%} of the tip"],
                )
            center = r.x
            left, right = root(-1, center, level, r.fun), root(+1, center, level, r.fun)
            break
        except NumericalError as e:
            failure = e
            notes.append(f"no harmonic orbit followed at φac = {level:g}: {e}")
    else:
        return result(np.zeros((0, 2)), None, notes or [str(failure)])
    top = level
    if left is None or right is None:
        return result(
            np.zeros((0, 2)), None, notes + ["the tongue is wider than the search interval"]
        )
    if right - left < min_width * tip:
        # the small-amplitude laws: width ∝ h^k with the modulation h ∝ φac^power, centre
        # shift ∝ φac² (the mean of Φ² and the orbit's mean both grow as φac²)
        # with damping the tongue lifts off the axis at a threshold not traced here: only
        # its top tenth is drawn
        s = np.linspace(0.9 if damped else 0.0, 1.0, 21)
        mid = tip + (0.5 * (left + right) - tip) * s**2
        half = 0.5 * (right - left) * s ** (k * power)
        wedge = np.vstack(
            [np.column_stack([mid - half, s * top]), np.column_stack([mid + half, s * top])[::-1]]
        )
        return result(
            wedge,
            None if damped else 0.0,
            notes
            + [
                f"narrower than {min_width:g}·tip (width {right - left:.3g} at φac = {top:g}): "
                f"not traced; drawn from its top with width ∝ φac^{k * power} and lean ∝ φac²"
                + (" (top tenth only: with damping its threshold is not known)" if damped else "")
            ],
        )
    # Ω scaled by the larger of the width at the top and the lean of the tongue from its
    # tip, so that both directions count alike
    scale = (max(right - left, abs(center - tip)), top)
    floor = 1e-3 * top

    def stop(u, v):
        if v > top:
            return "top"
        if v < floor:
            return "tip"
        if not (lo <= u <= hi):
            return "range"
        return ""

    def trace(om, lv, heading):
        """The boundary traced from (Ω, lv) heading down (-1) or up (+1) in φac, with
        each point's flag (not clear)."""
        flags = []
        pts, why = trace_curve(
            g,
            (om, lv),
            (0.0, float(heading)),
            scale,
            stop,
            max_points=max_points,
            failures=failures,
            on_point=lambda: flags.append(not clear()),
        )
        flags += [True] * (len(pts) - len(flags))  # a start where g failed
        return pts, flags[: len(pts)], why

    def down(om, side, lv, heading=-1):
        """Trace from (Ω, lv) on `side`'s boundary; past a stall, solve at fixed levels and
        go on from the first clear solution.  Returns (points, flags, reason)."""
        pts, flags, why = trace(om, lv, heading)
        if why != "the trace stalled":
            return pts, flags, why
        # the direction at the stall: a trace that went round the bottom of a damped
        # tongue heads up the other side
        if len(pts) > 1 and pts[-1, 1] != pts[-2, 1]:
            heading = 1 if pts[-1, 1] > pts[-2, 1] else -1
        now = side if heading < 0 else -side
        more, more_flags, resume = bridge(pts, flags, now, heading)
        pts, flags = np.vstack([pts, more.reshape(-1, 2)]), flags + more_flags
        if resume is None:
            return pts, flags, why
        rest, rest_flags, why = down(resume[0], now, resume[1], heading)
        return np.vstack([pts, rest]), flags + rest_flags, why

    def bridge(pts, flags, side, heading):
        """Past a stall at the last of `pts` on `side`'s boundary: the boundary solved at
        fixed levels beyond it (in the direction `heading` of φac).  Returns (the points
        between the stall and the resume point, their flags, the resume point (Ω, φac) or
        None); notes what it did."""
        sv = float(pts[-1, 1])
        ref = {float(v): float(u) for u, v in pts[-3:]}  # φac → Ω, for predictions
        new = {}  # φac → (Ω or None, clear)
        why = {}  # φac → why it is not resolved

        def predict(lv):
            vs = sorted(ref)
            if len(vs) == 1:
                return ref[vs[0]]
            if vs[0] <= lv <= vs[-1]:
                return float(np.interp(lv, vs, [ref[v] for v in vs]))
            a, b = (vs[0], vs[1]) if lv < vs[0] else (vs[-2], vs[-1])
            return ref[b] + (lv - b) * (ref[b] - ref[a]) / (b - a)

        def attempt(lv, u=None):
            """Solve at φac = lv (or take the root u found there); True if clear."""
            raised = []

            def f(w):
                try:
                    return g(w, lv)
                except (*failures, ValueError):
                    raised.append(True)
                    raise

            if u is None:
                u = root_near(
                    f,
                    predict(lv),
                    1e-3 * scale[0],
                    -side,
                    doublings=6,
                    xtol=1e-9 * tip,
                    failures=failures + (ValueError,),
                )
            ok = u is not None and clear()
            new[lv] = (u, ok)
            if not ok:
                why[lv] = (
                    "the pair of multipliers is ambiguous (mixed with another mode's)"
                    if u is not None
                    else "g could not be evaluated"
                    if raised
                    else "g has no sign change near the prediction"
                )
            if u is not None:
                ref[lv] = u
            return ok

        if heading < 0:
            beyond = lambda v: v > floor  # noqa: E731
        else:
            beyond = lambda v: v < top  # noqa: E731
        resume, upper = None, (sv if flags[-1] else None)  # upper: the last unresolved
        lv, misses = sv + heading * dv, 0
        while beyond(lv):
            if attempt(lv):
                resume = lv
                break
            misses += 1
            if misses == 3 and heading < 0 and lv > 0.2 * top:
                # the predictions may be off: look for the interior at this level
                try:
                    r2 = interior(lv)
                    u = root(side, r2.x, lv, r2.fun) if r2.fun < 0 else None
                    if u is not None and attempt(lv, u):
                        resume = lv
                        break
                except (*failures, ValueError):
                    pass
            upper, lv = lv, lv + heading * dv
        if resume is not None and upper is not None:
            # narrow the unresolved stretch from the resolved side
            lower = resume
            for _ in range(2):
                mid = 0.5 * (lower + upper)
                if attempt(mid):
                    lower = mid
                else:
                    upper = mid

        def refine(a, b, depth=2):
            """Halve [a, b] (clear levels) while the chord misses the boundary's midpoint."""
            mid = 0.5 * (a + b)
            chord = ref[a] + (mid - a) * (ref[b] - ref[a]) / (b - a)
            if attempt(mid) and abs(ref[mid] - chord) > CHORD_TOL * tip and depth > 1:
                refine(a, mid, depth - 1)
                refine(mid, b, depth - 1)

        done = sorted(v for v in new if new[v][1])
        for a, b in zip(done, done[1:]):
            refine(a, b)
        # the points, in the order of the trace; a level with no root lies on the chord
        # between its positioned neighbours (nothing lies past the last positioned one)
        vs = sorted(ref)
        known = [ref[v] for v in vs]
        order = sorted(
            (v for v in new if v != resume and vs[0] <= v <= vs[-1]), key=lambda v: heading * v
        )
        points = np.array(
            [[new[v][0] if new[v][0] is not None else np.interp(v, vs, known), v] for v in order]
        )
        out_flags = [not new[v][1] for v in order]
        solved = sorted(v for v in new if new[v][1])
        unresolved = sorted(v for v in new if not new[v][1])
        name = "left" if side < 0 else "right"
        text = f"{name} boundary stalled at φac = {sv:.4g}"
        if solved:
            text += "; solved at fixed φac = " + ", ".join(f"{v:.4g}" for v in solved)
        for reason in dict.fromkeys(why[v] for v in unresolved):
            text += f"; {reason} at φac = " + ", ".join(
                f"{v:.4g}" for v in unresolved if why[v] == reason
            )
        text += f"; traced on from φac = {resume:.4g}" if resume is not None else "; not resumed"
        notes.append(text)
        if resume is None:
            return points, out_flags, None
        return points, out_flags, (ref[resume], resume)

    dv = FILL_STEP * top
    down_l, fl_l, why_l = down(left, -1, top)
    notes.append(f"left boundary: {why_l}")
    if why_l == "top":  # round the bottom and up the other side: one closed curve
        boundary, flags = down_l, fl_l
    else:
        down_r, fl_r, why_r = down(right, +1, top)
        notes.append(f"right boundary: {why_r}")
        # a trace that stalls low down is where the two boundaries close in on the tip
        closes = all(
            w == "tip" or d[-1, 1] < 0.25 * top for w, d in ((why_l, down_l), (why_r, down_r))
        )
        if not closes:
            notes.append("the boundaries were not followed to the bottom of the tongue")
        # a chord that no trace followed (to the tip, or across the bottom) carries an
        # uncertain place holder at its middle
        pl, pr = down_l[::-1], down_r
        if closes:
            t = np.array([tip, 0.0])
            parts = [[t]] + ([[0.5 * (t + pl[0])]] if why_l != "tip" else []) + [pl, pr]
            fparts = [[False]] + ([[True]] if why_l != "tip" else []) + [fl_l[::-1], fl_r]
            if why_r != "tip":
                parts.append([0.5 * (pr[-1] + t)])
                fparts.append([True])
        else:
            parts = [pl, pr, [0.5 * (pr[-1] + pl[0])]]
            fparts = [fl_l[::-1], fl_r, [True]]
        boundary = np.vstack(parts)
        flags = [f for part in fparts for f in part]
    boundary, flags = _clip_top(boundary, np.asarray(flags, bool), top)
    tongue = result(boundary, _threshold(boundary, floor), notes, flags)
    runs = tongue.uncertain_ranges()
    if runs:
        notes.append(
            "boundary not resolved (uncertain, dotted in the figure) at φac "
            + ", ".join(f"{a:.4g}–{b:.4g}" for a, b in runs)
        )
    return tongue


def _threshold(b, floor):
    """The lowest φac of the boundary: 0 if it reaches the floor (the tip), else the vertex
    of the parabola φac(Ω) through the lowest traced point and its two neighbours (the
    bottom of a damped tongue lies between traced points)."""
    i = int(np.argmin(b[:, 1]))
    low = float(b[i, 1])
    if low <= floor:
        return 0.0
    if 0 < i < len(b) - 1:
        u, v = b[i - 1 : i + 2, 0], b[i - 1 : i + 2, 1]
        if len(set(u)) == 3:
            c2, c1, c0 = np.polyfit(u, v, 2)
            if c2 > 0:
                return float(min(low, c0 - c1 * c1 / (4 * c2)))
    return low


def _clip_top(b, flags, top):
    """Replace points above `top` by the crossing of the segment with φac = top; a
    crossing is uncertain if either end of its segment is."""
    out, out_flags = [], []
    for i, p in enumerate(b):
        if p[1] <= top:
            out.append(p)
            out_flags.append(flags[i])
            continue
        for j in (i - 1, i + 1):
            if 0 <= j < len(b) and b[j][1] <= top:
                q = b[j]
                s = (top - q[1]) / (p[1] - q[1])
                out.append(q + s * (p - q))
                out_flags.append(flags[i] or flags[j])
    if not out:
        return np.zeros((0, 2)), np.zeros(0, bool)
    return np.array(out), np.array(out_flags, bool)


@dataclass(frozen=True, eq=False)
class StabilityChart(SummaryHTML):
    """The Arnold tongues of the membrane's harmonic response in the (Ω, φac) plane.

    Ω is the AC frequency (normalised); φac the AC amplitude (normalised like φdc).
    """

    tongues: list
    omega_range: tuple
    ac_max: float
    natural_frequencies: np.ndarray = field(repr=False)
    pressure: float = 0.0
    dc: float = 0.0
    conservative: bool = True
    stats: dict = field(default_factory=dict, repr=False)
    reductions: dict = field(default_factory=dict, repr=False)  # mode -> MathieuReduction

    def reduction_boundaries(self, mode: int, points: int = 30) -> np.ndarray | None:
        """First-order boundaries of mode `mode`'s principal tongue from its single-mode
        reduction (undamped): (points, 3) rows (φac, Ω_left, Ω_right); None if absent."""
        red = self.reductions.get(mode)
        if red is None:
            return None
        a = np.linspace(0.0, self.ac_max, points)
        if red.zeta > 0:  # start at the threshold
            a0 = 4 * red.zeta / max(red.modulation(1.0), 1e-300)
            if red.dc == 0.0:
                a0 = np.sqrt(a0)
            if a0 >= self.ac_max:
                return None
            a = a0 + (self.ac_max - a0) * np.linspace(0, 1, points) ** 2
        rows = [(x, *b) for x in a if (b := red.principal_tongue(x)) is not None]
        return np.array(rows) if rows else None

    def regions_at(self, omega: float, ac: float) -> list:
        """The tongues (mode, k) that contain (Ω, φac)."""
        return [(t.mode, t.k) for t in self.tongues if t.contains(omega, ac)]

    def tongue(self, mode: int, k: int = 1) -> Tongue:
        for t in self.tongues:
            if t.mode == mode and t.k == k:
                return t
        raise KeyError(f"no tongue for mode {mode}, k = {k} in the chart")

    def _summary_fields(self) -> dict:
        return {
            "tongues": len(self.tongues),
            "found": sum(t.found for t in self.tongues),
            "omega range": self.omega_range,
            "ac max": self.ac_max,
            "conservative": self.conservative,
        }

    def to_dict(self) -> dict:
        return {
            "omega_range": list(self.omega_range),
            "ac_max": self.ac_max,
            "pressure": self.pressure,
            "dc": self.dc,
            "conservative": self.conservative,
            "natural_frequencies": self.natural_frequencies.tolist(),
            "tongues": [t.to_dict() for t in self.tongues],
            "reductions": {
                str(n): {
                    "omega_n": r.omega_n,
                    "depth": r.depth,
                    "mean_depth": r.mean_depth,
                    "zeta": r.zeta,
                }
                for n, r in self.reductions.items()
            },
            "stats": self.stats,
        }

    def to_xarray(self):
        import xarray as xr

        rows = [(i, *p) for i, t in enumerate(self.tongues) for p in t.boundary]
        arr = np.array(rows) if rows else np.zeros((0, 3))
        unsure = np.concatenate([t.uncertain for t in self.tongues] + [np.zeros(0, bool)])
        ds = xr.Dataset(
            {
                "omega": ("point", arr[:, 1]),
                "ac": ("point", arr[:, 2]),
                "tongue": ("point", arr[:, 0].astype(int)),
                "uncertain": ("point", unsure),
                "tongue_mode": ("tongue_index", [t.mode for t in self.tongues]),
                "tongue_k": ("tongue_index", [t.k for t in self.tongues]),
                "tongue_tip": ("tongue_index", [t.tip for t in self.tongues]),
                "tongue_notes": ("tongue_index", ["; ".join(t.notes) for t in self.tongues]),
            },
            attrs={
                "pressure": self.pressure,
                "dc": self.dc,
                "ac_max": self.ac_max,
                "conservative": int(self.conservative),
            },
        )
        ds["uncertain"].attrs["description"] = (
            "the boundary is not resolved at this point (see Tongue.uncertain and the notes)"
        )
        return ds

    def plot(self, ax=None, marks=None, omega_scale=1.0, ac_scale=1.0, units=None):
        from ..plotting import plot_stability_chart

        return plot_stability_chart(
            self, ax=ax, marks=marks, omega_scale=omega_scale, ac_scale=ac_scale, units=units
        )


def _recipe(m: Membrane) -> tuple:
    """A picklable description of a membrane with a built-in material."""
    spec = m.material.name + "".join(
        (":" if i == 0 else ",") + f"{k}={v!r}"
        for i, (k, v) in enumerate(m.material.params.items())
    )
    return (m.prestretch, spec, m.electrode_mass, m.elements, m.order, m.quadrature)


def _tongue_job(job):
    """One tongue, in a worker process.  BLAS runs single-threaded there: the products are
    small (2n × n), and a threaded BLAS in every worker oversubscribes the cores (measured:
    the paper's map took 2.4 times as long)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return _tongue(job)


def _tongue(job):
    from ..materials import material_by_name

    recipe, pressure, dc, damping, n, k, tip, lo, hi, ac_max = job
    lam, spec, me, ne, p, nq = recipe
    membrane = Membrane(lam, material_by_name(spec), me, ne, p, nq)
    # the reduction predicts where the tongue leans to at φac_max (the mean of Φ² moves ω_n:
    # first order in the modulation when Φdc = 0) and, for k = 1, how wide it is there
    red = single_mode_reduction(membrane, pressure, dc, n, damping)
    shift = np.sqrt(max(1.0 + red.mean_depth * 0.5 * ac_max**2, 0.25))
    center = tip * shift
    width = SEARCH_WIDTH
    pt = red.principal_tongue(ac_max) if k == 1 else None
    if pt is not None:
        width = max(width, 0.75 * (pt[1] - pt[0]) / tip + 0.02)
    g = MembraneFloquetTest(
        membrane,
        pressure,
        dc,
        n,
        k,
        max(lo, 0.95 * (min(center, tip) - width * tip), 1e-3 * tip),
        damping,
    )
    return trace_tongue(
        g,
        tip,
        lo,
        hi,
        ac_max,
        mode=n,
        k=k,
        power=2 if dc == 0.0 else 1,
        damped=damping is not None,
        center=center,
        width=width,
    )


def tongue_tips(natural, dc, lo, hi, modes=7, orders=(1, 3)):
    """[(n, k, Ω_tip)]: AC frequencies where 2ω_n/k = Ω_e lies in [lo, hi], each (n, k)
    once (an order repeated in `orders` counts once)."""
    f = 1.0 if dc != 0.0 else 0.5  # Ω = Ω_e, or Ω_e/2 when Φdc = 0
    out = []
    for n in range(1, min(modes, len(natural)) + 1):
        for k in sorted(set(orders)):
            tip = 2 * natural[n - 1] / k * f
            if lo < tip < hi:
                out.append((n, k, float(tip)))
    return sorted(out, key=lambda r: r[2])


def stability_chart(
    membrane: Membrane,
    pressure: float,
    dc: float,
    omega_range: tuple,
    ac_max: float,
    *,
    damping=None,
    modes: int = 7,
    orders=(1, 3),
    workers: int | None = None,
    progress: bool = False,
) -> StabilityChart:
    """The period-doubling tongues of modes 1…`modes`, orders k in `orders` (odd; each
    order once, however often it is listed), whose tips fall in `omega_range`, up to
    φac = `ac_max`.  Tongues run in parallel."""
    from ..parallel import map_points

    try:
        lo, hi = omega_range
    except (TypeError, ValueError):
        raise InputError(f"omega_range must be (start, stop), got {omega_range!r}") from None
    lo, hi = check_finite("omega_range start", lo), check_finite("omega_range stop", hi)
    ac_max = check_finite("ac_max", ac_max)
    if not 0 < lo < hi:
        raise InputError(f"omega_range must satisfy 0 < start < stop, got {lo:g}:{hi:g}")
    if not ac_max > 0:
        raise InputError(f"ac_max must be above 0, got {ac_max:g}")
    if isinstance(modes, bool) or not isinstance(modes, (int, np.integer)) or modes < 1:
        raise InputError(f"modes must be an integer ≥ 1, got {modes!r}")
    if modes > membrane.n_dof:  # a tongue per mode: the mesh has n_dof of them
        raise InputError(
            f"modes must be in 1…{membrane.n_dof} (the natural frequencies of this mesh, "
            f"{membrane.mesh.elements} elements of order {membrane.order}), got {modes}"
        )
    try:
        ks = sorted(set(orders))
    except TypeError:
        raise InputError(f"orders must be a list of odd integers ≥ 1, got {orders!r}") from None
    if not ks or any(
        isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k % 2 == 0 or k < 1
        for k in ks
    ):
        raise InputError(f"orders must be odd integers ≥ 1 (period doubling), got {orders!r}")
    orders = tuple(int(k) for k in ks)
    t0 = time.perf_counter()
    pm = PeriodMap(membrane, pressure, dc, damping=damping, omega_min=lo)
    tips = tongue_tips(pm.natural, dc, lo, hi, modes, orders)
    recipe = _recipe(membrane)
    jobs = [(recipe, pressure, dc, damping, n, k, tip, lo, hi, ac_max) for n, k, tip in tips]
    tongues = map_points(_tongue_job, jobs, workers=workers, progress=progress, desc="tongues")
    reductions = {
        n: single_mode_reduction(membrane, pressure, dc, n, damping) for n, k, _ in tips if k == 1
    }
    return StabilityChart(
        tongues,
        (lo, hi),
        ac_max,
        pm.natural,
        float(pressure),
        float(dc),
        pm.conservative,
        {
            "elapsed_s": time.perf_counter() - t0,
            "tongues": len(tongues),
            "uncertain_points": int(sum(t.uncertain.sum() for t in tongues)),
            "excitation_period_at_tip": [excitation_period(t[2], dc) for t in tips],
        },
        reductions,
    )
