"""Uncertainty benchmark (issue 18): `demembrane uncertainty vhb4905 --samples 1000` end to
end on every core, best of N, and what one forward solve costs, part by part.

Goal: ≤ 30 s on 2 cores.  Prints figures; asserts nothing (timings on a shared machine are
noisy).  Run: python benchmarks/uncertainty_speed.py [--repeat N] [--samples S]
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI does, before numpy loads

import resource  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402


def best_cpu(fn, repeat=5):
    """The least CPU seconds (this process) of `repeat` calls of fn."""
    best = float("inf")
    for _ in range(repeat):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


def parts():
    """CPU seconds of the pieces of one sample of vhb4905 (static mesh, 119 unknowns)."""
    import numpy as np

    import demembrane as dm
    from demembrane.analyses import uncertainty_forward as uf
    from demembrane.cases import load_case
    from demembrane.membrane import as_membrane

    case = load_case("vhb4905")
    s = case.to_setup("static")
    m = as_membrane(s.membrane)
    P = s.loads.pressure
    ref = uf.reference(case, 3)
    rng = np.random.default_rng(0)
    cases = [
        case.with_values(shear_modulus=case.shear_modulus * (1 + 0.04 * rng.standard_normal()))
        for _ in range(40)
    ]
    eq = dm.solve_equilibrium(m, P, 0.0)
    rows = {
        "equilibrium (from the flat state)": best_cpu(lambda: dm.solve_equilibrium(m, P, 0.0)),
        "3 natural modes": best_cpu(lambda: dm.natural_modes(eq, count=3)),
        "critical pressure, full search (harmonics 0-8)": best_cpu(
            lambda: dm.critical_pressure(m, 0.0), 3
        ),
        "critical voltage, full search (harmonics 0-8)": best_cpu(
            lambda: dm.critical_voltage(m, P), 3
        ),
    }

    def warm():
        for c in cases:
            uf._CRITICAL.clear()  # no reuse of the same normalised problem
            uf.solve_sample((c, {}, ref))

    def memo():  # new μ each time: P = pA/(μH) is new, φ = 0 and P_c stay the same
        for c in cases:
            c = c.with_values(shear_modulus=c.shear_modulus * (1 + 1e-3 * rng.standard_normal()))
            uf.solve_sample((c, {}, ref))

    rows["one sample, warm-started folds, no reuse"] = best_cpu(warm, 2) / len(cases)
    rows["one sample, warm-started folds + reuse (μ spread: P_c the same)"] = best_cpu(
        memo, 2
    ) / len(cases)
    for k, v in rows.items():
        print(f"  {k:<66} {1e3 * v:8.1f} ms CPU")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--samples", type=int, default=1000)
    args = ap.parse_args()
    cores = os.cpu_count()
    print(f"cores: {cores}  python {sys.version.split()[0]}")
    print("one forward solve of vhb4905, by part (best of 5 or 3):")
    parts()
    exe = os.path.join(os.path.dirname(sys.executable), "demembrane")
    cmd = [exe, "-q", "uncertainty", "vhb4905", "--samples", str(args.samples), "--json"]
    times, cpus = [], []
    for _ in range(args.repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    print(
        f"demembrane uncertainty vhb4905 --samples {args.samples} on {cores} cores: best "
        f"{min(times):.1f} s of {args.repeat} ({', '.join(f'{t:.1f}' for t in times)}); "
        f"CPU (all processes) {min(cpus):.1f} s; goal ≤ 30 s on 2 cores; load average "
        f"{os.getloadavg()[0]:.1f} (other work on the machine slows the wall time)"
    )


if __name__ == "__main__":
    main()
