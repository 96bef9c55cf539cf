"""Equilibria under volume control (paper §3, Fig. 4; §7, Fig. 12).

The enclosed volume v (eq 3) is prescribed and the pressure P is the Lagrange
multiplier, which is well posed on both sides of the pressure peak.  Newton on
[∂Π/∂x = 0, v(x) = v*] with the bordered Jacobian (docs/numerics.md, Continuation).
All values are normalised (docs/model.md, Normalisation).
"""

from __future__ import annotations

import numpy as np

from ..errors import InadmissibleStateError, InputError, NumericalError
from ..membrane import Membrane, MembraneSpec, as_membrane
from ..solvers.bordered import solve_bordered
from .checks import integer_in
from .path import Path, path_point
from .path_stop import PathEnd


def solve_at_volume(membrane: Membrane, volume: float, voltage: float, guess, pressure_guess):
    """Equilibrium with prescribed enclosed volume v (eq 3); P is the multiplier.

    Newton on [∂Π/∂x = 0, v(x) = v*] with the bordered Jacobian
    [[K, F_P], [∇vᵀ, 0]], where F_P = ∂F/∂P = −∇v/(2π) (the load is −pv).
    Returns (x, P).
    """
    m = membrane
    x = np.array(guess, float)
    P = float(pressure_guess)
    for _ in range(30):
        F, K = m.residual_and_tangent(x, P, voltage)
        FP = m.dresidual_dpressure(x)
        gv = -2 * np.pi * FP  # ∇v
        c = m.volume(x) - volume
        if np.linalg.norm(F, np.inf) < 1e-11 and abs(c) < 1e-12 * max(1.0, volume):
            return x, P
        try:
            dx, dP = solve_bordered(K, m.bandwidth, FP, gv, 0.0, -F, -c)
        except np.linalg.LinAlgError:
            break
        x = x + dx
        P = P + float(dP)
    raise NumericalError(
        f"volume control did not converge at volume={volume:g}, "
        f"voltage={voltage:g}; use smaller volume steps"
    )


def states_at_volumes(
    membrane: Membrane, volumes, voltage: float = 0.0, stop_on_failure: bool = False
):
    """(x, P) at each of the increasing `volumes` by volume control, with sub-steps.

    Returns (states, pressures, note); with `stop_on_failure` a volume that
    cannot be reached ends the lists early, with the reason in `note`.
    """
    m = membrane
    vols = np.asarray(volumes, float)
    if np.any(vols <= 0) or np.any(np.diff(vols) <= 0):
        raise InputError("volumes must be positive and increasing", parameter="volumes")
    x = m.cap_state(vols[0] * 2 / (np.pi * m.prestretch**2))
    P = 0.0
    v_done = None
    states, pressures = [], []
    for v in vols:
        # sub-step from the last solved volume when a full step does not converge
        target, lo = v, v_done
        for _ in range(12):
            try:
                x_new, P_new = solve_at_volume(m, target, voltage, x, P)
            except NumericalError:
                if lo is None:
                    raise
                target = 0.5 * (lo + target)
                continue
            x, P, lo = x_new, P_new, target
            if target == v:
                break
            target = v
        else:
            msg = (
                f"volume control failed at volume={v:g}, voltage={voltage:g} even with "
                "sub-steps; the apex may have localised (electromechanical thinning)"
            )
            if stop_on_failure and len(states) >= 2:
                return states, pressures, msg
            raise NumericalError(msg)
        v_done = v
        states.append(x)
        pressures.append(P)
    return states, pressures, ""


def volume_path(
    membrane: Membrane | MembraneSpec,
    volumes,
    voltage: float = 0.0,
    *,
    count: int = 1,
    stop_on_failure: bool = False,
    harmonics=None,
    progress=None,
) -> Path:
    """Equilibria at the given enclosed volumes v (increasing, units A³), fixed voltage φ.

    With `stop_on_failure`, a volume that cannot be reached (past the peak under
    voltage the apex can thin without bound: electromechanical localisation)
    ends the path there, with the reason in `Path.note`, instead of raising.
    `harmonics`: what each point's stability under pressure control is checked against
    (default 0 … 8, see `path.path_point`).  `progress`: None, or called as
    ``progress("points", done, total)`` after each point's frequencies and stability.
    """
    m = as_membrane(membrane)
    integer_in("count", count, 1, m.n_dof - 1)
    states, pressures, note = states_at_volumes(m, volumes, voltage, stop_on_failure)
    end = PathEnd.VOLUME_FAILED if note else None
    for i, x in enumerate(states):
        try:
            m.check_admissible(x, voltage, where=f"the path point at volume {volumes[i]:.6g}")
        except InadmissibleStateError as exc:
            if i < 2:
                raise
            states, pressures = states[:i], pressures[:i]
            end, note = PathEnd.MATERIAL_LIMIT, f"stopped at the material's limit: {exc}"
            break
    data = []
    for x, P in zip(states, pressures):
        data.append((m.prestretch, P, voltage) + path_point(m, x, P, voltage, count, harmonics))
        if progress is not None:
            progress("points", len(data), len(states))
    return Path.from_rows(m, "volume", data, [], states, note, end, harmonics)
