"""Parsing the text values of options: lists and ranges of numbers, memory sizes."""

from __future__ import annotations

import re

import click

from ..errors import InputError, check_finite

#: The most values one start:stop:count range may ask for (checked before allocating).
MAX_RANGE_COUNT = 1_000_000


def flag_name(name: str) -> str:
    """The option of a parameter name: ``"step_size"`` → ``"--step-size"``."""
    return name if name.startswith("-") else "--" + name.replace("_", "-")


def parse_values(name: str, text: str, item=None, together=None) -> list[float]:
    """A value, a comma list or start:stop:count (1 ≤ count ≤ MAX_RANGE_COUNT, inclusive
    ends, stop > start when count > 1); errors name the option ``--name``.

    `item` reads one value (default: a finite float; a ValueError is a bad number);
    `together(flag, values, text)`, if given, checks the values of a list or the ends of
    a range as written, before any is read (e.g. a unit on every one)."""
    import numpy as np

    flag = flag_name(name)
    text = str(text).strip()
    if item is None:

        def item(t):
            return check_finite(flag, float(t))

    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise InputError(f"{flag} range must be start:stop:count, got {text!r}")
        if together is not None:
            together(flag, parts[:2], text)
        try:
            a, b = (item(p) for p in parts[:2])
            n = int(parts[2])
        except InputError:  # the item's own refusal (an InputError is a ValueError)
            raise
        except ValueError:
            raise InputError(
                f"{flag} range must be start:stop:count with an integer count, got {text!r}"
            ) from None
        if not 1 <= n <= MAX_RANGE_COUNT:
            raise InputError(f"{flag} range count must be in 1…{MAX_RANGE_COUNT}, got {text!r}")
        if n > 1 and b <= a:
            raise InputError(f"{flag} range stop must exceed start, got {text!r}")
        return [float(v) for v in np.linspace(a, b, n)]
    items = text.split(",")
    if len(items) > MAX_RANGE_COUNT:
        raise InputError(f"{flag} takes at most {MAX_RANGE_COUNT} values")
    if together is not None:
        together(flag, items, text)
    vals = []
    for one in items:
        try:
            vals.append(item(one))
        except InputError:
            raise
        except ValueError:
            raise InputError(
                f"{flag} must be a number, a comma list or start:stop:count, got {text!r}"
            ) from None
    return vals


def parse_range(flag: str, text, n_parts: int) -> list:
    """start:stop (n_parts 2) or start:stop:count (3) → floats (count as int)."""
    parts = str(text).split(":")
    if len(parts) != n_parts:
        form = "start:stop" if n_parts == 2 else "start:stop:count (or one value)"
        raise click.BadParameter(f"must be {form}, got {text!r}", param_hint=flag)
    try:
        vals = [float(p) for p in parts[:2]]
        if n_parts == 3:
            vals.append(int(parts[2]))
    except ValueError:
        raise click.BadParameter(f"must be numbers, got {text!r}", param_hint=flag) from None
    return vals


_BYTES = {"": 1e9, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12}
_BYTES |= {"kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40}


def parse_memory(text) -> float:
    """'2GB', '500 MB', '1.5GiB' or a plain number (GB) → bytes (> 0)."""
    m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*([a-zA-Z]*)\s*", str(text))
    unit = m.group(2).lower() if m else None
    try:
        value = float(m.group(1)) * _BYTES[unit] if m else float("nan")
    except (KeyError, ValueError):
        value = float("nan")
    if not (value > 0 and value != float("inf")):
        raise click.BadParameter(
            f"must be a positive size such as 2GB or 500MB, got {text!r}",
            param_hint="--memory-limit",
        )
    return value
