#!/usr/bin/python3
"""The browser checker on tiny crafted pages: a sound page passes, and each
fault the report test is there to catch fails it, with its own message:
a missing or corrupt image, console.error, an uncaught script error, an
unscaled figure, a table running off the page, a print stylesheet that
hides the figures, a missing table. One browser serves every page.

    test_checker.py [ARTEFACT_DIR]   (keeps each page's screenshot there)"""
import os
import struct
import sys
import tempfile
import unittest
import zlib

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser  # noqa: E402
import check_page  # noqa: E402

ARTEFACTS = None


def png(width, height):
    """A grey PNG of that size, made here so that the test needs no image file."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    rows = b"".join(b"\x00" + b"\x80" * width for _ in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


# The report's own rules, in small: figures scale, tables scroll in their box.
STYLE = ("img { max-width: 100%; height: auto; } .table-wrap { overflow-x: auto; max-width: 100%; }"
         "body { margin: 1em; }")
TABLE = ('<div class="table-wrap"><table id="answer"><tr><th>beta</th></tr><tr><td>0.5</td></tr></table></div>')


def page(body, style=STYLE, table=TABLE):
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>t</title><style>{style}</style>"
            f"</head><body><h1>t</h1>{table}<figure><img src='wide.png' alt='w'><figcaption>c</figcaption>"
            f"</figure>{body}</body></html>")


class Checker(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory(prefix="granflow_check_page.")
        with open(os.path.join(cls.dir.name, "wide.png"), "wb") as f:
            f.write(png(1800, 60))  # wider than a laptop screen: must be scaled down
        with open(os.path.join(cls.dir.name, "corrupt.png"), "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\nnot an image")
        try:
            cls.driver = browser.start()
        except browser.Missing as e:
            raise unittest.SkipTest(str(e))

    @classmethod
    def tearDownClass(cls):
        browser.quit(cls.driver)
        cls.dir.cleanup()

    def failures(self, name, html):
        path = os.path.join(self.dir.name, name + ".html")
        with open(path, "w", encoding="utf-8") as f:
            f.write(html)
        out, _ = check_page.check(self.driver, path, tables=["answer"], artefacts=ARTEFACTS, name=name)
        for line in out:
            print(f"  {name}: FAIL: {line}")
        return out

    def assertFails(self, out, *words):
        for w in words:
            self.assertTrue(any(w in line for line in out), f"no failure with '{w}' in {out}")

    def test_sound_page_passes(self):
        self.assertEqual(self.failures("sound", page("<p>fine</p>")), [])

    def test_missing_image(self):
        out = self.failures("missing_image", page("<img src='nope.png' alt='n'>"))
        self.assertFails(out, "image 'nope.png' did not load", "console error")

    def test_corrupt_image(self):
        self.assertFails(self.failures("corrupt_image", page("<img src='corrupt.png' alt='c'>")),
                         "image 'corrupt.png' did not load")

    def test_console_error(self):
        out = self.failures("console_error", page("<script>console.error('boom from the page')</script>"))
        self.assertFails(out, "console error", "boom from the page")
        self.assertEqual(len(out), 1, out)

    def test_script_exception(self):
        self.assertFails(self.failures("exception", page("<script>no_such_function()</script>")),
                         "console error", "no_such_function")

    def test_unscaled_figure(self):
        out = self.failures("unscaled", page("", style="body { margin: 1em; }"))
        self.assertFails(out, "scrolls sideways", "image 'wide.png' is not scaled")

    def test_table_off_the_page(self):
        wide = ("<table id='answer'><tr>" + "".join(f"<th>column_heading_{i}</th>" for i in range(40))
                + "</tr><tr>" + "<td>1</td>" * 40 + "</tr></table>")
        self.assertFails(self.failures("wide_table", page("", table=wide)), "table 'answer' runs off the page")

    def test_print_hides_figures(self):
        out = self.failures("print_hides", page("", style=STYLE + "@media print { figure { display: none } }"))
        self.assertFails(out, "print: img 'wide.png' is hidden", "print: figcaption is hidden")

    def test_missing_table(self):
        self.assertFails(self.failures("no_table", page("", table="<p>no table</p>")), "no element with id 'answer'")


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        ARTEFACTS = sys.argv.pop(1)
    unittest.main(verbosity=2)
