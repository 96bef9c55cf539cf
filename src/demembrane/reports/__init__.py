"""The presentation of whole reports: one figure writer and one report renderer.

* `reports.figures`: `new_figure` makes an off-screen matplotlib figure (no pyplot state,
  no backend selected) and `save_figure` writes it (PNG, and PDF where asked) — the one
  place that saves the figures of `analyze`, `reproduce` and the gallery.
* `reports.document`: a report as a list of blocks (`Heading`, `Paragraph`, `Bullets`,
  `Table`, `Image`), rendered once to Markdown and to HTML by `write_report`.
* `reports.progress`: the progress bar of the report commands.
"""

from .document import Bullets, Heading, Image, Paragraph, Table, to_html, to_markdown, write_report
from .figures import new_figure, save_figure
from .progress import Progress

__all__ = [
    "Bullets",
    "Heading",
    "Image",
    "Paragraph",
    "Progress",
    "Table",
    "new_figure",
    "save_figure",
    "to_html",
    "to_markdown",
    "write_report",
]
