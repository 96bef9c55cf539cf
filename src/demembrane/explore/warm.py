"""Imported once by the explorer's fork server (`explore.solver.context`): it loads the
solvers and runs one snapshot of the vhb4905 preset, so the compiled kernels are in memory
and every worker forked from the server answers its first request at full speed."""

from .controls import Explorer
from .snapshot import take

take(Explorer.from_case("vhb4905"))
