"""The NumPy velocity Verlet of a one-off command (`membrane.vector_stepping`) against the
compiled one (`membrane.stepping.verlet`): the same steps, so the same trajectory to
round-off."""

from __future__ import annotations

import numpy as np
import pytest

from demembrane.analyses.integrate import integrate
from demembrane.analyses.load_history import LoadHistory
from demembrane.analyses.response import dynamic_membrane
from demembrane.materials.point import vectorised_kernels
from demembrane.membrane import integrator
from demembrane.membrane.dissipation import Damping


@pytest.mark.parametrize("damping", [None, Damping(0.05)], ids=["undamped", "damped"])
def test_numpy_steps_equal_the_compiled_ones(damping, monkeypatch):
    m = dynamic_membrane(3.0)
    monkeypatch.setattr(integrator, "stepping_cached", lambda: False)  # as on a first run
    loads = LoadHistory.sinusoidal(0.1, 0.1, 0.02, 2.28)
    compiled = integrate(m, loads, 20.0, damping=damping)
    with vectorised_kernels():
        stepper = integrator.Integrator(m)
        assert stepper.vectorised(5000)  # the run below steps in NumPy
        numpy_run = integrate(m, loads, 20.0, damping=damping)
    assert numpy_run.stats["steps"] == compiled.stats["steps"] > 1000
    # the same sums in another order over ~2600 steps of a stable, non-chaotic motion:
    # round-off grows linearly, 1e-10 of the amplitude is ~1e5× one step's rounding
    amp = np.ptp(compiled.apex_height)
    assert np.abs(numpy_run.apex_height - compiled.apex_height).max() <= 1e-10 * amp
    assert np.abs(numpy_run.apex_stretch - compiled.apex_stretch).max() <= 1e-10
    assert np.abs(numpy_run.samples[-1] - compiled.samples[-1]).max() <= 1e-10


def test_long_or_cached_runs_stay_compiled(monkeypatch):
    m = dynamic_membrane(3.0)
    integrate(m, LoadHistory.sinusoidal(0.1, 0.1, 0.02, 2.28), 1.0)  # fills numba's cache
    assert integrator.stepping_cached()
    with vectorised_kernels():
        assert not integrator.Integrator(m).vectorised(100)  # a cached stepper loads faster
    monkeypatch.setattr(integrator, "stepping_cached", lambda: False)
    with vectorised_kernels():
        assert not integrator.Integrator(m).vectorised(integrator.VECTOR_STEP_LIMIT + 1)
    assert not integrator.Integrator(m).vectorised(10)  # outside a one-off command
