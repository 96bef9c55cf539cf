"""Start-up benchmark (issue 17): a whole `demembrane` CLI process, end to end, warm (the
numba cache filled) and cold (a fresh `NUMBA_CACHE_DIR`), and the import time of the
package's layers.

Prints figures; asserts nothing.  Goals (issue 17): warm `modes` ≤ 0.4 s wall, cold
`modes` ≤ 2.0 s wall, on 2 cores, best of 5.
Run: python benchmarks/cli_start.py [--cold]
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

COMMANDS = {
    "--version": ["--version"],
    "modes": ["modes", "--harmonics", "0:8"],
    "modes --case": ["modes", "--case", "vhb4905"],
    "equilibrium": ["equilibrium", "--pressure", "0.1"],
}
IMPORTS = ["demembrane.cli", "demembrane.analyses", "demembrane.membrane", "numba", "xarray"]


def wall(args, env=None, repeat=5) -> float:
    """The best of `repeat` wall times of `demembrane ARGS` in a new process (s)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "demembrane", *args],
            check=True,
            stdout=subprocess.DEVNULL,
            env=env,
        )
        best = min(best, time.perf_counter() - t0)
    return best


def import_time(module: str) -> float:
    """The wall time of importing `module` in a new interpreter, less an empty one (s)."""

    def run(code):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        return time.perf_counter() - t0

    empty = min(run("pass") for _ in range(3))
    return min(run(f"import {module}") for _ in range(3)) - empty


def main(cold: bool) -> None:
    print(f"demembrane CLI start-up, {os.cpu_count()} cores, best of 5 (wall, s)")
    for name, args in COMMANDS.items():
        wall(args, repeat=1)  # fill the numba cache
        print(f"  warm {name:<14} {wall(args):6.2f}")
    if cold:
        for name, args in COMMANDS.items():
            times = []
            for _ in range(3):  # a fresh cache each time: every kernel compiles
                with tempfile.TemporaryDirectory() as cache:
                    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
                    times.append(wall(args, env=env, repeat=1))
            print(f"  cold {name:<14} {min(times):6.2f}  (best of 3, fresh NUMBA_CACHE_DIR)")
    print("import time of a module in a new interpreter (s):")
    for module in IMPORTS:
        print(f"  {module:<22} {import_time(module):6.3f}")


if __name__ == "__main__":
    main("--cold" in sys.argv[1:])
