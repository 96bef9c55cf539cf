"""Every command's output in one layout: a `Result` (values and tables, normalised, with
the run's scales), its JSON of the schema ``demembrane/1`` (``schema.json`` beside this
file), CF-style netCDF and tidy CSV.  Field names and units: `output.fields`."""

from .fields import FIELDS, SCHEMA_ID, Field, field
from .result import Result, Table
from .write import write

__all__ = ["FIELDS", "SCHEMA_ID", "Field", "Result", "Table", "field", "write"]
