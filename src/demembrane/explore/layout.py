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


#: The largest number of browser pages served at once: each holds a worker process
#: (`explore.solver`) and at most one background job per view (`explore.jobs`).
MAX_SESSIONS = 8
#: The pages open now.
_LIVE: set = set()


def app(spec: str, initial=None):
    """The page of one session (Panel calls this for each browser session); `initial` is
    the snapshot of the case as loaded (taken once when the server starts).  Past
    `MAX_SESSIONS` open pages a new one only says so."""
    if len(_LIVE) >= MAX_SESSIONS:
        return pn.pane.Markdown(
            f"demembrane explore: {MAX_SESSIONS} pages are open already; close one "
            "(each holds a solver process) and reload this page."
        )
    page = Page(spec, initial)
    _LIVE.add(page)

    def closed(_ctx):
        _LIVE.discard(page)
        page.close()

    pn.state.on_session_destroyed(closed)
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
        pn.Row(page.mode_w, page.animate),
        pn.Row(f.stretch, f.field),
        pn.Row(f.ladder, page.table),
        pn.Row(pn.Column(f.margins, page.background.margin_text), f.curve),
        page.background.panel(),
        pn.Row(*page.downloads()),
        pn.pane.Markdown(INTRO, width=880),
    )
    return pn.Row(side, views)


def close_pages() -> None:
    """Close every open page: its worker and its background jobs (the server stops)."""
    while _LIVE:
        _LIVE.pop().close()
