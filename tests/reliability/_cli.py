"""Shared helpers of the reliability tests: run the CLI in-process, check a one-line error."""

from __future__ import annotations

from click.testing import CliRunner

from demembrane.cli import main


def run(*args):
    """(exit code, stdout, stderr) of `demembrane ARGS`, in-process."""
    r = CliRunner().invoke(main, list(args))
    return r.exit_code, r.stdout, r.stderr


def one_line_error(rc, err, code, *words, absent=()):
    """Exit status `code` and one stderr line that contains every word and none of `absent`."""
    assert rc == code, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("demembrane: error:"), err
    for w in words:
        assert w in lines[0], (w, lines[0])
    for w in absent:
        assert w not in lines[0], (w, lines[0])
