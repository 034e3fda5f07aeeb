"""One headless Chromium per test process, shared by the browser tests.

A test module that drives a browser names this plugin (``pytest_plugins = ["browser_support"]``)
and asks for the session fixture :func:`chromium`: Chromium and chromedriver start once per test
process (once per pytest-xdist worker), on first use, instead of once per module, and are quit,
their profile folder removed, when the session ends. Each test gets the browser through
:func:`blank`: the top-level document, about:blank loaded, its window size, the console log read
away, so that nothing of the page before is left to see.

The browser runs headless (Chromium's new headless mode), without sandbox or GPU (WebGL through
SwiftShader), with background networking, component updates and sync off, and with the network
cut: every host name resolves to nothing except the loopback (``localhost``, ``127.0.0.1``, where
the live meshcat viewer listens). Its console log keeps every level (``goog:loggingPrefs``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--enable-unsafe-swiftshader",
                  "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE localhost , EXCLUDE 127.0.0.1")


def have_chromium() -> bool:
    return shutil.which(CHROMIUM) is not None and shutil.which(CHROMEDRIVER) is not None


@pytest.fixture(scope="session")
def chromium():
    """Headless Chromium through chromedriver, one per test process (installed by
    tools/install_chromium.sh if missing); quit at the end of the session."""
    if not have_chromium() and os.geteuid() == 0:
        subprocess.run(["bash", str(REPO / "tools" / "install_chromium.sh")], capture_output=True, timeout=900)
    if not have_chromium():
        pytest.skip("chromium/chromedriver cannot be installed here (run tools/install_chromium.sh)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="exopin-chromium-")
    try:
        opts = webdriver.ChromeOptions()
        opts.binary_location = CHROMIUM
        for flag in (*CHROMIUM_FLAGS, f"--user-data-dir={profile}"):
            opts.add_argument(flag)
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
        try:
            yield driver
        finally:
            driver.quit()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def blank(driver, width: int, height: int):
    """``driver`` on a fresh blank page: the top-level document, about:blank loaded, the window
    ``width`` x ``height`` pixels, the console log of the pages before read away."""
    driver.switch_to.default_content()
    driver.get("about:blank")
    driver.set_window_size(width, height)
    driver.get_log("browser")
    return driver
