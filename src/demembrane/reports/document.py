"""The one report renderer: a report is a list of blocks, written as Markdown and HTML.

The reports of `analyze` and `reproduce` are built from computed rows, so they are
described once, as data (`Heading`, `Paragraph`, `Bullets`, `Table`, `Image`), and
rendered by `to_markdown` and `to_html`; `write_report` writes both.  Text may hold two
inline marks of Markdown, ``**strong**`` and ```code```: Markdown keeps them, HTML turns
them into ``<strong>`` and ``<code>`` after escaping the text.
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Heading:
    """A heading of `level` 1 (the title) to 3."""

    text: str
    level: int = 2


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Bullets:
    """A list of items; an empty list is left out of the report."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class Table:
    """A table: a header row and rows of text cells."""

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Image:
    """A figure file `src` (relative to the report), described by `alt`."""

    src: str
    alt: str


#: The style sheet of the HTML reports.
STYLE = (
    "body{font-family:sans-serif;max-width:60em;margin:auto}table{border-collapse:collapse}"
    "td,th{border:1px solid #ccc;padding:2px 6px}strong{color:#b00}img{max-width:100%}"
)


def _present(blocks):
    return [b for b in blocks if not (isinstance(b, Bullets) and not b.items)]


def _markdown_block(block) -> str:
    if isinstance(block, Heading):
        return f"{'#' * block.level} {block.text}"
    if isinstance(block, Paragraph):
        return block.text
    if isinstance(block, Bullets):
        return "\n".join(f"- {item}" for item in block.items)
    if isinstance(block, Table):
        lines = [_markdown_row(block.header), _markdown_row(["---"] * len(block.header))]
        return "\n".join(lines + [_markdown_row(r) for r in block.rows])
    if isinstance(block, Image):
        return f"![{block.alt}]({block.src})"
    raise TypeError(f"not a report block: {block!r}")


def _markdown_row(cells) -> str:
    return "| " + " | ".join(cells) + " |"


def to_markdown(blocks) -> str:
    """The report as Markdown: the blocks separated by blank lines."""
    return "\n\n".join(_markdown_block(b) for b in _present(blocks)) + "\n"


_STRONG = re.compile(r"\*\*(.+?)\*\*")
_CODE = re.compile(r"`([^`]+)`")


def _inline(text: str) -> str:
    """`text` escaped for HTML, its ``**strong**`` and ```code``` marks as elements."""
    out = _CODE.sub(r"<code>\1</code>", html.escape(text))
    return _STRONG.sub(r"<strong>\1</strong>", out)


def _html_block(block) -> str:
    if isinstance(block, Heading):
        return f"<h{block.level}>{_inline(block.text)}</h{block.level}>"
    if isinstance(block, Paragraph):
        return f"<p>{_inline(block.text)}</p>"
    if isinstance(block, Bullets):
        return "<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in block.items) + "</ul>"
    if isinstance(block, Table):
        head = "<tr>" + "".join(f"<th>{_inline(c)}</th>" for c in block.header) + "</tr>"
        rows = ["<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in block.rows]
        return "<table>" + "\n".join([head, *rows]) + "</table>"
    if isinstance(block, Image):
        src, alt = html.escape(block.src, quote=True), html.escape(block.alt, quote=True)
        return f"<img src='{src}' alt='{alt}'>"
    raise TypeError(f"not a report block: {block!r}")


def to_html(blocks, title: str) -> str:
    """The report as a standalone HTML page titled `title`."""
    head = (
        "<!doctype html><html><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>"
    )
    body = "\n".join(_html_block(b) for b in _present(blocks))
    return f"{head}\n{body}\n</body></html>\n"


def write_report(folder, blocks, title: str) -> None:
    """Write the report as ``folder/report.md`` and ``folder/report.html``."""
    folder = Path(folder)
    blocks = list(blocks)
    (folder / "report.md").write_text(to_markdown(blocks))
    (folder / "report.html").write_text(to_html(blocks, title))
