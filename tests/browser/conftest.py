"""Fixtures for the browser tests of the built book: its folder, a local server, and Chromium.

Session fixtures are per process: under pytest-xdist (``make test-browser`` runs ``-n 2``) each worker
serves the book and drives a Chromium of its own. The practice pages' timings of every worker are merged
here into _build/practice-timing.json (the controller, or the one process without xdist, writes it).
"""
from __future__ import annotations

import json
import statistics
from pathlib import Path

import pytest

from webtest import BOOK_HTML, FAILURES, PRACTICE_TIMING, ROOT, StaticServer, chromium_browser

TARGET_MS = 50.0
PARTS: list[dict] = []  # the workers' PRACTICE_TIMING, as they finish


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
    return FAILURES


def pytest_sessionstart(session):
    """The last run's screenshots go, once, before any test (under xdist: in the controller, before the workers start)."""
    if not hasattr(session.config, "workeroutput"):
        for old in FAILURES.glob("*.png"):
            old.unlink()


def pytest_sessionfinish(session):
    workeroutput = getattr(session.config, "workeroutput", None)
    if workeroutput is not None:  # a pytest-xdist worker: its record goes to the controller
        workeroutput["practice_timing"] = json.dumps(PRACTICE_TIMING)


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    part = getattr(node, "workeroutput", {}).get("practice_timing")
    if part:
        PARTS.append(json.loads(part))


def merged() -> dict[str, list]:
    out: dict[str, list] = {k: [] for k in PRACTICE_TIMING}
    for part in PARTS + [PRACTICE_TIMING]:
        for k in out:
            out[k] += part.get(k, [])
    return out


def practice_report(record: dict[str, list]) -> dict:
    """Median, p95 and max of each time, the slowest typed checks, the pages and fields checked."""
    def stats(v):
        return {"n": len(v), "median": statistics.median(v),
                "p95": statistics.quantiles(v, n=20, method="inclusive")[-1] if len(v) > 1 else v[0], "max": max(v)}

    out = {k: stats(record[k]) for k in ("key_to_verdict_ms", "best_of_3_ms", "check_ms", "dispatch_ms") if record[k]}
    out["slowest"] = [f"{ms:.1f} ms {page} {text!r}" for ms, page, text in sorted(record["slowest"], reverse=True)[:5]]
    out["pages"] = len(record["pages"])
    out["fields"] = sum(n for _, n in record["pages"])
    out["target_ms"] = TARGET_MS
    out["p95_met"] = out["key_to_verdict_ms"]["p95"] < TARGET_MS
    return out


def pytest_terminal_summary(terminalreporter, config):
    """Writes the timings of the practice pages checked (recorded, not asserted), with the target beside them."""
    if hasattr(config, "workeroutput"):
        return
    record = merged()
    if not record["pages"] or not record["key_to_verdict_ms"]:
        return
    out = practice_report(record)
    built = len(list((BOOK_HTML / "book" / "practice").glob("*-*.html")))
    out["built_pages"] = built
    path = ROOT / "_build" / "practice-timing.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    k = out["key_to_verdict_ms"]
    terminalreporter.section("practice pages: key to verdict of the typed checks")
    terminalreporter.write_line(
        f"practice pages: {out['pages']} of {built}, answer fields: {out['fields']}, typed checks: {k['n']}, "
        f"key to verdict: median {k['median']:.2f} ms, p95 {k['p95']:.2f} ms, max {k['max']:.2f} ms "
        f"(target p95 < {TARGET_MS:g} ms: {'met' if out['p95_met'] else 'missed'}); every check "
        f"(data-check-ms, n={out['check_ms']['n']}): median {out['check_ms']['median']:.2f} ms (written to {path})")
