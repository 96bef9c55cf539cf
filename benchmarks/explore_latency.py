"""Latency of `demembrane explore` (issue 20), measured in the browser (Debian's chromium
driven by playwright): from a slider change — the prestretch handle focused and ArrowRight
pressed — to the updated `f1 = … Hz` on the page.  Timed inside the page: `performance.now()`
at the keydown and a MutationObserver on the shadow root that holds the `.dm-f1` text; 30
changes after 5 warm-ups.  Also the cold first load of the page (a fresh server's first
session) and a warm second load, from navigation to the first f1 shown.

Prints figures with os.cpu_count(); asserts nothing.  Goal (issue 20): ≤ 150 ms from the
change to the updated f1 on 2 cores for the default mesh.
Run: python benchmarks/explore_latency.py [CASE] [--changes N] [--warmup N]
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests.browser's helpers

from tests.browser.explore_server import (  # noqa: E402
    FIND_DEEP,
    SHADOW_TEXT,
    Server,
    launch_chromium,
    text_of,
    wait_text,
)

#: JS: arm a measurement — the next keydown starts the clock, the next f1 text that differs
#: from the present one stops it (window.__dm.dt, ms).
ARM = f"""() => {{
  const find = {FIND_DEEP}, text = {SHADOW_TEXT};
  const el = find('.dm-f1');
  const old = text(el);
  const root = el.shadowRoot || el.getRootNode();
  const dm = window.__dm = {{t0: null, dt: null, text: null}};
  const onKey = () => {{ if (dm.t0 === null) dm.t0 = performance.now(); }};
  window.addEventListener('keydown', onKey, {{capture: true, once: true}});
  const obs = new MutationObserver(() => {{
    const now = find('.dm-f1');
    const t = now ? text(now) : '';
    if (dm.t0 !== null && t !== old && /f1 = [0-9]/.test(t)) {{
      dm.dt = performance.now() - dm.t0; dm.text = t; obs.disconnect();
    }}
  }});
  obs.observe(root, {{subtree: true, childList: true, characterData: true, attributes: true}});
  return old;
}}"""


def change_latency(page, pause: float = 0.0) -> tuple[float, float | None]:
    """One ArrowRight on the prestretch handle: ms from the keydown to the new f1 text, and
    the server's own time for it where `.dm-status` reports one (`ok (32 ms)`)."""
    time.sleep(pause)
    page.evaluate(ARM)
    page.locator(".dm-control-prestretch .noUi-handle").first.press("ArrowRight")
    page.wait_for_function("() => window.__dm.dt !== null", timeout=60_000)
    match = re.search(r"\((\d+) ms\)", text_of(page, ".dm-status"))
    return page.evaluate("() => window.__dm.dt"), float(match.group(1)) if match else None


def load_time(browser, url: str) -> float:
    """Seconds from navigation in a fresh context to the first f1 on the page."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    page = context.new_page()
    start = time.perf_counter()
    page.goto(url)
    wait_text(page, ".dm-f1", timeout=120)
    elapsed = time.perf_counter() - start
    context.close()
    return elapsed


def percentile(values, q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", nargs="?", default="vhb4905")
    parser.add_argument("--changes", type=int, default=30)
    parser.add_argument("--warmup", type=int, default=5)
    parser.add_argument(
        "--pause", type=float, default=0.0, help="seconds between changes (0: back to back)"
    )
    opts = parser.parse_args()
    from playwright.sync_api import sync_playwright

    server = Server(opts.case)
    try:
        with sync_playwright() as playwright:
            browser = launch_chromium(playwright)
            cold = load_time(browser, server.url)
            warm = load_time(browser, server.url)
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.goto(server.url)
            wait_text(page, ".dm-f1", timeout=120)
            page.locator(".dm-control-prestretch .noUi-handle").first.focus()
            runs = [change_latency(page, opts.pause) for _ in range(opts.warmup + opts.changes)]
            browser.close()
    finally:
        server.stop()
    times = [t for t, _ in runs[opts.warmup :]]
    served = [s for _, s in runs[opts.warmup :] if s is not None]
    print(f"demembrane explore {opts.case}: cpu_count {os.cpu_count()}")
    print(f"  first load (cold server): {cold:.2f} s; second load: {warm:.2f} s")
    print(
        f"  slider change -> f1 on the page ({len(times)} changes after {opts.warmup} warm-ups):"
        f" median {statistics.median(times):.0f} ms, p90 {percentile(times, 0.9):.0f} ms,"
        f" max {max(times):.0f} ms  (goal: <= 150 ms on 2 cores; pause {opts.pause} s)"
    )
    if served:
        print(
            f"  of which the server's solve (.dm-status): median {statistics.median(served):.0f} ms"
        )


if __name__ == "__main__":
    main()
