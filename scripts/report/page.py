"""The HTML page: sections of figures (or why a figure is not available),
the table of every fitted number and the table of inputs."""
import datetime
import html
import math
import os

import units

STYLE = """
* { box-sizing: border-box; }
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: .9em; color: #444; }
/* A table wider than the page scrolls inside its own box, never the page. */
.table-wrap { max-width: 100%; overflow-x: auto; }
table { border-collapse: collapse; font-size: .85em; } td, th { border: 1px solid #ccc; padding: .2em .5em; }
th { background: #f4f4f4; } td.num { text-align: right; font-family: monospace; white-space: nowrap; }
td { overflow-wrap: break-word; }
.missing { color: #8a4b00; } .note { color: #8a4b00; }
@media print {
  @page { margin: 1.5cm; }
  body { max-width: none; margin: 0; padding: 0; font-size: 10pt; }
  /* A scroll box would clip on paper: the table wraps to the page's width instead. */
  .table-wrap { overflow: visible; }
  table { width: 100%; font-size: 8pt; }
  td.num { white-space: normal; }
  figure, tr { break-inside: avoid; } h2 { break-after: avoid; }
  figure img { border: none; }
  a { color: inherit; text-decoration: none; }
}
"""


def _e(x):
    return html.escape(str(x))


def _num(v):
    if isinstance(v, float):
        return "NaN (no value)" if not math.isfinite(v) else f"{v:.4g}"
    return _e(v)


def _figure(f):
    if f.available:
        return (f'<figure id="{_e(f.name)}"><img src="{_e(f.file)}" alt="{_e(f.title)}">'
                f"<figcaption><b>{_e(f.title)}.</b> {_e(f.caption)}</figcaption></figure>")
    return f'<p class="missing" id="{_e(f.name)}"><b>{_e(f.title)}</b>: not available: {_e(f.reason)}.</p>'


def _fit_table(rows):
    if not rows:
        return "<p class=\"missing\">No fitted numbers: the inputs hold no fits.</p>"
    out = ["<div class=\"table-wrap\"><table id=\"fits\"><tr><th>quantity</th><th>value</th><th>uncertainty</th>"
           "<th>unit</th><th>input file</th><th>note</th></tr>"]
    for r in rows:
        out.append(f"<tr><td>{_e(r.quantity)}</td><td class=\"num\">{_num(r.value)}</td>"
                   f"<td class=\"num\">{_e(r.uncertainty)}</td><td>{_e(r.unit)}</td><td>{_e(r.source)}</td>"
                   f"<td>{_e(r.note)}</td></tr>")
    out.append("</table></div>")
    return "\n".join(out)


def _inputs_table(runs, analyses, fssas):
    out = ["<div class=\"table-wrap\"><table id=\"inputs\"><tr><th>file</th><th>kind</th><th>d</th><th>N</th>"
           "<th>phi [1]</th><th>gammadot t0 [1]</th><th>contents</th></tr>"]
    for r in runs:
        what = (f"{len(r.strain)} rows to strain {r.strain[-1]:.3g}" if len(r.strain) else "no rows")
        if r.route == "aqs":
            what += f", {r.events} events"
        out.append(f"<tr><td>{_e(r.path)}</td><td>{r.route} run</td><td>{r.dimension}</td><td>{r.particles}</td>"
                   f"<td class=\"num\">{r.volume_fraction:.4g}</td><td class=\"num\">{_num(r.rate)}</td>"
                   f"<td>{_e(what)}</td></tr>")
    for a in analyses:
        parts = ", ".join(sorted(k for k in a.groups if k != "snapshots"))
        out.append(f"<tr><td>{_e(a.path)}</td><td>analysis of {a.route}</td><td>{a.dimension}</td>"
                   f"<td>{a.particles}</td><td class=\"num\">{a.volume_fraction:.4g}</td><td></td>"
                   f"<td>{a.snapshots} snapshots: {_e(parts)}</td></tr>")
    for f in fssas:
        routes = ", ".join(f"{k}: {len(v['sizes'])} sizes" for k, v in f.routes.items())
        out.append(f"<tr><td>{_e(f.path)}</td><td>fssa</td><td>{f.dimension}</td><td></td><td></td><td></td>"
                   f"<td>{_e(routes)}</td></tr>")
    out.append("</table></div>")
    return "\n".join(out)


def _answer_table(rows, header):
    if not rows:
        return "<p class=\"missing\">No spectrum among the inputs: the answer needs a granflow analyze output.</p>"
    head = "".join(f"<th>{_e(h)}</th>" for h in header)
    out = [f"<div class=\"table-wrap\"><table id=\"answer\"><tr>{head}</tr>"]
    out.extend("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in r) + "</tr>" for r in rows)
    out.append("</table></div>")
    return "\n".join(out)


def write(outdir, sections, fit_rows, notes, runs, analyses, fssas, answer=None):
    d = next((x.dimension for x in runs + analyses + fssas), None)
    made = sum(f.available for s in sections for f in s.figures)
    missing = [f for s in sections for f in s.figures if not f.available]
    body = [f"<h1>granflow report{f' ({d}D)' if d else ''}</h1>",
            f"<p>Made {datetime.datetime.now().astimezone().isoformat(timespec='seconds')} from "
            f"{len(runs)} run file(s), {len(analyses)} analysis output(s) and {len(fssas)} fssa output(s); "
            f"{made} figure(s), {len(missing)} not available. Units (docs/physics.md section 1): lengths in "
            f"d_m = {units.D_M:.6g} (2 R_S), the inputs' mean diameter; stresses in k_s/d_m^(d-2), energies in "
            "k_s d_m^2, times in t0 = eta/k_s.</p>"]
    if answer is not None:
        body.append("<h2>The answer: E(k) ~ k^beta against d - 1 - d_f</h2>")
        body.append(_answer_table(*answer))
    if notes:
        body.append("<h2>Notes on the inputs</h2><ul>" + "".join(f'<li class="note">{_e(n)}</li>' for n in notes)
                    + "</ul>")
    if missing:
        body.append("<h2>Not available</h2><ul>" + "".join(
            f'<li class="missing"><a href="#{_e(f.name)}">{_e(f.title)}</a>: {_e(f.reason)}</li>' for f in missing)
            + "</ul>")
    for s in sections:
        body.append(f"<h2>{_e(s.title)}</h2>")
        body.extend(_figure(f) for f in s.figures)
    body.append("<h2>Fitted numbers</h2>")
    body.append(_fit_table(fit_rows))
    body.append("<h2>Inputs</h2>")
    body.append(_inputs_table(runs, analyses, fssas))
    text = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>granflow report</title>"
            f"<style>{STYLE}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
    final = os.path.join(outdir, "index.html")
    tmp = os.path.join(outdir, ".index.html.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, final)
    return final, made, len(missing)
