"""The period map of the forced membrane and its derivative, the monodromy matrix.

Under static P and Φ = Φdc + Φac sin Ωt (eq 24) the membrane is forced with the period of
Φ², the *excitation period* T_e = 2π/Ω (π/Ω when Φdc = 0, eq 25).  The period map
y = (x, v) ↦ Φ(y) advances a state by k·T_e with velocity Verlet (`membrane.integrator`),
and its derivative ∂Φ/∂y (the monodromy) comes from the compiled variational equations;
its fixed points are the periodic orbits (`shooting`, `periodic`).

The time step is that of the dynamics (`response.time_step`): stable (cfl·2/ω_max) and
resolving the forcing (`response.STEPS_PER_PERIOD` steps per period 2π/Ω, at least), fitted
so that a whole number of steps spans the period; the map is therefore the exact map of the
same discrete dynamics `integrate` steps.  See docs/model.md for the normalisation.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from ..errors import InputError, NumericalError, check_finite
from ..membrane import Membrane, MembraneSpec, as_membrane
from ..membrane.integrator import Integrator
from ..solvers import banded
from .integrate import check_motion_state
from .solve import solve_equilibrium
from .time_steps import (
    FREQUENCY,
    STEPS_PER_PERIOD,
    check_cfl,
    check_steps_per_period,
    quantity_error,
    stable_time_step,
    time_step,
)

#: The most time steps per orbit of a period map (each step also carries the 2n tangent
#: vectors: about 1e6 steps is already minutes of CPU).
MAX_ORBIT_STEPS = 10**6
#: The highest Ω a period map takes, as a multiple of the mesh's highest natural frequency
#: ω_max.  The mesh represents no mode above ω_max: far above it every modal response falls
#: as (ω_n/Ω)², the step is set by the forcing alone, and the orbit reflects the truncation
#: of the mesh rather than the membrane.  At 100·ω_max the modal responses are ≤ 1e-4 of
#: their static values; beyond about 1e8·ω_max they fall below rounding and the orbit is the
#: static state itself (amplitude 0 after 0 Newton steps), a degenerate result.  Above the
#: bound Ω is refused.
OMEGA_MAX_FACTOR = 100.0


def excitation_period(omega: float, voltage: float) -> float:
    """T_e = 2π/Ω, or π/Ω when the DC part Φdc (`voltage`) is 0 (Φ² then has twice the
    frequency, eq 25); Ω and T_e normalised (docs/model.md)."""
    return (np.pi if voltage == 0.0 else 2 * np.pi) / omega


class PeriodMap:
    """The period map of the membrane under P and Φdc + Φac sin Ωt, with its derivative.

    Parameters
    ----------
    membrane : a `Membrane` or a `MembraneSpec` (use the dynamics mesh,
        `MeshSpec.named("dynamics")`).
    pressure, voltage : static P and the DC part Φdc (normalised, docs/model.md).
    damping : optional `Damping` (C = αM + βK₀ from the static state at (P, Φdc)).
    periods : k, the orbit period in excitation periods.
    omega_min : the lowest Ω this map will be used at; it fixes the number of steps per
        orbit so that dt ≤ cfl·2/ω_max and dt ≤ 2π/(N·Ω) there, N = `steps_per_period`
        (≥ 40, default `response.STEPS_PER_PERIOD`).  The step count is then held fixed, so
        the map is smooth in Ω, and at higher Ω the step is only finer.
    steps : the number of steps per orbit, overriding the above (at most `MAX_ORBIT_STEPS`).
    """

    def __init__(
        self,
        membrane: Membrane | MembraneSpec,
        pressure: float,
        voltage: float,
        *,
        damping=None,
        periods: int = 1,
        omega_min: float = 1.0,
        steps: int | None = None,
        cfl: float = 0.5,
        steps_per_period: int = STEPS_PER_PERIOD,
    ):
        m = as_membrane(membrane, "dynamics")
        if not (isinstance(periods, (int, np.integer)) and periods >= 1):
            raise InputError(
                f"periods must be an integer ≥ 1, got {periods!r}", parameter="periods"
            )
        omega_min = check_finite("omega", omega_min)
        if omega_min <= 0:
            raise InputError(f"omega must be > 0, got {omega_min:g}", parameter="omega")
        cfl = check_cfl(cfl)
        check_steps_per_period(steps_per_period)
        if steps is not None and not (
            isinstance(steps, (int, np.integer)) and not isinstance(steps, bool) and steps >= 1
        ):
            raise InputError(f"steps must be an integer ≥ 1, got {steps!r}", parameter="steps")
        self.membrane = m
        self.pressure = check_finite("pressure", pressure)
        self.voltage = check_finite("voltage", voltage)
        self.periods = int(periods)
        self.static = solve_equilibrium(m, pressure, voltage)
        xs = self.static.x
        dt_stable, self.omega_max = stable_time_step(m, xs, pressure, voltage, cfl)
        self.check_omega(omega_min)
        # a whole number of steps per excitation period, so the map of one period is part of it
        Te = excitation_period(omega_min, self.voltage)
        dt = time_step(dt_stable, omega_min, steps_per_period)
        per = float(np.ceil(Te / dt))
        if steps is None and self.periods * per > MAX_ORBIT_STEPS:
            raise InputError(
                f"an orbit at omega = {omega_min:g} needs {self.periods * per:.3g} time steps, "
                f"more than the {MAX_ORBIT_STEPS:.0e} allowed: raise the lowest omega",
                parameter="omega",
            )
        self.steps = int(steps) if steps else self.periods * int(per)
        if self.steps > MAX_ORBIT_STEPS:
            raise InputError(
                f"steps must be at most {MAX_ORBIT_STEPS:.0e}, got {steps!r}", parameter="steps"
            )
        self.n = m.n_dof
        ub = m.bandwidth
        M = m.mass()
        #: the mass matrix M (dense, n × n)
        self.mass = banded.to_dense(M, ub)
        self.damping = damping if damping is not None and damping.ratio > 0 else None
        K0 = m.residual_and_tangent(xs, pressure, voltage)[1]
        #: the tangent at the static state (dense), and its modes: natural frequencies ω_n
        #: and mass-normalised shapes ψ_n (columns)
        self.stiffness = banded.to_dense(K0, ub)
        w2, self.modes = eigh(self.stiffness, self.mass)
        self.natural = np.sqrt(np.abs(w2))
        #: ω_n² (signed: negative for a statically unstable mode) and the modal damping
        #: c_n = α + βω_n² of C = αM + βK₀ (0 without damping), for `krylov.LinearMap`
        self.omega_squared = w2
        self.modal_damping = np.zeros(self.n)
        C = None
        if self.damping is not None:
            alpha, beta = self.damping.coefficients(self.natural)
            C = alpha * M + beta * K0
            self.modal_damping = alpha + beta * w2
        self._integrator = Integrator(m, damping=C)

    @property
    def omega_limit(self) -> float:
        """The highest Ω this map takes: `OMEGA_MAX_FACTOR` · ω_max of the mesh."""
        return OMEGA_MAX_FACTOR * self.omega_max

    def check_omega(self, omega: float):
        """Refuse Ω above `omega_limit` (InputError naming omega and the range)."""
        if not omega <= self.omega_limit:
            raise quantity_error(
                "omega must be in (0, {limit}] ("
                f"{OMEGA_MAX_FACTOR:g} × the highest natural frequency of the mesh, "
                "{wmax}), got {omega}: far above the mesh's spectrum the orbit reflects "
                "its truncation, not the membrane",
                limit=(FREQUENCY, self.omega_limit),
                wmax=(FREQUENCY, self.omega_max),
                omega=(FREQUENCY, float(omega)),
            )

    @property
    def conservative(self) -> bool:
        """True without damping: the map is symplectic and nothing decays."""
        return self.damping is None

    def period(self, omega: float) -> float:
        return self.periods * excitation_period(omega, self.voltage)

    def static_state(self) -> np.ndarray:
        """y = (x_s, 0): the static equilibrium at (P, Φdc), at rest."""
        return np.concatenate([self.static.x, np.zeros(self.n)])

    def __call__(
        self,
        y,
        omega,
        ac,
        tangent=True,
        t0=0.0,
        record=False,
        states=False,
        strict=False,
        directions=None,
    ):
        """Φ(y) after one orbit period, and the monodromy ∂Φ/∂y (None unless `tangent`).

        With `directions` (2n × m, or one 2n-vector), the second item is ∂Φ/∂y · directions
        (2n × m) instead: the Jacobian-vector products of Newton–Krylov shooting
        (`krylov`), carried as m tangent vectors (in band form for a few of them,
        `membrane.integrator.banded_tangents`).  With `record`, also z(0) at every step
        (returns a third item); with `states` too, x at every step (a fourth item,
        steps + 1 rows).  A motion that becomes inadmissible raises NumericalError (so that
        Newton's line search can back off), or with `strict` the membrane's
        InadmissibleStateError if it left the material's domain.
        """
        self.check_omega(omega)
        n = self.n
        x = np.array(y[:n], float)
        v = np.array(y[n:], float)
        if directions is not None:
            D = np.asarray(directions, float).reshape(2 * n, -1)
            dX, dV = D[:n].T.copy(), D[n:].T.copy()  # carried in place: never the caller's
            tangent = True
        else:
            m = 2 * n if tangent else 0
            dX = np.zeros((m, n))
            dV = np.zeros((m, n))
            for j in range(min(m, n)):
                dX[j, j] = 1.0
                dV[n + j, j] = 1.0
        N = self.steps
        dt = self.period(omega) / N
        t = t0 + np.arange(N + 1) * dt
        P = np.full(N + 1, self.pressure)
        phi = self.voltage + ac * np.sin(omega * t)  # as `LoadHistory.sinusoidal` feeds integrate
        done, rec = self._integrator.period_map(x, v, dX, dV, dt, P, phi, states=states)
        apex, xs = rec.apex, rec.samples
        if done < N:
            phi = self.voltage + ac * np.sin(omega * (t0 + (done + 1) * dt))
            where = f"t = {t0 + (done + 1) * dt:.4g} of the period at Ω={omega:g}, φac={ac:g}"
            if strict:
                check_motion_state(self.membrane, x, abs(phi), where)
            raise NumericalError(
                f"the motion became inadmissible (a stretch reached 0 or the state left the "
                f"material's domain) at {where}: the membrane may snap dynamically; try smaller "
                "loads"
            )
        out = np.concatenate([x, v])
        mon = None
        if tangent:
            # row j of (dX, dV) is the image of unit vector j: the columns of ∂Φ/∂y
            mon = np.concatenate([dX, dV], axis=1).T
        if states:
            return out, mon, apex, xs
        return (out, mon, apex) if record else (out, mon)
