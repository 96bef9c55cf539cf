import os

import numpy as np
import pytest
from hypothesis import settings

import demembrane as dm

# CI replays a fixed set of generated examples, so a run is reproducible; locally hypothesis
# explores new ones (and remembers failures in .hypothesis/)
settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture(scope="session")
def paper_case():
    """The paper's §4 case: λ0 = 3, P = 0.1, φ² = 0.01, default mesh."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    return eq, dm.natural_modes(eq, count=7)


@pytest.fixture(scope="session")
def paper_reference():
    """The same case on a much finer mesh (48 elements of order 8): ω converged to ~1e-13."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0, elements=48, order=8), 0.1, 0.1)
    return eq, dm.natural_modes(eq, count=7)


def fitted_order(h, err):
    """Slope of log(err) against log(h) by least squares."""
    return float(np.polyfit(np.log(h), np.log(err), 1)[0])
