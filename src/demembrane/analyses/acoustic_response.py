"""The acoustic frequency response of a DE loudspeaker (paper §6): SPL, harmonics, THD.

`acoustic_response` finds the periodic steady state at each AC frequency
(`acoustic_orbit.run_point`: shooting with viscous damping, settled time integration with
viscoelastic branches), spread over the local pool (`parallel.map_points`), and gives the
harmonics of the volume velocity and of the on-axis pressure (`acoustic`), the THD and the
subharmonic.  A point whose steady state is not found is marked and the sweep goes on.
"""

from __future__ import annotations

import time
from functools import partial

import numpy as np

from ..errors import InputError, NumericalError, check_finite
from ..parallel import map_points
from .acoustic import check_distance, check_model
from .acoustic_orbit import ACOUSTIC_STEPS_PER_PERIOD, AcousticSettings, run_point
from .acoustic_result import AcousticResponse, excitation_note

#: The most drive frequencies of one call.
MAX_FREQUENCIES = 20000
#: The most harmonics K (k = 1…K) analysed.
MAX_HARMONICS = 30


def acoustic_response(
    setup_or_case,
    frequencies,
    distance=None,
    model: str = "infinite_baffle",
    harmonics: int = 10,
    *,
    air_density: float | None = None,
    sound_speed: float | None = None,
    scales=None,
    workers: int | None = None,
    progress: bool = False,
    steps_per_period: int = ACOUSTIC_STEPS_PER_PERIOD,
) -> AcousticResponse:
    """Volume velocity, on-axis pressure, harmonics and THD at each drive frequency.

    `setup_or_case` is a `Case` (`load_case`: `frequencies` of the AC voltage in Hz,
    `distance` in m, default the case's listening distance or 1 m; the air from the case,
    default 1.2 kg/m³ and 343 m/s; the dynamics mesh) or a normalised `Setup` (its own
    mesh: use the dynamics one; `frequencies` Ω in √(μ/ρ)/A,
    `distance` in A, and `air_density` ρ₀/ρ and `sound_speed` c/√(μ/ρ) required; `scales`
    optional, for SPL).  The drive is Φdc + Φac sin Ωt from the set-up's loads (eq 24);
    `model` is "infinite_baffle" (Rayleigh integral, default) or "monopole" (`acoustic`);
    harmonics k = 1…`harmonics` of Ω_e (Ω, or 2Ω when Φdc = 0, eq 25).  `workers`: local
    processes (default all cores; 1: in this process).  `steps_per_period`: time steps per
    excitation period 2π/Ω_e, at least (`acoustic_orbit.ACOUSTIC_STEPS_PER_PERIOD`).
    """
    t0 = time.perf_counter()
    setup, omegas, d, air, scales, band = _inputs(
        setup_or_case, frequencies, distance, air_density, sound_speed, scales
    )
    model = check_model(model)
    if not (isinstance(harmonics, (int, np.integer)) and 1 <= harmonics <= MAX_HARMONICS):
        raise InputError(
            f"harmonics must be an integer in 1…{MAX_HARMONICS}, got {harmonics!r}",
            parameter="harmonics",
        )
    loads = setup.loads
    settings = AcousticSettings(
        setup.membrane, float(loads.pressure), float(loads.voltage),
        float(loads.ac), d, air[0], air[1], model, int(harmonics), setup.damping,
        setup.viscoelastic, steps_per_period,
    )  # fmt: skip
    natural = _natural(settings)
    tongues = principal_tongues(settings)
    points = map_points(
        partial(run_point, settings), list(omegas), workers=workers, progress=progress,
        desc="acoustic",
    )  # fmt: skip
    notes = [excitation_note(settings.voltage, settings.ac)]
    if settings.viscoelastic is not None:
        notes.append(
            "viscoelastic branches: each steady state by settled time integration (shooting "
            "carries no internal state of the branches)"
        )
    failed = [p for p in points if not p.converged]
    if failed and len(failed) == len(points):  # nothing computed: not a result (as `sweep`)
        raise NumericalError(
            f"no steady state at any of the {len(points)} frequencies; the first: "
            f"{failed[0].message}"
        )
    if failed:
        notes.append(f"{len(failed)} of {len(points)} points found no steady state (marked)")
    stats = {"elapsed_s": time.perf_counter() - t0, "points": len(points)}
    return AcousticResponse(points, settings, natural, scales, band, notes, stats, tongues)


def _inputs(obj, frequencies, distance, air_density, sound_speed, scales):
    """(Setup on the dynamics mesh, Ω array, d, (ρ₀/ρ, c/√(μ/ρ)), scales, band), all
    normalised, from a Case (SI) or a Setup (normalised), each input checked."""
    f = np.atleast_1d(np.asarray(frequencies, float))
    if f.ndim != 1 or f.size == 0 or f.size > MAX_FREQUENCIES:
        raise InputError(
            f"frequencies must be 1 to {MAX_FREQUENCIES} values, got {f.size}",
            parameter="frequencies",
        )
    if not (np.all(np.isfinite(f)) and np.all(f > 0)):
        bad = f[~(np.isfinite(f) & (f > 0))][0]
        raise InputError(
            f"frequencies must be finite and > 0, got {bad:g}", parameter="frequencies"
        )
    if hasattr(obj, "to_setup") and hasattr(obj, "scales"):  # a `cases.Case` (SI)
        s = obj.scales
        d = obj.listening_distance or 1.0 if distance is None else distance
        d = check_distance(d) / s.length
        air = s.air(
            check_finite("air_density", air_density or obj.air_density),
            check_finite("sound_speed", sound_speed or obj.sound_speed),
        )
        setup = obj.to_setup("dynamics")
        return setup, np.asarray(s.to_omega_from_hz(f)), d, air, s, obj.band
    if distance is None:
        raise InputError("distance (in A) is needed with a normalised Setup", parameter="distance")
    if air_density is None or sound_speed is None:
        raise InputError(
            "air_density (ρ₀/ρ) and sound_speed (c/√(μ/ρ)) are needed with a normalised Setup",
            parameter="air_density" if air_density is None else "sound_speed",
        )
    for name, v in (("air_density", air_density), ("sound_speed", sound_speed)):
        if not check_finite(name, v) > 0:
            raise InputError(f"{name} must be > 0, got {v!r}", parameter=name)
    return obj, f, check_distance(distance), (air_density, sound_speed), scales, None


def _natural(settings: AcousticSettings) -> np.ndarray:
    """ω_n of the static state at (P, Φdc) on the dynamics mesh (for the resonance marks)."""
    from ..errors import DemembraneError
    from .modes import natural_modes
    from .solve import solve_equilibrium

    try:
        eq = solve_equilibrium(settings.membrane.build(), settings.pressure, settings.voltage)
        return np.asarray(natural_modes(eq, count=6).omega)
    except DemembraneError:
        return np.zeros(0)


#: The modes whose principal tongue the single-mode reduction estimates.
TONGUE_MODES = 4


def principal_tongues(settings: AcousticSettings) -> list[dict]:
    """The principal tongues at the drive's φac of the lowest `TONGUE_MODES` modes, by
    their single-mode (Mathieu) reduction with the viscous damping (`mathieu`): each as
    {"mode", "omega_low", "omega_high"} in AC frequency Ω; a mode below its threshold
    (h < 4ζ), or whose reduction fails, has none."""
    from ..errors import DemembraneError
    from .mathieu import single_mode_reduction

    out = []
    for n in range(1, TONGUE_MODES + 1):
        try:
            red = single_mode_reduction(
                settings.membrane, settings.pressure, settings.voltage, mode=n,
                damping=settings.damping,
            )  # fmt: skip
            span = red.principal_tongue(settings.ac)
        except DemembraneError:
            continue
        if span is not None:
            out.append({"mode": n, "omega_low": span[0], "omega_high": span[1]})
    return out


__all__ = ["AcousticResponse", "acoustic_response"]
