"""`demembrane analyze CASE`: one report on a user's own membrane.

It gives the equilibrium shape and stretches at the case's loads, the distance
to the critical state, the natural frequencies and modes — every mode of every
harmonic n (n nodal diameters) and the torsional modes up to the highest r–z mode
computed (or as far as the operating band reaches), each marked as driven by the
case's axisymmetric loads (the n = 0 r–z modes) or only by imperfections and
parametric excitation (n ≥ 1, torsional), and as reached by band signals or not —
the frequency response over a band around the lowest r–z modes, the principal
tongues of parametric (subharmonic) resonance of the lowest r–z modes in the
(signal frequency, AC amplitude) plane, and — for a loudspeaker-type use —
warnings when ω1/2 or 2ω1 falls in the case's operating band, when the operating
AC amplitude puts band frequencies inside a tongue, since superharmonic and
subharmonic responses distort the output (paper §6), and when band signals reach
modes that only imperfections or parametric excitation drive — and, when the case has an
[operation] band and a listening distance, its loudspeaker output over the band
(`case_analysis.acoustic`: SPL, THD, harmonics).
Everything is written as figures, datasets and report.md / report.html.

The steps are in `case_analysis.steps` (equilibrium, critical state, modes, response),
`case_analysis.spectrum` (the whole spectrum and its band check) and
`case_analysis.resonances` (distortion and parametric resonance); the report's blocks in
`case_analysis.report`.
"""

from __future__ import annotations

import time
from pathlib import Path

from ..io import write_result
from ..present import si
from ..reports import Progress, write_report
from .acoustic import acoustic_step
from .report import TITLE, report_blocks
from .resonances import distortion_warnings, parametric_step
from .spectrum import spectrum_step
from .steps import (
    critical_step,
    equilibrium_step,
    equilibrium_summary,
    modes_step,
    response_band,
    response_step,
)

STEPS = (
    "equilibrium",
    "critical state",
    "modes",
    "frequency response",
    "parametric resonance",
    "report",
)


def analyze(
    case, out_dir="analysis", quick: bool = False, progress: bool = True, modes: int = 6
) -> dict:
    """Analyse a case; write figures, datasets and a report into the folder `out_dir`.

    `case` is a `Case` (`load_case`); `modes` natural r–z modes are computed, and the
    modes table lists every mode of every harmonic up to the highest of them (further when
    the operating band reaches further, up to twice it); `quick` computes a coarser
    frequency response.  Returns the summary (SI units), also written as
    ``summary.json``.

    The folder is written as a whole (`io.atomic_folder`): everything goes into a
    temporary sibling folder that replaces `out_dir` only when the report is
    complete, so an interrupted run leaves the previous analysis as it was.
    matplotlib and the folder are checked before any computing.
    """
    from ..io import atomic_folder, check_out_dir
    from ..plotting import require_matplotlib

    require_matplotlib("analyze")
    check_out_dir(out_dir, "out_dir")
    with atomic_folder(out_dir, "out_dir") as tmp:
        return _analyze(case, tmp, quick, progress, modes)


def _analyze(case, out: Path, quick: bool, progress: bool, count: int) -> dict:
    from ..cases import state_flags

    t0 = time.perf_counter()
    bar = Progress(len(STEPS), "analyze", progress)
    setup = case.to_setup()
    membrane = setup.membrane.build()
    eq = equilibrium_step(case, setup, membrane, out)
    bar.step("equilibrium")
    crit = critical_step(case, setup, membrane)
    bar.step("critical state")
    md, f_hz = modes_step(case, eq, count, out)
    spectrum, spectrum_warnings = spectrum_step(case, eq, float(md.omega[-1]), out)
    bar.step("modes")
    band = response_band(case, setup, f_hz, count, quick)
    response_step(case, setup, md, f_hz, band, quick, out)
    bar.step("frequency response")
    tongues, tongue_warnings = parametric_step(case, setup, band.ac, band.signal_hz, out)
    bar.step("parametric resonance")
    acoustic, acoustic_blocks = acoustic_step(case, out)  # with a band and a distance
    warnings = state_flags(eq, case) + distortion_warnings(float(f_hz[0]), case.band, case.voltage)
    warnings += spectrum_warnings
    summary = {
        "case": case.name,
        "prestretch": case.prestretch,
        "pressure_pa": case.pressure,
        "voltage_v": case.voltage,
        **equilibrium_summary(case, eq),
        **crit,
        "frequencies_hz": f_hz.tolist(),
        "kinds": md.kind,
        **spectrum,
        "warnings": warnings + tongue_warnings,
        "response_ac_v": si(band.ac, "H*sqrt(mu/epsilon)", case.scales),
        "parametric_tongues": tongues,
        "elapsed_s": time.perf_counter() - t0,
        **acoustic,
    }
    write_report(out, report_blocks(summary, case.scales) + acoustic_blocks, TITLE)
    write_result(out / "summary.json", record=summary)
    bar.step("report")
    bar.close()
    return summary


__all__ = ["analyze", "distortion_warnings"]
