"""Matrix-free periodic orbits: Newton–Krylov shooting and Arnoldi Floquet multipliers.

The dense monodromy ∂Φ/∂y of the period map (`period_map.PeriodMap`) carries 2n tangent
vectors through every time step, so its cost grows as n²–n³.  Here only its products
with vectors are used, ∂Φ/∂y · v, each one tangent vector carried in band form through the
same compiled steps (`membrane.tangents`: the same discrete variational equation, so the
products are exact to rounding), at a cost linear in n:

- Newton's correction solves (∂Φ/∂y − I) δy = −(Φ(y) − y) by GMRES
  (`scipy.sparse.linalg.gmres`);
- the Floquet multipliers nearest a target σ (−1 for period doubling, +1 for a fold or
  symmetry breaking) come from shift-invert Arnoldi (`scipy.sparse.linalg.eigs`) with the
  inner solves with ∂Φ/∂y − σI by GMRES too.

Both are preconditioned by `LinearMap`: the period map of the linearised, unforced
membrane about the static state, (x, v) ↦ exp over N discrete velocity-Verlet steps of
q̈_j + c_j q̇_j + ω_j² q_j = 0 in the modal coordinates q = Ψᵀ M δx of K₀ (mass-normalised
shapes Ψ, ω_j² and c_j = α + βω_j² from `PeriodMap`).  It is exact at φac = 0, so the
preconditioned operator differs from I by O(φac) and the orbit's amplitude, and GMRES
needs a number of products that does not grow with the mesh (a few near-resonant modes
are outliers it resolves in a few more).  Its cost is two dense n × n modal transforms,
negligible beside a period of time steps on the meshes used.
"""

from __future__ import annotations

import numpy as np

from ..errors import NumericalError
from .period_map import PeriodMap


def verlet_step_matrix(w2, c, dt):
    """The one-step matrices of damped velocity Verlet for q̈ + c q̇ + w2 q = 0 on (q, q̇),
    stacked (len(w2) × 2 × 2): a = −w2 q − c q̇, q̇½ = q̇ + ½dt a, q' = q + dt q̇½,
    (1 + ½dt c) q̇' = q̇½ − ½dt w2 q' (`membrane.stepping`)."""
    h = 0.5 * dt
    S = np.empty((w2.size, 2, 2))
    vq, vp = -h * w2, 1.0 - h * c  # q̇½ = vq q + vp q̇
    S[:, 0, 0] = 1.0 + dt * vq
    S[:, 0, 1] = dt * vp
    S[:, 1, 0] = (vq - h * w2 * S[:, 0, 0]) / (1.0 + h * c)
    S[:, 1, 1] = (vp - h * w2 * S[:, 0, 1]) / (1.0 + h * c)
    return S


#: GMRES restarts after this many products (its basis is RESTART vectors of 2n entries).
RESTART = 80
#: A GMRES solve stalled by rounding is accepted within this factor of its tolerance: the
#: products carry the rounding of a whole period of steps (~1e-12 relative on the paper's
#: meshes), so a 1e-12 solve can stall a little above it.
ACCEPT = 100.0


class LinearMap:
    """The period map of the linearised, unforced membrane at Ω (see module doc), and
    solves with it shifted: (Φ_lin − σI)⁻¹ r, a preconditioner for ∂Φ/∂y − σI."""

    def __init__(self, pm: PeriodMap, omega: float):
        n = pm.n
        dt = pm.period(omega) / pm.steps
        S = verlet_step_matrix(pm.omega_squared, pm.modal_damping, dt)
        self.power = np.linalg.matrix_power(S, pm.steps)  # n × 2 × 2
        self.psi = pm.modes
        self.dual = pm.modes.T @ pm.mass  # q = Ψᵀ M δx
        self.n = n

    def multipliers(self) -> np.ndarray:
        """The 2n multipliers of the linear map (the e^{±iω_j T} of the discrete steps)."""
        return np.linalg.eigvals(self.power).reshape(-1)

    def solve(self, r, sigma: float = 1.0):
        """(Φ_lin − σI)⁻¹ r for r = (δx, δv), mode by mode (a mode whose multiplier is σ to
        rounding is left unscaled: the operator is singular there)."""
        n = self.n
        q = self.dual @ r[:n]
        p = self.dual @ r[n:]
        A = self.power - sigma * np.eye(2)
        det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
        scale = np.abs(A).max(axis=(1, 2)) ** 2
        ok = np.abs(det) > 1e-14 * np.maximum(scale, 1e-300)
        det = np.where(ok, det, 1.0)
        sq = np.where(ok, (A[:, 1, 1] * q - A[:, 0, 1] * p) / det, q)
        sp = np.where(ok, (-A[:, 1, 0] * q + A[:, 0, 0] * p) / det, p)
        return np.concatenate([self.psi @ sq, self.psi @ sp])


class Monodromy:
    """∂Φ/∂y at one orbit point, matrix-free: `matvec` carries one tangent vector through
    the period (`PeriodMap` with `directions`); `dense` builds the whole matrix in one pass
    (2n tangent vectors), `near` the multipliers nearest a target by Arnoldi.
    `products` counts the tangent vectors carried so far."""

    def __init__(self, pm: PeriodMap, y, omega: float, ac: float):
        self.pm, self.y, self.omega, self.ac = pm, np.array(y, float), omega, ac
        self.shape = (2 * pm.n, 2 * pm.n)
        self.products = 0
        self._linear = None

    @property
    def linear(self) -> LinearMap:
        if self._linear is None:
            self._linear = LinearMap(self.pm, self.omega)
        return self._linear

    def matvec(self, v):
        self.products += 1
        return self.pm(self.y, self.omega, self.ac, directions=v)[1][:, 0]

    def dense(self) -> np.ndarray:
        """The whole monodromy (2n × 2n), one pass with 2n tangent vectors."""
        self.products += self.shape[0]
        return self.pm(self.y, self.omega, self.ac)[1]

    def solve(self, b, sigma=1.0, rtol=1e-12, maxiter: int | None = None, strict=True):
        """x with (∂Φ/∂y − σI) x = b by preconditioned GMRES (`gmres_solve`)."""
        return gmres_solve(
            lambda v: self.matvec(v) - sigma * v,
            lambda r: self.linear.solve(r, sigma),
            b,
            rtol,
            maxiter or self.shape[0],
            strict,
        )

    def near(self, sigma: float, k: int = 4, tol: float = 1e-12):
        """The k Floquet multipliers nearest σ and their eigenvectors (columns), by
        shift-invert Arnoldi on (∂Φ/∂y − σI)⁻¹ (`scipy.sparse.linalg.eigs`).

        Where a multiplier lies very near σ the inner GMRES solves stall above `tol`; their
        iterates are taken, and every eigenpair found is then checked by its true residual
        ‖∂Φ/∂y·v − μv‖ ≤ `EIGEN_CHECK`·‖v‖.  NumericalError if ARPACK does not converge or
        a pair fails the check.
        """
        from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, LinearOperator, eigs

        N = self.shape[0]
        k = min(k, N - 2)
        A = LinearOperator(self.shape, matvec=self.matvec, dtype=float)
        inv = LinearOperator(
            self.shape, matvec=lambda b: self.solve(b, sigma, tol, strict=False), dtype=float
        )
        start = self.linear.solve(np.ones(N), sigma)
        try:
            mu, vec = eigs(A, k=k, sigma=sigma, OPinv=inv, v0=start, tol=tol, ncv=min(N, 2 * k + 2))
        except (ArpackNoConvergence, ArpackError) as exc:
            raise NumericalError(f"Arnoldi found no multipliers near {sigma:g}: {exc}") from None
        for m, v in zip(mu, vec.T):
            w = self.matvec(v.real) + 1j * self.matvec(v.imag)
            if not np.linalg.norm(w - m * v) <= EIGEN_CHECK * np.linalg.norm(v):
                raise NumericalError(
                    f"Arnoldi's multiplier {m:.6g} near {sigma:g} failed its check"
                )
        order = np.argsort(np.abs(mu - sigma))
        return mu[order], vec[:, order]


#: The largest relative residual ‖∂Φ/∂y·v − μv‖/‖v‖ of an eigenpair `Monodromy.near` returns.
EIGEN_CHECK = 1e-7


def product_budget(n: int) -> int:
    """The GMRES products a Newton–Krylov correction may take on n unknowns before the
    whole monodromy (2n tangent vectors in one pass, whose products are dense or banded)
    is the cheaper way: measured, one pass with the whole monodromy costs about n/2
    single products on 79 unknowns (benchmarks/periodic_speed.py)."""
    return max(20, n // 2)


def _correction(J: Monodromy, G, eta: float):
    """δy with (∂Φ/∂y − I) δy = −G: GMRES to η within `product_budget`, else the whole
    monodromy's dense solve."""
    try:
        return J.solve(-G, 1.0, rtol=eta, maxiter=product_budget(J.pm.n))
    except NumericalError:
        return np.linalg.solve(J.dense() - np.eye(G.size), -G)


def dense_monodromy(mon) -> np.ndarray:
    """The monodromy as an array: `mon` itself, or a `Monodromy` formed whole."""
    return mon.dense() if isinstance(mon, Monodromy) else np.asarray(mon)


def gmres_solve(apply, precondition, b, rtol, maxiter, strict=True):
    """x with apply(x) = b by right-preconditioned GMRES (`scipy.sparse.linalg.gmres` on
    A P⁻¹, x = P⁻¹ u, restarted every `RESTART` products) to ‖b − A x‖ ≤ rtol·‖b‖, or
    within `ACCEPT` of it where rounding in the products stalls it.  Raises NumericalError
    if it gets to neither in `maxiter` products (with `strict`; else returns the iterate)."""
    from scipy.sparse.linalg import LinearOperator, gmres

    N = b.size
    AP = LinearOperator((N, N), matvec=lambda u: apply(precondition(u)), dtype=float)
    restart = min(RESTART, maxiter)
    u, info = gmres(AP, b, rtol=rtol, atol=0.0, restart=restart, maxiter=-(-maxiter // restart))
    x = precondition(u)
    if info != 0 and strict:
        r = np.linalg.norm(b - apply(x)) / max(np.linalg.norm(b), 1e-300)
        if not r <= ACCEPT * rtol:
            raise NumericalError(
                f"GMRES did not converge in {maxiter} products (relative residual {r:.2e})"
            )
    return x


def newton_krylov(pm: PeriodMap, omega: float, ac: float, guess=None, tol=1e-10, maxiter=25):
    """Newton on Φ(y) − y = 0 with GMRES for each correction (see module doc).

    The same iteration as `shooting.shoot` (a damped step where the full one grows the
    residual); each linear solve is inexact, to a relative residual η = min(10⁻², ‖G‖),
    so that Newton stays quadratic.  GMRES gets `product_budget` products; where it needs
    more (a strong forcing or a large amplitude detunes the linear-map preconditioner),
    the step is solved with the whole monodromy instead, which costs about as much.
    Returns (y, `Monodromy` at y, iterations, residual, products) — products the number
    of tangent vectors carried.
    """
    y = pm.static_state() if guess is None else np.array(guess, float)
    products = 0
    yT = pm(y, omega, ac, tangent=False)[0]
    res = np.inf
    for it in range(maxiter + 1):
        if yT is None:  # every damped try left the domain: go on from the shortest step
            yT = pm(y, omega, ac, tangent=False)[0]
        G = yT - y
        res = float(np.linalg.norm(G)) / (1.0 + float(np.linalg.norm(y)))
        if not np.isfinite(res):
            break
        J = Monodromy(pm, y, omega, ac)
        if res <= tol:
            return y, J, it, res, products
        dy = _correction(J, G, float(np.clip(res, 1e-12, 1e-2)))
        products += J.products
        s, yT = 1.0, None
        for _ in range(6):
            try:
                y1T = pm(y + s * dy, omega, ac, tangent=False)[0]
            except NumericalError:
                s *= 0.5
                continue
            r1 = np.linalg.norm(y1T - y - s * dy) / (1.0 + np.linalg.norm(y + s * dy))
            yT = y1T
            if r1 < res or s < 0.1:
                break
            s *= 0.5
            yT = None
        y = y + s * dy
    raise NumericalError(
        f"shooting did not converge at Ω={omega:g}, φac={ac:g} (residual {res:.2e} after "
        f"{maxiter} Newton–Krylov steps); start from a nearer orbit or continue from a "
        "smaller φac"
    )
