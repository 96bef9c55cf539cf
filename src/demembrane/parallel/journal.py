"""A resumable record of the finished points of a run (`map_points`' `on_result`).

Execution infrastructure, like the pool: it knows nothing of what a point computes.  The
caller hands it JSON-ready data (dicts, lists, strings, finite floats, ints, None) — a key
of the run's settings, and one record per finished point — and turns the records it reads
back into results itself (e.g. `analyses.sweep_points.SweepPoint.from_record`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..errors import InputError


class Journal:
    """An append-only record of finished points (JSON lines), each line flushed and
    fsynced as it is written, so a killed run loses at most the point in progress.

    The first line holds a key of the run's settings; `load` refuses a journal
    whose key differs, and ignores a torn last line.  `key` and the records given to
    `append` must be JSON-ready (no NaN: `json.dumps` is called with ``allow_nan=False``).
    """

    def __init__(self, path, key: dict):
        self.path = Path(path)
        self.key = json.loads(json.dumps(key, sort_keys=True, allow_nan=False))

    def exists(self) -> bool:
        return self.path.exists()

    def load(self) -> dict:
        """{index: record} of the points already finished."""
        try:
            lines = self.path.read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError):
            raise InputError(
                f"{self.path} is not a readable demembrane journal", parameter="journal"
            ) from None
        if not lines:
            return {}
        try:
            head = json.loads(lines[0])
        except json.JSONDecodeError:
            head = None
        if not isinstance(head, dict) or head.get("journal") != "demembrane":
            raise InputError(f"{self.path} is not a demembrane journal", parameter="journal")
        if head.get("key") != self.key:
            raise InputError(
                f"the journal {self.path} belongs to a sweep with other settings; "
                "delete it, or rerun with the settings it was started with",
                parameter="journal",
            )
        done = {}
        for line in lines[1:]:
            try:
                rec = json.loads(line)
                done[int(rec["k"])] = rec["result"]
            except (json.JSONDecodeError, TypeError, KeyError, ValueError):
                break  # a line torn by a kill: that point and the rest are computed again
        return done

    def start(self):
        """A new journal (replacing any old one)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "w") as f:
            f.write(json.dumps({"journal": "demembrane", "key": self.key}) + "\n")
            f.flush()
            os.fsync(f.fileno())

    def append(self, k: int, record: dict):
        """Add the JSON-ready `record` of point k."""
        with open(self.path, "a") as f:
            f.write(json.dumps({"k": k, "result": record}, allow_nan=False) + "\n")
            f.flush()
            os.fsync(f.fileno())

    def remove(self):
        if self.path.exists():
            self.path.unlink()
