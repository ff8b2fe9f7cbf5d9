"""What a page must be in the browser, each check a function of an open page
(a selenium driver) that returns the failures it found, as sentences."""

IMAGES = """
return Array.from(document.images).map(i => ({src: i.getAttribute('src'), complete: i.complete,
  natural: i.naturalWidth, width: i.getBoundingClientRect().width,
  right: i.getBoundingClientRect().right}));
"""


def images_load(driver):
    """Every <img> has loaded and decoded: a broken one is complete with naturalWidth 0."""
    imgs = driver.execute_script(IMAGES)
    bad = [i["src"] for i in imgs if not i["complete"] or i["natural"] <= 0]
    return [f"image '{s}' did not load (broken or missing)" for s in bad]


def no_console_errors(entries):
    """No SEVERE console entry: script errors, console.error, failed resource loads."""
    return [f"console error: {e['message']}" for e in entries if e.get("level") == "SEVERE"]


TABLE = """
const t = document.getElementById(arguments[0]);
if (!t) return null;
return {tag: t.tagName, rows: t.querySelectorAll('tr').length, cells: t.querySelectorAll('td').length,
        shown: t.getClientRects().length > 0};
"""


def table_present(driver, table_id):
    """The table of that id is on the page, shown, with at least one row of data."""
    t = driver.execute_script(TABLE, table_id)
    if t is None:
        return [f"no element with id '{table_id}'"]
    if t["tag"] != "TABLE":
        return [f"'{table_id}' is a <{t['tag'].lower()}>, not a table"]
    out = []
    if t["cells"] == 0:
        out.append(f"table '{table_id}' has no data cells")
    if not t["shown"]:
        out.append(f"table '{table_id}' is not shown")
    return out


LAYOUT = """
const vw = document.documentElement.clientWidth;
const scrolls = e => { for (let p = e.parentElement; p; p = p.parentElement) {
  const o = getComputedStyle(p).overflowX; if (o === 'auto' || o === 'scroll') return p; } return null; };
const tables = Array.from(document.querySelectorAll('table')).map(t => {
  const box = scrolls(t);
  const r = (box || t).getBoundingClientRect();
  return {id: t.id || t.querySelector('th, td')?.textContent.slice(0, 30), right: r.right,
          boxed: !!box, width: t.getBoundingClientRect().width};
});
return {vw: vw, scroll: document.documentElement.scrollWidth, tables: tables};
"""


def fits_viewport(driver, width, height):
    """At width x height: no horizontal scroll of the page, figures scaled to
    fit, each table within the viewport or scrolling inside its own box."""
    import browser
    browser.set_viewport(driver, width, height)
    lay = driver.execute_script(LAYOUT)
    where = f"at {width}x{height}"
    out = []
    if lay["scroll"] > lay["vw"]:
        out.append(f"{where}: the page scrolls sideways (scrollWidth {lay['scroll']} > viewport {lay['vw']})")
    for i in driver.execute_script(IMAGES):
        if i["right"] > lay["vw"] + 0.5:
            out.append(f"{where}: image '{i['src']}' is not scaled to the width (its right edge at {i['right']:.0f}"
                       f" > {lay['vw']})")
    for t in lay["tables"]:
        if t["right"] > lay["vw"] + 0.5:
            out.append(f"{where}: table '{t['id']}' runs off the page (right edge {t['right']:.0f} > {lay['vw']})")
    return out


PRINTED = """
const gone = e => { const s = getComputedStyle(e);
  return e.getClientRects().length === 0 || s.visibility === 'hidden' || parseFloat(s.opacity) === 0; };
const essential = Array.from(document.querySelectorAll('h1, h2, img, table, figcaption'));
return {hidden: essential.filter(gone).map(e => e.tagName.toLowerCase() + (e.id ? '#' + e.id : '')
          + (e.getAttribute('src') ? " '" + e.getAttribute('src') + "'" : '')),
        count: essential.length,
        wide: Array.from(document.querySelectorAll('img, table')).filter(e => e.getBoundingClientRect().right
              > document.documentElement.clientWidth + 0.5).map(e => e.tagName === 'IMG'
              ? "image '" + e.getAttribute('src') + "'" : "table '" + (e.id || '?') + "'")};
"""


def printable(driver, pdf):
    """In print media every heading, figure, caption and table is still shown,
    and figures and tables fit an A4 page (about 720 CSS px of text width);
    the PDF the browser printed is one."""
    import browser
    out = []
    browser.set_viewport(driver, 720, 1000)
    browser.set_media(driver, "print")
    try:
        p = driver.execute_script(PRINTED)
    finally:
        browser.set_media(driver, "")
    out += [f"print: {h} is hidden by the print stylesheet" for h in p["hidden"]]
    out += [f"print: {w} is wider than the printed page" for w in p["wide"]]
    if not pdf.startswith(b"%PDF-") or len(pdf) < 1000:
        out.append(f"print: the browser's print to PDF gave no PDF ({len(pdf)} bytes)")
    return out


def pdf_pages(pdf):
    """Pages in a PDF that Chromium printed (its page objects are not compressed)."""
    import re
    return len(re.findall(rb"/Type\s*/Page\b(?!s)", pdf))
