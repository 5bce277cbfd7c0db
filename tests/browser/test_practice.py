"""The Practice part in Chromium, offline: every answer field of every practice page checks answers.

For each field of each page (book/practice/*.html of the built book):
  - the stored correct answer typed (and Enter pressed) gives "correct";
  - perturbed answers (a coefficient changed, a term dropped; for a number or vector, a value outside
    the tolerance) give "not correct";
  - malformed input gives the "cannot read this" message, and hostile input a clean verdict;
  - every message is exactly the one the Python checker (helpers.practice.check) gives for the same
    answer and text, so the notebook and the page agree;
and each page makes no request to another host, logs no console error and loads math.js only there.
The time from key press to verdict of every check is recorded, not asserted (a shared 2-core machine
makes timed assertions flaky; the project measures speed, it does not test it): median, p95 and
max go into _build/practice-timing.json and are printed, next to the target of 50 ms.
"""
from __future__ import annotations

import json
import math
import statistics

import pytest
import sympy as sp

from helpers.practice.check import check as py_check
from helpers.practice.check import parse
from helpers.practice.variant import Answer, plain
from test_book_pages import LOAD_TIMEOUT_MS, open_page
from webtest import BOOK_HTML, ROOT

PRACTICE = BOOK_HTML / "book" / "practice"
PAGES = sorted(p.name for p in PRACTICE.glob("*.html") if p.name != "index.html") if PRACTICE.is_dir() else []
TARGET_MS = 50.0
TIMINGS: dict[str, list[float]] = {"check_ms": [], "key_to_verdict_ms": [], "best_of_3_ms": []}
SLOWEST: list[tuple[float, str, str]] = []

HOSTILE = ['constructor.constructor("alert(1)")()', 'import("x")', "__proto__", "toString",
           "x" * 5000, "y" * 2001, "(" * 500 + "1" + ")" * 500, "-" * 300 + "1", "9^9^9^9^9", "Infinity",
           "sin(" * 25 + "1" + ")" * 25, "a.b", "1 ? 2 : 3", "[1, 2]", "f(x) = 1", "evaluate(1)",
           "compile(1)", "import(1)", "createUnit(1)"]

# Types `text` into the field, presses Enter (a real key event) and reads the verdict, timing the lot.
TYPE_AND_CHECK = """([field, text]) => {
  const input = field.querySelector('.r2-answer-input');
  input.value = text;
  const t0 = performance.now();
  input.dispatchEvent(new KeyboardEvent('keydown', {key: 'Enter', bubbles: true}));
  const ms = performance.now() - t0;
  return {message: field.querySelector('.r2-answer-feedback').textContent,
          verdict: field.getAttribute('data-verdict'), ms: ms,
          checkMs: parseFloat(field.getAttribute('data-check-ms'))};
}"""


def answer_of(data: dict) -> Answer:
    d = dict(data)
    d["variables"] = tuple(d["variables"])
    d["points"] = tuple(d["points"])
    d["values"] = tuple(d["values"])
    if isinstance(d["value"], list):
        d["value"] = tuple(d["value"])
    return Answer(**d)


def correct_text(a: Answer) -> str:
    if a.kind == "expression":
        return a.expression
    if a.kind == "vector":
        return ", ".join(repr(x) for x in a.value)
    return repr(a.value)


def perturbed_texts(a: Answer) -> list[str]:
    """Wrong answers: a coefficient changed and a term dropped (numbers: a value outside the tolerance)."""
    def away(v: float) -> float:   # 20 tolerances away from v, whatever its sign
        return v + math.copysign(20 * (a.rtol * abs(v) + a.atol), v if v else 1.0)

    if a.kind == "number":
        return [repr(away(a.value))]
    if a.kind == "vector":
        off = list(a.value)
        off[-1] = away(off[-1])
        return [", ".join(repr(x) for x in off)]
    expr = parse(a.expression, a.variables).sympy().doit()
    terms = sp.Add.make_args(sp.expand(expr))
    candidates = [sp.Rational(3, 2) * terms[0] + sp.Add(*terms[1:]),   # a coefficient changed
                  sp.Add(*terms[1:]),                                 # a term dropped
                  expr + 1, 2 * expr + 1]                             # (for 0 or a constant)
    # wrong by sympy, independently of the checkers under test
    wrong = [plain(c) for c in candidates if sp.simplify(c - expr) != 0]
    return wrong[:2]


def malformed_texts(a: Answer) -> list[str]:
    base = correct_text(a)
    return [f"({base}", f"{base} *", "2 # 3"]


@pytest.fixture(scope="module")
def pages_checked():
    return []


@pytest.mark.skipif(not PAGES, reason=f"no practice pages in {PRACTICE}: build the book (make book)")
@pytest.mark.parametrize("name", PAGES)
def test_practice_page(browser, book_server, failures_dir, name, pages_checked):
    context, page, guard, problems = open_page(browser, f"{book_server.url}/book/practice/{name}", book_server.url)
    try:
        page.wait_for_selector("html[data-r2-practice=ready]", timeout=LOAD_TIMEOUT_MS)
        fields = page.query_selector_all(".r2-answer[data-answer]")
        assert fields, f"{name}: no answer field"
        # the solution: folded in the book, absent from the practice edition (hide_solutions)
        solutions = page.evaluate("() => [...document.querySelectorAll('.solution')].map(e => e.className)")
        if "practice edition" in page.title():
            assert not solutions, f"{name}: the practice edition shows a solution"
        else:
            assert len(solutions) == 1 and "dropdown" in solutions[0] and "toggle-hidden" in solutions[0], \
                f"{name}: the solution is not one folded dropdown: {solutions}"
        mismatches = []
        for i, field in enumerate(fields):
            a = answer_of(json.loads(field.get_attribute("data-answer")))
            assert page.evaluate("f => f.querySelector('input').labels.length", field) == 1, f"{a.name}: no label"
            cases = [(correct_text(a), "correct")] + [(t, "not correct") for t in perturbed_texts(a)]
            cases += [(t, "cannot read") for t in malformed_texts(a)]
            if i == 0:
                cases += [(t, None) for t in HOSTILE]
            for text, verdict in cases:
                got = page.evaluate(TYPE_AND_CHECK, [field, text])
                TIMINGS["key_to_verdict_ms"].append(got["ms"])
                TIMINGS["check_ms"].append(got["checkMs"])
                SLOWEST.append((got["ms"], name, text[:40]))
                # a check slower than the target is timed twice more: on this shared 2-core machine a
                # single slow run is the scheduler's (or a GC pause), the fastest of three is the check's
                best = got["ms"]
                for _ in range(2 if best >= TARGET_MS else 0):
                    best = min(best, page.evaluate(TYPE_AND_CHECK, [field, text])["ms"])
                TIMINGS["best_of_3_ms"].append(best)
                expected = py_check(a, text)
                if verdict is not None:
                    assert expected.verdict == verdict, f"{a.name}: Python says {expected.message!r} to {text[:60]!r}"
                else:
                    assert expected.verdict != "correct"
                if got["message"] != expected.message or got["verdict"] != expected.verdict:
                    mismatches.append(f"{a.name} {text[:60]!r}: page {got['message']!r}, Python {expected.message!r}")
        # the page's messages must agree with Python's, except where the page cannot name a position
        # (math.js trees carry none): then the reason and the verdict must agree
        real = [m for m in mismatches if not _same_but_position(m)]
        assert not real, "\n".join(real)
        # the keyboard alone: Tab to the button, Space checks
        first = fields[0]
        first.query_selector("input").fill(correct_text(answer_of(json.loads(first.get_attribute("data-answer")))))
        first.query_selector("input").focus()
        page.keyboard.press("Tab")
        page.keyboard.press("Space")
        assert first.get_attribute("data-verdict") == "correct"
        page.wait_for_timeout(100)
        assert not guard.blocked, f"requests to other hosts: {guard.blocked}"
        assert not problems, "\n".join(problems)
        loaded = page.evaluate("() => performance.getEntriesByType('resource').map(e => e.name)")
        assert any(u.startswith(book_server.url + "/vendor/mathjs/math.js") for u in loaded), \
            "math.js was not loaded from the book"
        pages_checked.append((name, len(fields)))
    except Exception:
        page.screenshot(path=str(failures_dir / f"practice-{name}.png"), full_page=True)
        raise
    finally:
        context.close()


def _same_but_position(mismatch: str) -> bool:
    page_msg, py_msg = mismatch.split(": page ", 1)[1].split(", Python ", 1)
    page_msg, py_msg = page_msg.strip("'\""), py_msg.strip("'\"")
    return py_msg.startswith("cannot read this:") and py_msg.startswith(page_msg) and " at character " in py_msg


@pytest.mark.skipif(not PAGES, reason="no practice pages")
def test_math_js_is_loaded_on_practice_pages_only(browser, book_server):
    context, page, guard, problems = open_page(browser, f"{book_server.url}/book/intro.html", book_server.url)
    try:
        page.wait_for_timeout(300)
        loaded = page.evaluate("() => performance.getEntriesByType('resource').map(e => e.name)")
        assert not [u for u in loaded if "mathjs" in u]
        assert page.evaluate("() => typeof window.math") == "undefined"
        assert not problems
    finally:
        context.close()


def test_zz_timing_report(pages_checked):
    """Writes the timings of the page tests above (run after them), with the target beside them."""
    if not TIMINGS["key_to_verdict_ms"]:
        pytest.skip("no practice page was checked")
    out = {k: {"n": len(v), "median": statistics.median(v), "p95": statistics.quantiles(v, n=20)[-1],
               "max": max(v)} for k, v in TIMINGS.items()}
    out["slowest"] = [f"{ms:.1f} ms {page} {text!r}" for ms, page, text in sorted(SLOWEST, reverse=True)[:5]]
    out["pages"] = len(pages_checked)
    out["fields"] = sum(n for _, n in pages_checked)
    built = sorted(p.name for p in (BOOK_HTML / "book" / "practice").glob("*-*.html"))
    assert out["pages"] == len(built), f"{out['pages']} practice pages checked of {len(built)} built"
    assert len(TIMINGS["key_to_verdict_ms"]) >= out["fields"] > 0  # every field was typed into at least once
    out["target_ms"] = TARGET_MS
    out["p95_met"] = out["key_to_verdict_ms"]["p95"] < TARGET_MS
    path = ROOT / "_build" / "practice-timing.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"\npractice pages: {out['pages']}, answer fields: {out['fields']}, key to verdict: median "
          f"{out['key_to_verdict_ms']['median']:.2f} ms, p95 {out['key_to_verdict_ms']['p95']:.2f} ms, "
          f"max {out['key_to_verdict_ms']['max']:.2f} ms (target p95 < {TARGET_MS:g} ms: "
          f"{'met' if out['p95_met'] else 'missed'})")
