"""Command-line interface: each subcommand maps onto one library call.

The commands live in small modules by topic (`core`, `stability`, `dynamics`,
`fitting`); `app` holds the group, the error handling and the shared options.
"""

from . import core, dynamics, fitting, periodic, product, stability  # noqa: F401
from .app import main, parse_values

__all__ = ["main", "parse_values"]
