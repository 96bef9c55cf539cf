"""Figures of the results, drawn only from the data each result holds (plotting imports
no analysis).  matplotlib is imported inside the functions only.

* `statics`: `plot_shape` (deformed shapes, Fig. 2), `plot_stretches` (λ1 and λ2 against
  R, Fig. 3), `plot_modes` (mode shapes and stretch perturbations, Figs 6–7), `plot_path`
  (p and ω1 against v, Fig. 4), `plot_critical_curves` (Fig. 5), `plot_tuning` (ω1 against
  λ0 or P, Figs 8–9), `plot_fit` (p–v data and the fitted curves, Fig. 12);
* `dynamics`: `plot_sweep` (amplitudes against Ω, Fig. 10), `plot_response` (apex height
  and spectrum, Fig. 11), `plot_orbit` (a periodic orbit and its multipliers),
  `plot_frequency_response` (a continued frequency-response curve);
* `charts`: `plot_stability_chart` (the Arnold tongues in the (Ω, φac) plane);
* `spectrum`: `plot_ladder` (the whole spectrum's ω by harmonic n) and
  `plot_mode_surface` (one mode in 3D, the inflated shape revolved with the mode added);
  `animation.animate_mode` (that mode oscillating, .gif or .mp4) and `vtu.write_vtu`
  (the revolved surface with every mode as point data, for ParaView), both on the
  geometry of `revolve`.

Each function takes the results and optional axes, and returns the axes; without axes
it draws on a new pyplot figure.  `require_matplotlib` is the check, before any
computing, of everything that draws.
"""

from .animation import animate_mode
from .base import require_matplotlib
from .charts import plot_stability_chart
from .dynamics import plot_frequency_response, plot_orbit, plot_response, plot_sweep
from .spectrum import plot_ladder, plot_mode_surface
from .statics import (
    plot_critical_curves,
    plot_fit,
    plot_modes,
    plot_path,
    plot_shape,
    plot_stretches,
    plot_tuning,
)
from .vtu import write_vtu

__all__ = [
    "animate_mode",
    "plot_critical_curves",
    "plot_fit",
    "plot_frequency_response",
    "plot_ladder",
    "plot_mode_surface",
    "plot_modes",
    "plot_orbit",
    "plot_path",
    "plot_response",
    "plot_shape",
    "plot_stability_chart",
    "plot_stretches",
    "plot_sweep",
    "plot_tuning",
    "require_matplotlib",
    "write_vtu",
]
