"""A line of text the page updates and the browser tests read (Panel)."""

from __future__ import annotations

import html

import panel as pn


class TextPane(pn.pane.HTML):
    """Text in a span of css class `cls` (the tests find it by that class), escaped: it
    may repeat a value typed on the page.

    With a fixed `height` the pane always keeps its place (an overlong text scrolls):
    showing or hiding a pane makes the browser lay out the whole page again, which held a
    new f1 back by ~150 ms (benchmarks/explore_latency.py).  Without one it is hidden
    while empty (the error line under each control, shown only on an error)."""

    def __init__(self, cls: str, style: str = "", **kw):
        self._cls, self._style = cls, style
        self._fixed = kw.get("height") is not None
        if self._fixed:
            kw.setdefault("styles", {"overflow-y": "auto"})
        super().__init__("", visible=self._fixed, **kw)

    @property
    def text(self) -> str:
        return getattr(self, "_text", "")

    @text.setter
    def text(self, value: str) -> None:
        if value == getattr(self, "_text", None):
            return
        self._text = value
        body = html.escape(value).replace("\n", "<br>") or "&nbsp;"
        self.object = f'<span class="{self._cls}" style="{self._style}">{body}</span>'
        if not self._fixed:
            self.visible = bool(value)
