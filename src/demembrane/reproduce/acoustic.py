"""Beyond the paper: the loudspeaker output of the §7 VHB 4905 membrane (issue 19).

The preset with the viscoelastic VHB set (Wang et al. 2016), 1.5 kV AC on a 1 kV DC bias
(with Φdc = 0, as in Fig. 13, the output would be at twice the signal frequency, eq 25),
20 Hz–1 kHz: the on-axis SPL at 1 m (infinite baffle) and the THD, with the Fig. 13 signal
frequencies marked.  The branches relax in 0.6–61 s, so at audio frequencies (ωτ ≫ 1) they
act as springs and dissipate little: without viscous damping the parametric tongues of the
higher modes grow to the chain limit.  A viscous ratio ζ = 0.02 at mode 1 (stiffness
proportional; an assumption, no measurement is known to us) is added.
"""

from __future__ import annotations

import time

import numpy as np

from ..analyses.acoustic_response import acoustic_response
from ..case_analysis.acoustic import dataset, summary
from ..cases import load_case
from ..reports import new_figure
from .paper import FIG13, VISCO_SOURCE
from .result import FigureResult

TITLE = "Beyond the paper: loudspeaker SPL and THD of the VHB 4905 membrane"
#: The case: the preset, its viscoelastic set, a DC bias and the assumed viscous ratio.
SETS = [
    "viscoelastic.preset=vhb-wang2016",
    "loads.voltage=1kV",
    "loads.ac_voltage=1.5kV",
    "damping.ratio=0.02",
]
#: Time steps per excitation period (at least): 96 puts Verlet's phase error at the second
#: harmonic at (2π/48)²/24 ≈ 7e-4, ample for a figure, at half the default's cost.
STEPS_PER_PERIOD = 96


def acoustic_vhb4905(quick=False):
    """SPL, THD and the harmonics of the viscoelastic VHB 4905 loudspeaker, 20 Hz–1 kHz
    (8 log-spaced frequencies with `quick`, else 16), Fig. 13's signal frequencies marked
    (dashed, 13a–d)."""
    case = load_case("vhb4905", SETS)
    t0 = time.perf_counter()
    freqs = np.geomspace(20.0, 1000.0, 8 if quick else 16)
    res = acoustic_response(case, freqs, 1.0, steps_per_period=STEPS_PER_PERIOD)
    elapsed = time.perf_counter() - t0
    marks = [(hz, f"13{tag}") for tag, (hz, _) in FIG13.items()]
    fig, axes = new_figure((13, 3.8), 1, 3)
    res.plot(axes=axes, marks=marks)
    fig.suptitle(
        "VHB 4905, 80 Pa, 1 kV DC + 1.5 kV AC, viscoelastic set + ζ = 0.02; on axis at 1 m; "
        "dashed: the signal frequencies of Fig. 13 (there with Φdc = 0)",
        fontsize="small",
    )
    ds = dataset(res)
    ds.attrs.update(viscoelastic_source=VISCO_SOURCE, sets="; ".join(SETS), elapsed_s=elapsed)
    sm = summary(res)
    ok = res.converged
    spl, hz = res.spl()[ok, 0], res.frequency_hz[ok]
    numbers = {
        "peak_spl_db": sm.get("peak_level"),
        "peak_hz": sm.get("peak_frequency"),
        "max_thd": sm.get("max_thd"),
        "converged": sm["converged"],
        "points": sm["points"],
        "in_tongue_hz": sm["in_tongue"],
        "failed": {
            f"{h:.4g} Hz": p.message
            for h, p in zip(res.frequency_hz, res.points)
            if not p.converged
        },
        # the SPL at Fig. 13's signal frequencies inside the range (14 Hz is below it)
        "fig13_spl_db": {
            tag: float(np.interp(hz13, hz, spl))
            for tag, (hz13, _) in FIG13.items()
            if hz.size and hz[0] <= hz13 <= hz[-1]
        },
        "elapsed_s": elapsed,
    }
    return FigureResult("acoustic_vhb4905", TITLE, fig, ds, numbers)
