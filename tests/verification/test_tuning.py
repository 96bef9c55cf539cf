"""Frequency tuning (paper §5): the trends of Figs 8 and 9, and the sweep's behaviour."""

import numpy as np

from demembrane.analyses.tuning import tune
from demembrane.membrane import MembraneSpec


def test_fig9_low_prestretch_rises_with_pressure():
    t = tune(MembraneSpec(1.1), [0.0, 0.1, 0.2, 0.4], [0.0])
    w = [p.omega[0] for p in t.points]
    assert np.all(np.diff(w) > 0)


def test_fig9_high_prestretch_falls_with_pressure():
    t = tune(MembraneSpec(3.0), [0.0, 0.1, 0.2, 0.4], [0.0, 0.1])
    _, _, _, w = t.grid()
    assert np.all(np.diff(w[0, :, :, 0], axis=0) < 0)


def test_fig8_rise_and_fall_with_prestretch():
    lams = [1.05, 1.5, 2.0, 3.0, 4.0, 5.0]
    t = tune(MembraneSpec(3.0), [0.05], [0.1], prestretches=lams)
    w = np.array([p.omega[0] for p in t.points])
    k = int(np.argmax(w))
    assert 0 < k < len(lams) - 1, "the maximum must be interior"
    assert np.all(np.diff(w[: k + 1]) > 0) and np.all(np.diff(w[k:]) < 0)


def test_beyond_critical_points_do_not_abort():
    t = tune(MembraneSpec(3.0), [0.1, 0.9, 0.2], [0.1])
    assert [p.omega is None for p in t.points] == [False, True, False]
    bad = t.points[1]
    assert "critical pressure" in bad.error and not bad.stable
    assert t.to_xarray()["omega"].isnull().sum() == 1
