"""Every page fits its column on a 390 px phone, and in a 1300 px window (there, of the generated
practice pages one per family). This file holds the measurement (``fits_its_column``); it is made in the
page loads of the other tests, a load less for each page and width: test_book_pages measures each page
it serves (1300 px) and each page it opens from the disk (390 px), test_practice each generated practice
page on the phone and the first of each family again in the window. ``test_every_page_is_measured_at_both_widths``
keeps that covering every page.

On each page of the built book, after MathJax and the widgets have rendered:
  - the page itself never scrolls sideways (document scrollWidth <= window width);
  - no paragraph, list item, display equation, table, output or code block is wider than the
    book's column or cut: its content fits in its own box (scrollWidth <= clientWidth + 1) and the
    box ends inside the column.
An element that is itself a scroll box (overflow-x auto or scroll), or sits in one, may be wider
inside: it scrolls in its own box, which must still end inside the column. Exercise 2's printed
tables must fit without any scroll in the 1300 px window (STRICT). A failing page is saved
as a screenshot in _build/browser-failures/ (R2_BROWSER_FAILURES), named after the page and width.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from webtest import BOOK_HTML

SKIP_DIRS = {"_static", "_sources", "_images", "_downloads", "vendor"}
WIDTHS = {"window-1300": (1300, 900), "phone-390": (390, 844)}
# Printed outputs that must fit without a sideways scroll, at that width: Ex2's tables (issue 11).
# Elsewhere a printed sympy expression may scroll inside its own box.
STRICT = {("notebooks/ex2_pointing.html", "window-1300")}
TIMEOUT_MS = 30_000


def content_pages(folder: Path) -> list[str]:
    """The book's HTML pages with content (assets, search, genindex and redirects left out)."""
    if not folder.is_dir():
        return []
    pages = []
    for p in sorted(folder.rglob("*.html")):
        rel = p.relative_to(folder)
        if SKIP_DIRS & set(rel.parts[:-1]) or rel.name in ("search.html", "genindex.html"):
            continue
        if 'http-equiv="refresh"' in p.read_text(errors="ignore")[:2000].lower():
            continue
        pages.append(rel.as_posix())
    return pages


PAGES = content_pages(BOOK_HTML)

SETTLE = """async () => {
  const deadline = Date.now() + %d;
  const wait = () => new Promise(r => setTimeout(r, 50));
  if (document.querySelector('script[src*="mathjax"]')) {
    while (!(window.MathJax && MathJax.startup && MathJax.startup.promise) && Date.now() < deadline) await wait();
    if (window.MathJax && MathJax.startup) await MathJax.startup.promise;
  }
  const views = [...document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]')];
  const rendered = () => views.every(v => v.previousElementSibling && v.previousElementSibling.querySelector('.jupyter-widgets'));
  while (!rendered() && Date.now() < deadline) await wait();
  if (window.MathJax && MathJax.startup) await MathJax.startup.promise;  // widget labels are typeset later
  // r2-offline.js fits over-long inline formulas once the page is typeset
  while (window.MathJax && !document.documentElement.dataset.r2MathFitted && Date.now() < deadline) await wait();
  document.querySelectorAll('img[loading=lazy]').forEach(i => i.loading = 'eager');
  while (![...document.images].every(i => i.complete) && Date.now() < deadline) await wait();
  await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  return rendered();
}""" % TIMEOUT_MS

# The checked elements, and the measurement (see the module docstring). ``strict``: printed outputs
# (text in a cell's output) must fit without a sideways scroll as well, as they do in a 1300 px window.
MEASURE = """(strict) => {
  const column = document.querySelector('article.bd-article') || document.querySelector('main') || document.body;
  const cs = getComputedStyle(column), outer = column.getBoundingClientRect();
  const col = {left: outer.left + parseFloat(cs.paddingLeft), right: outer.right - parseFloat(cs.paddingRight)};
  col.width = col.right - col.left;
  const selectors = ['p', 'li', 'mjx-container', 'table', 'pre', 'img', '.cell_output > *', 'div.math',
                     'div.highlight', 'blockquote', 'dl', '.admonition', '.proof', '.widget-subarea'];
  const scrolls = e => ['auto', 'scroll'].includes(getComputedStyle(e).overflowX);
  const visible = e => { const r = e.getBoundingClientRect(); return r.width > 0 && r.height > 0; };
  const name = e => {
    const tag = e.tagName.toLowerCase(), cls = (e.className && e.className.toString().trim().split(/\\s+/).slice(0, 2).join('.')) || '';
    const text = (e.textContent || e.getAttribute('alt') || '').trim().replace(/\\s+/g, ' ').slice(0, 70);
    return `${tag}${cls ? '.' + cls : ''} "${text}"`;
  };
  const problems = [], seen = new Set();
  for (const e of column.querySelectorAll(selectors.join(','))) {
    if (seen.has(e) || !visible(e) || e.closest('mjx-assistive-mml')) continue;
    seen.add(e);
    // the box that must hold it: the element itself or the nearest scroll box around it, inside the column
    let box = e;
    while (box !== column && !scrolls(box)) box = box.parentElement;
    const held = box === column ? e : box;
    if (seen.has(held) && held !== e) continue;  // that scroll box is checked on its own
    const r = held.getBoundingClientRect();
    if (r.right > col.right + 1 || r.left < col.left - 1) {
      problems.push(`${name(held)} spans ${Math.round(r.left - col.left)}..${Math.round(r.right - col.left)} px of a ${Math.round(col.width)} px column`);
      continue;
    }
    const inline = e.tagName === 'MJX-CONTAINER' && e.getAttribute('display') !== 'true';
    if (box === column && !inline && e.tagName !== 'IMG' && e.clientWidth > 0 && e.scrollWidth > e.clientWidth + 1) {
      problems.push(`${name(e)} is cut or spills: content ${e.scrollWidth} px in a box of ${e.clientWidth} px`);
    } else if (strict && e.tagName === 'PRE' && e.closest('.cell_output') && e.scrollWidth > e.clientWidth + 1) {
      problems.push(`printed output ${name(e)} needs a sideways scroll: ${e.scrollWidth} px in ${e.clientWidth} px`);
    }
  }
  const page = document.documentElement.scrollWidth;
  if (page > window.innerWidth) problems.unshift(`the page scrolls sideways: ${page} px in a ${window.innerWidth} px window`);
  return {problems, column: Math.round(col.width)};
}"""


def fits_its_column(page, page_path: str, width: str, failures_dir: Path) -> None:
    """Asserts that the page loaded in ``page`` (at ``width``) fits its column; a screenshot if not."""
    w, h = WIDTHS[width]
    assert page.evaluate(SETTLE), "the stored widgets did not render"
    result = page.evaluate(MEASURE, (page_path, width) in STRICT)
    if result["problems"]:
        shot = failures_dir / f"width-{width}-{page_path.replace('/', '_')}.png"
        page.screenshot(path=str(shot), full_page=True)
    problems = result["problems"]
    assert not problems, (f"{page_path} at {w} px (column {result['column']} px), {len(problems)} problem(s):\n  "
                          + "\n  ".join(problems[:25]))


@pytest.mark.skipif(not PAGES, reason=f"no built book at {BOOK_HTML}")
def test_every_page_is_measured_at_both_widths():
    """Each content page is measured at both widths in another test's page load (this file's docstring);
    of the generated practice pages in the 1300 px window, the first of each family."""
    from test_book_pages import AS_A_FILE, SERVED
    from test_practice import FIRST_OF_FAMILY, PAGES as PRACTICE_PAGES

    practice = {f"book/practice/{n}" for n in PRACTICE_PAGES}
    measured = ({(p, "window-1300") for p in SERVED} | {(p, "phone-390") for p in AS_A_FILE}
                | {(p, "phone-390") for p in practice} | {(f"book/practice/{n}", "window-1300") for n in FIRST_OF_FAMILY})
    missing = [(p, w) for p in PAGES for w in WIDTHS
               if (p, w) not in measured and not (w == "window-1300" and p in practice)]
    assert not missing, f"pages not measured: {missing}"
    assert {n.split("-")[0] for n in FIRST_OF_FAMILY} == {n.split("-")[0] for n in PRACTICE_PAGES}
