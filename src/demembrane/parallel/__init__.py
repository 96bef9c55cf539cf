"""Execution infrastructure for independent points: run them in parallel (`map_points`, a
local process pool or a Dask cluster) and record the finished ones so that an interrupted
run resumes (`Journal`).  It knows nothing of the physics: the analyses hand it picklable
top-level functions and their inputs (a `MembraneSpec`, loads, dissipation objects)."""

from .journal import Journal
from .pool import map_points

__all__ = ["Journal", "map_points"]
