"""The README's two screenshots of `demembrane explore` (issue 20), taken with playwright
driving Debian's chromium: docs/gallery/explore-overview.png (the page of vhb4905 at
prestretch 3.2 and 150 Pa: controls, f1, shape, distributions, spectrum) and
docs/gallery/explore-error.png (an infeasible pressure, 700 Pa: the critical-pressure
message beside the control and f1 = —).

Run from the repository: python docs/explore_screenshots.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # tests.browser's helpers

from tests.browser.explore_server import Server, launch_chromium, set_control, wait_text  # noqa: E402

GALLERY = ROOT / "docs" / "gallery"


def main():
    from playwright.sync_api import sync_playwright

    server = Server("vhb4905")
    try:
        with sync_playwright() as playwright:
            browser = launch_chromium(playwright)
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.goto(server.url)
            f1 = wait_text(page, ".dm-f1", timeout=120)
            set_control(page, "prestretch", "3.2")
            f1 = wait_text(page, ".dm-f1", f1)
            set_control(page, "pressure", "150")
            f1 = wait_text(page, ".dm-f1", f1)
            time.sleep(3)  # the background views (margins, critical curve) follow
            page.screenshot(path=str(GALLERY / "explore-overview.png"))
            set_control(page, "pressure", "700")
            wait_text(page, ".dm-error-pressure", timeout=60)
            time.sleep(1)
            page.screenshot(path=str(GALLERY / "explore-error.png"))
            browser.close()
    finally:
        server.stop()
    print("wrote", GALLERY / "explore-overview.png", GALLERY / "explore-error.png")


if __name__ == "__main__":
    main()
