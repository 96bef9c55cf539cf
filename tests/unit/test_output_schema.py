"""Issue 16: the JSON of every command validates against the one schema file in the repo
(`src/demembrane/output/schema.json`), which is the one `output.schema` makes; a key
outside the vocabulary fails it.  The runs are those of test_output_formats.py (cached
there: one run per command and format in a session)."""

from __future__ import annotations

import copy
import functools
import json

import pytest

from demembrane.output import schema
from demembrane.output.fields import is_word

from .test_output_formats import RUNS, json_of

jsonschema = pytest.importorskip("jsonschema")


def committed() -> dict:
    return json.loads(schema.PATH.read_text())


def test_the_committed_schema_is_the_one_the_code_makes():
    assert schema.PATH.read_text() == schema.text(), (
        "run `python -m demembrane.output.schema` to rewrite schema.json"
    )


def test_the_schema_is_a_valid_json_schema():
    jsonschema.Draft202012Validator.check_schema(committed())


@pytest.mark.parametrize(("cmd", "system"), RUNS)
def test_every_command_json_validates(cmd, system):
    obj = json_of(cmd, system)
    jsonschema.validate(obj, committed(), cls=jsonschema.Draft202012Validator)
    assert obj["schema"] == "demembrane/1" and obj["command"] == cmd


#: Issue 18's commands that print a Result too, outside test_output_formats' matrix (their
#: runs are seconds, not tenths): small runs with a case (the preset's spreads, 2 × 16
#: samples; one free variable, 2 starts).
ISSUE18 = {
    "uncertainty": ["vhb4905", "--samples", "32", "--modes", "1", "--workers", "1"],
    "design": ["vhb4905", "--target", "f1 = 70 Hz", "--free", "prestretch=2:4", "--starts", "2"],
}
#: The tables each must hold (one row per quantity, per (quantity, spread), …).
ISSUE18_TABLES = {
    "uncertainty": ("statistics", "sobol_indices", "spreads", "failures"),
    "design": ("design_variables", "targets", "constraints", "design_quantities"),
}


@pytest.fixture(scope="module")
def issue18_json():
    from ..reliability._cli import run

    @functools.cache
    def get(cmd):
        code, stdout, stderr = run(cmd, *ISSUE18[cmd], "--json")
        assert code == 0, stderr
        return json.loads(stdout)

    return get


@pytest.mark.parametrize("cmd", list(ISSUE18))
def test_issue18_command_json_validates(cmd, issue18_json):
    """`uncertainty` and `design` print the schema's object (their own dicts before: no
    "schema", "command", "units", … — those fail here), every numeric field with a unit,
    every table a column per field with equal lengths."""
    obj = issue18_json(cmd)
    jsonschema.validate(obj, committed(), cls=jsonschema.Draft202012Validator)
    assert obj["schema"] == "demembrane/1" and obj["command"] == cmd
    assert obj["units_system"] == "SI" and obj["case"] == "vhb4905"
    for name in ISSUE18_TABLES[cmd]:
        table = obj[name]
        assert len({len(v) for v in table.values()}) == 1, name
        for col in table:
            if not is_word(col):
                assert col in obj["units"], (name, col)
    # a unit "per row: X" names a column X of the same table
    for name in ISSUE18_TABLES[cmd]:
        for col in obj[name]:
            unit = obj["units"].get(col, "")
            if unit.startswith("per row: "):
                assert unit.removeprefix("per row: ") in obj[name], (name, col, unit)


def test_issue18_tables_hold_the_result(issue18_json):
    u = issue18_json("uncertainty")
    stats = u["statistics"]
    assert stats["quantity"][0] == "f1" and stats["quantity_unit"][0] == "Hz"
    d = len(u["spreads"]["parameter"])
    assert len(u["sobol_indices"]["quantity"]) == d * len(stats["quantity"])
    assert u["solves"] == 32 and u["failed"] == sum(u["failures"]["count"])
    for k in ("q05", "q50", "q95", "mean", "sd", "first_order_mean", "first_order_sd"):
        assert len(stats[k]) == len(stats["quantity"])
    assert stats["q05"][0] <= stats["q50"][0] <= stats["q95"][0]
    g = issue18_json("design")
    assert g["design_variables"]["variable"] == ["prestretch"]
    assert g["design_variables"]["variable_unit"] == ["1"]
    assert g["prestretch"] == g["design_variables"]["variable_value"][0]
    assert g["targets"]["target_unit"] == ["Hz"]
    # the issue's 1e-6 relative on the target
    assert g["targets"]["achieved"][0] == pytest.approx(70.0, rel=1e-6)
    c = g["constraints"]
    assert c["binding"].count(True) == 1
    assert c["constraint"][c["binding"].index(True)] == g["binding_constraint"]
    assert min(c["slack"]) == g["worst_slack"] >= 0


@pytest.mark.parametrize(
    "old",
    [
        pytest.param({"case": "vhb4905", "quantities": [], "sobol": [], "notes": []}, id="uq"),
        pytest.param({"case": "vhb4905", "design": {"prestretch": 3.0}}, id="design"),
    ],
)
def test_the_old_records_fail_the_schema(old):
    """The ad-hoc records these commands printed before do not pass (the test above can
    fail)."""
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(old, committed(), cls=jsonschema.Draft202012Validator)


def _modes_json() -> dict:
    return json_of("modes", "si")


@pytest.mark.parametrize(
    "change",
    [
        pytest.param(lambda d: d.update(dc=0.0), id="unknown key dc"),
        pytest.param(lambda d: d.update(ac_max=1.0), id="unknown key ac_max"),
        pytest.param(lambda d: d["modes"].update(voltage=[0.0]), id="unknown column"),
        pytest.param(lambda d: d.update(schema="demembrane/0"), id="another schema"),
        pytest.param(lambda d: d.update(scales=None), id="SI without scales"),
        pytest.param(lambda d: d["units"].update(dc="V"), id="unknown unit key"),
        pytest.param(lambda d: d.pop("units"), id="no units"),
        pytest.param(lambda d: d.update(pressure="80 Pa"), id="a number as text"),
    ],
)
def test_a_json_outside_the_vocabulary_fails(change):
    obj = copy.deepcopy(_modes_json())
    jsonschema.validate(obj, committed(), cls=jsonschema.Draft202012Validator)
    change(obj)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(obj, committed(), cls=jsonschema.Draft202012Validator)
