"""`solve_equilibrium`: the static equilibrium at given (λ0, P, φ) (paper §3).

The state is the stable one reached by loading along s·(P, φ), s: 0 → 1, from the
flat prestretched state (`loading`), past limit points of the loading path by
arclength continuation (`through_limit`); a load beyond the critical state is refused
naming it (`critical.beyond_critical`).  docs/numerics.md, Equilibrium, tells the method.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..membrane import Membrane, MembraneSpec, as_membrane
from .checks import finite, loads
from .critical import beyond_critical
from .equilibrium import Equilibrium
from .harmonic_stability import harmonic_numbers
from .loading import equilibrium_by_loading


def solve_equilibrium(
    membrane: Membrane | MembraneSpec,
    pressure: float,
    voltage: float = 0.0,
    *,
    initial=None,
    min_step: float = 1e-3,
    stretch_limit: float | None = None,
    harmonics=None,
) -> Equilibrium:
    """Equilibrium of `membrane` under pressure P and voltage φ (normalised).

    The state is the stable one reached by loading along s·(P, φ), s: 0 → 1,
    from the flat prestretched state: by load stepping while it converges, then,
    past a limit point of the loading path, by pseudo-arclength continuation to
    the first stable state at the requested load (`Equilibrium.branch` and
    `Equilibrium.note` say which).

    Parameters
    ----------
    membrane : Membrane or MembraneSpec
    pressure : float
        P = pA/(μH) ≥ 0 (dimensionless).
    voltage : float
        φ = Φ/(H√(μ/ε)) ≥ 0 (dimensionless).
    initial : array, optional
        A starting state vector (e.g. a neighbouring solution); tried first
        with a full step, and the result (branch "initial") is the stable
        state Newton reaches from it.
    min_step : float
        Load-step fraction, in (0, 0.5], below which stepping hands over to
        arclength continuation.
    stretch_limit : float, optional
        Apex stretch λ1 = λ2 at which the continuation gives up looking for a
        return of the load (default: the material's equibiaxial limit, e.g.
        the Gent lock; for a material without one, max(10, 3λ0)).
    harmonics : optional
        What `Equilibrium.stable` checks on first use (default 0 … 8, `harmonic_numbers`);
        the loading follows the axisymmetric branch (see `Equilibrium.unstable_harmonics`).

    Raises
    ------
    InputError
        An argument out of range (`InputError.parameter` names it).
    NoEquilibriumError
        No stable equilibrium at this load: the loading path passes the
        critical state and never regains the load (beyond the critical state).
    NumericalError
        Neither stepping nor continuation could follow the loading path.
    """
    m, ns = as_membrane(membrane), None if harmonics is None else harmonic_numbers(harmonics)
    P, phi = loads(pressure, voltage)
    P, phi = P + 0.0, phi + 0.0  # a given −0.0 is 0.0 (no "-0" in outputs)
    min_step = finite("min_step", min_step)
    if not 0.0 < min_step <= 0.5:
        raise InputError(f"min_step must be in (0, 0.5], got {min_step:g}", parameter="min_step")
    if stretch_limit is not None:
        stretch_limit = finite("stretch_limit", stretch_limit)
        if not stretch_limit > 1.0:
            raise InputError(
                f"stretch_limit must be a finite number > 1, got {stretch_limit:g}",
                parameter="stretch_limit",
            )
    if initial is not None:
        initial = np.asarray(initial, float)
        if initial.shape != (m.n_dof,):
            raise InputError(
                f"initial must be a state vector of {m.n_dof} entries, got shape {initial.shape}",
                parameter="initial",
            )
    return equilibrium_by_loading(
        m,
        P,
        phi,
        explain=beyond_critical,
        initial=initial,
        min_step=min_step,
        stretch_limit=stretch_limit,
        harmonics=ns,
    )
