"""The JSON Schema of every command's JSON (``schema.json`` beside this module), made
from the field vocabulary (`output.fields`) and the table names (`TABLES`).

``python -m demembrane.output.schema`` rewrites ``schema.json``; a test checks that the
committed file is the one these definitions make, and that every command's JSON
validates against it.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..scaling import NORMALISED_UNITS
from .fields import FIELDS, SCALES, SCHEMA_ID, WORDS

#: The names of the tables (objects of equal-length columns) a command's JSON may hold.
TABLES = (
    "modes",
    "nodes",
    "points",
    "limit_points",
    "curve",
    "multipliers",
    "orbit",
    "history",
    "natural_modes",
    "tongues",
    "tongue_tips",
    "uncertain_ranges",
    "events",
    "jumps",
    "parameters",
    "data",
    "sensitivities",
    "statistics",
    "sobol_indices",
    "spreads",
    "failures",
    "design_variables",
    "targets",
    "constraints",
    "design_quantities",
)

PATH = Path(__file__).with_name("schema.json")


def _alternatives(names) -> str:
    return "|".join(re.escape(n) for n in sorted(names, key=lambda n: (-len(n), n)))


def build() -> dict:
    """The schema as a dict."""
    numbers = f"^({_alternatives(FIELDS)})(_[0-9]+)?$"
    words = f"^({_alternatives(WORDS)})(_[0-9]+)?$"
    tables = f"^({_alternatives(TABLES)})$"
    strings = {"type": "array", "items": {"type": "string"}}
    scales = {
        "type": "object",
        "required": [*SCALES, "units"],
        "properties": {k: {"type": "number", "exclusiveMinimum": 0} for k in SCALES}
        | {"units": {"type": "object", "additionalProperties": {"type": "string"}}},
        "additionalProperties": False,
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "title": "The JSON output of every demembrane command",
        "description": "Scalars by field name; tables as objects of equal-length columns; "
        "units of every numeric field; the membrane's scales (null: normalised run).",
        "type": "object",
        "required": [
            "schema",
            "command",
            "version",
            "command_line",
            "units_system",
            "case",
            "scales",
            "units",
            "flags",
            "notes",
            "stats",
        ],
        "properties": {
            "schema": {"const": SCHEMA_ID},
            "command": {"type": "string"},
            "version": {"type": "string"},
            "command_line": {"type": ["string", "null"]},
            "units_system": {"enum": ["SI", "normalised"]},
            "case": {"type": ["string", "null"]},
            "scales": {"oneOf": [{"type": "null"}, scales]},
            "units": {
                "type": "object",
                "propertyNames": {"pattern": numbers},
                "additionalProperties": {"type": "string"},
            },
            "normalised_by": {
                "type": "object",
                "propertyNames": {"pattern": numbers},
                "additionalProperties": {"enum": sorted(set(NORMALISED_UNITS) - {"1"})},
            },
            "flags": strings,
            "notes": strings,
            "stats": {"type": "object"},
        },
        "patternProperties": {
            numbers: {"type": ["number", "null"]},
            words: {},
            tables: {
                "type": "object",
                "minProperties": 1,
                "propertyNames": {"pattern": f"{numbers[:-1]}|{words[1:]}"},
                "additionalProperties": {"type": "array"},
            },
        },
        "additionalProperties": False,
        "if": {"properties": {"units_system": {"const": "SI"}}},
        "then": {"properties": {"scales": scales}},
        "else": {"properties": {"scales": {"type": "null"}}},
    }


def text() -> str:
    return json.dumps(build(), indent=2, ensure_ascii=False) + "\n"


if __name__ == "__main__":
    PATH.write_text(text())
    print(f"wrote {PATH}")
