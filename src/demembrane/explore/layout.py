"""The explorer's page layout: where each control and view sits (Panel)."""

from __future__ import annotations

import panel as pn

from .controls import CONTROLS
from .page import Page

INTRO = (
    "Every change re-solves the equilibrium and the whole spectrum (harmonics n = 0…8, "
    "10 modes per family: the defaults of `demembrane modes`); margins and the critical "
    "curve follow in the background. Values in SI; the switch shows the loads normalised."
)


def app(spec: str, initial=None):
    """The page of one session (Panel calls this for each browser session); `initial` is
    the snapshot of the case as loaded (taken once when the server starts)."""
    page = Page(spec, initial)
    pn.state.on_session_destroyed(lambda _ctx: page.close())
    controls = []
    for c in CONTROLS:
        controls += [page.controls[c.key], page.errors[c.key]]
    side = pn.Column(
        pn.pane.Markdown("### demembrane explore"),
        page.preset,
        page.model,
        page.units_w,
        *controls,
        width=330,
    )
    f = page.figures
    head = pn.Column(page.f1, page.status, page.warnings)
    views = pn.Column(
        head,
        pn.Row(f.shape, f.surface),
        pn.Row(page.animate, pn.pane.Str("select a row of the table to view its mode")),
        pn.Row(f.stretch, f.field),
        pn.Row(f.ladder, page.table),
        pn.Row(pn.Column(f.margins, page.background.margin_text), f.curve),
        page.background.panel(),
        pn.Row(*page.downloads()),
        pn.pane.Markdown(INTRO, width=880),
    )
    return pn.Row(side, views)
