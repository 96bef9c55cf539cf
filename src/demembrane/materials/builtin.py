"""The built-in materials: neo-Hookean, Gent, Arruda–Boyce and Mooney–Rivlin (eqs 14–16).

Each is an ideal dielectric with an isotropic elastic energy f(I1, I2) in units of μ,
compiled in `materials.kernels` (the time stepping) and in NumPy in `materials.laws`;
`material_by_name` builds one from a short name
such as ``"gent:jm=97.2"``.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from . import laws
from .base import Limit, Material, equibiaxial_stretch, first_invariant
from .point import PointKernel, law


def _ideal_displacement(l1, l2, phi):
    return phi * (l1 * l2) ** 2


def _builtin(name: str, model: int, params: dict, kernel_params, limit=None) -> Material:
    """A built-in material: the point kernel `materials.kernels` with law `model` (compiled
    on first use, by the time stepping), evaluated at points by `laws.hat_points`."""
    kernel = PointKernel("demembrane.materials.kernels", law(model, kernel_params), laws.hat_points)
    factory = BUILTIN[name][0]
    return Material(name, params, kernel, _ideal_displacement, limit, factory=factory)


def neo_hookean() -> Material:
    """Ideal dielectric neo-Hookean elastomer (eq 14): W/μ = ½(I1 − 3)."""
    return _builtin("neo-hookean", laws.NEO_HOOKEAN, {}, [0.0])


def gent(jm: float) -> Material:
    """Gent elastomer: W/μ = −½ Jm ln(1 − (I1 − 3)/Jm), ideal dielectric.

    Parameters
    ----------
    jm : float
        Limit of I1 − 3 (dimensionless, > 0); neo-Hookean as Jm → ∞.
    """
    jm = _parameter("gent", "jm", jm)
    if not jm > 0:
        raise InputError(f"gent jm must be a finite number > 0, got {jm!r}")
    limit = Limit(
        "I1 − 3",
        "jm",
        jm,
        lambda a, b: first_invariant(a, b) - 3.0,
        "the Gent lock",
        equibiaxial_stretch(3.0 + jm),
    )
    return _builtin("gent", laws.GENT, {"jm": jm}, [jm], limit)


#: The largest Arruda–Boyce locking stretch accepted: its series terms N^(1−i) are then
#: below 1e-12 of the neo-Hookean one (and N^i would overflow for λm ≳ 1e38).
AB_MAX_STRETCH_LIMIT = 1e6


def arruda_boyce(stretch_limit: float) -> Material:
    """Arruda–Boyce eight-chain elastomer (five-term series), ideal dielectric.

    W/μ = k Σᵢ Cᵢ N^(1−i) (I1ⁱ − 3ⁱ) with N = λm², the series coefficients
    of Arruda & Boyce (1993) and k chosen so that the small-strain shear
    modulus is exactly μ.

    The admissible domain is below the locking stretch: the chain stretch of
    the eight-chain cell λ_chain = √(I1/3) < λm, i.e. I1 < 3N.  The truncated
    series is finite beyond it, but the model it approximates (inverse
    Langevin) is not, so such states are refused.

    Parameters
    ----------
    stretch_limit : float
        Chain locking stretch λm (dimensionless, > 1).
    """
    lm = _parameter("arruda-boyce", "stretch_limit", stretch_limit)
    if not 1 < lm <= AB_MAX_STRETCH_LIMIT:
        raise InputError(
            f"arruda-boyce stretch_limit must be a finite number in (1, "
            f"{AB_MAX_STRETCH_LIMIT:g}], got {stretch_limit!r} (beyond it the series is "
            "neo-Hookean to rounding: use neo-hookean)"
        )
    n = lm**2
    factor = sum(2 * (i + 1) * c * 3.0**i / n**i for i, c in enumerate(laws.AB_C))
    limit = Limit(
        "chain stretch √(I1/3)",
        "stretch_limit",
        lm,
        lambda a, b: np.sqrt(first_invariant(a, b) / 3.0),
        "the locking stretch λm",
        equibiaxial_stretch(3.0 * n),
    )
    return _builtin(
        "arruda-boyce",
        laws.ARRUDA_BOYCE,
        {"stretch_limit": lm},
        [n, 1.0 / factor],
        limit,
    )


def mooney_rivlin(alpha: float) -> Material:
    """Mooney–Rivlin elastomer: W/μ = ½(1 − α)(I1 − 3) + ½α(I2 − 3), ideal dielectric.

    Parameters
    ----------
    alpha : float
        C2/(C1 + C2), in [0, 1); α = 0 is neo-Hookean.
    """
    alpha = _parameter("mooney-rivlin", "alpha", alpha)
    if not (0 <= alpha < 1):
        raise InputError(f"mooney-rivlin alpha must be in [0, 1), got {alpha!r}")
    return _builtin("mooney-rivlin", laws.MOONEY_RIVLIN, {"alpha": alpha}, [alpha])


def _parameter(material: str, name: str, value) -> float:
    """A material parameter as a finite float; bools, strings and NaN/inf are refused."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
        raise InputError(f"{material} {name} must be a number, got {value!r}")
    v = float(value)
    if not np.isfinite(v):
        raise InputError(f"{material} {name} must be a finite number, got {value!r}")
    return v


#: name -> (constructor, the parameters it requires, an example value of each).  There are
#: no defaults: a Gent lock or a locking stretch is a property of the elastomer (Jm ≈ 97 for
#: VHB, ≈ 10–30 for stiffer silicones), so a missing one is an error, in a material name as
#: in a case file (the examples only illustrate the syntax in the message).
BUILTIN = {
    "neo-hookean": (neo_hookean, {}),
    "gent": (gent, {"jm": 97.2}),
    "arruda-boyce": (arruda_boyce, {"stretch_limit": 5.99}),
    "mooney-rivlin": (mooney_rivlin, {"alpha": 0.1}),
}


def material_by_name(spec: str) -> Material:
    """A built-in material from ``"name"`` or ``"name:key=value,key=value"``.

    Examples: ``"neo-hookean"``, ``"gent:jm=97.2"``, ``"arruda-boyce:stretch_limit=6"``,
    ``"mooney-rivlin:alpha=0.1"``.  Every parameter of a model must be given (there are no
    defaults, as in a case file); a missing one is an `InputError`.
    """
    if not isinstance(spec, str):
        raise InputError(
            f"material name must be a string such as 'gent:jm=97.2', got {spec!r}; "
            f"choose one of {', '.join(BUILTIN)}"
        )
    name, _, rest = spec.strip().partition(":")
    name = name.strip().lower().replace("_", "-")
    if name not in BUILTIN:
        raise InputError(
            f"unknown material {spec!r}; choose one of {', '.join(BUILTIN)} "
            "(parameters as name:key=value)"
        )
    ctor, examples = BUILTIN[name]
    kwargs = {}
    for item in filter(None, (s.strip() for s in rest.split(","))):
        key, eq, val = item.partition("=")
        key = key.strip()
        if not eq or key not in examples:
            raise InputError(
                f"material {name!r} takes parameters {', '.join(examples) or 'none'}; got {item!r}"
            )
        try:
            kwargs[key] = float(val)
        except ValueError:
            raise InputError(f"material parameter {key} must be a number, got {val!r}") from None
    missing = [k for k in examples if k not in kwargs]
    if missing:
        example = ",".join(f"{k}={v:g}" for k, v in examples.items())
        raise InputError(
            f"material {name!r} needs {' and '.join(missing)} (no default: it is a property "
            f"of the elastomer), e.g. '{name}:{example}'"
        )
    return ctor(**kwargs)
