"""The figure of a stability chart: the Arnold tongues of parametric resonance in the
(Ω, φac) plane."""

from __future__ import annotations

import numpy as np

from .base import axes_or_new

#: The colour of each mode's tongues (mode n: the (n − 1)-th, cyclically).
MODE_COLORS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
)
#: The legend entry of the boundary segments the tongue tracer did not resolve.
UNCERTAIN_LABEL = "boundary not resolved (uncertain)"
UNTRACED_LABEL = "not traced: g could not be followed (uncertain)"


def plot_stability_chart(chart, ax=None, marks=None, omega_scale=1.0, ac_scale=1.0, units=None):
    """Arnold tongues in the (Ω, φac) plane, each filled and labelled (n, k); `marks` is a
    list of (Ω, φac, label) excitations to mark (normalised).  A boundary segment next to
    a point flagged `Tongue.uncertain` (not resolved) is drawn dotted, with open markers at
    the flagged points.  The single-mode reduction's boundaries (dashed) and the harmonic
    resonances Ω_e = ω_n (dotted) are drawn too; `omega_scale` and `ac_scale` multiply the
    axes (e.g. into Hz and kV, with their labels in `units`)."""
    ax = axes_or_new(ax, figsize=(8, 4))
    scale = (omega_scale, ac_scale)
    labelled = [
        any([_draw_tongue(ax, chart, t, scale) for t in chart.tongues if t.found]),
        _draw_reductions(ax, chart, scale),
        _draw_resonances(ax, chart, omega_scale),
    ]
    for om, a, label in marks or []:
        ax.plot(om * omega_scale, a * ac_scale, "kx", ms=6)
        ax.annotate(
            label,
            (om * omega_scale, a * ac_scale),
            textcoords="offset points",
            xytext=(3, 4),
            fontsize="x-small",
        )
    ax.set_xlim(chart.omega_range[0] * omega_scale, chart.omega_range[1] * omega_scale)
    if any(labelled):
        ax.legend(fontsize="x-small", loc="lower right")
    ax.set_ylim(0, chart.ac_max * ac_scale * 1.08)
    xl, yl = units or (r"$\Omega A\sqrt{\rho/\mu}$", r"$\phi_{ac}$")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.set_title(
        "period-doubling tongues (mode n, order k) of the harmonic response"
        + (" — no damping" if chart.conservative else ""),
        loc="left",
        fontsize="small",
    )
    return ax


def _boundary_runs(tongue) -> list[tuple[bool, list[int]]]:
    """The tongue's boundary segments as runs drawn alike: (dotted, point indices), dotted
    where a segment touches a point flagged uncertain."""
    u, runs = tongue.uncertain, []
    for i, j in tongue.segments():
        dotted = bool(u[i] or u[j])
        if runs and runs[-1][0] == dotted and runs[-1][1][-1] == i:
            runs[-1][1].append(j)
        else:
            runs.append((dotted, [i, j]))
    return runs


def _draw_tongue(ax, chart, t, scale) -> bool:
    """One tongue: filled, its boundary solid (dotted where uncertain, open markers at the
    uncertain points), the band above the level it was traced from hatched
    (`Tongue.unresolved`, over the width of its top), and labelled "n,k" above its top.
    True if it drew a dotted run or a band (labelled once per axes: the legend entry is
    given to the first)."""
    b, c = t.boundary, MODE_COLORS[(t.mode - 1) % len(MODE_COLORS)]
    x, y, u = b[:, 0] * scale[0], b[:, 1] * scale[1], t.uncertain
    ax.fill(x, y, color=c, alpha=0.35 if t.k == 1 else 0.6, lw=0)
    dotted_any = False
    for dotted, k in _boundary_runs(t):
        first = dotted and not _has_label(ax, UNCERTAIN_LABEL)
        ax.plot(
            x[k],
            y[k],
            color="k" if dotted else c,
            ls=":" if dotted else "-",
            lw=1.4 if dotted else 0.8,
            label=UNCERTAIN_LABEL if first else None,
        )
        dotted_any |= dotted
    if u.any():
        ax.plot(x[u], y[u], "o", mfc="none", mec="k", ms=3, ls="none")
    if t.unresolved is not None:  # not traced above the level it was traced from: hatched
        lo, hi = t.unresolved
        top = b[:, 1] >= lo * (1 - 1e-9)
        w = (b[top, 0] if top.any() else b[:, 0]) * scale[0]
        ax.fill_between(
            [w.min(), w.max()], lo * scale[1], hi * scale[1], facecolor="none", edgecolor="k",
            hatch="//", lw=0.5, label=None if _has_label(ax, UNTRACED_LABEL) else UNTRACED_LABEL,
        )  # fmt: skip
        dotted_any = True
    ax.annotate(
        f"{t.mode},{t.k}",
        (b[np.argmax(b[:, 1]), 0] * scale[0], chart.ac_max * scale[1]),
        ha="center",
        va="bottom",
        fontsize="x-small",
        color=c,
    )
    return dotted_any


def _has_label(ax, label: str) -> bool:
    return any(line.get_label() == label for line in ax.get_lines())


def _draw_reductions(ax, chart, scale) -> bool:
    """The first-order single-mode reduction's boundaries of each k = 1 tongue, dashed;
    True if any was drawn."""
    label = "single-mode reduction (1st order)"
    drawn = False
    for t in chart.tongues:
        rb = chart.reduction_boundaries(t.mode) if t.k == 1 else None
        if rb is None:
            continue
        for col in (1, 2):
            ax.plot(
                rb[:, col] * scale[0],
                rb[:, 0] * scale[1],
                color="k",
                ls="--",
                lw=0.6,
                label=None if drawn else label,
            )
            drawn = True
    return drawn


def _draw_resonances(ax, chart, omega_scale) -> bool:
    """The harmonic resonances Ω_e = ω_n of the lowest 8 modes inside the chart's range
    (Ω = ω_n/2 with no DC voltage), dotted; True if any was drawn."""
    label = r"harmonic resonances $\Omega_e = \omega_n$"
    drawn = False
    for w in chart.natural_frequencies[:8]:
        f = w * (1.0 if chart.voltage != 0.0 else 0.5)
        if chart.omega_range[0] <= f <= chart.omega_range[1]:
            ax.axvline(
                f * omega_scale,
                color="0.7",
                lw=0.6,
                ls=":",
                label=None if drawn else label,
            )
            drawn = True
    return drawn
