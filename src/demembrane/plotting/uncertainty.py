"""The figure of an `uncertainty` result: violins of each quantity's spread and its Sobol
indices."""

from __future__ import annotations

import numpy as np

from .base import axes_or_new


def plot_uncertainty(res, ax=None):
    """Violins of each quantity q as (q / q_nominal − 1) in %, over the sample of A and B,
    with the 5/50/95 % quantiles (ticks) and the first-order estimate's mean ± 2σ (a bar);
    without `ax`, a second panel with the first-order and total Sobol indices.  Returns
    the axes (the violins' axes, or both)."""
    axes = axes_or_new(ax, n=1 if ax is not None else 2, figsize=(10.5, 4.0))
    first = axes if ax is not None else axes[0]
    qs = [q for q in res.quantities if res.nominal.get(q)]
    data = [100 * (res.sample(q) / res.nominal[q] - 1) for q in qs]
    pos = np.arange(len(qs))
    keep = [i for i, d in enumerate(data) if d.size > 1]
    if keep:
        parts = first.violinplot(
            [data[i] for i in keep], positions=pos[keep], widths=0.8, showextrema=False
        )
        for body in parts["bodies"]:
            body.set_alpha(0.45)
    for i, q in enumerate(qs):
        if data[i].size:
            lo, med, hi = np.quantile(data[i], [0.05, 0.5, 0.95])
            first.plot([i, i], [lo, hi], color="k", lw=1)
            first.plot(i, med, "o", color="k", ms=4, label="median, 5–95 %" if i == 0 else None)
        lin = res.linear.get(q)
        if lin is not None and np.isfinite(lin[1]):
            m = 100 * (lin[0] / res.nominal[q] - 1)
            s = 100 * lin[1] / abs(res.nominal[q])
            first.errorbar(
                i + 0.25,
                m,
                yerr=2 * s,
                fmt="s",
                color="C3",
                ms=4,
                capsize=3,
                label="first order ± 2σ" if i == 0 else None,
            )
    first.axhline(0.0, color="0.6", lw=0.8)
    first.set_xticks(pos, qs, rotation=30, ha="right")
    first.set_ylabel("deviation from nominal (%)")
    first.set_title(f"{res.case}: {res.stats.get('solves')} solves, {res.failed} failed")
    first.legend(fontsize=8, loc="best")
    if ax is not None:
        return first
    _sobol_panel(axes[1], res)
    return axes


def _sobol_panel(ax, res):
    """Bars of S_i and S_Ti per quantity and parameter, with their intervals."""
    qs, ps = list(res.quantities), list(res.parameters)
    width = 0.8 / max(1, 2 * len(ps))
    x = np.arange(len(qs))
    for j, p in enumerate(ps):
        for k, (what, ci) in enumerate((("first", "first_ci"), ("total", "total_ci"))):
            val = np.array([getattr(res.sobol[q], what)[j] for q in qs])
            bounds = np.array([getattr(res.sobol[q], ci)[j] for q in qs])
            err = np.abs(np.stack([val - bounds[:, 0], bounds[:, 1] - val]))
            off = (2 * j + k - (2 * len(ps) - 1) / 2) * width
            ax.bar(
                x + off,
                val,
                width,
                yerr=np.nan_to_num(err),
                capsize=2,
                color=f"C{j}",
                alpha=0.5 if k == 0 else 0.9,
                label=f"{'S' if k == 0 else 'S_T'} {p.split('.')[-1]}",
            )
    ax.set_xticks(x, qs, rotation=30, ha="right")
    ax.set_ylabel("Sobol index")
    ax.set_ylim(-0.1, 1.6)  # an estimate may pass 1 by its sampling error; room for the legend
    ax.set_title(f"Sobol indices ({100 * res.stats.get('level', 0.95):.0f} % intervals)")
    ax.legend(fontsize=7, ncol=2)
