"""The explorer's background views (placeholder until explore.jobs lands)."""

from __future__ import annotations

import panel as pn


class Background:
    def __init__(self, page):
        self.page = page
        self.margin_text = pn.pane.Str("", css_classes=["dm-margins"])

    def cancel_all(self):
        pass

    def inputs_changed(self, toml, shot):
        pass

    def panel(self):
        return pn.Column()

    def close(self):
        pass
