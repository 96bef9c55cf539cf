"""The figure writer and the report renderer of `analyze` and `reproduce` (demembrane.reports)."""

import re
from pathlib import Path

import pytest

from demembrane.reports import (
    Bullets,
    Heading,
    Image,
    Paragraph,
    Table,
    new_figure,
    save_figure,
    to_html,
    to_markdown,
    write_report,
)

BLOCKS = [
    Heading("Report of `x`", 1),
    Heading("Warnings"),
    Bullets(("**a < b & c**", "plain")),
    Bullets(()),  # empty: left out
    Table(("quantity", "value", "note"), (("ω1", "2.28", ""), ("ok", "**no**", "a|b"[:1]))),
    Image("fig.png", "fig"),
    Paragraph("Data: `fig.nc`."),
]


def test_markdown_is_the_blocks_separated_by_blank_lines():
    assert to_markdown(BLOCKS) == (
        "# Report of `x`\n\n## Warnings\n\n- **a < b & c**\n- plain\n\n"
        "| quantity | value | note |\n| --- | --- | --- |\n| ω1 | 2.28 |  |\n| ok | **no** | a |"
        "\n\n![fig](fig.png)\n\nData: `fig.nc`.\n"
    )


def test_html_escapes_text_and_renders_the_inline_marks():
    page = to_html(BLOCKS, "a & b")
    assert page.startswith("<!doctype html>") and page.endswith("</body></html>\n")
    assert "<title>a &amp; b</title>" in page
    assert "<h1>Report of <code>x</code></h1>" in page
    assert "<li><strong>a &lt; b &amp; c</strong></li><li>plain</li>" in page
    assert "<table><tr><th>quantity</th>" in page
    assert "<td><strong>no</strong></td>" in page
    assert "<img src='fig.png' alt='fig'>" in page
    assert "<p>Data: <code>fig.nc</code>.</p>" in page
    assert page.count("<ul>") == 1  # the empty list is left out
    assert "**" not in page and "`" not in page


def test_write_report_writes_both(tmp_path):
    write_report(tmp_path, BLOCKS, "t")
    assert (tmp_path / "report.md").read_text() == to_markdown(BLOCKS)
    assert (tmp_path / "report.html").read_text() == to_html(BLOCKS, "t")


def test_a_block_of_another_type_is_refused():
    with pytest.raises(TypeError, match="not a report block"):
        to_markdown(["text"])


def test_figures_need_no_backend_and_no_pyplot(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    backend, open_figures = matplotlib.get_backend(), plt.get_fignums()
    fig, ax = new_figure((4, 3), 1, 2)
    assert len(ax) == 2
    ax[0].plot([0, 1], [1, 0])
    paths = save_figure(fig, tmp_path, "f", formats=("png", "pdf"), dpi=50)
    assert [p.name for p in paths] == ["f.png", "f.pdf"]
    assert paths[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    assert matplotlib.get_backend() == backend  # the user's backend is left as it was
    assert plt.get_fignums() == open_figures  # not registered with pyplot


def test_save_figure_closes_a_pyplot_figure(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    fig, _ = plt.subplots()
    save_figure(fig, tmp_path, "g")
    assert fig.number not in plt.get_fignums()


def test_the_library_selects_no_matplotlib_backend():
    """Only the CLI entry point may call matplotlib.use (a notebook keeps its backend)."""
    src = Path(__file__).resolve().parents[2] / "src" / "demembrane"
    calls = [
        str(p.relative_to(src))
        for p in src.rglob("*.py")
        if p.parts[len(src.parts)] != "cli" and re.search(r"matplotlib\.use\(", p.read_text())
    ]
    assert calls == []
