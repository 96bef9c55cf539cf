"""A line of text the page updates and the browser tests read (Panel)."""

from __future__ import annotations

import html

import panel as pn


class TextPane(pn.pane.HTML):
    """A line of text in a span of css class `cls` (the tests find it by that class);
    hidden while empty.  The text is escaped: it may repeat a value typed on the page."""

    def __init__(self, cls: str, style: str = "", **kw):
        self._cls, self._style = cls, style
        super().__init__("", visible=False, **kw)

    @property
    def text(self) -> str:
        return getattr(self, "_text", "")

    @text.setter
    def text(self, value: str) -> None:
        self._text = value
        body = html.escape(value).replace("\n", "<br>")
        self.object = f'<span class="{self._cls}" style="{self._style}">{body}</span>'
        self.visible = bool(value)
