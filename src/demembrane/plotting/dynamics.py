"""Figures of the motion: a frequency sweep (Fig. 10), a forced response with its spectrum
(Fig. 11), a periodic orbit with its Floquet multipliers, and a continued
frequency-response curve."""

from __future__ import annotations

import numpy as np

from .base import axes_or_new


def plot_sweep(sweep, axes=None):
    """Amplitude of displacement (a) and of stretch (b) at the centre against Ω (Fig. 10).

    Natural frequencies are marked: solid for out-of-plane, dashed for in-plane modes.
    """
    axes = axes_or_new(axes, 2, figsize=(10, 3.8))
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
    axes = axes_or_new(axes, 2, figsize=(10, 3.2))
    tr = response.trajectory
    t, z = tr.t, tr.apex_height
    if window is not None:
        sel = t >= t[-1] - window
        t, z = t[sel], z[sel]
    axes[0].plot(t, z, lw=0.8)
    axes[0].set_xlabel(r"$t\sqrt{\mu/\rho}/A$")
    axes[0].set_ylabel(r"$z(0)/A$")
    axes[0].set_title(
        rf"$\Omega$ = {response.omega:.3g}: {response.response}",
        loc="left",
        fontsize="small",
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


def plot_orbit(orbit, axes=None):
    """A periodic orbit: apex height over one period (a), Floquet multipliers (b)."""
    axes = axes_or_new(axes, 2, figsize=(9, 3.6))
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
    ax = axes_or_new(ax)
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
    if bb is not None and bend and bend.source == "backbone" and bb.omega.size:
        # the free-oscillation frequency as an AC frequency: Ω_e = ω/order, Ω = Ω_e/2 if φdc = 0
        f = (0.5 if fr.voltage == 0.0 else 1.0) / bend.order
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
        ev = [e for e in fr.events if e.kind.value == typ]
        if ev:
            ax.plot(
                [e.omega * omega_scale for e in ev],
                [e.amplitude * amplitude_scale for e in ev],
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
