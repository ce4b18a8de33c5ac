"""The report's HTML: one self-contained page laid out from Section records (no physics here).

Figures are PNG files in ``figures/`` beside index.html, linked by relative paths, so the page
opens from the file system. A small script writes each image's load state into the page
(``data-loaded`` on every ``<img>``, and ``#image-status``), which the browser test reads back.
"""
from __future__ import annotations

import html
import math
from datetime import datetime, timezone

from validation.checks.record import Check
from validation.report.headline import Headline, headline
from validation.report.model import Report, Section

STYLE = """
body { font-family: sans-serif; max-width: 72rem; margin: 1rem auto; padding: 0 1rem; }
table { border-collapse: collapse; margin: 0.5rem 0 1rem; font-size: 0.85rem; }
th, td { border: 1px solid #bbb; padding: 0.2rem 0.4rem; text-align: left; vertical-align: top; }
tr.pass td.verdict { background: #c8f0c8; } tr.fail td.verdict { background: #f6b8b8; }
tr.finding td.verdict { background: #f8e3a8; }
.verdict-banner { padding: 0.6rem 1rem; font-size: 1.3rem; font-weight: bold; }
.verdict-banner.pass { background: #c8f0c8; } .verdict-banner.fail { background: #f6b8b8; }
.missing { background: #eee; border-left: 4px solid #888; padding: 0.3rem 0.6rem; }
figure { display: inline-block; margin: 0.5rem; } figure img { max-width: 34rem; }
#headline figure { margin: 0.2rem; } #headline figure img { max-width: 35rem; }
#headline figcaption { font-size: 0.8rem; }
details > summary { cursor: pointer; font-size: 1.15rem; font-weight: bold; margin: 0.6rem 0; }
.scroll { max-height: 24rem; overflow: auto; }
"""

IMAGE_SCRIPT = """
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images), ok = 0;
  imgs.forEach(function (img) {
    var loaded = img.complete && img.naturalWidth > 0;
    img.setAttribute('data-loaded', loaded ? 'yes' : 'no');
    if (loaded) { ok += 1; }
  });
  document.getElementById('image-status').textContent = ok + '/' + imgs.length + ' images loaded';
  imgs.forEach(function (img) {
    var box = img.getBoundingClientRect();
    img.setAttribute('data-box', [box.left, box.top, box.width, box.height].join(','));
  });
  Array.prototype.forEach.call(document.querySelectorAll('section'), function (sec) {
    sec.setAttribute('data-rendered-height', String(sec.getBoundingClientRect().height));
  });
});
"""


def esc(value) -> str:
    return html.escape(str(value))


def fmt(value: float) -> str:
    """A number for a table cell: 4 significant digits, '-' when not finite."""
    if isinstance(value, float) and not math.isfinite(value):
        return "-"
    return f"{value:.4g}" if isinstance(value, float) else esc(value)


def verdict_class(check: Check) -> str:
    return "pass" if check.passed else ("fail" if check.gating else "finding")


def checks_table(checks) -> str:
    """Table of checks with pass / fail / finding colouring."""
    head = ("<tr><th>check</th><th>quantity</th><th>value</th><th>reference</th>"
            "<th>tolerance</th><th>verdict</th><th>reference source</th><th>note</th></tr>")
    rows = []
    for c in checks:
        tol = f"{c.tolerance:g} ({c.tolerance_kind})"
        verdict = "pass" if c.passed else ("FAIL" if c.gating else "contradicted (non-gating)")
        rows.append(f'<tr class="{verdict_class(c)}"><td>{esc(c.name)}</td><td>{esc(c.quantity)}'
                    f'</td><td>{fmt(c.value)} {esc(c.unit)}</td><td>{fmt(c.reference)}</td>'
                    f'<td>{esc(tol)}</td><td class="verdict">{verdict}</td>'
                    f'<td>{esc(c.reference_source)}</td><td>{esc(c.note)}</td></tr>')
    return f'<table class="checks">{head}{"".join(rows)}</table>'


def frame_table(frame, max_rows: int = 60) -> str:
    """A DataFrame as an HTML table (long frames are thinned; the CSV holds every row)."""
    if len(frame) > max_rows:
        step = math.ceil(len(frame) / max_rows)
        frame = frame.iloc[::step]
    head = "".join(f"<th>{esc(c)}</th>" for c in frame.columns)
    body = "".join("<tr>" + "".join(f"<td>{fmt(v)}</td>" for v in row) + "</tr>"
                   for row in frame.itertuples(index=False))
    return f'<div class="scroll"><table><tr>{head}</tr>{body}</table></div>'


def _finding_items(findings) -> str:
    """List items: name = value against reference: note."""
    return "".join(f"<li><b>{esc(c.name)}</b> = {fmt(c.value)} against {fmt(c.reference)}"
                   f": {esc(c.note)}</li>" for _, c in findings)


def headline_html(head: Headline, figure_src: dict) -> str:
    """The headline figures side by side, then the key metrics of the 3 m/s landing."""
    figures = "".join(
        f'<figure><img class="headline" src="{esc(figure_src[f.name])}" alt="{esc(f.caption)}">'
        f"<figcaption>{esc(f.caption)}: model against the paper's reported points</figcaption>"
        "</figure>" for f in head.figures)
    head_row = ("<tr><th>3 m/s, variable damper</th><th>paper</th><th>model</th>"
                "<th>deviation</th><th>role in the fit</th><th>verdict</th></tr>")
    rows = "".join(
        f'<tr class="{"pass" if r.verdict == "pass" else ("fail" if r.verdict == "FAIL" else "finding")}">'
        f"<td>{esc(r.quantity)}</td><td>{fmt(r.paper)} {esc(r.unit)}</td>"
        f"<td>{fmt(r.model)} {esc(r.unit)}</td><td>{esc(r.deviation)}</td><td>{esc(r.role)}</td>"
        f'<td class="verdict">{esc(r.verdict)}</td></tr>' for r in head.metrics.itertuples())
    table = f'<table id="key-metrics">{head_row}{rows}</table>' if rows else ""
    note = ("<p>Fit targets are matched by the fitted inner-hole diameter d5; identities follow "
            "from the derived effective area and gas column; the rest is not fitted.</p>"
            if rows else "")
    return f'<div id="headline">{figures}{table}{note}</div>'


def folded_findings(key: str, title: str, findings) -> str:
    """A non-gating list folded under a summary line that shows its count."""
    return (f'<details id="{key}-details"><summary>{len(findings)} {esc(title)}</summary>'
            f'<ul id="{key}">{_finding_items(findings)}</ul></details>')


def first_screen(report: Report, figure_src: dict) -> str:
    """The verdict, the failed checks, the headline figures and metrics, then the non-gating
    findings folded with their counts, and the contents."""
    failed = report.gating_failures
    total = len(report.checks)
    cls = "pass" if report.passed else "fail"
    word = "PASS" if report.passed else "FAIL"
    parts = [f'<div id="verdict" class="verdict-banner {cls}">{word}: {len(failed)} of {total} '
             f'checks failed; {esc(report.findings_phrase())}</div>']
    if failed:
        parts.append('<h2>Failed checks</h2><table id="failed-checks"><tr><th>section</th>'
                     "<th>check</th><th>value</th><th>reference</th></tr>" + "".join(
                         f'<tr class="fail"><td><a href="#{esc(s.key)}">{esc(s.title)}</a></td>'
                         f"<td>{esc(c.name)}</td><td>{fmt(c.value)} {esc(c.unit)}</td>"
                         f"<td>{fmt(c.reference)} ({esc(c.tolerance_kind)} {c.tolerance:g})</td>"
                         "</tr>" for s, c in failed) + "</table>")
    head = headline(report.sections)
    if head is not None:
        parts.append(headline_html(head, figure_src))
    if report.contradictions:
        parts.append(folded_findings(
            "findings", "reported numbers that the paper's own data contradict (non-gating)",
            report.contradictions))
    if report.validity_limits:
        parts.append(folded_findings(
            "validity-limits", "limits of the lumped model's validity: laminar range, "
            "quasi-steady flow (non-gating, not code defects)", report.validity_limits))
    if report.other_model:
        parts.append(folded_findings(
            "other-model", "comparisons whose reference is the paper's laminar model, not this "
            "buffer's (non-gating)", report.other_model))
    incomplete = [s for s in report.sections if s.missing]
    if incomplete:
        parts.append('<h2>Not yet available</h2><ul id="incomplete">' + "".join(
            f'<li><a href="#{esc(s.key)}">{esc(s.title)}</a>: {esc("; ".join(s.missing))}</li>'
            for s in incomplete) + "</ul>")
    parts.append('<nav id="contents"><h2>Contents</h2><ol>' + "".join(
        f'<li><a href="#{esc(s.key)}">{esc(s.title)}</a> ({len(s.checks)} checks, '
        f'{len(s.failed)} failed; {s.status.value})</li>' for s in report.sections) + "</ol></nav>")
    return "\n".join(parts)


def section_html(section: Section, figure_src: dict) -> str:
    """One ``<section id=...>`` with its text, missing notes, checks, tables and figures."""
    out = [f'<section id="{esc(section.key)}" data-status="{section.status.value}">',
           f"<h2>{esc(section.title)}</h2>"]
    out += [f"<p>{esc(p)}</p>" for p in section.paragraphs]
    out += [f'<p class="missing">Not yet available: {esc(m)}</p>' for m in section.missing]
    if section.checks:
        out.append(checks_table(section.checks))
    for table in section.tables:
        out.append(f"<h3>{esc(table.title)}</h3><p>CSV: <a href=\"{esc(table.name)}.csv\">"
                   f"{esc(table.name)}.csv</a></p>{frame_table(table.frame)}")
    for fig in section.figures:
        out.append(f'<figure><img src="{esc(figure_src[fig.name])}" alt="{esc(fig.caption)}">'
                   f"<figcaption>{esc(fig.caption)}</figcaption></figure>")
    out.append("</section>")
    return "\n".join(out)


def render(report: Report, figure_src: dict) -> str:
    """The whole page; ``figure_src`` maps figure names to their relative paths."""
    opts = ", ".join(f"{k} = {v}" for k, v in report.options.items())
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    timing = ", ".join(f"{t.key} {t.seconds:.1f} s" for t in report.timings)
    body = "\n".join(section_html(s, figure_src) for s in report.sections)
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>hpbuffer validation report</title><style>{STYLE}</style></head><body>"
            f"<h1>hpbuffer validation report</h1><details id=\"run-options\"><summary "
            f'style="font-size:0.9rem;font-weight:normal">{esc(stamp)}; run options</summary>'
            f"<p>{esc(opts)}</p></details>"
            f"{first_screen(report, figure_src)}\n{body}\n"
            f'<footer><p>Stage times: {esc(timing)}</p><p id="image-status">images not checked'
            f"</p></footer><script>{IMAGE_SCRIPT}</script></body></html>\n")
