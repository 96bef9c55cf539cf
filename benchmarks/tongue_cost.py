"""Cost of the stability charts, tongue by tongue (issue 17): evaluations of the Floquet
test function g, period maps with the 2n tangent vectors (the monodromy, ≈ 10 ms each on
the 39-unknown mesh) and without them (≈ 0.5 ms), and the CPU time, each tongue traced in
this one process.  The counts do not depend on the machine's load, so two trees compare
by them (run the other with PYTHONPATH=<its src> NUMBA_CACHE_DIR=<a folder of its own>).

Charts: the paper's case (λ0 = 3, P = 0.1, φdc = 0.1, Ω 0.5…12, φac ≤ 0.05: the
`stability-chart` of issue 17's table and `reproduce`'s chart_paper) and VHB 4905 (Φdc =
0, 10–80 Hz, φac ≤ 2 kV: chart_vhb4905).  Prints figures; asserts nothing.

Run: python benchmarks/tongue_cost.py [paper] [vhb4905]
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as in the chart's workers

import sys
import time

from demembrane.analyses import stability_chart as chart
from demembrane.analyses.period_map import PeriodMap
from demembrane.cases import load_case
from demembrane.membrane import MembraneSpec
from demembrane.present import normalised

COUNTS = {"tangent": 0, "plain": 0}
_CALL = PeriodMap.__call__


def _counted(self, y, omega, ac, tangent=True, **kw):
    COUNTS["tangent" if tangent or kw.get("directions") is not None else "plain"] += 1
    return _CALL(self, y, omega, ac, tangent=tangent, **kw)


def charts() -> dict:
    vhb = load_case("vhb4905")
    setup, s = vhb.to_setup("dynamics"), vhb.scales
    lo, hi = (normalised(f, "sqrt(mu/rho)/A", s, "Hz") for f in (10.0, 80.0))
    return {
        "paper": (MembraneSpec(3.0, mesh="dynamics"), 0.1, 0.1, (0.5, 12.0), 0.05),
        "vhb4905": (
            setup.membrane,
            setup.loads.pressure,
            0.0,
            (lo, hi),
            normalised(2000.0, "H*sqrt(mu/epsilon)", s),
        ),
    }


def run(name, spec, pressure, voltage, omega_range, ac_max):
    m = spec.build()
    pm = PeriodMap(m, pressure, voltage, omega_min=omega_range[0])
    tips = chart.tongue_tips(pm.natural, voltage, *omega_range, 7, (1, 3))
    print(f"\n{name}: {len(tips)} tongues (mode n, order k)")
    print("    n  k     tip   evaluations  tangent  plain   CPU s  uncertain points")
    total = {"evaluations": 0, "tangent": 0, "plain": 0, "cpu": 0.0}
    for n, k, tip in tips:
        COUNTS.update(tangent=0, plain=0)
        job = chart._TongueJob(spec, pressure, voltage, None, n, k, tip, omega_range, ac_max)
        c0 = time.process_time()
        t = chart._tongue(job)
        cpu = time.process_time() - c0
        print(
            f"   {n:2d} {k:2d} {tip:7.3f} {t.evaluations:11d} {COUNTS['tangent']:8d} "
            f"{COUNTS['plain']:6d} {cpu:7.2f}  {int(t.uncertain.sum())}"
        )
        total["evaluations"] += t.evaluations
        total["tangent"] += COUNTS["tangent"]
        total["plain"] += COUNTS["plain"]
        total["cpu"] += cpu
    print(
        f"   all: {total['evaluations']} evaluations, {total['tangent']} tangent passes, "
        f"{total['plain']} plain; {total['cpu']:.1f} s CPU in one process"
    )


def main():
    PeriodMap.__call__ = _counted
    print(f"cores: {os.cpu_count()}; load average {os.getloadavg()[0]:.1f}")
    chosen = sys.argv[1:] or ["paper", "vhb4905"]
    every = charts()
    spec, pressure, voltage, _, _ = every["paper"]
    pm = PeriodMap(spec.build(), pressure, voltage, omega_min=4.0)  # compile the kernels
    pm(pm.static_state(), 4.3, 0.01)
    for name in chosen:
        run(name, *every[name])


if __name__ == "__main__":
    main()
