"""The figures of `reproduce`: each builder runs its analysis and returns a `FigureResult`
(the matplotlib figure, the dataset behind it with units in attributes, and its key
numbers).  `quick=True` uses coarser sweeps (fewer points, shorter runs) with the same
figures.

The builders live by figure group: `statics` (Figs 2–5), `frequencies` (Figs 6–9 and the
§7 frequencies), `whole_spectrum` (every mode up to ω7 of the §4 case, beyond the paper),
`dynamics` (Figs 10–11), `experiments` (Figs 12–14 and the viscoelastic Fig. 13) and
`charts` (the maps of parametric resonance).
"""

from __future__ import annotations

from ..reports import save_figure
from .charts import chart_paper, chart_vhb4905
from .dynamics import fig10, fig11
from .experiments import fig12, fig13, fig13_damped, fig14
from .frequencies import fig06, fig07, fig08, fig09
from .statics import fig02, fig03, fig04, fig05
from .whole_spectrum import spectrum

#: name -> builder, in the order of the report.
BUILDERS = {
    f.__name__: f
    for f in (
        fig02,
        fig03,
        fig04,
        fig05,
        fig06,
        fig07,
        spectrum,
        fig08,
        fig09,
        fig10,
        fig11,
        fig12,
        fig13,
        fig14,
        fig13_damped,
        chart_paper,
        chart_vhb4905,
    )
}


def build_and_save(names, out_dir=".", quick=False, dpi=110) -> dict:
    """Build the named figures, save each as PNG in `out_dir`; return their numbers."""
    from pathlib import Path

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    numbers = {}
    for name in names:
        res = BUILDERS[name](quick)
        save_figure(res.figure, out, name, dpi=dpi)
        numbers[name] = res.numbers
    return numbers
