"""Figures of the static membrane: shapes (Fig. 2), stretches (Fig. 3), modes (Figs 6–7),
p–v paths with ω1 (Fig. 4), critical curves (Fig. 5), frequency tuning (Figs 8–9) and a
p–v fit (Fig. 12)."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import axes_or_new


def _label(eq, vary):
    if vary == "voltage":
        return rf"$\varepsilon\Phi^2/\mu H^2$ = {eq.voltage**2:.3g}"
    if vary == "pressure":
        return rf"$pA/\mu H$ = {eq.pressure:.3g}"
    return rf"$P$ = {eq.pressure:.3g}, $\phi^2$ = {eq.voltage**2:.3g}"


def plot_shape(equilibria, ax=None, vary=None):
    """Deformed shapes z(r)/A of one or more equilibria (Fig. 2)."""
    ax = axes_or_new(ax)
    for eq in equilibria:
        ax.plot(eq.r, eq.z, label=_label(eq, vary))
    ax.set_xlabel("$r/A$")
    ax.set_ylabel("$z/A$")
    ax.legend(fontsize="small")
    return ax


def plot_stretches(equilibria, axes=None, vary="voltage"):
    """Longitudinal and latitudinal stretches against R/A (Fig. 3)."""
    axes = axes_or_new(axes, 2)
    for eq in equilibria:
        (line,) = axes[0].plot(eq.R, eq.stretch1, label=_label(eq, vary))
        axes[1].plot(eq.R, eq.stretch2, color=line.get_color(), label=_label(eq, vary))
    axes[0].set_ylabel(r"$\lambda_1$")
    axes[1].set_ylabel(r"$\lambda_2$")
    for a in axes:
        a.set_xlabel("$R/A$")
        a.legend(fontsize="small")
    return axes


def plot_modes(modes, modes_to_plot=None, axes=None, amplitude=0.1):
    """Mode shapes (a) and stretch perturbations (b, c) about the equilibrium.

    The equilibrium is dashed; each mode n is drawn as x₀ + c·x̂ₙ with
    c = `amplitude` (units A, with ∫(r̂² + ẑ²) dR = 1).  Odd modes give
    Fig. 6, even modes Fig. 7 of the paper.
    """
    sel = modes_to_plot
    sel = list(range(1, modes.count + 1)) if sel is None else list(sel)
    axes = axes_or_new(axes, 3, figsize=(12.5, 3.6))
    eq = modes.equilibrium
    axes[0].plot(eq.r, eq.z, "k--", lw=1, label="equilibrium")
    axes[1].plot(eq.R, eq.stretch1, "k--", lw=1)
    axes[2].plot(eq.R, eq.stretch2, "k--", lw=1)
    for n in sel:
        i = n - 1
        c = amplitude
        lab = rf"mode {n} ($\omega$ = {modes.omega[i]:.3g}, {modes.kind[i]})"
        (line,) = axes[0].plot(eq.r + c * modes.r_hat[i], eq.z + c * modes.z_hat[i], label=lab)
        axes[1].plot(eq.R, eq.stretch1 + c * modes.dstretch1[i], color=line.get_color())
        axes[2].plot(eq.R, eq.stretch2 + c * modes.dstretch2[i], color=line.get_color())
    axes[0].set_xlabel("$r/A$")
    axes[0].set_ylabel("$z/A$")
    axes[0].legend(fontsize="x-small")
    axes[1].set_xlabel("$R/A$")
    axes[1].set_ylabel(r"$\lambda_1$")
    axes[2].set_xlabel("$R/A$")
    axes[2].set_ylabel(r"$\lambda_2$")
    for a, t in zip(axes, "abc"):
        a.set_title(f"({t})", loc="left", fontsize="small")
    return np.asarray(axes)


def plot_path(paths, ax=None, label="voltage"):
    """Pressure and fundamental frequency against volume (Fig. 4).

    Solid: stable points; dotted: unstable (beyond the peak, pressure control).
    ω1 (twin axis) is drawn where it is real, and vanishes at the peak.
    """
    ax = axes_or_new(ax)
    ax2 = ax.twinx()
    for p in paths:
        lab = rf"$\varepsilon\Phi^2/\mu H^2$ = {p.voltage[0] ** 2:.3g}"
        st = np.asarray(p.stable)
        P = np.where(st, p.pressure, np.nan)
        (line,) = ax.plot(p.volume, P, label=lab)
        ax.plot(p.volume, np.where(~st, p.pressure, np.nan), ":", color=line.get_color())
        w = p.omega[:, 0]
        ax2.plot(p.volume, np.where(w >= 0, w, np.nan), "--", color=line.get_color())
    ax.set_xlabel("$v/A^3$")
    ax.set_ylabel(r"$pA/\mu H$ (solid)")
    ax2.set_ylabel(r"$\omega_1 A\sqrt{\rho/\mu}$ (dashed)")
    ax2.set_ylim(bottom=0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize="small", loc="lower center")
    return ax


def plot_critical_curves(curves, ax=None):
    """Critical curves in the (P, φ) plane for several prestretches (Fig. 5)."""
    ax = axes_or_new(ax)
    for c in curves:
        ax.plot(c.pressure, c.voltage, label=rf"$\lambda_0$ = {c.prestretch:g}")
    ax.set_xlabel(r"$pA/\mu H$")
    ax.set_ylabel(r"$\Phi/(H\sqrt{\mu/\varepsilon})$")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize="small")
    ax.set_title("stable below each curve", fontsize="small")
    return ax


def plot_tuning(tuning, x="prestretch", ax=None):
    """ω1 against prestretch (Fig. 8) or pressure (Fig. 9), a line per other load."""
    ax = axes_or_new(ax)
    lams, Ps, phis, w = tuning.grid()
    if x == "prestretch":
        for j, P in enumerate(Ps):
            for k, f in enumerate(phis):
                ax.plot(
                    lams,
                    w[:, j, k, 0],
                    label=rf"$pA/\mu H$ = {P:.3g}, $\varepsilon\Phi^2/\mu H^2$ = {f**2:.3g}",
                )
        ax.set_xlabel(r"$\lambda_0$")
    elif x == "pressure":
        for i, lam in enumerate(lams):
            for k, f in enumerate(phis):
                ax.plot(
                    Ps,
                    w[i, :, k, 0],
                    label=rf"$\lambda_0$ = {lam:g}, $\varepsilon\Phi^2/\mu H^2$ = {f**2:.3g}",
                )
        ax.set_xlabel(r"$pA/\mu H$")
    else:
        raise InputError(f"x must be 'prestretch' or 'pressure', got {x!r}", parameter="x")
    ax.set_ylabel(r"$\omega_1 A\sqrt{\rho/\mu}$")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize="x-small")
    return ax


def plot_fit(fit, ax=None):
    """Measured p–v points against the fitted model curves (`FitResult.curves`), in ml
    and Pa (Fig. 12)."""
    ax = axes_or_new(ax)
    d = fit.data
    for curve in fit.curves:
        volt = curve.voltage
        sel = d.voltage == volt
        (line,) = ax.plot(curve.volume * 1e6, curve.pressure, label=f"model, {volt / 1e3:g} kV")
        ax.plot(
            d.volume[sel] * 1e6,
            d.pressure[sel],
            "o",
            mfc="none",
            color=line.get_color(),
            label=f"data, {volt / 1e3:g} kV",
        )
    ax.set_xlabel("volume (ml)")
    ax.set_ylabel("pressure (Pa)")
    names = ", ".join(
        f"{n} = {v:.5g} ± {c:.2g}" for n, v, c in zip(fit.names, fit.values, fit.ci95)
    )
    ax.set_title(f"{names}; average error {100 * fit.average_error:.1f}%", fontsize="small")
    ax.legend(fontsize="x-small")
    return ax
