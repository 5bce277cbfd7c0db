"""Debian's Chromium under Playwright, on this machine's loopback only (shared by tests/browser and tests/live).

Also where the built book and the failure screenshots are (R2_BOOK_HTML, R2_BROWSER_FAILURES).

Playwright's own browser download does not work here; Debian's ``chromium`` (``apt-get install
chromium``, which ``make test`` runs where it is missing) does. The flags keep Chromium from calling
its own services (updates, sync, safe browsing), which are not the book's requests.
"""
from __future__ import annotations

import functools
import http.server
import json
import os
import re
import threading
from contextlib import contextmanager
from pathlib import Path
from urllib.parse import urlsplit

ROOT = Path(__file__).resolve().parents[2]
BOOK_HTML = Path(os.environ.get("R2_BOOK_HTML", ROOT / "_build" / "html")).resolve()
FAILURES = Path(os.environ.get("R2_BROWSER_FAILURES", ROOT / "_build" / "browser-failures")).resolve()

# axe-core, the accessibility checker the tests inject into each page (never loaded by the book itself):
# the npm devDependency pinned in assets/package-lock.json, installed by `make vendor` (npm ci).
AXE_DIR = ROOT / "assets" / "node_modules" / "axe-core"

# Debian's Chromium and its headless flags: one definition, shared with the exam printer.
from helpers.publish.pdf import CHROMIUM_FLAGS, chromium_path  # noqa: E402


def axe_source() -> str:
    """axe.min.js at the version pinned in assets/package-lock.json, or a clear error that says how to get it."""
    lock = json.loads((ROOT / "assets" / "package-lock.json").read_text())
    pinned = lock["packages"]["node_modules/axe-core"]["version"]
    script, meta = AXE_DIR / "axe.min.js", AXE_DIR / "package.json"
    if not script.is_file():
        raise RuntimeError(f"{script} is missing: run `make vendor` (npm ci --prefix assets)")
    installed = json.loads(meta.read_text())["version"]
    if installed != pinned:
        raise RuntimeError(f"axe-core {installed} is installed, the lock pins {pinned}: run `npm ci --prefix assets`")
    return script.read_text()


def launch(playwright):
    return playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_FLAGS)


@contextmanager
def chromium_browser():
    """Debian's Chromium, headless, driven by Playwright, for the length of a ``with`` block."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = launch(playwright)
        try:
            yield browser
        finally:
            browser.close()


class StaticServer:
    """A Python http.server for one folder, on 127.0.0.1 and a free port, in a daemon thread."""

    def __init__(self, folder: Path):
        handler = functools.partial(_QuietHandler, directory=str(folder))
        self.httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_port}"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.httpd.shutdown()
        self.httpd.server_close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


class OwnHostOnly:
    """Route handler: let requests to the allowed origin (and data:/blob:/file: URLs) through, abort
    every other one and record it."""

    def __init__(self, allowed_origin: str | None):
        self.allowed = urlsplit(allowed_origin).netloc if allowed_origin else None
        self.blocked: list[str] = []

    def is_own(self, url: str) -> bool:
        parts = urlsplit(url)
        if parts.scheme in ("data", "blob", "about"):
            return True
        if parts.scheme == "file":
            return self.allowed is None
        return parts.scheme in ("http", "https", "ws", "wss") and parts.netloc == self.allowed

    def __call__(self, route):
        url = route.request.url
        if self.is_own(url):
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort()


def one_practice_page_per_family(pages: list[str]) -> list[str]:
    """``pages`` without the generated practice pages but the first of each family. Those pages are one
    template filled from data: every one of them is checked by test_practice in a load on the phone
    (measured as test_widths measures, test_book_pages' served checks, every answer typed), and what
    is the template's is checked on the first of each family only: opened from disk (test_book_pages),
    reloaded in the 1300 px window with its answers restored, axe-core, the Practice index
    (test_practice)."""
    practice = re.compile(r"book/practice/(ex\d+)-\d+\.html")
    first: dict[str, str] = {}
    for page in pages:
        m = practice.fullmatch(page)
        if m:
            first.setdefault(m.group(1), page)
    return [page for page in pages if not practice.fullmatch(page) or page in first.values()]


# What tests/browser/test_practice.py records in this process (one pytest-xdist worker, or the whole run):
# key-to-verdict times of the typed checks, the page's own check times, the pages and their field counts.
# conftest.py merges every worker's record into _build/practice-timing.json.
PRACTICE_TIMING: dict[str, list] = {"key_to_verdict_ms": [], "best_of_3_ms": [], "check_ms": [], "dispatch_ms": [],
                                    "slowest": [], "pages": []}
