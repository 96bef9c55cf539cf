"""Fixtures of the browser tests: one `demembrane explore vhb4905` server and one headless
Debian chromium per test process (session fixtures).  The tests are two xdist groups,
"browser" (test_explore_page.py) and "browser_resources" (test_explore_resources.py), so
under xdist two workers may each start a server and a chromium.

Without chromium, playwright or panel the tests skip with the reason; with
DEMEMBRANE_REQUIRE_BROWSER=1 (set by .ci/run) they fail instead, so CI cannot pass them
silently.
"""

from __future__ import annotations

import importlib.util
import os

import pytest

from .explore_server import Server, chromium_path, launch_chromium


def _missing() -> str | None:
    """Why the browser tests cannot run here, or None."""
    for module, extra in (("playwright", "test"), ("panel", "explore")):
        if importlib.util.find_spec(module) is None:
            return f"{module} is not installed (pip install -e '.[{extra}]')"
    if chromium_path() is None:
        return "no chromium on PATH (Debian: apt-get install chromium)"
    return None


def _need_browser():
    reason = _missing()
    if reason is None:
        return
    if os.environ.get("DEMEMBRANE_REQUIRE_BROWSER"):
        pytest.fail(f"DEMEMBRANE_REQUIRE_BROWSER is set but {reason}", pytrace=False)
    pytest.skip(f"browser tests: {reason}")


@pytest.fixture(scope="session")
def explore_server():
    """The running `demembrane explore vhb4905 --no-browser --port <free>` (a `Server`: its
    `url`, `proc`, `lines`, `stderr()`); terminated at the end of the session."""
    _need_browser()
    try:
        server = Server("vhb4905")
    except RuntimeError as e:
        pytest.fail(str(e), pytrace=False)
    yield server
    server.stop()


@pytest.fixture(scope="session")
def explore_url(explore_server):
    return explore_server.url


@pytest.fixture(scope="session")
def browser():
    """Headless Debian chromium (playwright's sync API), closed at the end of the session."""
    _need_browser()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = launch_chromium(playwright)
        yield chromium
        chromium.close()


@pytest.fixture
def page(browser, explore_url):
    """A fresh page (a new Panel session, so the preset's values) on the explorer, loaded
    until f1 is shown."""
    from .explore_server import wait_text

    context = browser.new_context(accept_downloads=True, viewport={"width": 1400, "height": 1000})
    tab = context.new_page()
    tab.goto(explore_url)
    wait_text(tab, ".dm-f1", timeout=60)
    yield tab
    context.close()
