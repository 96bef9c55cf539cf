"""Second review of issue 13 on the dynamics commands: an explicit --elements 0 /
--order 0 refused (not the default mesh), a damaged sweep journal recomputed (not trusted
or crashed on), and a torn-membrane refusal of a --case run with its time in seconds."""

import json

import pytest
from click.testing import CliRunner

from demembrane.cli import main

from ._cli import one_line_error, run

SMALL = ["--elements", "2", "--order", "2"]  # 7 unknowns: behaviour, not accuracy


# -- 1. --elements 0 / --order 0 were taken as "the default mesh" (0 is falsy) ---------------


@pytest.mark.parametrize("flag, word", [("--elements", "elements"), ("--order", "order")])
@pytest.mark.parametrize("command", ["respond", "sweep"])
def test_a_zero_mesh_size_is_refused_not_replaced_by_the_default(command, flag, word):
    extra = ["--quiet", "--workers", "1"] if command == "sweep" else []
    rc, _, err = run(
        command, "--omega", "5", "--ac", "0.01", "--pressure", "0.05", "--duration", "2",
        flag, "0", *extra,
    )  # fmt: skip
    one_line_error(rc, err, 2, word, "got 0")


# -- 2. a damaged journal: its bad entries are computed again ------------------------------

GOOD = {
    "excitation_omega": 4.0, "phase": 0.0, "harmonic_amplitude": 0.0,
    "dissipated_per_cycle": None, "settle": 0.0, "stretch_amplitude": 0.1,
    "dominant_omega": 2.3, "response": "other", "flags": [], "error": None,
}  # fmt: skip


@pytest.mark.parametrize(
    "entry",
    [
        {"k": 100, "result": {"omega": 2.0}},  # index beyond the sweep (was an IndexError)
        {"k": 0, "result": {"omega": 2.0}},  # fields missing (was a KeyError)
        {"k": 0, "result": GOOD | {"omega": 2.0, "amplitude": None}},  # a NaN amplitude
        {"k": 0, "result": GOOD | {"omega": 2.0, "amplitude": -1.0}},  # a negative one
        {"k": 0, "result": GOOD | {"omega": 9.0, "amplitude": 5.0}},  # another Ω
        {"k": 0, "result": GOOD | {"omega": 2.0, "amplitude": 5.0, "flags": "x"}},
        {"k": 0, "result": [1, 2]},
    ],
)
def test_a_damaged_journal_entry_is_computed_again(tmp_path, entry):
    out = str(tmp_path / "s.json")
    args = ["sweep", "--omega", "2:3:2", "--ac", "0.01", "--pressure", "0.05",
            "--duration", "3", "--quiet", "--workers", "1", *SMALL]  # fmt: skip
    rc, _, err = run(*args, "--json")
    assert rc == 0, err
    fresh = json.loads(_)
    rc, _, err = run(*args, "--out", out)
    assert rc == 0, err
    # a journal of the same settings: its header, then the damaged entry
    journal = tmp_path / "s.json.journal"
    head = _journal_head(args, tmp_path)
    journal.write_text(head + json.dumps(entry) + "\n", encoding="utf-8")
    rc, _, err = run(*args, "--out", out, "--resume")
    assert rc == 0, err
    got = json.loads((tmp_path / "s.json").read_text())
    # the recomputed point is the fresh one, bit for bit (the run is deterministic)
    assert got["points"]["amplitude"] == fresh["points"]["amplitude"]
    assert got["points"]["omega"] == fresh["points"]["omega"]
    assert got["stats"]["resumed"] == 0


def _journal_head(args, tmp_path) -> str:
    """The header line a sweep with `args` writes (read from an interrupted-like start)."""
    out = str(tmp_path / "h.json")
    import demembrane.analyses.sweep as sw

    seen = {}
    orig = sw.map_points

    def stop(*a, **kw):
        seen["head"] = (tmp_path / "h.json.journal").read_text().splitlines()[0]
        raise KeyboardInterrupt

    sw.map_points = stop
    try:
        run(*args, "--out", out)
    finally:
        sw.map_points = orig
    return seen["head"] + "\n"


# -- 3. a torn membrane in a --case run: the time in seconds, not the normalised loads ---------


@pytest.mark.parametrize("ac", ["100 kV", "30 kV"])
def test_a_torn_membrane_of_a_case_is_reported_in_seconds(ac):
    rc, _, err = run(
        "respond", "--case", "vhb4905", "--set", f"loads.ac_voltage={ac}",
        "--set", "loads.duration=0.1 s", *SMALL,
    )  # fmt: skip
    one_line_error(rc, err, 2, "not positive and finite", " s of the motion", absent=("phi=", "P="))


# -- 4. stability-chart's table of a --case run: Hz and kV, not the normalised Ω and φac ------


@pytest.mark.parametrize(
    "args, words, absent",
    [
        # a case: tip and threshold in the case's units (the tip of mode 1 is at ω1 ≈ 58.8 Hz)
        (
            ["--case", "vhb4905", "--frequency", "50:70", "--ac", "0:2kV",
             "--set", "damping.ratio=0.02"],
            ["tip 58.8", " Hz", " kV"],
            ["Ω", "tip 1.07"],
        ),
        # normalised, damped, no instability up to φac = 0.05: the table says why
        (
            ["--omega", "2:3", "--ac", "0:0.05", "--pressure", "0.05", "--damping-ratio", "0.02"],
            ["tip Ω 2.40", "no boundary traced: no instability"],
            [" Hz", " kV"],
        ),
    ],
)  # fmt: skip
def test_the_stability_chart_table_is_in_the_units_of_the_run(args, words, absent):
    rc, out, err = run("stability-chart", "--modes", "1", "--orders", "1", "--quiet",
                       "--workers", "1", *args)  # fmt: skip
    assert rc == 0, err
    for w in words:
        assert w in out, (w, out)
    for w in absent:
        assert w not in out, (w, out)


# -- 5. the sweep's legend of * : a flag (a limit, or something not resolved) ---------------


def test_the_sweep_legend_does_not_call_every_flag_a_physical_limit():
    # a 3-long run at Ω = 2: too short to resolve the dominant frequency, so flagged
    rc, out, err = run("sweep", "--omega", "2", "--ac", "0.01", "--pressure", "0.05",
                       "--duration", "3", "--quiet", "--workers", "1", *SMALL)  # fmt: skip
    assert rc == 0, err
    assert "dominant frequency not resolved" in out
    assert "physical limit" not in out


# -- 6. periodic continuation of a --case run: its notes and events in Hz and mm -----------


def test_periodic_notes_of_a_case_are_in_hz_and_name_the_option():
    # 2.5 kV near the 2:1 resonance of mode 2 (~ 25–28 Hz): both branches pass
    # --max-amplitude (1 A = the undeformed radius, 14.82 mm) and end with a note
    rc, out, err = run(
        "periodic", "--case", "vhb4905", "--frequency", "25:32:8",
        "--set", "damping.ratio=0.01", "--set", "loads.ac_voltage=2.5 kV",
    )  # fmt: skip
    assert rc == 0, err
    notes = [ln for ln in out.splitlines() if ln.startswith("note: branch")]
    assert notes, out
    for ln in notes:
        assert " Hz" in ln and "--max-amplitude = 1 A (14.82 mm)" in ln, ln
        assert "Ω =" not in ln and "max_amplitude" not in ln.replace("--max-amplitude", ""), ln


# -- 7. respond --out .csv: the results of --json are in the table, not only the history ---


@pytest.mark.parametrize(
    "args",
    [
        ["--omega", "5", "--ac", "0.05", "--pressure", "0.05", "--duration", "3",
         "--damping-ratio", "0.05"],
        ["--case", "vhb4905", "--set", "loads.duration=0.1 s"],
    ],
)  # fmt: skip
def test_respond_csv_holds_the_numbers_of_json(tmp_path, args):
    import csv

    out = tmp_path / "r.csv"
    rc, stdout, err = run("respond", *args, *SMALL, "--json")
    assert rc == 0, err
    ref = json.loads(stdout)
    rc, _, err = run("respond", *args, *SMALL, "--out", str(out))
    assert rc == 0, err
    rows = [{k.split(" [")[0]: v for k, v in row.items()} for row in csv.DictReader(out.open())]
    header = {"schema", "command", "version", "command_line", "units_system", "case"}
    for k, v in ref.items():
        if isinstance(v, float):
            # repr round trip of a float64 in CSV: exact (0 relative tolerance)
            assert float(rows[0][k]) == v, k
        elif isinstance(v, str) and k not in header:
            assert rows[-1][k] == v, k
    assert "response" in rows[0] and "amplitude" in rows[0] and "apex_height" in rows[0]


def test_periodic_csv_holds_the_numbers_of_json(tmp_path):
    import csv

    args = ["periodic", "--omega", "5", "--ac", "0.02", "--pressure", "0.05", *SMALL]
    rc, stdout, err = run(*args, "--json")
    assert rc == 0, err
    ref = json.loads(stdout)
    out = tmp_path / "p.csv"
    rc, _, err = run(*args, "--out", str(out))
    assert rc == 0, err
    row = next(csv.DictReader(out.open()))
    headers = {
        "amplitude": "amplitude [normalised: A]",
        "max_modulus": "max_modulus",
        "mean_apex": "mean_apex [normalised: A]",
        "omega": "omega [normalised: sqrt(mu/rho)/A]",
    }
    for k, header in headers.items():
        assert float(row[header]) == ref[k], k  # repr round trip: exact (0 tolerance)
    assert row["stability"] == ref["stability"]


# -- 8. --damping-mode / --damping-kind without --damping-ratio: refused, not dropped --------


@pytest.mark.parametrize("flag, value", [("--damping-kind", "mass"), ("--damping-mode", "2")])
@pytest.mark.parametrize("command", ["respond", "sweep", "periodic", "stability-chart"])
def test_a_damping_mode_or_kind_alone_is_refused(command, flag, value):
    extra = {
        "respond": ["--omega", "5"],
        "sweep": ["--omega", "5", "--quiet"],
        "periodic": ["--omega", "5"],
        "stability-chart": ["--modes", "1", "--quiet"],
    }
    rc, _, err = run(command, *extra[command], flag, value, *SMALL)  # fmt: skip
    one_line_error(rc, err, 2, flag, "--damping-ratio")


@pytest.mark.parametrize("ratio", ["2", "1", "-0.1"])
def test_case_damping_ratio_out_of_range_names_the_case_key(ratio):
    r = CliRunner().invoke(
        main, ["respond", "--case", "vhb4905", "--set", f"damping.ratio={ratio}", "--json"]
    )
    assert r.exit_code == 2
    assert "damping.ratio" in r.output and "[0, 1)" in r.output


@pytest.mark.parametrize("text", ["4:6:4", "4:6:3"])
def test_a_curve_ending_short_of_the_stop_says_where(text):
    from demembrane.analyses.frequency_response import frequency_response
    from demembrane.analyses.response import dynamic_membrane
    from demembrane.membrane.dissipation import Damping

    lo, hi, n = (float(v) for v in text.split(":"))
    fr = frequency_response(
        dynamic_membrane(3.0), 0.1, 0.1, 0.01, lo, hi, int(n), damping=Damping(0.02)
    )
    top = max(o.omega for o in fr.orbits)
    if top < hi * (1 - 1e-9):  # the last step passed the stop: the notes must say so
        assert any(f"{top:.5g}" in n and "end of the range" in n for n in fr.notes), fr.notes
    else:
        assert not any("end of the range" in n for n in fr.notes)
