"""The keys of a case file: each section's keys, their dimensions and units, and which are
required; the built-in material models and their parameters."""

from __future__ import annotations

import difflib

#: section -> key -> (dimension, unit the number is stored in, required).  A dimension of
#: None is a word (lower-cased), "list:<dim>" a list of quantities.
SCHEMA = {
    "membrane": {
        "ring_radius": ("[length]", "m", False),
        "undeformed_radius": ("[length]", "m", False),
        "thickness": ("[length]", "m", True),
        "prestretch": ("", "", True),
        "density": ("[mass] / [length] ** 3", "kg/m^3", True),
        "electrode_mass_ratio": ("", "", False),
        "electrode_mass_per_area": ("[mass] / [length] ** 2", "kg/m^2", False),
        "breakdown_field": ("[mass] * [length] / [current] / [time] ** 3", "V/m", False),
    },
    "material": {
        "model": (None, None, False),
        "shear_modulus": ("[mass] / [length] / [time] ** 2", "Pa", True),
        "relative_permittivity": ("", "", True),
        "jm": ("", "", False),
        "stretch_limit": ("", "", False),
        "alpha": ("", "", False),
    },
    "operation": {
        "band_low": ("1 / [time]", "Hz", False),
        "band_high": ("1 / [time]", "Hz", False),
        "listening_distance": ("[length]", "m", False),
    },
    "acoustic": {
        "air_density": ("[mass] / [length] ** 3", "kg/m^3", False),
        "sound_speed": ("[length] / [time]", "m/s", False),
    },
    "damping": {
        "ratio": ("", "", False),
        "mode": ("", "", False),
        "kind": (None, None, False),
    },
    "viscoelastic": {
        "preset": (None, None, False),
        "equilibrium_model": (None, None, False),
        "equilibrium_modulus": ("[mass] / [length] / [time] ** 2", "Pa", False),
        "branch_moduli": ("list:[mass] / [length] / [time] ** 2", "Pa", False),
        "branch_times": ("list:[time]", "s", False),
    },
    "loads": {
        "pressure": ("[mass] / [length] / [time] ** 2", "Pa", False),
        "voltage": ("[mass] * [length] ** 2 / [current] / [time] ** 3", "V", False),
        "ac_voltage": ("[mass] * [length] ** 2 / [current] / [time] ** 3", "V", False),
        "frequency": ("1 / [time]", "Hz", False),
        "duration": ("[time]", "s", False),
    },
}
MODELS = ("neo-hookean", "gent", "arruda-boyce", "mooney-rivlin")
MODEL_PARAMS = {"gent": "jm", "arruda-boyce": "stretch_limit", "mooney-rivlin": "alpha"}


def all_keys() -> list[str]:
    """Every key as ``section.key``."""
    return [f"{s}.{k}" for s, keys in SCHEMA.items() for k in keys]


def did_you_mean(word, options) -> str:
    """`` (did you mean 'x'?)`` for the closest of `options` to `word`, or ``""``."""
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""
