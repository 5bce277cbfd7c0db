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


def _typeset(page, path: Path, problems: list[str]):
    page.goto(path.resolve().as_uri(), wait_until="load")
    page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                           timeout=TYPESET_TIMEOUT_MS)
    page.evaluate("() => MathJax.startup.promise")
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


def print_pdfs(pages: Sequence[Path]) -> list[Path]:
    """Print each HTML page to the PDF beside it; the PDFs' paths."""
    from playwright.sync_api import sync_playwright

    outputs = []
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_FLAGS)
        try:
            for path in map(Path, pages):
                problems: list[str] = []
                page = browser.new_page(viewport={"width": PRINT_WIDTH_PX, "height": 1000})
                page.emulate_media(media="print")
                page.route("**/*", lambda route: route.continue_() if route.request.url.startswith("file:")
                           else (problems.append(f"refused {route.request.url}"), route.abort())[1])
                page.on("requestfailed", lambda r: problems.append(f"failed request {r.url}"))
                page.on("console", lambda m: m.type == "error" and problems.append(f"console error: {m.text}"))
                page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
                _typeset(page, path, problems)
                if problems:
                    raise RuntimeError(f"{path}: " + "; ".join(problems))
                target = path.with_suffix(".pdf")
                pdf = page.pdf(format="A4", print_background=True, prefer_css_page_size=True,
                               margin={"top": "18mm", "bottom": "18mm", "left": "16mm", "right": "16mm"})
                target.write_bytes(reproducible(pdf))
                page.close()
                outputs.append(target)
        finally:
            browser.close()
    return outputs
