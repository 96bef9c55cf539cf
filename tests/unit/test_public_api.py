"""The public API: `import demembrane as dm` and the `dm.*` names (issue 14)."""

from __future__ import annotations

import inspect
import subprocess
import sys

import demembrane as dm


def test_every_public_name_resolves_and_is_documented():
    for name in dm.__all__:
        value = getattr(dm, name)
        if name.startswith("__"):
            continue
        assert inspect.getdoc(value), f"dm.{name} has no docstring"


def test_dir_lists_the_public_names():
    assert set(dm.__all__) <= set(dir(dm))


def test_an_unknown_name_is_an_attribute_error():
    try:
        dm.no_such_thing  # noqa: B018
    except AttributeError as exc:
        assert "no_such_thing" in str(exc)
    else:
        raise AssertionError("dm.no_such_thing resolved")


def test_import_loads_no_analysis():
    # the names load on first use: `import demembrane` must not pay for numba kernels,
    # scipy or the analyses (cold start)
    code = (
        "import sys, demembrane; "
        "print(sorted(m for m in sys.modules if m.startswith(('demembrane.', 'numba', 'scipy'))))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    # kernel_cache: the numba cache check (hashlib and pathlib only, no numba)
    assert out.stdout.strip() == "['demembrane.errors', 'demembrane.kernel_cache']"


def test_one_calling_convention():
    # the membrane first, then the loads by their names, the options keyword-only
    for name, loads in [
        ("solve_equilibrium", ["pressure", "voltage"]),
        ("critical_pressure", ["voltage"]),
        ("respond", ["pressure", "voltage", "ac", "omega", "duration"]),
        ("sweep", ["pressure", "voltage", "ac", "omegas", "duration"]),
        ("periodic_orbit", ["pressure", "voltage", "ac", "omega"]),
        ("frequency_response", ["pressure", "voltage", "ac"]),
        ("stability_chart", ["pressure", "voltage"]),
        ("tune", ["pressures", "voltages"]),
    ]:
        params = list(inspect.signature(getattr(dm, name)).parameters.values())
        assert params[0].name == "membrane", name
        positional = [p.name for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
        assert positional[1 : 1 + len(loads)] == loads, (name, positional)
        for p in params:
            if p.name in ("damping", "viscoelastic", "breakdown_field", "workers", "progress"):
                assert p.kind is p.KEYWORD_ONLY, (name, p.name)
