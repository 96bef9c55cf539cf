"""Issue 16: the JSON of every command validates against the one schema file in the repo
(`src/demembrane/output/schema.json`), which is the one `output.schema` makes; a key
outside the vocabulary fails it.  The runs are those of test_output_formats.py (cached
there: one run per command and format in a session)."""

from __future__ import annotations

import copy
import json

import pytest

from demembrane.output import schema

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
