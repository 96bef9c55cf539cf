"""Start-up benchmark (issue 17): a whole `demembrane` CLI process, end to end, warm (the
numba cache filled) and cold (a fresh `NUMBA_CACHE_DIR`), and the import time of the
package's layers.

Prints figures; asserts nothing.  Goals (issue 17): warm `modes` ≤ 0.4 s wall, cold
`modes` ≤ 2.0 s wall, cold `respond --duration 50` ≤ 4.0 s wall, on 2 cores, best of 5.
Run: python benchmarks/cli_start.py [--cold] [COMMAND ...] (names of `COMMANDS`, e.g.
modes respond; all by default).  With PYTHONPATH=<another tree's src> it measures that tree.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time

COMMANDS = {
    "--version": ["--version"],
    "modes": ["modes", "--harmonics", "0:8"],
    "modes --case": ["modes", "--case", "vhb4905"],
    "equilibrium": ["equilibrium", "--pressure", "0.1"],
    "respond": ["respond", *"--pressure 0.1 --voltage 0.1 --ac 0.01 --omega 2.28".split()]
    + ["--duration", "50"],
}
IMPORTS = ["demembrane.cli", "demembrane.analyses", "demembrane.membrane", "numba", "xarray"]


def installed(env=None) -> dict:
    """The environment `env` (default ours) as after an install: Python may write its
    bytecode (pip compiles it on install; with PYTHONDONTWRITEBYTECODE every run would
    compile the package's sources again, 0.4 s of a `modes` run)."""
    env = dict(os.environ if env is None else env)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def wall(args, env=None, repeat=5) -> tuple[float, float]:
    """The best of `repeat` wall times of `demembrane ARGS` in a new process, and the best
    of its CPU times (user + system, s): on a loaded machine the CPU time is the steadier."""
    env = installed(env)
    best, cpu = float("inf"), float("inf")
    for _ in range(repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "demembrane", *args],
            check=True,
            stdout=subprocess.DEVNULL,
            env=env,
        )
        best = min(best, time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        used = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
        cpu = min(cpu, used)
    return best, cpu


def import_time(module: str) -> float:
    """The wall time of importing `module` in a new interpreter, less an empty one (s)."""

    def run(code):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, env=installed())
        return time.perf_counter() - t0

    empty = min(run("pass") for _ in range(3))
    run(f"import {module}")  # write the bytecode
    return min(run(f"import {module}") for _ in range(3)) - empty


def main(cold: bool, only: list[str]) -> None:
    commands = {k: v for k, v in COMMANDS.items() if not only or k in only}
    print(
        f"demembrane CLI start-up, {len(os.sched_getaffinity(0))} cores, best of 5 (s: wall, CPU)"
    )
    for name, args in commands.items():
        wall(args, repeat=1)  # fill the numba cache
        w, c = wall(args)
        print(f"  warm {name:<14} {w:6.2f}  {c:6.2f}")
    if cold:
        for name, args in commands.items():
            times = []
            for _ in range(5):  # a fresh cache each time: every kernel compiles
                with tempfile.TemporaryDirectory() as cache:
                    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
                    times.append(wall(args, env=env, repeat=1))
            w, c = min(t[0] for t in times), min(t[1] for t in times)
            print(f"  cold {name:<14} {w:6.2f}  {c:6.2f}  (fresh NUMBA_CACHE_DIR)")
    print("import time of a module in a new interpreter (s):")
    for module in IMPORTS:
        print(f"  {module:<22} {import_time(module):6.3f}")


if __name__ == "__main__":
    flags = sys.argv[1:]
    main("--cold" in flags, [f for f in flags if not f.startswith("--")])
