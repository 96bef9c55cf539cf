"""Start `demembrane explore` on a free port and drive Debian's chromium with playwright: the
helpers that the browser tests (tests/browser), the latency benchmark
(benchmarks/explore_latency.py) and the README screenshots (docs/explore_screenshots.py) share.

No browser is downloaded: playwright launches the system's `chromium` (Debian's package,
which `.ci/run` installs) through `executable_path`.  Panel renders each component inside a
shadow root; playwright's CSS selectors pierce them, but the text of a Panel pane lies in the
shadow root of the element that carries the css class, so `shadow_text` reads it there.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading

#: Flags for a headless chromium in a closed network: no sandbox (CI runs as root), no GPU,
#: and none of the background connections (updates, sync, QUIC) that the network refuses.
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

#: The line the command prints once it listens (the contract of issue 20).
SERVING = re.compile(r"demembrane explore: serving .* at (http://[^/\s]+:\d+/)")

#: `f1 = 58.8246 Hz` on the page; group 1 is the number as printed.
F1 = re.compile(r"f1 = (-?[0-9][0-9.]*(?:e[-+]?\d+)?) Hz")

#: JS: the first element matching a CSS selector in the document or any (nested) shadow root.
FIND_DEEP = """(sel) => {
  const find = (root) => {
    const hit = root.querySelector(sel);
    if (hit) return hit;
    for (const node of root.querySelectorAll('*')) {
      if (node.shadowRoot) { const r = find(node.shadowRoot); if (r) return r; }
    }
    return null;
  };
  return find(document);
}"""

#: JS: the visible text of an element; of a Panel component (the css class on the shadow
#: host, whose own `innerText` is empty) the text inside its shadow root, without the root's
#: <style> and <link> children.
SHADOW_TEXT = """(e) => {
  if (!e.shadowRoot) return (e.innerText || e.textContent || '').trim();
  return Array.from(e.shadowRoot.children)
    .filter((c) => !['STYLE', 'LINK', 'SCRIPT'].includes(c.tagName))
    .map((c) => c.innerText).join(' ').trim();
}"""

#: The f1 the page shows while a solve slower than 250 ms runs (explore/page.py): a passing
#: state, never the answer a test or a timing waits for.
PENDING = "f1 = … (solving)"

#: JS for wait_for_function: the text of `sel` once it is non-empty, differs from `old` and
#: is not the pending placeholder (on a loaded machine a test read 'f1 = … (solving)', or
#: the f1 of the inputs before the last change, as the new f1).
_CHANGED = f"""([sel, old]) => {{
  const e = ({FIND_DEEP})(sel);
  if (!e) return null;
  const t = ({SHADOW_TEXT})(e);
  return t && t !== old && t !== {PENDING!r} ? t : null;
}}"""


def chromium_path() -> str | None:
    """The system's chromium executable, or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def explore_command(*args: str) -> list[str]:
    """`demembrane explore ARGS` run by this interpreter."""
    return [sys.executable, "-m", "demembrane", "explore", *args]


class Server:
    """`demembrane explore CASE --no-browser --port <free>` as a child process: `url` once it
    printed its serving line; its stdout lines are kept in `lines`, its stderr in a file."""

    def __init__(self, case: str = "vhb4905", *extra: str, timeout: float = 60.0):
        self.port = free_port()
        self.lines: list[str] = []
        self._stderr = tempfile.TemporaryFile(mode="w+")
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        args = [case, "--no-browser", "--port", str(self.port), *extra]
        self.proc = subprocess.Popen(
            explore_command(*args),
            stdout=subprocess.PIPE,
            stderr=self._stderr,
            text=True,
            env=env,
        )
        self._ready = threading.Event()
        self.url: str | None = None
        threading.Thread(target=self._read, daemon=True).start()
        self._wait(timeout)

    def _read(self):
        for line in self.proc.stdout:  # drains stdout so the server never blocks on it
            self.lines.append(line.rstrip("\n"))
            match = SERVING.search(line)
            if match and self.url is None:
                self.url = match.group(1)
                self._ready.set()
        self._ready.set()  # the process ended

    def _wait(self, timeout: float):
        if not self._ready.wait(timeout) or self.url is None:
            self.stop()
            raise RuntimeError(
                f"demembrane explore did not print its serving line within {timeout:.0f} s "
                f"(exit status {self.proc.returncode}); stdout: {self.lines[-5:]}; "
                f"stderr:\n{self.stderr()[-4000:]}"
            )

    def stderr(self) -> str:
        self._stderr.seek(0)
        return self._stderr.read()

    def stop(self, timeout: float = 10.0) -> int | None:
        """SIGTERM, then SIGKILL after `timeout` s; the exit status."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout)
        return self.proc.returncode


def launch_chromium(playwright):
    """Headless Debian chromium through playwright's sync API."""
    return playwright.chromium.launch(
        executable_path=chromium_path(), args=CHROMIUM_ARGS, headless=True
    )


def text_of(page, selector: str) -> str:
    """The visible text of the first element matching `selector` (shadow roots pierced)."""
    return page.locator(selector).first.evaluate(SHADOW_TEXT)


def wait_text(page, selector: str, old: str = "", timeout: float = 30.0) -> str:
    """Wait until `selector`'s text is non-empty and not `old`; return it."""
    handle = page.wait_for_function(_CHANGED, arg=[selector, old], timeout=timeout * 1000)
    return handle.json_value()


def set_control(page, key: str, value) -> None:
    """Type `value` into the text box of the control `key` and press Enter."""
    box = page.locator(f".dm-control-{key} input").first
    box.fill(str(value))
    box.press("Enter")


def wait_for_text(page, selector: str, pattern: str, timeout: float = 60.0) -> str:
    """Wait until `selector`'s text contains `pattern` (plain text); return the text."""
    js = f"""([sel, want]) => {{
      const e = ({FIND_DEEP})(sel);
      const t = e ? ({SHADOW_TEXT})(e) : '';
      return t.includes(want) ? t : null;
    }}"""
    handle = page.wait_for_function(js, arg=[selector, pattern], timeout=timeout * 1000)
    return handle.json_value()
