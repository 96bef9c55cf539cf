"""Issue 17 (speed a user feels): a command that reads a case started in 2.2–2.5 s against
0.85 s without one (loaded machine): pint's registry parsed its definitions (≈ 0.3 s, now
cached by pint) and the spreads' support check imported scipy.special (≈ 0.2 s, now
math.erfc).  These tests hold scipy.special out and the numbers the same."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.special import ndtr

from demembrane.cases.quantities import quantity
from demembrane.cases.uncertainty import Spread

PROBE = (
    "import json, sys; from demembrane.cases import load_case; c = load_case('vhb4905'); "
    "print(json.dumps({m: m in sys.modules for m in ('scipy.special', 'pint')}))"
)


def _probe(env=None):
    out = subprocess.run(
        [sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, check=True
    )
    return json.loads(out.stdout)


def test_reading_a_case_does_not_import_scipy_special():
    loaded = _probe()
    assert loaded["pint"]  # the case's quantities were read by pint
    assert not loaded["scipy.special"]


def test_an_unusable_pint_cache_folder_still_reads_the_case(tmp_path):
    blocked = tmp_path / "file"
    blocked.write_text("")  # a file where the cache folder should be: no folder can be made
    env = {**os.environ, "XDG_CACHE_HOME": str(blocked)}
    assert _probe(env)["pint"]


def test_quantities_still_convert():
    assert quantity("shear_modulus", "25.1 kPa", "[pressure]", "Pa") == pytest.approx(25100.0)
    assert quantity("thickness", "0.5 mm", "[length]", "m") == pytest.approx(5e-4)


@pytest.mark.parametrize("dist", ["normal", "lognormal"])
def test_the_probability_outside_a_range_equals_scipys(dist):
    scale = 0.04 * 25100.0 if dist == "normal" else 0.04
    sp = Spread("material.shear_modulus", dist, 25100.0, "Pa", scale, None, None)
    for low, high in [(0.0, np.inf), (20000.0, 30000.0), (25000.0, 25200.0), (1e-3, 1e9)]:
        if dist == "normal":
            z = (np.array([low, high]) - sp.nominal) / sp.scale
        else:
            with np.errstate(divide="ignore"):
                z = np.log(np.maximum([low, high], 0.0) / sp.nominal) / sp.scale
        ref = float(ndtr(z[0]) + 1.0 - ndtr(z[1]))
        # erfc against ndtr: equal to a few ulps of 1 (the old form's own rounding)
        assert abs(sp.outside(low, high) - ref) < 1e-15
