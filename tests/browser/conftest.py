"""Fixtures for the browser tests of the built book: its folder, a local server, and Chromium."""
from __future__ import annotations

from pathlib import Path

import pytest

from webtest import BOOK_HTML, FAILURES, StaticServer, chromium_browser


@pytest.fixture(scope="session")
def book_html() -> Path:
    if not (BOOK_HTML / "index.html").is_file():
        pytest.fail(f"no built book at {BOOK_HTML}: build it first (`make book`), or set R2_BOOK_HTML")
    return BOOK_HTML


@pytest.fixture(scope="session")
def book_server(book_html):
    with StaticServer(book_html) as server:
        yield server


@pytest.fixture(scope="session")
def browser():
    with chromium_browser() as chromium:
        yield chromium


@pytest.fixture(scope="session")
def failures_dir() -> Path:
    FAILURES.mkdir(parents=True, exist_ok=True)
    for old in FAILURES.glob("*.png"):
        old.unlink()
    return FAILURES
