"""Rebuild the README's pictures with the commands themselves:

    python docs/images/make.py

plot.png (`vhc plot`), render.png (`vhc render`), and view.png (a screenshot of the
`vhc view` page, taken in Debian's headless Chromium through Playwright)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
WALK = str(ROOT / "examples" / "walk.vh")


def vhc(*args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "vhdsl", *args], cwd=ROOT, stderr=subprocess.PIPE, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))


def main() -> None:
    for args in (
        ["plot", WALK, "--dof", "r_hip.rx", "--dof", "r_knee.rx", "-o", str(HERE / "plot.png")],
        ["render", WALK, "--frames", "4", "-o", str(HERE / "render.png")],
    ):
        process = vhc(*args)
        assert process.wait() == 0, process.stderr.read()
    server = vhc("view", "examples/walk.vh", "--no-browser")
    try:
        url = server.stderr.readline().split()[2]
        from playwright.sync_api import sync_playwright

        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(
                executable_path="/usr/bin/chromium",
                args=["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--enable-unsafe-swiftshader", "--use-angle=swiftshader"],
            )
            page = browser.new_page(viewport={"width": 960, "height": 520})
            page.goto(url)
            page.wait_for_selector("body[data-status=ready]", timeout=90_000)
            page.select_option("#dof", "r_knee.rx")
            page.locator("#time").fill("0.77")
            time.sleep(1.0)
            page.screenshot(path=str(HERE / "view.png"))
            browser.close()
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main()
