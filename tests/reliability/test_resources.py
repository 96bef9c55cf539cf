"""Class 8 of issue 13: runs that would exhaust memory or CPU are refused up front, with a
one-line error naming the option to change, before anything large is allocated."""

import tracemalloc

import pytest
from click.testing import CliRunner

from demembrane import InputError
from demembrane.analyses.frequency_response import frequency_response
from demembrane.analyses.integrate import integrate
from demembrane.analyses.load_history import LoadHistory
from demembrane.analyses.response import dynamic_membrane, respond
from demembrane.analyses.sweep import sweep
from demembrane.cli import main

#: What a refusal may allocate: the membrane, its equilibrium and one eigenproblem (≪ 50 MB;
#: the refused runs would need gigabytes).
SMALL = 50e6


def run(*args):
    r = CliRunner().invoke(main, list(args))
    return r.exit_code, r.stdout, r.stderr


def refused(rc, err, *words):
    assert rc == 2, err
    line = err.strip()
    assert "\n" not in line and line.startswith("demembrane: error:"), err
    for w in words:
        assert w in line, (w, line)


@pytest.mark.parametrize("cfl", ["1e-6", "1e-5"])
def test_respond_with_a_tiny_cfl_is_refused(cfl):
    rc, _, err = run("respond", "--omega", "2", "--duration", "20", "--cfl", cfl)
    refused(rc, err, "--cfl", "--duration", "--memory-limit", "GB")


@pytest.mark.parametrize("limit", ["1MB", "0.001", "100kB"])
def test_memory_limit_option_is_the_budget(limit):
    rc, _, err = run("respond", "--omega", "2", "--duration", "20", "--memory-limit", limit)
    refused(rc, err, "--memory-limit")
    rc, out, _ = run("respond", "--omega", "2", "--duration", "2", "--memory-limit", "1GB")
    assert rc == 0 and "amplitude" in out


@pytest.mark.parametrize(
    "omega", ["1:2:1000000", "1:2:1000000000", "1:2:" + "9" * 40, "1,2," * 600000]
)
def test_sweeps_with_too_many_points_or_steps_are_refused(omega):
    rc, out, err = run("sweep", "--omega", omega, "--quiet")
    refused(rc, err, "--omega")
    assert out == ""


@pytest.mark.parametrize("omega", [1e4, 3e4])
def test_sweep_steps_beyond_the_memory_budget_name_the_options(omega):
    rc, _, err = run("sweep", "--omega", f"1,{omega:g}", "--duration", "300", "--quiet")
    refused(rc, err, "--memory-limit", "--duration")


@pytest.mark.parametrize(
    "call",
    [
        lambda m: integrate(m, LoadHistory.sinusoidal(0.0, 0.1, 0.01, 2.0), 20.0, cfl=1e-6),
        lambda m: integrate(m, LoadHistory.constant(0.0, 0.1), 1e7),
        lambda m: respond(m, 0.0, 0.1, 0.01, 1e6, 300.0),
        lambda m: respond(m, 0.0, 0.1, 0.01, 2.0, 20.0, memory_limit=1e5),
        lambda m: sweep(m, 0.0, 0.1, 0.01, [1.0, 2.0], 20.0, memory_limit=1e5),
        lambda m: sweep(m, 0.0, 0.1, 0.01, [1.0, 2.0], 1e9),
        lambda m: sweep(m, 0.0, 0.1, 0.01, [1.0] * 2_000_000, 1.0),
        lambda m: frequency_response(m, 0.1, 0.1, 0.01, 1.0, 2.0, 10**6),
        lambda m: frequency_response(m, 0.1, 0.1, 0.01, 1.0, 2.0, 100, memory_limit=1e5),
        lambda m: frequency_response(m, 0.1, 0.1, 0.01, 1e-7, 2.0, 10),
    ],
)
def test_api_refuses_before_allocating(call):
    m = dynamic_membrane(3.0)
    tracemalloc.start()
    try:
        with pytest.raises(InputError):
            call(m)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < SMALL
