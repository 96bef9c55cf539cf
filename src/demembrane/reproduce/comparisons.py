"""The paper's numbers beside ours: one `Comparison` per number the paper states, each with
its tolerance and whether ours is within it."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .paper import FIG11_PAPER, FIG13, FOX_S7_HZ, PAPER_S4, PAPER_S7_HZ


class Comparison(NamedTuple):
    """A row of the report: the quantity, the paper's value and ours (as printed), their
    difference, whether ours is within the tolerance, and the tolerance."""

    quantity: str
    paper: str
    ours: str
    difference: str
    ok: bool
    tolerance: str


def fit_check(quick):
    """Fit μ to synthetic VHB 4910 p–v data (4% noise) made at the paper's 25.1 kPa."""
    from ..analyses.fitting import PVData, fit_pv, model_pressure
    from ..cases import load_case

    c = load_case("vhb4910")
    rng = np.random.default_rng(2010)
    v = np.linspace(10e-6, 120e-6, 30)
    volt = np.zeros_like(v)
    p = model_pressure(c, v, volt)
    data = PVData(v, p * (1 + 0.04 * rng.standard_normal(v.size)), volt)
    return fit_pv(c.with_values(shear_modulus=18e3), data)


def _section4(numbers):
    w = numbers["fig06"]["omega"]
    for i, (p, o) in enumerate(zip(PAPER_S4, w), 1):
        yield Comparison(
            f"§4 ω{i} (normalised)",
            f"{p:.1f}",
            f"{o:.4f}",
            f"{o - p:+.4f}",
            abs(o - p) <= 0.06,
            "±0.06 (the paper gives two digits)",
        )
    kinds = numbers["fig06"]["kind"]
    expect = ["out-of-plane" if i % 2 == 0 else "in-plane" for i in range(7)]
    same = kinds == expect
    yield Comparison(
        "§4 odd modes out of plane, even in plane",
        "yes",
        "yes" if same else "no",
        "",
        same,
        "exact",
    )


def _section7(numbers):
    s7 = numbers["section7"]
    for n, ref in PAPER_S7_HZ.items():
        o = s7["hz"][n]
        yield Comparison(
            f"§7 VHB 4905 mode {n} (Hz; Fox measured {FOX_S7_HZ[n]:g})",
            f"{ref:g}",
            f"{o:.2f}",
            f"{100 * (o / ref - 1):+.2f}%",
            abs(o / ref - 1) <= 0.01,
            "±1% (density 960 kg/m³ assumed)",
        )


def _responses(numbers):
    for tag, d in numbers["fig11"].items():
        yield Comparison(
            f"Fig. 11({tag}) response at Ω = {d['omega']:.3f}",
            FIG11_PAPER[tag],
            d["response"],
            "",
            d["response"] == FIG11_PAPER[tag],
            "class",
        )
    for tag, d in numbers["fig13"].items():
        yield Comparison(
            f"Fig. 13({tag}) AC {d['ac_hz']:g} Hz, response {d['response_hz']:.1f} Hz",
            FIG13[tag][1],
            d["response"],
            "",
            d["response"] == FIG13[tag][1],
            "class",
        )


def _critical(numbers):
    pc = numbers["fig05"]["pure_pressure"][4.0]
    yield Comparison(
        "critical pressure at λ0 = 4, φ = 0 vs the limit 2/λ0",
        f"{2 / 4:.4f}",
        f"{pc:.4f}",
        f"{100 * (pc / 0.5 - 1):+.2f}%",
        abs(pc / 0.5 - 1) < 0.01,
        "±1% (large-prestretch limit)",
    )


def _fit(fit):
    mu = fit.values[0]
    yield Comparison(
        "§7 fitted shear modulus (kPa; synthetic data, see notes)",
        "25.1",
        f"{mu / 1e3:.2f} ± {fit.ci95[0] / 1e3:.2f}",
        f"{100 * (mu / 25.1e3 - 1):+.2f}%",
        abs(mu - 25.1e3) <= fit.ci95[0],
        "25.1 inside the 95% interval (4% noise)",
    )
    yield Comparison(
        "§7 average error of the p–v fit",
        "4%",
        f"{100 * fit.average_error:.1f}%",
        "",
        True,
        "information",
    )


def _beyond(numbers):
    for key, fig in (("fig11", "chart_paper"), ("fig13", "chart_vhb4905")):
        for tag in "abcd" if fig in numbers else ():
            want = [[1, 1]] if tag == "d" else []
            got = [list(t) for t in numbers[fig][key][tag]["in_tongues"]]
            yield Comparison(
                f"beyond the paper: Fig. {key[3:]}({tag}) in a period-doubling tongue",
                "mode 1, k = 1 (subharmonic)" if want else "none",
                ", ".join(f"mode {n}, k = {k}" for n, k in got) or "none",
                "",
                got == want,
                "consistent with the time integration's class",
            )
    for tag, d in numbers.get("fig13_damped", {}).items():
        yield Comparison(
            f"beyond the paper: Fig. 13({tag}) undamped / viscoelastic amplitude",
            "≈ 10 (predicted / measured, §7)",
            f"{d['undamped_mm'] / d['viscoelastic_mm']:.1f}",
            "",
            True,
            "information (Fox's amplitudes are not available here)",
        )


def _spectrum(numbers):
    """The whole spectrum of the §4 case (beyond the paper): complete below ω7, and its
    n = 0 r–z rows the paper's modes."""
    sp = numbers.get("spectrum")
    if sp is None:
        return
    w7, top = sp["omega7"], sp["complete_below"]
    yield Comparison(
        "beyond the paper: every mode up to §4 ω7 listed (all n, torsional)",
        "n = 0 only",
        f"{len(sp['rows'])} frequencies, complete below {top:.4f}",
        f"{top - w7:+.4f}",
        top > w7,
        f"complete below > ω7 = {w7:.4f}",
    )
    rz = [r["omega"] for r in sp["rows"] if r["n"] == 0 and r["family"] == "rz"]
    if "fig06" in numbers:
        w = numbers["fig06"]["omega"]
        gap = max(abs(a / b - 1) for a, b in zip(rz, w)) if len(rz) == len(w) else np.inf
        yield Comparison(
            "beyond the paper: the spectrum's n = 0 r–z rows are the §4 modes",
            f"{len(w)} modes",
            f"{len(rz)} modes",
            f"{gap:.1e}",
            gap <= 1e-10,
            # the same matrices on the same mesh, by two eigensolvers: round-off apart
            "1e-10 relative (same mesh)",
        )


def comparisons(numbers, fit) -> list[Comparison]:
    """Every comparison of the report, from the figures' `numbers` and the modulus `fit`."""
    return [
        *_section4(numbers),
        *_section7(numbers),
        *_responses(numbers),
        *_critical(numbers),
        *_fit(fit),
        *_beyond(numbers),
        *_spectrum(numbers),
    ]
