"""Case files: a membrane, its material and its loads in physical units (TOML + pint).

A case names its quantities as strings with units, e.g. ``thickness = "0.5 mm"``::

    [membrane]
    ring_radius = "1.75 in"        # or undeformed_radius (one of the two)
    thickness = "0.5 mm"           # undeformed thickness H
    prestretch = 3
    density = "960 kg/m^3"
    electrode_mass_ratio = 4       # or electrode_mass_per_area (on the mounted membrane)
    breakdown_field = "100 MV/m"   # optional

    [material]
    model = "neo-hookean"          # or gent (jm), arruda-boyce (stretch_limit),
                                   # mooney-rivlin (alpha)
    shear_modulus = "25.1 kPa"
    relative_permittivity = 4.55

    [loads]
    pressure = "80 Pa"
    voltage = "0 kV"               # DC voltage Φdc
    ac_voltage = "1.5 kV"          # Φac
    frequency = "29 Hz"            # of the AC voltage
    duration = "0.5 s"

    [operation]                    # optional: the band of the input signal, for `analyze`
    band_low = "20 Hz"
    band_high = "200 Hz"
    listening_distance = "1 m"     # on the axis, for the acoustic output (`acoustic`)

    [acoustic]                     # optional: the air of the acoustic output
    air_density = "1.2 kg/m^3"     # the defaults
    sound_speed = "343 m/s"

`Case.scales` converts to and from the normalised groups (`scaling`) and `Case.to_setup`
gives the normalised `Setup` every analysis takes.  Errors name the key.

Modules: `cases.schema` (the keys), `cases.quantities` (a quantity with units, read by
pint), `cases.case` (the `Case` type), `cases.load` (reading and checking a case).
"""

from .case import Case, CaseViscoelastic, state_flags
from .load import case_from_entries, load_case, preset_names
from .quantities import quantity
from .schema import MODEL_PARAMS, MODELS, SCHEMA

__all__ = [
    "MODELS",
    "MODEL_PARAMS",
    "SCHEMA",
    "Case",
    "CaseViscoelastic",
    "load_case",
    "case_from_entries",
    "preset_names",
    "quantity",
    "state_flags",
]
