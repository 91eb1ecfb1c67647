"""Headless Chromium for the view's screenshots, tests and benchmark (Selenium).

Debian's ``chromium`` and ``chromium-driver`` are used as installed (the Makefile's
setup installs them); nothing is downloaded: the driver's path is given to Selenium,
so its driver manager never runs.  The browser starts with the switches that keep it
from reaching any host by itself (background networking, component updates, sync,
QUIC) and with a fresh profile in a temporary folder, removed when it quits.

Examples
--------
>>> missing = browser_missing()
>>> missing is None or missing.startswith("needs")
True
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ...errors import RSError

__all__ = ["FLAGS", "browser_missing", "chromium", "screenshots"]

#: switches for a headless Chromium that contacts no host unless a page asks it to
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-default-apps", "--disable-extensions", "--metrics-recording-only",
         "--no-default-browser-check", "--disable-features=Translate,OptimizationHints,"
         "MediaRouter,InterestFeedContentSuggestions,CertificateTransparencyComponentUpdater",
         "--hide-scrollbars", "--force-device-scale-factor=1")


def _binaries() -> tuple[str | None, str | None]:
    browser = next((p for p in (shutil.which(n) for n in ("chromium", "chromium-browser"))
                    if p), None)
    return browser, shutil.which("chromedriver")


def browser_missing() -> str | None:
    """None when headless Chromium can be driven here, else why not."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "needs selenium (pip install -e '.[dev]')"
    browser, driver = _binaries()
    if browser is None or driver is None:
        return ("needs Debian's chromium and chromium-driver (make setup installs them: "
                "tools/system_deps.py chromium:chromium chromium-driver:chromedriver)")
    return None


@contextmanager
def chromium(width: int = 1400, height: int = 900, *, logs: bool = False,
             timeout: float = 60.0) -> Iterator[Any]:
    """A Selenium driver of headless Chromium; quits (and removes its profile) on exit.
    With ``logs``, the console and network logs are kept (``driver.get_log``)."""
    missing = browser_missing()
    if missing is not None:
        raise RSError(f"headless chromium is not available: {missing}")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    browser, driver_path = _binaries()
    assert browser is not None and driver_path is not None
    profile = tempfile.mkdtemp(prefix="rs-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={profile}")
    options.add_argument(f"--window-size={width},{height}")
    if logs:
        options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    os.environ.setdefault("SE_AVOID_STATS", "true")
    service = Service(executable_path=driver_path, log_output=os.devnull)
    driver = None
    try:
        driver = webdriver.Chrome(service=service, options=options)
        driver.set_page_load_timeout(timeout)
        driver.set_script_timeout(timeout)
        yield driver
    finally:
        if driver is not None:
            driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def screenshots(pages: list[tuple[str | Path, str | Path]], *, width: int = 1400,
                height: int = 900) -> None:
    """Open each HTML file of ``(page, png)`` and save what the browser shows as png."""
    from selenium.webdriver.support.ui import WebDriverWait

    with chromium(width, height) as driver:
        for page, png in pages:
            driver.get(Path(page).resolve().as_uri())
            WebDriverWait(driver, 30).until(
                lambda d: d.execute_script("return !!(window.RSVIEW && window.RSVIEW.ready)"))
            driver.save_screenshot(str(png))
