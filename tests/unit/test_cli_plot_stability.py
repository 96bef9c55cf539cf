"""--plot on critical-curve, tune and snap-through (issue 16, point 5): a figure file,
and a bad path refused before any work."""

import pytest
from click.testing import CliRunner

from demembrane.cli import main

MESH = ["--elements", "4", "--order", "4"]  # small meshes: the figure file, not the accuracy
COMMANDS = {
    "critical-curve": ["critical-curve", "--prestretch", "2,3", "--points", "4", *MESH],
    "tune": ["tune", "--prestretch", "2:4:3", "--pressure", "0.05", "--voltage", "0,0.1", *MESH],
    "snap-through": ["snap-through", *MESH],
}


@pytest.mark.parametrize("name", list(COMMANDS))
def test_plot_writes_a_figure(name, tmp_path):
    path = tmp_path / f"{name}.png"
    res = CliRunner().invoke(main, [*COMMANDS[name], "--plot", str(path)])
    assert res.exit_code == 0, res.output
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("name", list(COMMANDS))
def test_a_bad_plot_path_is_refused_before_any_work(name, tmp_path, monkeypatch):
    import demembrane.cli.stability as stability

    def never(*args, **kwargs):  # the refusal must come before the membrane is built
        raise AssertionError("work started")

    monkeypatch.setattr(stability, "warm_up", never)
    for bad in (tmp_path / "x.txt", tmp_path / "missing" / "x.png"):
        res = CliRunner().invoke(main, [*COMMANDS[name], "--plot", str(bad)])
        assert res.exit_code == 2, res.output
        assert len(res.output.strip().splitlines()) == 1
