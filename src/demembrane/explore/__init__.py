"""The browser explorer (`demembrane explore`, issue 20).

A Panel (HoloViz) app served from the command's own process on 127.0.0.1: controls in SI
for a case's membrane, material and loads (`explore.controls`), the fast views recomputed
on every change (`explore.snapshot`: equilibrium, spectrum, f1, flags; drawn by
`explore.figures`), the slower views (margins, critical curve, sweep, stability chart,
p–v path) as background child processes (`explore.jobs`), and the page that ties them
together (`explore.page`, served by `explore.server`).  Panel is the optional extra
``pip install -e '.[explore]'``; nothing in the core package imports it.
"""
