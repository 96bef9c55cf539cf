"""Command-line interface: each subcommand maps onto one library call.

Each command parses its options, builds a `Setup` (`inputs`: from the normalised flags or
``Case.to_setup``), runs one analysis and presents its result (`present`: SI with a case).
The commands live in small modules by topic (`core`, `stability`, `path`, `dynamics`,
`periodic`, `chart`, `fitting`, `product`); `app` holds the group and turns errors into exit
statuses (`messages` restates them in the options' words); `options` the shared options.
"""

from . import chart, core, dynamics, fitting, path, periodic, product, stability  # noqa: F401
from .app import main

__all__ = ["main"]
