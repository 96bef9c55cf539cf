"""Checks of the statics' arguments.

Each refusal is an `InputError` whose `parameter` names the Python parameter at fault,
with a one-line message giving the accepted range.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_finite
from ..membrane import check_loads


def is_integer(value) -> bool:
    """Whether `value` is an integer (a bool is not)."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def integer_in(name: str, value, low: int, high: int):
    """`value` if it is an integer in [low, high], else an `InputError` naming `name`."""
    if not (is_integer(value) and low <= value <= high):
        raise InputError(
            f"{name} must be an integer from {low} to {high}, got {value!r}", parameter=name
        )
    return value


def finite(name: str, value, parameter: str | None = None) -> float:
    """`value` as a finite float (`errors.check_finite`), the refusal naming `parameter`.

    `name` is how the message names it (e.g. "ds (the arclength step)"); `parameter`
    defaults to `name`.
    """
    try:
        return check_finite(name, value)
    except InputError as exc:
        raise InputError(str(exc), parameter=parameter or name) from None


def above(name: str, value, low: float = 0.0, parameter: str | None = None) -> float:
    """`value` as a finite float greater than `low`, the refusal naming `parameter`."""
    v = finite(name, value, parameter)
    if not v > low:
        raise InputError(
            f"{name} must be a finite number > {low:g}, got {value!r}",
            parameter=parameter or name,
        )
    return v


def loads(pressure, voltage) -> tuple[float, float]:
    """(P, φ) checked by `membrane.check_loads` (finite, ≥ 0), the refusal naming the load."""
    try:
        return check_loads(pressure, voltage)
    except InputError as exc:
        name = "pressure" if str(exc).startswith("pressure") else "voltage"
        raise InputError(str(exc), parameter=name) from None
