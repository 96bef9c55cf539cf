"""The datasets of a case's report, written as the commands write theirs: SI under each
name with the normalised value beside it (`present.with_normalised`), CF units, the
scales, the case and the demembrane version as global attributes."""

from __future__ import annotations


def write_dataset(path, ds, case) -> None:
    """Write the dataset `ds` (normalised units declared) of `case` to the .nc `path`."""
    from .. import __version__, present
    from ..io import write_result

    ds = present.with_normalised(ds, case.scales)
    ds.attrs |= {"Conventions": "CF-1.10", "demembrane_version": __version__}
    ds.attrs |= {"case": case.name, "units_system": "SI"}
    write_result(path, ds)
