"""The figure of `analyses.sensitivity.Sensitivities`: a heat map of the elasticities
d ln q / d ln p, quantities by rows, parameters by columns."""

from __future__ import annotations

import numpy as np

from .base import axes_or_new, require_matplotlib


def plot_elasticities(res, ax=None):
    """Heat map of d ln q/d ln p (diverging colours, symmetric about 0), each cell annotated;
    a NaN cell (p or q is 0) is left blank.  Returns the axes."""
    require_matplotlib("Sensitivities.plot")
    nq, npar = len(res.quantities), len(res.parameters)
    ax = axes_or_new(ax, figsize=(3.2 + 0.8 * npar, 1.9 + 0.5 * nq))
    E = res.matrix()
    finite = E[np.isfinite(E)]
    top = max(float(np.max(np.abs(finite))) if finite.size else 1.0, 1e-12)
    im = ax.imshow(np.ma.masked_invalid(E), cmap="RdBu_r", vmin=-top, vmax=top, aspect="auto")
    for i in range(nq):
        for j in range(npar):
            if np.isfinite(E[i, j]):
                dark = abs(E[i, j]) > 0.6 * top
                ax.text(j, i, f"{E[i, j] + 0.0:.3g}", ha="center", va="center", fontsize=7,
                        color="white" if dark else "black")  # fmt: skip
    ax.set_xticks(range(npar), res.parameters, rotation=45, ha="right")
    ax.set_yticks(range(nq), [f"{q} ({res.values[q]:.4g} {res.units[q]})" for q in res.quantities])
    ax.figure.colorbar(im, ax=ax, label="d ln q / d ln p")
    ax.set_title("sensitivities" + (f": {res.case}" if res.case else ""), fontsize=9)
    return ax
