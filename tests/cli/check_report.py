"""Checks a granflow report directory:
    check_report.py DIR [--figures a,b,...] [--missing c,d,...] [--text STRING ...]
index.html exists and references every PNG in DIR; every referenced figure
file exists, is a PNG (8-byte signature, IHDR chunk with a plausible size)
and is not trivially small; the named figures are drawn (--figures) or
listed as not available with a reason (--missing); each --text appears."""
import argparse
import os
import re
import struct
import sys

PNG = b"\x89PNG\r\n\x1a\n"


def fail(msg):
    print(f"  check_report: {msg}")
    sys.exit(1)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--figures", default="")
    p.add_argument("--missing", default="")
    p.add_argument("--text", action="append", default=[])
    a = p.parse_args()
    index = os.path.join(a.dir, "index.html")
    if not os.path.isfile(index):
        fail(f"no {index}")
    page = open(index, encoding="utf-8").read()
    if not page.startswith("<!DOCTYPE html>") or "</html>" not in page:
        fail("index.html is not a complete HTML page")
    srcs = re.findall(r'<img src="([^"]+)"', page)
    if len(srcs) != len(set(srcs)):
        fail("a figure is referenced twice")
    for s in srcs:
        if "/" in s or not s.endswith(".png"):
            fail(f"figure reference '{s}' is not a PNG beside index.html")
        path = os.path.join(a.dir, s)
        if not os.path.isfile(path):
            fail(f"index.html references '{s}', which does not exist")
        data = open(path, "rb").read()
        if data[:8] != PNG:
            fail(f"'{s}' does not start with the PNG signature")
        if data[12:16] != b"IHDR":
            fail(f"'{s}' has no IHDR chunk first")
        w, h = struct.unpack(">II", data[16:24])
        if not (200 <= w <= 10000 and 200 <= h <= 10000):
            fail(f"'{s}' is {w} x {h} pixels")
        if len(data) < 8000:
            fail(f"'{s}' is only {len(data)} bytes: not a drawn matplotlib figure")
        if data[-12:-8] != b"\x00\x00\x00\x00" or data[-8:-4] != b"IEND":
            fail(f"'{s}' does not end with an IEND chunk (truncated)")
    pngs = sorted(f for f in os.listdir(a.dir) if f.endswith(".png") and not f.startswith("."))
    unref = [f for f in pngs if f not in srcs]
    if unref:
        fail(f"PNG files not referenced by index.html: {unref}")
    for name in filter(None, a.figures.split(",")):
        if f"{name}.png" not in srcs:
            why = re.search(rf'id="{re.escape(name)}"><b>[^<]*</b>: not available: ([^<]*)', page)
            fail(f"figure '{name}' is not drawn" + (f" ({why.group(1)})" if why else ""))
    for name in filter(None, a.missing.split(",")):
        if not re.search(rf'id="{re.escape(name)}"><b>[^<]*</b>: not available: [^<]{{10,}}', page):
            fail(f"figure '{name}' is not listed as not available with a reason")
    for t in a.text:
        if t not in page:
            fail(f"index.html does not contain '{t}'")
    print(f"  report ok: {len(srcs)} figures")


if __name__ == "__main__":
    main()
