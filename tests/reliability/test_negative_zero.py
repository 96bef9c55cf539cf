"""No "-0.0" in any JSON or CSV output (issue 13, class 11: negative zeros were printed)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from demembrane.cli import main
from demembrane.io import jsonable


@pytest.mark.parametrize(
    "value",
    [-0.0, np.float64(-0.0), np.array([-0.0, 1.0]), {"a": [-0.0, {"b": np.float32(-0.0)}]}],
)
def test_jsonable_turns_negative_zero_into_zero(value):
    text = json.dumps(jsonable(value))
    assert "-0.0" not in text and "0.0" in text


@pytest.mark.parametrize(
    "args",
    [
        ["equilibrium"],  # unloaded: z = 0 and the volume −π∫r²z' dR = −0.0
        ["equilibrium", "--prestretch", "2"],
        ["modes", "--count", "2"],
    ],
)
@pytest.mark.parametrize("ext", [".json", ".csv"])
def test_outputs_carry_no_negative_zero(args, ext, tmp_path):
    out = tmp_path / f"r{ext}"
    res = CliRunner().invoke(main, [*args, "--elements", "3", "--order", "3", "--out", str(out)])
    assert res.exit_code == 0, res.output
    text = out.read_text()
    assert not any(tok.strip('"[]') == "-0.0" for tok in text.replace(",", " ").split())
