"""What a figure builder of `reproduce` returns, and the helpers that make its dataset."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class FigureResult:
    """A figure of the paper: its `name` (file stem), `title`, the matplotlib `figure`,
    the `dataset` behind it (xarray, units in attributes) and its key `numbers`."""

    name: str
    title: str
    figure: object
    dataset: object
    numbers: dict = field(default_factory=dict)


def dataset(variables: dict, coords: dict, **attrs):
    """An xarray Dataset of `variables` over `coords`, with `attrs`."""
    import xarray as xr

    return xr.Dataset(variables, coords=coords, attrs=attrs)


def padded(arrays) -> list[np.ndarray]:
    """The 1-D `arrays` as floats, padded with NaN to the length of the longest."""
    n = max(len(a) for a in arrays)
    return [np.pad(np.asarray(a, float), (0, n - len(a)), constant_values=np.nan) for a in arrays]
