"""The whole spectrum of a case: every mode (every harmonic n, the torsional modes
included) up to a frequency, provably complete there, and which of them the case's loads
drive.

A perfect membrane under uniform pressure and voltage is loaded axisymmetrically, so its
loads drive only the n = 0 r–z modes (the paper's modes).  The modes with n ≥ 1 nodal
diameters and the torsional modes (n = 0, u_θ alone) are orthogonal to that load; they
are driven only by imperfections (thickness, electrode or clamping not quite uniform),
off-centre electrodes, or parametrically, by the AC voltage modulating their stiffness
(principal resonance at an excitation frequency near 2ω).  Frequencies ω in √(μ/ρ)/A.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from ..analyses.mode_spectrum import ModeSpectrum, mode_spectrum
from ..errors import NumericalError
from ..membrane.harmonics import MAX_HARMONIC, RZ
from ..present import normalised, si
from .files import write_dataset

#: How the axisymmetric loads drive a mode: directly (n = 0 r–z) or not at all.
DIRECT = "loads (axisymmetric)"
INDIRECT = "imperfections or parametric only"
#: The sentence every output that lists the whole spectrum carries.
DRIVE_NOTE = (
    "Uniform pressure and voltage drive only the n = 0 r–z modes; the modes with n ≥ 1 "
    "nodal diameters and the torsional modes are driven only by imperfections, off-centre "
    "electrodes and parametric (AC) excitation."
)
#: The first try of `complete_spectrum`: harmonics 0 … FIRST_HARMONICS, FIRST_COUNT modes
#: per family; both double until the list is complete below the limit.
FIRST_HARMONICS = 8
FIRST_COUNT = 10


def driven_directly(spec: ModeSpectrum) -> np.ndarray:
    """True for each mode of `spec` the axisymmetric loads drive: the n = 0 r–z modes."""
    return (spec.harmonic == 0) & (spec.family == RZ)


def drive_labels(spec: ModeSpectrum) -> list[str]:
    """`DIRECT` or `INDIRECT` for each mode of `spec`."""
    return [DIRECT if d else INDIRECT for d in driven_directly(spec)]


def subset(spec: ModeSpectrum, keep) -> ModeSpectrum:
    """The modes of `spec` where the boolean array `keep` holds, in the same order; its
    `complete_below` is the smaller of `spec`'s and the lowest ω left out (so that every
    mode below it is still in the list)."""
    keep = np.asarray(keep, bool)
    dropped = spec.omega[~keep]
    below = min(spec.complete_below, float(dropped.min()) if dropped.size else np.inf)
    per_mode = (
        "harmonic",
        "family",
        "index",
        "omega",
        "omega_squared",
        "kind",
        "multiplicity",
        "surface_shares",
        "cylindrical_shares",
        "shapes",
    )
    fields = {f: getattr(spec, f)[keep] for f in per_mode}
    return dataclasses.replace(spec, complete_below=below, **fields)


def complete_spectrum(eq, omega_limit: float) -> ModeSpectrum:
    """The spectrum about `eq`, computed far enough that no mode with ω ≤ `omega_limit`
    is missing: its `complete_below` exceeds `omega_limit` (take `subset(spec,
    spec.omega <= omega_limit)` for the list up to the limit).

    Starts from harmonics 0 … `FIRST_HARMONICS` with `FIRST_COUNT` modes per family and
    doubles both (up to n = `MAX_HARMONIC` and every mode of the mesh) until
    `complete_below` > `omega_limit`; raises `NumericalError` if even that is not enough.
    """
    top_n, count = FIRST_HARMONICS, FIRST_COUNT
    # mode_spectrum allows n_nodes - 2 per family, but asking for every mode of the
    # torsional family (n_nodes - 2 unknowns) fails in the Lanczos solver: one fewer
    most = eq.membrane.mesh.n_nodes - 3
    while True:
        spec = mode_spectrum(eq, harmonics=range(top_n + 1), count=count)
        if spec.complete_below > omega_limit:
            return spec
        if top_n == MAX_HARMONIC and count == most:
            raise NumericalError(
                f"the spectrum is complete only below ω = {spec.complete_below:.6g} with "
                f"harmonics 0…{top_n} and {count} modes each, not up to {omega_limit:.6g}"
            )
        top_n, count = min(2 * top_n, MAX_HARMONIC), min(2 * count, most)


#: The band marks: a signal in the band excites the mode at its frequency (resonance) or
#: at twice it (principal parametric resonance).
RESONANCE = "resonance"
PARAMETRIC = "parametric"
#: The modes table of `analyze` reaches at most this multiple of the highest r–z mode
#: computed (beyond, the spectrum grows as ω²: hundreds of modes); the outputs say where
#: the band check stops when the band reaches further.
SPAN_CAP = 2.0
#: Relative slack of the cut at the highest r–z mode: the spectrum's n = 0 r–z
#: frequencies equal `natural_modes`' to round-off (two eigensolvers, ~1e-12).
CUT_SLACK = 1e-9


def band_marks(f_hz, band, dc: bool) -> list[str]:
    """How a signal in `band` (Hz, or None) reaches each mode frequency in `f_hz`:
    "resonance" (an excitation at f: a signal at f with a DC voltage, at f/2 without, since
    the force goes as Φ², eq 25), "parametric" (an excitation at 2f, the principal
    parametric resonance: a signal at 2f, or at f without DC), both ("resonance,
    parametric") or ""."""
    if band is None:
        return ["" for _ in f_hz]
    lo, hi = band
    per = 1.0 if dc else 0.5  # signal frequency per excitation frequency
    out = []
    for f in f_hz:
        hits = [
            name for name, exc in ((RESONANCE, f), (PARAMETRIC, 2 * f)) if lo <= per * exc <= hi
        ]
        out.append(", ".join(hits))
    return out


def spectrum_span(case, omega_top: float) -> tuple[float, float]:
    """(ω listed, ω needed): the modes table reaches the highest r–z mode computed,
    `omega_top`, or the highest mode a band signal resonates with, whichever is higher,
    but at most `SPAN_CAP` × `omega_top` (ω in √(μ/ρ)/A)."""
    need = omega_top
    if case.band is not None:
        per = 1.0 if case.voltage != 0 else 0.5
        need = max(need, normalised(case.band[1] / per, "sqrt(mu/rho)/A", case.scales, "Hz"))
    return min(need, SPAN_CAP * omega_top), need


def spectrum_step(case, eq, omega_top: float, out):
    """Every mode up to `spectrum_span` about `eq`: the dataset ``spectrum.nc`` and the
    summary's entries (SI) and warnings."""
    s = case.scales
    listed, need = spectrum_span(case, omega_top)
    cut = listed * (1 + CUT_SLACK)
    full = complete_spectrum(eq, cut)
    spec = subset(full, full.omega <= cut)
    f_hz = si(spec.omega, "sqrt(mu/rho)/A", s, "Hz")
    marks = band_marks(f_hz, case.band, case.voltage != 0)
    drive = drive_labels(spec)
    hz = si(1.0, "sqrt(mu/rho)/A", s, "Hz")
    ds = spec.to_xarray().assign(
        frequency_hz=("mode", f_hz, {"units": "Hz"}),
        driven_by=("mode", drive),
        in_band=("mode", marks),
    )
    ds.attrs.update(
        listed_up_to_hz=listed * hz, complete_below_hz=full.complete_below * hz, note=DRIVE_NOTE
    )
    write_dataset(Path(out) / "spectrum.nc", ds, case)
    summary = {
        "modes": {
            "harmonic": spec.harmonic.tolist(),
            "index": spec.index.tolist(),
            "family": spec.family.tolist(),
            "kind": spec.kind.tolist(),
            "multiplicity": spec.multiplicity.tolist(),
            "frequency_hz": f_hz.tolist(),
            "driven_by": drive,
            "in_band": marks,
        },
        "modes_listed_up_to_hz": listed * hz,
        "modes_complete_below_hz": full.complete_below * hz,
        "modes_note": DRIVE_NOTE,
    }
    return summary, spectrum_warnings(summary["modes"], case, listed * hz, need * hz)


def spectrum_warnings(modes: dict, case, listed_hz: float, need_hz: float) -> list[str]:
    """A warning when band signals reach modes the axisymmetric loads do not drive, and
    when the band reaches beyond the modes listed (`listed_hz` < `need_hz`)."""
    if case.band is None:
        return []
    hits = [
        f"(n={n}, k={k}, {kind}) {f:.4g} Hz: {mark}"
        for n, k, kind, f, d, mark in zip(
            modes["harmonic"],
            modes["index"],
            modes["kind"],
            modes["frequency_hz"],
            modes["driven_by"],
            modes["in_band"],
        )
        if mark and d == INDIRECT
    ]
    out = []
    if hits:
        shown = "; ".join(hits[:6]) + (f"; and {len(hits) - 6} more" if len(hits) > 6 else "")
        out.append(
            f"{len(hits)} modes with n ≥ 1 nodal diameters or torsional lie where signals in "
            f"the operating band excite them ({shown}): the case's uniform loads do not drive "
            "them, but imperfections and off-centre electrodes do (resonance), and the AC "
            "voltage can drive them parametrically (excitation near twice their frequency); "
            "the parametric tongues are computed for the r–z modes only"
        )
    if listed_hz < need_hz:
        out.append(
            f"the band check covers modes up to {listed_hz:.4g} Hz only; signals in the band "
            f"also reach modes up to {need_hz:.4g} Hz, which are not listed"
        )
    return out
