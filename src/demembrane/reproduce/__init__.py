"""Reproduce every figure and number of the paper: `reproduce(out_dir, quick)`."""

from .figures import BUILDERS
from .report import reproduce
from .result import FigureResult

__all__ = ["BUILDERS", "FigureResult", "reproduce"]
