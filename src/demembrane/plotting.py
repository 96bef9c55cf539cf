"""Figures of the paper (matplotlib is imported only inside these functions).

* `plot_shape` — deformed shapes, Fig. 2;
* `plot_stretches` — λ1 and λ2 against R, Fig. 3;
* `plot_modes` — mode shapes and stretch perturbations, Figs 6 and 7.

Each function takes the results and optional axes, and returns the axes.
"""

from __future__ import annotations

import numpy as np

from .errors import InputError


def require_matplotlib(what: str = "figures"):
    """Raise `InputError` naming the install command when matplotlib cannot be imported;
    called before any computing by everything that draws (`what` names it)."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError(
            f"{what} need matplotlib, which is not installed: pip install 'demembrane[plot]'"
        ) from None


def _axes(ax, n=1, figsize=None):
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    _, ax = plt.subplots(1, n, figsize=figsize or (4.2 * n, 3.6), constrained_layout=True)
    return ax


def _label(eq, vary):
    if vary == "voltage":
        return rf"$\varepsilon\Phi^2/\mu H^2$ = {eq.voltage**2:.3g}"
    if vary == "pressure":
        return rf"$pA/\mu H$ = {eq.pressure:.3g}"
    return rf"$P$ = {eq.pressure:.3g}, $\phi^2$ = {eq.voltage**2:.3g}"


def plot_shape(equilibria, ax=None, vary=None):
    """Deformed shapes z(r)/A of one or more equilibria (Fig. 2)."""
    ax = _axes(ax)
    for eq in equilibria:
        ax.plot(eq.r, eq.z, label=_label(eq, vary))
    ax.set_xlabel("$r/A$")
    ax.set_ylabel("$z/A$")
    ax.legend(fontsize="small")
    return ax


def plot_stretches(equilibria, axes=None, vary="voltage"):
    """Longitudinal and latitudinal stretches against R/A (Fig. 3)."""
    axes = _axes(axes, 2)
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
    axes = _axes(axes, 3, figsize=(12.5, 3.6))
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
    ax = _axes(ax)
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
    ax = _axes(ax)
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
    ax = _axes(ax)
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
        raise ValueError(f"x must be 'prestretch' or 'pressure', got {x!r}")
    ax.set_ylabel(r"$\omega_1 A\sqrt{\rho/\mu}$")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize="x-small")
    return ax


def plot_sweep(sweep, axes=None):
    """Amplitude of displacement (a) and of stretch (b) at the centre against Ω (Fig. 10).

    Natural frequencies are marked: solid for out-of-plane, dashed for in-plane modes.
    """
    axes = _axes(axes, 2, figsize=(10, 3.8))
    axes[0].plot(sweep.omega, sweep.amplitude, "k.-", lw=0.8, ms=3)
    axes[1].plot(sweep.omega, sweep.stretch_amplitude, "k.-", lw=0.8, ms=3)
    for a in axes:
        for n, (w, kind) in enumerate(zip(sweep.natural_frequencies, sweep.natural_kinds), 1):
            if sweep.omega.min() <= w <= sweep.omega.max():
                a.axvline(
                    w,
                    color="tab:red" if kind == "out-of-plane" else "tab:blue",
                    ls="-" if kind == "out-of-plane" else "--",
                    lw=0.7,
                    alpha=0.7,
                )
                a.text(
                    w,
                    1.0,
                    rf"$\omega_{n}$",
                    transform=a.get_xaxis_transform(),
                    ha="center",
                    va="bottom",
                    fontsize="x-small",
                )
        a.set_xlabel(r"$\Omega A\sqrt{\rho/\mu}$")
        a.set_yscale("log")
    axes[0].set_ylabel(r"amplitude of $z(0)/A$")
    axes[1].set_ylabel(r"amplitude of $\lambda(0)$")
    axes[0].set_title("(a)", loc="left")
    axes[1].set_title("(b)", loc="left")
    return axes


def plot_response(response, axes=None, window=None):
    """Apex height against time (a) and its spectrum (b) (Fig. 11 style)."""
    axes = _axes(axes, 2, figsize=(10, 3.2))
    tr = response.trajectory
    t, z = tr.t, tr.apex_height
    if window is not None:
        sel = t >= t[-1] - window
        t, z = t[sel], z[sel]
    axes[0].plot(t, z, lw=0.8)
    axes[0].set_xlabel(r"$t\sqrt{\mu/\rho}/A$")
    axes[0].set_ylabel(r"$z(0)/A$")
    axes[0].set_title(
        rf"$\Omega$ = {response.omega:.3g}: {response.response}", loc="left", fontsize="small"
    )
    y = tr.apex_height - tr.apex_height.mean()
    dt = tr.t[1] - tr.t[0]
    spec = np.abs(np.fft.rfft(y * np.hanning(y.size)))
    w = 2 * np.pi * np.fft.rfftfreq(y.size, dt)
    keep = w <= 4 * max(response.omega, response.dominant_omega)
    axes[1].semilogy(w[keep], spec[keep] + 1e-300, lw=0.8)
    axes[1].axvline(response.omega, color="k", ls=":", lw=0.8, label=r"$\Omega$")
    axes[1].axvline(response.dominant_omega, color="tab:red", ls="--", lw=0.8, label="dominant")
    axes[1].set_xlabel(r"$\omega A\sqrt{\rho/\mu}$")
    axes[1].set_ylabel("spectrum of $z(0)$")
    axes[1].legend(fontsize="x-small")
    return axes


def plot_fit(fit, ax=None, points: int = 60):
    """Measured p–v points against the fitted model curves, in ml and Pa (Fig. 12)."""
    from .analyses.fitting import model_pressure

    ax = _axes(ax)
    d = fit.data
    for volt in np.unique(d.voltage):
        sel = d.voltage == volt
        v = np.linspace(d.volume[sel].min(), d.volume[sel].max(), points)
        p = model_pressure(fit.case, v, np.full(points, volt))
        (line,) = ax.plot(v * 1e6, p, label=f"model, {volt / 1e3:g} kV")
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


def plot_orbit(orbit, axes=None):
    """A periodic orbit: apex height over one period (a), Floquet multipliers (b)."""
    axes = _axes(axes, 2, figsize=(9, 3.6))
    axes[0].plot(orbit.t, orbit.apex, lw=1.0)
    axes[0].set_xlabel(r"$t\sqrt{\mu/\rho}/A$")
    axes[0].set_ylabel(r"$z(0)/A$")
    axes[0].set_title(
        rf"$\Omega$ = {orbit.omega:.4g}, $\phi_{{ac}}$ = {orbit.ac:.3g}: {orbit.stability}",
        loc="left",
        fontsize="small",
    )
    th = np.linspace(0, 2 * np.pi, 400)
    axes[1].plot(np.cos(th), np.sin(th), color="0.6", lw=0.8)
    mu = orbit.multipliers
    axes[1].plot(mu.real, mu.imag, "o", ms=3.5, mfc="none")
    axes[1].set_aspect("equal")
    axes[1].set_xlabel(r"Re $\mu$")
    axes[1].set_ylabel(r"Im $\mu$")
    axes[1].set_title(f"max |μ| = {orbit.max_modulus:.6f}", loc="left", fontsize="small")
    return axes


def plot_frequency_response(fr, ax=None, omega_scale=1.0, amplitude_scale=1.0, units=None):
    """Amplitude against Ω along the continued curve: stable solid, unstable dashed;
    folds and period doublings marked."""
    ax = _axes(ax)
    om, amp, st, br = fr.omega, fr.amplitude, fr.stable, fr.branch
    for b in np.unique(br):
        sel = np.flatnonzero(br == b)
        for i0, i1 in zip(sel[:-1], sel[1:]):
            ax.plot(
                om[[i0, i1]] * omega_scale,
                amp[[i0, i1]] * amplitude_scale,
                color="tab:blue",
                ls="-" if (st[i0] and st[i1]) else "--",
                lw=1.2,
            )
    bb, bend = fr.backbone, fr.bending()
    if bb is not None and bend and bend.get("from") == "backbone" and bb.omega.size:
        # the free-oscillation frequency as an AC frequency: Ω_e = ω/order, Ω = Ω_e/2 if φdc = 0
        f = (0.5 if fr.stats.get("dc", 1.0) == 0.0 else 1.0) / bend["order"]
        keep = bb.amplitude <= 1.05 * amp.max()
        ax.plot(
            bb.omega[keep] * f * omega_scale,
            bb.amplitude[keep] * amplitude_scale,
            color="0.5",
            ls=":",
            lw=1.2,
            label=f"backbone, mode {bb.mode}",
        )
    marks = {"fold": ("s", "tab:red"), "period doubling": ("^", "tab:green")}
    for typ, (mk, c) in marks.items():
        ev = [e for e in fr.events if e["type"] == typ]
        if ev:
            ax.plot(
                [e["omega"] * omega_scale for e in ev],
                [e["amplitude"] * amplitude_scale for e in ev],
                mk,
                color=c,
                ms=5,
                label=typ,
                ls="none",
            )
    xl, yl = units or (r"$\Omega A\sqrt{\rho/\mu}$", "amplitude of $z(0)$ / A")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.plot([], [], color="tab:blue", ls="-", label="stable")
    ax.plot([], [], color="tab:blue", ls="--", label="unstable")
    ax.legend(fontsize="x-small")
    if fr.conservative:
        ax.set_title("no damping: stable = neutrally stable", loc="left", fontsize="small")
    return ax


def plot_stability_chart(chart, ax=None, marks=None, omega_scale=1.0, ac_scale=1.0, units=None):
    """Arnold tongues in the (Ω, φac) plane, each filled and labelled (n, k); `marks` is a
    list of (Ω, φac, label) excitations to mark (normalised).  A boundary segment next to
    a point flagged `Tongue.uncertain` (not resolved) is drawn dotted, with open markers at
    the flagged points."""
    ax = _axes(ax, figsize=(8, 4))
    colors = [
        "tab:blue",
        "tab:orange",
        "tab:green",
        "tab:red",
        "tab:purple",
        "tab:brown",
        "tab:pink",
    ]
    uncertain_label = "boundary not resolved (uncertain)"
    for t in chart.tongues:
        if not t.found:
            continue
        b = t.boundary
        c = colors[(t.mode - 1) % len(colors)]
        ax.fill(
            b[:, 0] * omega_scale,
            b[:, 1] * ac_scale,
            color=c,
            alpha=0.35 if t.k == 1 else 0.6,
            lw=0,
        )
        x, y, u = b[:, 0] * omega_scale, b[:, 1] * ac_scale, t.uncertain
        runs = []  # (dotted, point indices) of consecutive segments drawn alike
        for i, j in t.segments():
            dotted = bool(u[i] or u[j])
            if runs and runs[-1][0] == dotted and runs[-1][1][-1] == i:
                runs[-1][1].append(j)
            else:
                runs.append((dotted, [i, j]))
        for dotted, k in runs:
            ax.plot(
                x[k],
                y[k],
                color="k" if dotted else c,
                ls=":" if dotted else "-",
                lw=1.4 if dotted else 0.8,
                label=uncertain_label if dotted else None,
            )
            if dotted:
                uncertain_label = None
        if u.any():
            ax.plot(x[u], y[u], "o", mfc="none", mec="k", ms=3, ls="none")
        ax.annotate(
            f"{t.mode},{t.k}",
            (b[np.argmax(b[:, 1]), 0] * omega_scale, chart.ac_max * ac_scale),
            ha="center",
            va="bottom",
            fontsize="x-small",
            color=c,
        )
    red_label = "single-mode reduction (1st order)"
    for t in chart.tongues:
        rb = chart.reduction_boundaries(t.mode) if t.k == 1 else None
        if rb is None:
            continue
        for col in (1, 2):
            ax.plot(
                rb[:, col] * omega_scale,
                rb[:, 0] * ac_scale,
                color="k",
                ls="--",
                lw=0.6,
                label=red_label,
            )
            red_label = None
    label = r"harmonic resonances $\Omega_e = \omega_n$"
    for w in chart.natural_frequencies[:8]:
        f = w * (1.0 if chart.dc != 0.0 else 0.5)
        if chart.omega_range[0] <= f <= chart.omega_range[1]:
            ax.axvline(f * omega_scale, color="0.7", lw=0.6, ls=":", label=label)
            label = None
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
    if label is None or red_label is None or uncertain_label is None:  # a labelled line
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
