#!/usr/bin/python3
"""Opens an HTML page in headless Chromium and checks it as a reader would
see it: every image loads, the console shows no error, the named tables are
there, the page fits a laptop screen and prints. Keeps a full-page
screenshot and the printed PDF in the artefact folder.

    check_page.py PAGE.html [--table ID ...] [--viewport WxH ...] [--artefacts DIR] [--name NAME]

Exit 0 when every check passes, 1 when one fails (each failure a line on
stdout), 2 when the browser is not installed."""
import argparse
import os
import sys
import time

sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser  # noqa: E402
import page_checks as pc  # noqa: E402


def check(driver, path, tables=(), viewports=((1366, 768),), artefacts=None, name="page"):
    """The failures of the page at path; the artefacts written when a folder is given."""
    w, h = viewports[0]
    browser.set_viewport(driver, w, h)
    browser.console(driver)  # what an earlier page left in the log is not this page's
    driver.get("file://" + os.path.abspath(path))  # returns after the load event: images are in
    out = pc.images_load(driver)
    out += pc.no_console_errors(browser.console(driver))
    for t in tables:
        out += pc.table_present(driver, t)
    if artefacts:
        os.makedirs(artefacts, exist_ok=True)
        with open(os.path.join(artefacts, f"{name}_screenshot.png"), "wb") as f:
            f.write(browser.full_page_png(driver))
    for w, h in viewports:
        out += pc.fits_viewport(driver, w, h)
    pdf = browser.print_pdf(driver)
    out += pc.printable(driver, pdf)
    if artefacts:
        with open(os.path.join(artefacts, f"{name}_print.pdf"), "wb") as f:
            f.write(pdf)
    # Printing and the layout probes must not have logged errors either.
    out += pc.no_console_errors(browser.console(driver))
    return out, pc.pdf_pages(pdf)


def viewport(text):
    w, _, h = text.partition("x")
    return int(w), int(h)


def main(argv):
    p = argparse.ArgumentParser(prog="check_page.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("page")
    p.add_argument("--table", action="append", default=[], help="id of a table that must be shown with data")
    p.add_argument("--viewport", action="append", type=viewport, help="WxH in CSS px (default 1366x768)")
    p.add_argument("--artefacts", help="folder for NAME_screenshot.png and NAME_print.pdf")
    p.add_argument("--name", default="page")
    a = p.parse_args(argv)
    if not os.path.isfile(a.page):
        print(f"check_page: no page '{a.page}'")
        return 1
    t0 = time.time()
    try:
        driver = browser.start()
    except browser.Missing as e:
        print(f"check_page: {e}")
        return 2
    try:
        failures, pages = check(driver, a.page, a.table, a.viewport or [(1366, 768)], a.artefacts, a.name)
    finally:
        browser.quit(driver)
    for f in failures:
        print(f"FAIL: {f}")
    where = f"; artefacts in {a.artefacts}" if a.artefacts else ""
    print(f"check_page: {a.page}: {len(failures)} failure(s), printed {pages} page(s), {time.time() - t0:.1f} s{where}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
