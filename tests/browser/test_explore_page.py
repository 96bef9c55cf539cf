"""Issue 20, "What it must show": `demembrane explore` in a real browser (Debian's chromium
driven by playwright).  The page follows the contract's selectors: `.dm-control-<key>`
(an EditableFloatSlider: its text box `input`, its slider handle `.noUi-handle`), `.dm-f1`
(`f1 = <number> Hz`), `.dm-error-<key>`, `.dm-status`, `.dm-export-toml`, `.dm-run-<view>`.

Every displayed f1 is compared with `demembrane modes --case … --json` for the same inputs,
to the digits the page prints.
"""

from __future__ import annotations

import functools
import json
import socket
import subprocess
import sys
import time

import pytest

from .explore_server import F1, Server, explore_command, set_control, text_of, wait_text

# slow: each test drives a page of a running server (8–30 s apiece, see conftest.py)
pytestmark = [pytest.mark.xdist_group("browser"), pytest.mark.slow]

#: The page's controls (the contract's keys).
CONTROLS = [
    "prestretch",
    "pressure",
    "voltage",
    "ac_voltage",
    "frequency",
    "electrode_mass_ratio",
    "shear_modulus",
    "relative_permittivity",
    "model_parameter",
    "density",
    "thickness",
    "ring_radius",
    "breakdown_field",
]


@functools.cache
def cli_f1(case: str = "vhb4905", prestretch: str | None = None, pressure: str | None = None):
    """`modes.frequency_hz[0]` of `demembrane modes --case CASE [--set …] --json` (Hz)."""
    args = [sys.executable, "-m", "demembrane", "modes", "--case", case, "--json"]
    if prestretch is not None:
        args += ["--set", f"prestretch={prestretch}"]
    if pressure is not None:
        args += ["--set", f"pressure={pressure} Pa"]
    run = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)["modes"]["frequency_hz"][0]


def shown_f1(text: str) -> str:
    """The number of `f1 = <number> Hz` in the f1 element's text, as printed."""
    match = F1.search(text)
    assert match, f"the f1 element reads {text!r}, not 'f1 = <number> Hz'"
    return match.group(1)


def same_digits(printed: str, reference: float) -> str:
    """`reference` rounded to as many decimals as `printed` has (the page's digits)."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return f"{reference:.{decimals}f}"


def box(page, key: str) -> str:
    """The value in the text box of control `key`, as the page shows it."""
    return page.locator(f".dm-control-{key} input").first.input_value()


def test_page_loads_with_every_control_and_the_preset_f1(page):
    for key in CONTROLS:
        assert page.locator(f".dm-control-{key}").count() == 1, key
        assert page.locator(f".dm-control-{key} input").count() >= 1, key
    for selector in (".dm-preset", ".dm-model", ".dm-units", ".dm-status", ".dm-export-toml"):
        assert page.locator(selector).count() >= 1, selector
    printed = shown_f1(text_of(page, ".dm-f1"))
    assert printed == same_digits(printed, cli_f1())  # the preset vhb4905 as it stands
    assert len(printed.split(".")[1]) >= 3  # the contract prints 4 decimals


def test_typed_prestretch_and_pressure_give_the_f1_of_modes(page):
    before = text_of(page, ".dm-f1")
    set_control(page, "prestretch", "3.2")
    after_prestretch = wait_text(page, ".dm-f1", before)
    set_control(page, "pressure", "150")
    after = wait_text(page, ".dm-f1", after_prestretch)
    prestretch, pressure = box(page, "prestretch"), box(page, "pressure")
    assert float(prestretch) == 3.2 and float(pressure) == 150
    printed = shown_f1(after)
    assert printed == same_digits(printed, cli_f1("vhb4905", prestretch, pressure))
    assert text_of(page, ".dm-status").strip().lower().startswith("ok")


def test_slider_handle_arrow_key_gives_the_f1_of_modes(page):
    before = text_of(page, ".dm-f1")
    start = float(box(page, "prestretch"))
    handle = page.locator(".dm-control-prestretch .noUi-handle").first
    handle.focus()
    handle.press("ArrowRight")
    after = wait_text(page, ".dm-f1", before)
    time.sleep(0.3)  # the text box follows the slider in the same update; let it land
    prestretch = box(page, "prestretch")
    assert float(prestretch) > start  # one step to the right
    printed = shown_f1(text_of(page, ".dm-f1"))
    assert printed == shown_f1(after)
    assert printed == same_digits(printed, cli_f1("vhb4905", prestretch, box(page, "pressure")))


def test_infeasible_pressure_shows_the_critical_pressure_and_the_app_recovers(page):
    before = text_of(page, ".dm-f1")
    set_control(page, "pressure", "700")  # vhb4905 at λ0 = 3: critical pressure 564.617 Pa
    error = wait_text(page, ".dm-error-pressure", timeout=60)
    assert "critical pressure 564.6" in error, error
    assert "Traceback" not in error and "\n" not in error.strip()  # the one-line message
    f1 = wait_text(page, ".dm-f1", before)
    assert "—" in f1 and not F1.search(f1), f1
    status = text_of(page, ".dm-status")
    assert "critical pressure" in status and "Traceback" not in status, status
    # the server still answers: a feasible pressure gives a fresh f1 and clears the error
    set_control(page, "pressure", "100")
    again = wait_text(page, ".dm-f1", f1)
    printed = shown_f1(again)
    assert printed == same_digits(printed, cli_f1("vhb4905", box(page, "prestretch"), "100"))
    assert "critical pressure" not in text_of(page, ".dm-error-pressure")


def test_exported_toml_reproduces_the_state_through_modes(page, tmp_path):
    before = text_of(page, ".dm-f1")
    set_control(page, "prestretch", "3.3")
    middle = wait_text(page, ".dm-f1", before)
    set_control(page, "pressure", "120")
    printed = shown_f1(wait_text(page, ".dm-f1", middle))
    with page.expect_download(timeout=60_000) as download:
        page.locator(".dm-export-toml").first.click()
    assert download.value.suggested_filename == "vhb4905-explore.toml"
    path = tmp_path / download.value.suggested_filename
    download.value.save_as(path)
    assert path.stat().st_size > 0
    assert printed == same_digits(printed, cli_f1(str(path)))  # the file alone, no --set


def test_screenshot_of_the_page(page, tmp_path):
    from PIL import Image

    path = tmp_path / "explore.png"
    page.screenshot(path=str(path), full_page=True)
    print(f"screenshot: {path}")
    with Image.open(path) as image:
        width, height = image.size
        colours = image.convert("RGB").getcolors(maxcolors=1 << 16)
    assert width >= 800 and height >= 600
    # a rendered page (text, sliders, figures), not a blank or one-colour error page
    assert colours is None or len(colours) > 50, len(colours)


def _listening(pid: int, port: int) -> list[str]:
    """The addresses on which process `pid` listens on TCP `port`."""
    import psutil

    proc = psutil.Process(pid)
    conns = proc.net_connections("inet") if hasattr(proc, "net_connections") else proc.connections()
    return [c.laddr.ip for c in conns if c.status == psutil.CONN_LISTEN and c.laddr.port == port]


def _other_addresses() -> list[str]:
    """This machine's IPv4 addresses other than loopback (`hostname -I`)."""
    import psutil

    return [
        a.address
        for addrs in psutil.net_if_addrs().values()
        for a in addrs
        if a.family == socket.AF_INET and not a.address.startswith("127.")
    ]


def test_server_binds_only_to_loopback(explore_server):
    listening = _listening(explore_server.proc.pid, explore_server.port)
    assert listening and set(listening) <= {"127.0.0.1", "::1"}, listening
    for address in _other_addresses():
        with pytest.raises(OSError):  # refused: nothing listens there
            socket.create_connection((address, explore_server.port), timeout=5).close()


def test_remote_host_without_allow_remote_exits_2_in_one_line(explore_server):
    args = explore_command("vhb4905", "--no-browser", "--port", "0", "--host", "0.0.0.0")
    run = subprocess.run(args, capture_output=True, text=True, timeout=60)
    assert run.returncode == 2, (run.returncode, run.stderr[-2000:])
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("demembrane: error:"), run.stderr
    assert "--allow-remote" in lines[0] and "serving" not in run.stdout


def test_remote_host_with_allow_remote_warns(explore_server):
    server = Server("vhb4905", "--host", "0.0.0.0", "--allow-remote")
    try:
        assert "warning" in server.stderr().lower(), server.stderr()
        assert "0.0.0.0" in set(_listening(server.proc.pid, server.port))
    finally:
        server.stop()
