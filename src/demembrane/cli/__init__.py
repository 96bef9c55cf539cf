"""Command-line interface: each subcommand maps onto one library call.

Each command parses its options, builds a `Setup` (`inputs`: from the normalised flags or
``Case.to_setup``), runs one analysis and presents its result (`present`: SI with a case).
The commands live in small modules by topic (`core`, `stability`, `path`, `dynamics`,
`periodic`, `chart`, `fitting`, `product`); `app` holds the group and turns errors into exit
statuses (`messages` restates them in the options' words); `options` the shared options.

The command's BLAS runs on one thread (``OPENBLAS_NUM_THREADS=1`` unless set): every matrix
here is small (a band of 117 unknowns, a 78 × 78 monodromy), and OpenBLAS's threads make
the banded Cholesky factorisation (dpbtrf, the stability check of every state) thousands
of times slower on a loaded machine (measured: 1.5 s against 0.07 ms for 175 unknowns on
2 busy cores).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy and scipy load OpenBLAS

from . import acoustic, chart, core, design, dynamics, explore, fitting, path, periodic, product, sensitivity, stability, uncertainty  # noqa: E402, F401, E501, I001
from .app import main  # noqa: E402

__all__ = ["main"]
