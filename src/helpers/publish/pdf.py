"""Print local HTML pages to PDF with Debian's headless Chromium (driven by Playwright), after MathJax
has typeset them.

Each page is opened as a ``file://`` URL with every other request refused (the pages are offline by
construction: a refused request, a failed local one, a console error, a MathJax error or an image
that did not load is an error that names the page). The PDF is written next to the page
(``statement.html`` -> ``statement.pdf``).

Chromium (Skia) stamps ``/CreationDate`` and ``/ModDate`` with the time of printing. They are
rewritten in place to one fixed date, ``SOURCE_DATE_EPOCH`` when it is set, else 2000-01-01 (same
length, so the cross-reference offsets stay valid); the PDFs are then the same bytes for the same
seed on the same machine and Chromium version (not promised across Chromium versions).
A tagged PDF (Playwright's ``tagged=True``, with the document outline) is not made: Chromium names its
structure elements after DOM node ids (``/ID (node00000007)``), which change from run to run.
"""
from __future__ import annotations

import os
import re
import shutil
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Sequence

CHROMIUM = os.environ.get("R2_CHROMIUM", "/usr/bin/chromium")
#: Headless and quiet: without the background-networking flags Chromium keeps calling its services.
CHROMIUM_FLAGS = [
    "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
    "--disable-dev-shm-usage",
]
TYPESET_TIMEOUT_MS = 60_000
#: The page is laid out at the width of an A4 page's text (210 mm - 2 x 16 mm, in CSS px) and with
#: print styles, so that what the page fits to its column (long formulas) is what gets printed.
PRINT_WIDTH_PX = round((210 - 2 * 16) / 25.4 * 96)
_PDF_DATE = re.compile(rb"/(CreationDate|ModDate) \(D:(\d{14})([^)]*)\)")


def chromium_path() -> str:
    path = shutil.which(CHROMIUM) or (CHROMIUM if os.access(CHROMIUM, os.X_OK) else None)
    if not path:
        raise RuntimeError(f"Chromium not found at {CHROMIUM}: `apt-get install chromium` "
                           "(`make exam` and `make test` do it) or set R2_CHROMIUM")
    return path


def fixed_date() -> bytes:
    epoch = int(os.environ.get("SOURCE_DATE_EPOCH", "946684800"))   # 2000-01-01T00:00:00Z
    return time.strftime("%Y%m%d%H%M%S", time.gmtime(epoch)).encode()


def reproducible(pdf: bytes) -> bytes:
    """``pdf`` with the 14 digits of its creation and modification dates set to ``fixed_date()``
    (same byte length, so the cross-reference table stays valid)."""
    date = fixed_date()
    return _PDF_DATE.sub(lambda m: b"/" + m.group(1) + b" (D:" + date + m.group(3) + b")", pdf)


def _typeset(page, path: Path, problems: list[str], timeout_ms: int = TYPESET_TIMEOUT_MS):
    page.goto(path.resolve().as_uri(), wait_until="load", timeout=timeout_ms)
    page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                           timeout=timeout_ms)
    page.evaluate("() => MathJax.startup.promise")
    # MathJax's web fonts load as the glyphs are first used: measuring or printing before they are in would
    # print (and fit) with whatever had arrived, which made two prints of one page differ on a busy machine
    page.evaluate("() => document.fonts.ready.then(() => document.fonts.status)")
    state = page.evaluate("""() => ({
        errors: [...document.querySelectorAll('mjx-merror')].map(e => e.textContent).slice(0, 5),
        raw: /\\\\\\(|\\\\\\[/.test(document.body.innerText),
        images: [...document.images].filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src)
    })""")
    if state["errors"]:
        problems.append(f"MathJax errors: {state['errors']}")
    if state["raw"]:
        problems.append("raw TeX delimiters left in the text after typesetting")
    if state["images"]:
        problems.append(f"images that did not load: {state['images']}")


@contextmanager
def browser():
    """Debian's headless Chromium under Playwright, closed on exit."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_FLAGS)
        try:
            yield chromium
        finally:
            chromium.close()


def open_offline(chromium, path: Path, problems: list[str], width: int = PRINT_WIDTH_PX,
                 timeout_ms: int = TYPESET_TIMEOUT_MS):
    """``path`` opened as a ``file://`` page at the A4 text width with print styles, every non-local request
    refused and recorded in ``problems`` (with failed requests, console and page errors), once MathJax has
    typeset it (``_typeset``), waiting up to ``timeout_ms`` for each step (the whole book takes ~2 min)."""
    page = chromium.new_page(viewport={"width": width, "height": 1000})
    page.emulate_media(media="print")
    page.route("**/*", lambda route: route.continue_() if route.request.url.startswith("file:")
               else (problems.append(f"refused {route.request.url}"), route.abort())[1])
    page.on("requestfailed", lambda r: problems.append(f"failed request {r.url}"))
    page.on("console", lambda m: m.type == "error" and problems.append(f"console error: {m.text}"))
    page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
    page.set_default_timeout(timeout_ms)
    _typeset(page, Path(path), problems, timeout_ms)
    return page


#: The page numbers that ``save_pdf(..., page_numbers=True)`` prints at the foot of every page.
PAGE_NUMBER_FOOTER = ('<div style="font-size: 8pt; width: 100%; text-align: center; font-family: serif;">'
                      '<span class="pageNumber"></span> / <span class="totalPages"></span></div>')


def save_pdf(page, target: Path, page_numbers: bool = False) -> Path:
    """Print ``page`` to ``target`` (A4, the pages' margins), with reproducible dates."""
    options = dict(format="A4", print_background=True, prefer_css_page_size=True,
                   margin={"top": "18mm", "bottom": "18mm", "left": "16mm", "right": "16mm"})
    if page_numbers:
        options.update(display_header_footer=True, header_template="<span></span>", footer_template=PAGE_NUMBER_FOOTER)
    target = Path(target)
    target.write_bytes(reproducible(page.pdf(**options)))
    return target


#: What ``formula_boxes`` reads from a typeset page: for every formula MathJax typeset, its TeX, whether
#: it is displayed, its printed width and the text column's width (CSS px), how far it sticks out of the
#: column on either side, and its size relative to the text: the font size of its ``mjx-container`` over
#: the larger of its parent's and the page's body text (a formula in a table printed smaller counts as
#: smaller). The column is the page's ``article`` (the book) or ``body``.
FORMULA_BOXES_JS = """() => {
  const column = document.querySelector('article') || document.body;
  const style = getComputedStyle(column), rect = column.getBoundingClientRect();
  const left = rect.left + parseFloat(style.paddingLeft), right = rect.right - parseFloat(style.paddingRight);
  const bodyText = parseFloat(getComputedStyle(document.body).fontSize), out = [];
  for (const item of MathJax.startup.document.math) {
    const box = item.typesetRoot, math = box && box.querySelector('mjx-math');
    if (!math || !box.isConnected) continue;
    const r = math.getBoundingClientRect();
    if (r.width === 0 && r.height === 0) continue;   // not shown (display: none)
    const size = parseFloat(getComputedStyle(box).fontSize);
    const text = Math.max(parseFloat(getComputedStyle(box.parentElement).fontSize), bodyText);
    out.push({tex: item.math, display: !!item.display, width: r.width, column: right - left,
              overflow: Math.max(0, r.right - right, left - r.left), scale: size / text});
  }
  return out;
}"""


def formula_boxes(page) -> list[dict]:
    """Every typeset formula of ``page`` (opened by ``open_offline``), measured as printed (``FORMULA_BOXES_JS``)."""
    return page.evaluate(FORMULA_BOXES_JS)


def print_pdfs(pages: Sequence[Path]) -> list[Path]:
    """Print each HTML page to the PDF beside it; the PDFs' paths."""
    outputs = []
    with browser() as chromium:
        for path in map(Path, pages):
            problems: list[str] = []
            page = open_offline(chromium, path, problems)
            if problems:
                raise RuntimeError(f"{path}: " + "; ".join(problems))
            outputs.append(save_pdf(page, path.with_suffix(".pdf")))
            page.close()
    return outputs
