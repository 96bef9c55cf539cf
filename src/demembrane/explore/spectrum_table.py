"""The explorer's spectrum table: plain HTML (a scrolled table of every mode).

A rich grid widget redrew for ~100 ms in the browser at each change and delayed the new
f1 (benchmarks/explore_latency.py); a static table of ~90 rows costs a few ms.
"""

from __future__ import annotations

import html


def spectrum_table(shot, units) -> str:
    """Rows #, n, k, kind, mult and f (Hz) or ω (√(μ/ρ)/A) of the snapshot's spectrum,
    sorted by frequency; # is what the mode selector takes."""
    sp = shot.spectrum
    f = units.omega(sp.omega, shot.case.scales)
    label = "ω (√(μ/ρ)/A)" if units.normalised else "f (Hz)"
    head = "".join(f"<th>{h}</th>" for h in ("#", "n", "k", "kind", "mult", label))
    rows = [
        f"<tr><td>{i + 1}</td><td>{sp.harmonic[i]}</td><td>{sp.index[i]}</td>"
        f"<td>{html.escape(str(sp.kind[i]))}</td><td>{sp.multiplicity[i]}</td>"
        f"<td>{float(f[i]):.4f}</td></tr>"
        for i in range(len(sp))
    ]
    style = (
        "<style>.dm-spectrum table{border-collapse:collapse;font:12px sans-serif}"
        ".dm-spectrum td,.dm-spectrum th{padding:1px 8px;text-align:right;"
        "border-bottom:1px solid #eee}.dm-spectrum th{position:sticky;top:0;"
        "background:#fafafa}</style>"
    )
    return (
        f'{style}<div class="dm-spectrum" style="height:290px;overflow-y:auto">'
        f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table></div>"
    )
