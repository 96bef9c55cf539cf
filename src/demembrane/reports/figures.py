"""The one figure writer of `analyze`, `reproduce` and the gallery.

Figures are `matplotlib.figure.Figure` objects made without pyplot: they belong to no
window manager, so drawing them neither needs nor selects a backend (a notebook user's
backend is left as it is) and they need no closing.  matplotlib is imported inside the
functions only (it is an optional dependency, `demembrane[plot]`).
"""

from __future__ import annotations

from pathlib import Path

#: Resolution of the PNG figures of the reports (dots per inch).
REPORT_DPI = 110


def new_figure(figsize: tuple[float, float], nrows: int = 1, ncols: int = 1):
    """An off-screen figure of `nrows` × `ncols` axes with constrained layout.

    Returns ``(figure, axes)``: one `Axes` for a 1 × 1 grid, else an array of them (as
    `matplotlib.pyplot.subplots` gives).  `figsize` is (width, height) in inches.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots(nrows, ncols)


def save_figure(
    figure, folder, name: str, formats: tuple[str, ...] = ("png",), dpi: int = REPORT_DPI
) -> list[Path]:
    """Write `figure` as ``folder/name.<format>`` for each of `formats`; return the paths.

    PNG is written at `dpi`; vector formats (PDF, SVG) at the figure's own resolution,
    which only rasterised artists use.  A figure made by pyplot is closed once written,
    so a long run does not keep its figures open.
    """
    folder = Path(folder)
    paths = []
    for fmt in formats:
        path = folder / f"{name}.{fmt}"
        if fmt == "png":
            figure.savefig(path, dpi=dpi)
        else:
            figure.savefig(path)
        paths.append(path)
    if getattr(figure.canvas, "manager", None) is not None:  # registered with pyplot
        import matplotlib.pyplot as plt

        plt.close(figure)
    return paths
