"""What every figure function shares: the check that matplotlib is installed, and axes
for a plot when the caller gives none."""

from __future__ import annotations

from ..errors import InputError


def require_matplotlib(what: str = "figures"):
    """Raise `InputError` naming the install command when matplotlib cannot be imported;
    called before any computing by everything that draws (`what` names it)."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError(
            f"{what} need matplotlib, which is not installed: pip install 'demembrane[plot]'"
        ) from None


def axes_or_new(ax, n=1, figsize=None):
    """`ax` when given, else the axes of a new pyplot figure of 1 × `n` axes (for a
    user's own plots; the reports draw on `reports.new_figure`)."""
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    _, ax = plt.subplots(1, n, figsize=figsize or (4.2 * n, 3.6), constrained_layout=True)
    return ax
