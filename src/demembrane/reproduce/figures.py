"""The figures of `reproduce`: each builder runs its analysis and returns a `FigureResult`
(the matplotlib figure, the dataset behind it with units in attributes, and its key
numbers).  `quick=True` uses coarser sweeps (fewer points, shorter runs) with the same
figures.

The builders live by figure group: `statics` (Figs 2–5), `frequencies` (Figs 6–9 and the
§7 frequencies), `whole_spectrum` (every mode up to ω7 of the §4 case, beyond the paper),
`dynamics` (Figs 10–11), `experiments` (Figs 12–14 and the viscoelastic Fig. 13),
`charts` (the maps of parametric resonance) and `acoustic` (the loudspeaker output of the
§7 membrane, beyond the paper).
"""

from __future__ import annotations

import time

from ..reports import save_figure
from .acoustic import acoustic_vhb4905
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
        acoustic_vhb4905,
    )
}


#: The builders that spread their own points over the local pool (the Fig. 10 sweep, the
#: tongues of the charts): `reproduce` runs them one after another, each on every core.
POOLED = ("fig10", "chart_paper", "chart_vhb4905", "acoustic_vhb4905")
#: The other builders, longest first (their CPU times in a full run), so that the
#: processes `reproduce` runs them in side by side finish together; a builder not listed
#: goes last.
LONGEST_FIRST = ("fig09", "fig12", "fig05", "fig08", "fig04", "fig11", "fig13_damped", "fig13")


def write_figure(task) -> tuple:
    """Build the figure `name` of `task` = (name, out, quick) and write it into the folder
    `out` (PNG + PDF + netCDF): (its numbers, its title, the time it took in s).  A
    top-level function, for `parallel.map_points`; BLAS runs single-threaded (the matrices
    are small, and processes side by side share the cores)."""
    from threadpoolctl import threadpool_limits

    from ..io import write_result

    name, out, quick = task
    with threadpool_limits(limits=1):
        t0 = time.perf_counter()
        res = BUILDERS[name](quick)
        save_figure(res.figure, out, name, formats=("png", "pdf"))
        write_result(out / f"{name}.nc", res.dataset)
        return res.numbers, res.title, time.perf_counter() - t0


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
