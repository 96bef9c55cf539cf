"""Whole-report benchmark (issue 17, item 3): `reproduce`, `analyze vhb4905` (its tongues
included) and `stability-chart` of the paper's case, each run end to end as a user runs
it — a new `demembrane` process writing its files into a temporary folder.

Warm: the numba cache is filled by a first run that is not timed.  `--cold`: each run gets
a fresh `NUMBA_CACHE_DIR` (every kernel compiles, as after a fresh install).  Prints the
wall time and the CPU time of the process and its workers (their sum over cores), best of
`--repeat` (default 5; `reproduce` best of `--repeat-long`, default 3); asserts nothing.

Goals (issue 17): `reproduce` warm ≤ 20 s and cold ≤ 45 s, `analyze vhb4905` warm ≤ 5 s,
`stability-chart` of the paper's case ≤ 4 s, on 2 cores.

Run: python benchmarks/report_times.py [--cold] [--only NAME ...] [--repeat N]
     [--repeat-long N]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

#: name -> the command's arguments; "{out}" is a fresh temporary folder or file stem.
COMMANDS = {
    "reproduce": ["reproduce", "--out", "{out}/reproduce"],
    "analyze vhb4905": ["analyze", "vhb4905", "--out", "{out}/analysis"],
    "stability-chart": [
        "stability-chart",
        "--prestretch",
        "3",
        "--pressure",
        "0.1",
        "--voltage",
        "0.1",
        "--omega",
        "0.5:12",
        "--ac",
        "0:0.05",
        "--plot",
        "{out}/chart.png",
        "--json",
    ],
}
#: The commands timed best of --repeat-long (a run takes tens of seconds).
LONG = ("reproduce",)


def run_once(args, env=None) -> tuple[float, float]:
    """(wall, CPU) seconds of one `demembrane -q ARGS` process, its workers included, with
    its files in a new temporary folder."""
    with tempfile.TemporaryDirectory() as out:
        argv = [a.replace("{out}", out) for a in args]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "demembrane", "-q", *argv],
            check=True,
            stdout=subprocess.DEVNULL,
            env=env,
        )
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def best(args, repeat: int, cold: bool) -> tuple[float, float]:
    """The best wall time of `repeat` runs and the CPU time of that run (s)."""
    runs = []
    for _ in range(repeat):
        if cold:  # a fresh cache each time: every kernel compiles
            with tempfile.TemporaryDirectory() as cache:
                runs.append(run_once(args, dict(os.environ, NUMBA_CACHE_DIR=cache)))
        else:
            runs.append(run_once(args))
    return min(runs)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cold", action="store_true", help="a fresh NUMBA_CACHE_DIR per run")
    p.add_argument("--only", nargs="+", choices=list(COMMANDS), help="these commands only")
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--repeat-long", type=int, default=3)
    a = p.parse_args(argv)
    names = a.only or list(COMMANDS)
    state = "cold (fresh NUMBA_CACHE_DIR)" if a.cold else "warm"
    print(f"demembrane whole-report times, {os.cpu_count()} cores, {state} (s)")
    print(f"  {'command':<18} {'wall':>7} {'CPU':>7}  runs")
    for name in names:
        args = COMMANDS[name]
        repeat = a.repeat_long if name in LONG else a.repeat
        if not a.cold:
            run_once(args)  # fill the numba cache
        wall, cpu = best(args, repeat, a.cold)
        print(f"  {name:<18} {wall:7.1f} {cpu:7.1f}  best of {repeat}", flush=True)


if __name__ == "__main__":
    main()
