"""Class 3 of issue 13: the time step resolves the excitation period as well as the
stability limit, in `respond`, `sweep` and the period maps."""

import numpy as np
import pytest

from demembrane.analyses.period_map import PeriodMap, excitation_period
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.analyses.time_steps import STEPS_PER_PERIOD

#: (P, Φdc, Φac): a DC bias (excitation at Ω) and none (excitation at 2Ω, eq 25).
LOADS = [(0.1, 0.1, 0.01), (0.1, 0.0, 0.05)]


@pytest.fixture(scope="module")
def membrane():
    return dynamic_membrane(3.0)


@pytest.mark.parametrize("omega", [50.0, 300.0, 1000.0])
@pytest.mark.parametrize("loads", LOADS)
def test_amplitudes_agree_with_a_ten_times_finer_step(membrane, omega, loads):
    P, dc, ac = loads
    T = min(5.0, 600.0 / omega)  # a few hundred periods: short, and enough for max − min
    r = respond(membrane, P, dc, ac, omega, T)
    assert 2 * np.pi / omega / r.trajectory.dt >= STEPS_PER_PERIOD - 1e-9
    fine = respond(membrane, P, dc, ac, omega, T, dt=r.trajectory.dt / 10)
    # 1e-3: the accuracy the issue asks of the default step (STEPS_PER_PERIOD's study)
    assert r.amplitude == pytest.approx(fine.amplitude, rel=1e-3)
    assert r.stretch_amplitude == pytest.approx(fine.stretch_amplitude, rel=1e-3)


@pytest.mark.parametrize("omega", [20.0, 1256.6])
def test_a_smaller_cfl_no_longer_changes_the_answer(membrane, omega):
    # the example: the amplitude depended on --cfl by a factor 3.6 at Ω = 1256.6
    a = respond(membrane, 0.1, 0.1, 0.02, omega, 1.0)
    b = respond(membrane, 0.1, 0.1, 0.02, omega, 1.0, cfl=0.005)
    # 1e-3: both steps resolve the forcing (the smaller one is finer still)
    assert a.amplitude == pytest.approx(b.amplitude, rel=1e-3)
    assert a.stretch_amplitude == pytest.approx(b.stretch_amplitude, rel=1e-3)


@pytest.mark.parametrize("omega", [0.5, 5.0, 50.0, 500.0])
@pytest.mark.parametrize("dc", [0.0, 0.1])
def test_period_maps_resolve_the_forcing(membrane, omega, dc):
    pm = PeriodMap(membrane, 0.1, dc, omega_min=omega)
    dt = excitation_period(omega, dc) / pm.steps
    assert dt <= 2 * np.pi / (STEPS_PER_PERIOD * omega) * (1 + 1e-12)  # forcing resolved
    assert dt <= 2 * 0.5 / pm.omega_max * (1 + 1e-12)  # and stable (cfl 0.5)


@pytest.mark.parametrize("bad", [10, 39, 0, 40.5, True])
def test_too_few_steps_per_period_is_refused(membrane, bad):
    from demembrane import InputError

    with pytest.raises(InputError, match="steps_per_period"):
        respond(membrane, 0.1, 0.1, 0.01, 5.0, 1.0, steps_per_period=bad)
