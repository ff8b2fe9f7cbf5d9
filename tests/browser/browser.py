"""Headless Chromium through Debian's chromium-driver and python3-selenium
(scripts/setup_browser.sh installs them), with the DevTools calls the checks
use. Nothing is fetched: the driver and the browser are the system's."""
import base64
import os
import shutil
import tempfile

CHROMIUM = os.environ.get("GRANFLOW_CHROMIUM", "/usr/bin/chromium")
DRIVER = os.environ.get("GRANFLOW_CHROMEDRIVER", "/usr/bin/chromedriver")


class Missing(Exception):
    """The browser, its driver or selenium is not installed."""


def start(width=1366, height=768):
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        raise Missing("python3-selenium is not installed (scripts/setup_browser.sh)")
    for path in (CHROMIUM, DRIVER):
        if not os.access(path, os.X_OK):
            raise Missing(f"'{path}' is not installed (scripts/setup_browser.sh)")
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    # A profile of its own, removed on quit: runs side by side never share one.
    profile = tempfile.mkdtemp(prefix="granflow_chromium.")
    for arg in ("--headless=new", "--no-sandbox",  # root in CI has no user namespace sandbox
                "--disable-gpu", "--disable-dev-shm-usage", "--hide-scrollbars",
                "--no-first-run", "--disable-extensions", f"--user-data-dir={profile}",
                f"--window-size={width},{height}"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=DRIVER), options=opts)
    driver.granflow_profile = profile
    set_viewport(driver, width, height)
    return driver


def quit(driver):
    try:
        driver.quit()
    finally:
        shutil.rmtree(driver.granflow_profile, ignore_errors=True)


def set_viewport(driver, width, height):
    """The layout viewport in CSS pixels, whatever the window's decorations."""
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})


def set_media(driver, media):
    """'print' lays the page out with its print stylesheet; '' goes back to screen."""
    driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": media})


def full_page_png(driver):
    """The whole page, not only the viewport, as PNG bytes."""
    size = driver.execute_cdp_cmd("Page.getLayoutMetrics", {})["cssContentSize"]
    shot = driver.execute_cdp_cmd("Page.captureScreenshot", {
        "format": "png", "captureBeyondViewport": True,
        "clip": {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1}})
    return base64.b64decode(shot["data"])


def print_pdf(driver):
    """What printing gives: A4, the page's own print stylesheet, as PDF bytes."""
    pdf = driver.execute_cdp_cmd("Page.printToPDF", {
        "paperWidth": 8.27, "paperHeight": 11.69, "printBackground": False, "preferCSSPageSize": True})
    return base64.b64decode(pdf["data"])


def console(driver):
    """The console entries since the last call (the driver empties its log when read)."""
    return driver.get_log("browser")
