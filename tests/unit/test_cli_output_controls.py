"""Issue 16 point 5, output controls: -q/--quiet and -v/--verbose on the group (the
`demembrane` logger), the group's -q implying each command's --quiet, progress bars on
`path`, and --plot on modes, equilibrium, path, respond and sweep (checked before any
work)."""

from __future__ import annotations

import io
import logging

import pytest
from click.testing import CliRunner

from demembrane.cli import main
from demembrane.errors import InputError

MESH = ["--elements", "4", "--order", "4"]  # small meshes: the outputs, not the accuracy
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

#: One short run of each command that draws a figure with --plot.
PLOTTED = {
    "modes": ["modes", "--pressure", "0.1", "--harmonics", "0:2", "--count", "2", *MESH],
    "equilibrium": ["equilibrium", "--pressure", "0.1", "--voltage", "0.1", *MESH],
    "path": ["path", "--voltage", "0.05", "--steps", "8", "--harmonics", "0:1", *MESH],
    "path-voltage": ["path", "--parameter", "voltage", "--pressure", "0.1", "--steps", "8"]
    + ["--harmonics", "0:1", *MESH],
    "respond": ["respond", "--pressure", "0.1", "--voltage", "0.1", "--ac", "0.02"]
    + ["--omega", "2", "--duration", "40", "--elements", "3", "--order", "4"],
    "sweep": ["sweep", "--pressure", "0.1", "--voltage", "0.1", "--ac", "0.02"]
    + ["--omega", "1.5:2.5:3", "--duration", "40", "--workers", "1", "--quiet"]
    + ["--elements", "3", "--order", "4"],
}


def invoke(*args):
    r = CliRunner().invoke(main, [str(a) for a in args])
    return r.exit_code, r.stdout, r.stderr


@pytest.fixture(autouse=True)
def _default_logging():
    """Every test starts, and leaves the logger, at the default level."""
    from demembrane.cli.outputs import configure_logging

    configure_logging()
    yield
    configure_logging()


def test_quiet_and_verbose_together_are_one_line_exit_2():
    rc, out, err = invoke("-q", "-v", "demo")
    assert rc == 2 and out == ""
    assert err.strip().splitlines() == [
        "demembrane: error: give at most one of -q/--quiet and -v/--verbose"
    ]


def test_verbose_levels_through_the_demembrane_logger():
    rc, _, err = invoke("demo")
    assert rc == 0 and err == ""  # by default nothing but results (and warnings)
    rc, out, err = invoke("-v", "demo")
    assert rc == 0 and "Zhu, Cai & Suo" in out
    assert "info: running demo" in err and "info: demo done in" in err
    assert "debug:" not in err
    rc, _, err = invoke("-vv", "demo")
    assert rc == 0 and "debug: arguments: -vv demo" in err
    assert logging.getLogger("demembrane").level == logging.DEBUG
    rc, _, err = invoke("-q", "demo")
    assert rc == 0 and err == ""
    assert logging.getLogger("demembrane").level == logging.WARNING


def test_no_done_line_after_a_failure():
    """-v says a command finished only when it did: a refused run ends in its error."""
    rc, _, err = invoke("-v", "equilibrium", "--prestretch", "0.5")
    assert rc == 2
    assert "done in" not in err and err.strip().splitlines()[-1].startswith("demembrane: error:")


def test_group_quiet_implies_the_commands_quiet(monkeypatch):
    """`demembrane -q sweep` runs as `sweep --quiet`: no progress bar."""
    import demembrane.analyses.sweep as module

    seen = []

    def fake_sweep(*args, progress, **kwargs):
        seen.append(progress)
        raise InputError("stopped by the test", parameter="omega")

    monkeypatch.setattr(module, "sweep", fake_sweep)
    args = ["sweep", "--omega", "1:2:2", "--duration", "40", *MESH]
    assert invoke(*args)[0] == 2
    assert invoke("-q", *args)[0] == 2
    assert invoke(*args, "--quiet")[0] == 2
    assert seen == [True, False, False]


def test_group_quiet_reaches_the_report_commands(monkeypatch, tmp_path):
    import demembrane.reproduce as module

    seen = []

    def fake_run(out_dir, quick, progress):
        seen.append(progress)
        raise InputError("stopped by the test", parameter="out")

    monkeypatch.setattr(module, "reproduce", fake_run)
    assert invoke("-q", "reproduce", "--quick", "--out", tmp_path / "r")[0] == 2
    assert invoke("reproduce", "--quick", "--out", tmp_path / "r")[0] == 2
    assert seen == [False, True]


@pytest.mark.parametrize("name", sorted(PLOTTED))
def test_plot_writes_a_figure(tmp_path, name):
    figure = tmp_path / f"{name}.png"
    rc, out, err = invoke("-v" if name == "path" else "--debug", *PLOTTED[name], "--plot", figure)
    assert rc == 0, err
    assert figure.read_bytes()[:8] == PNG_MAGIC and figure.stat().st_size > 5000
    assert f"figure written to {figure}" in err
    assert out  # the command's own output is unchanged by --plot
    # -q: the figure still, the notice not
    figure.unlink()
    rc, _, err = invoke("-q", *PLOTTED[name], "--plot", figure)
    assert rc == 0 and figure.read_bytes()[:8] == PNG_MAGIC
    assert "figure written" not in err


@pytest.mark.parametrize("name", sorted(PLOTTED))
def test_bad_plot_path_is_refused_before_any_work(monkeypatch, tmp_path, name):
    """A bad --plot is one line, exit 2, before the equilibrium is even solved."""
    import demembrane.analyses as analyses
    import demembrane.cli.app as app

    def no_work(*_, **__):
        raise AssertionError("work started before --plot was checked")

    monkeypatch.setattr(app, "warm_up", no_work)
    monkeypatch.setattr(analyses, "solve_equilibrium", no_work)
    for bad, words in (
        (tmp_path / "f.txt", "must end in .png, .pdf or .svg"),
        (tmp_path / "missing" / "f.png", "does not exist"),
    ):
        rc, out, err = invoke(*PLOTTED[name], "--plot", bad)
        lines = err.strip().splitlines()
        assert rc == 2 and len(lines) == 1, err
        assert lines[0].startswith("demembrane: error:") and "--plot" in lines[0]
        assert words in lines[0] and out == ""


def test_warnings_still_print_with_quiet():
    """-q hides progress and notes, never a warning about the result."""
    args = ["equilibrium", "--prestretch", "1", "--pressure", "0.05", "--voltage", "0.3"]
    for group in ([], ["-q"]):
        rc, out, _ = invoke(*group, *args, *MESH)
        assert rc == 0 and "warning: loss of tension" in out


def test_path_reports_each_stage():
    """The progress hook of `trace_path`: every continuation step, then every point."""
    from demembrane.analyses.path import trace_path
    from demembrane.membrane import Membrane

    calls = []
    p = trace_path(
        Membrane(3.0, elements=4, order=4),
        0.0,
        0.05,
        max_steps=6,
        harmonics=(0, 1),
        progress=lambda *a: calls.append(a),
    )
    steps = [c for c in calls if c[0] == "continuation"]
    points = [c for c in calls if c[0] == "points"]
    assert [c[1] for c in steps] == list(range(1, len(steps) + 1))
    assert all(c[2] == 6 for c in steps)
    n = len(p.pressure)
    assert points == [("points", i, n) for i in range(1, n + 1)]
    assert calls.index(points[0]) == len(steps)  # the points come after the continuation


def test_volume_path_reports_its_points():
    from demembrane.analyses.volume import volume_path
    from demembrane.membrane import Membrane

    calls = []
    p = volume_path(
        Membrane(3.0, elements=4, order=4),
        [1.0, 2.0, 3.0],
        0.05,
        harmonics=(0,),
        progress=lambda *a: calls.append(a),
    )
    assert calls == [("points", i, 3) for i in (1, 2, 3)] and len(p.pressure) == 3


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_staged_progress_draws_on_a_terminal_only(monkeypatch):
    from demembrane.reports.progress import StagedProgress

    def drawn(show, stream):
        monkeypatch.setattr("sys.stderr", stream)
        bars = StagedProgress("path", show=show)
        for i in range(1, 4):
            bars("continuation", i, 10)
        bars("points", 1, 3)
        bars.close()
        return stream.getvalue()

    text = drawn(True, _Terminal())
    # one bar per stage, each with its total (tqdm redraws at most every 0.1 s)
    assert "path: continuation" in text and "/10" in text
    assert "path: points" in text and "/3 " in text
    assert drawn(False, _Terminal()) == ""
    assert drawn(True, io.StringIO()) == ""  # not a terminal: captured output stays clean


def test_help_documents_both_quiet_flags():
    _, out, _ = invoke("--help")
    assert "-q, --quiet" in out and "-v, --verbose" in out
    _, out, _ = invoke("sweep", "--help")
    assert "demembrane -q" in out
    _, out, _ = invoke("path", "--help")
    assert "--plot" in out and "--quiet" in out
