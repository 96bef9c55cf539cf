"""Figures of the acoustic output (`AcousticResponse`): SPL, THD and harmonic levels."""

from __future__ import annotations

import numpy as np

from .base import axes_or_new


def _axis(res):
    """(the AC frequencies to plot, the axis label, frequency of normalised Ω); with
    Φdc = 0 the label says that the output is at twice the signal frequency (eq 25)."""
    twice = "; output at 2×, eq 25" if res.settings.voltage == 0.0 else ""
    if res.scales is not None:
        label = f"signal frequency (Hz){twice}"
        return res.frequency_hz, label, lambda w: res.scales.to_hz(w)
    return res.omega, f"signal frequency Ω (√(μ/ρ)/A){twice}", lambda w: w


def _levels(res):
    """(label, levels points × K): SPL in dB re 20 µPa with scales, else 20 log10 |p_k|
    (dB re 1 μ)."""
    spl = res.spl()
    if spl is not None:
        return "SPL (dB re 20 µPa)", spl
    with np.errstate(divide="ignore"):
        return "level (dB re 1 μ)", 20 * np.log10(np.abs(res.pressure) / np.sqrt(2))


def _marks(ax, res, f, to_f, marks, legend=False):
    """The operating band (grey), the resonances Ω_e = ω_n (dotted), the principal tongues'
    centres Ω_e = 2ω_n (dash-dot) and their single-mode estimate at the drive's φac (light
    red), the points found inside a tongue (red lines) and `marks` (dashed); with `legend`,
    each kind labelled once."""
    if res.band is not None:
        ax.axvspan(*res.band, color="0.92", zorder=0, label="operating band" if legend else None)
    per = 2.0 if res.settings.voltage == 0.0 else 1.0  # Ω = Ω_e / per
    lo, hi = np.nanmin(f), np.nanmax(f)
    labels = {":": "resonance Ω_e = ω_n", "-.": "Ω_e = 2ω_n (tongue centre)"}
    for i, t in enumerate(res.tongues):
        a, b = float(to_f(t["omega_low"])), float(to_f(t["omega_high"]))
        if b >= lo and a <= hi:
            text = "principal tongue (single mode)" if legend and i == 0 else None
            ax.axvspan(a, b, color="tab:red", alpha=0.12, lw=0, label=text)
    for w in res.natural[:4]:
        for mult, style in ((1.0, ":"), (2.0, "-.")):
            x = float(to_f(mult * w / per))
            if lo <= x <= hi:
                ax.axvline(x, color="C7", ls=style, lw=0.8,
                           label=labels.pop(style, None) if legend else None)  # fmt: skip
    tongue = res.in_tongue
    for i, x in enumerate(f[tongue]):
        ax.axvline(x, color="tab:red", alpha=0.3, lw=2,
                   label="inside a tongue" if legend and i == 0 else None)  # fmt: skip
    for x, label in marks:
        ax.axvline(x, color="k", ls="--", lw=0.7)
        ax.annotate(label, (x, 0.99), xycoords=("data", "axes fraction"), fontsize=7,
                    rotation=90, va="top", ha="right")  # fmt: skip
    ax.set_xscale("log")
    _plain_ticks(ax)
    ax.grid(True, which="both", alpha=0.3)


def _plain_ticks(ax):
    """Frequencies as plain numbers (20, 50, 100, 200 …) on the log axis."""
    from matplotlib.ticker import FuncFormatter

    def major(x, _):
        return f"{x:g}"

    def minor(x, _):
        return f"{x:g}" if f"{x:e}"[0] in "25" else ""

    ax.xaxis.set_major_formatter(FuncFormatter(major))
    ax.xaxis.set_minor_formatter(FuncFormatter(minor))


def plot_acoustic(res, axes=None, marks=()):
    """Three panels: the fundamental's level (SPL) against the signal frequency on a log
    axis; the THD in %; the levels of the harmonics k = 2…K (colour by k).  Dotted: the
    resonances (Ω_e = ω_n); dash-dot: the principal tongues (Ω_e = 2ω_n); red: points
    inside a tongue; ×: points with no steady state.  Returns the axes."""
    axes = axes_or_new(axes, 3, figsize=(13, 3.8))
    f, xlabel, to_f = _axis(res)
    label, L = _levels(res)
    ok = res.converged
    ax = axes[0]
    ax.plot(f[ok], L[ok, 0], "C0-", lw=1.5, label="fundamental")
    sub = np.array([abs(p.subharmonic_pressure) for p in res.points])
    if np.any(np.isfinite(sub)):
        _, Ls = _levels_of(res, sub)
        ax.plot(f, Ls, "C3o", ms=3, label="subharmonic Ω_e/2")
    if (~ok).any():
        ax.plot(f[~ok], np.full((~ok).sum(), np.nanmin(L[ok, 0]) if ok.any() else 0), "kx",
                label="no steady state")  # fmt: skip
    ax.set_ylabel(label)
    sc, d = getattr(res, "scales", None), res.settings.distance
    at = f"{d * sc.length:.3g} m" if sc is not None else f"{d:.3g} A"
    ax.set_title(f"on axis at {at}, {res.settings.model.replace('_', ' ')}")
    ax = axes[1]
    ax.plot(f[ok], 100 * res.thd[ok], "C1-", lw=1.5)
    ax.set_yscale("log")
    ax.set_ylabel("THD (%)")
    ax.set_title("total harmonic distortion")
    ax = axes[2]
    K = L.shape[1]
    cmap = _cmap()
    for k in range(1, K):
        ax.plot(f[ok], L[ok, k], color=cmap(k / max(K - 1, 1)), lw=1, label=f"k={k + 1}")
    if ok.any() and K > 1:
        top = np.nanmax(L[ok, 1:])
        ax.set_ylim(top - 120, top + 10)
    ax.set_ylabel(label)
    ax.set_title("harmonics k = 2…K")
    ax.legend(fontsize=6, ncol=3, loc="lower left")
    for i, a in enumerate(axes):
        _marks(a, res, f, to_f, marks, legend=i == 0)
        a.set_xlabel(xlabel)
    axes[0].legend(fontsize=6, loc="best")
    return axes


def _levels_of(res, amplitude):
    spl = res.spl()
    if spl is not None:
        from ..scaling import sound_pressure_level

        with np.errstate(divide="ignore", invalid="ignore"):
            return "", sound_pressure_level(amplitude * res.scales.stress)
    with np.errstate(divide="ignore", invalid="ignore"):
        return "", 20 * np.log10(amplitude / np.sqrt(2))


def _cmap():
    import matplotlib

    return matplotlib.colormaps["viridis"]
