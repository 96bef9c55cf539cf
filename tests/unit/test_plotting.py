"""Figures drawn from the data a result holds (demembrane.plotting)."""

from types import SimpleNamespace

import numpy as np
import pytest

from demembrane.errors import InputError

pytest.importorskip("matplotlib")

from demembrane.plotting import plot_stability_chart, plot_tuning  # noqa: E402
from demembrane.reports import new_figure  # noqa: E402


def _chart(voltage):
    """A chart with no tongues: only the harmonic resonances Ω_e = ω_n are drawn."""
    return SimpleNamespace(
        tongues=[],
        natural_frequencies=np.array([2.0, 3.5, 5.0]),
        voltage=voltage,
        omega_range=(0.5, 4.0),
        ac_max=0.05,
        conservative=True,
        reduction_boundaries=lambda mode: None,
    )


@pytest.mark.parametrize("marks", [None, [(1.0, 0.01, "11a")]])
def test_a_chart_with_a_labelled_line_has_a_legend(marks):
    _, ax = new_figure((6, 3))
    plot_stability_chart(_chart(0.1), ax=ax, marks=marks)
    legend = ax.get_legend()
    assert legend is not None  # with marks too (the legend was lost when marks were given)
    assert [t.get_text() for t in legend.get_texts()] == [
        r"harmonic resonances $\Omega_e = \omega_n$"
    ]
    # φdc ≠ 0: the resonances at Ω = ω_n inside the range (2.0 and 3.5), one legend entry
    assert sorted(
        line.get_xdata()[0] for line in ax.get_lines() if line.get_linestyle() == ":"
    ) == [
        2.0,
        3.5,
    ]


def test_without_dc_the_resonances_are_at_half_the_frequencies():
    _, ax = new_figure((6, 3))
    plot_stability_chart(_chart(0.0), ax=ax, omega_scale=10.0)
    xs = sorted(line.get_xdata()[0] for line in ax.get_lines() if line.get_linestyle() == ":")
    assert xs == [10.0, 17.5, 25.0]  # Ω = ω_n/2 (eq 25), times omega_scale


def test_plot_tuning_names_a_wrong_axis():
    tuning = SimpleNamespace(grid=lambda: ([3.0], [0.1], [0.0], np.ones((1, 1, 1, 1))))
    _, ax = new_figure((4, 3))
    with pytest.raises(InputError, match="x must be 'prestretch' or 'pressure'") as info:
        plot_tuning(tuning, "volume", ax=ax)
    assert info.value.parameter == "x"
