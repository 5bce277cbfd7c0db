"""The Practice part in Chromium, offline: every answer field of every practice page checks answers.

Each page is opened on a 390 px phone, and first measured there as test_widths measures every page
(it fits its column) and given test_book_pages' checks of a served page (math typeset, no raw TeX,
images described, one search field, no console error; test_book_pages leaves these pages to this
file). For each field of each page (book/practice/*.html of the built book), the first three pages of each
family typed into in full (``TYPED``; on the others the first field is answered by keyboard alone):
  - the field's data is the Python Answer (regenerated from its family and seed) without the correct
    expression's text (issue 18, item 6);
  - the stored correct answer typed (and Enter pressed) gives "correct"; so do the other input forms
    of issue 18 (a vector in [ ] with spaces, with semicolons, a matrix row by row in [[..], [..]] and
    in rows separated by ';', the unit after the value, an implicit-product formula with the other
    spellings of its names) and a 4-significant-digit answer; a decimal comma gets "use a decimal
    point"; each stored mistake's value (numbers and vectors) gets its message, and the sign flipped,
    a matrix typed column by column get theirs;
  - perturbed answers (a coefficient changed, a term dropped; for a number or vector, a value outside
    the tolerance) give "not correct";
  - malformed input gives the "cannot read this" message, and hostile input a clean verdict;
  - every message is exactly the one the Python checker (helpers.grading.check) gives for the same
    answer and text, so the notebook and the page agree;
and each page makes no request to another host, logs no console error and loads math.js only there.
What is the template's rather than the variant's is checked on the first page of each family
(``FIRST_OF_FAMILY``; the pages of a family differ only in their numbers and formulas): after every field
is answered right, a reload in a 1300 px window restores what was typed and its verdict (localStorage),
and that load fits its column and passes the served checks with axe-core; the Practice index counts the
exercise solved, until its button clears it. (On all 80 pages these cost about 7 s a page, two page
loads of the three and axe-core: about 8 of CI's minutes; with 150 pages, typing only into the first three of
each family saves about 2 s a page.)
The stored mistakes of expression answers hold only values at points (no formula to type): they are
tested on a synthesized page, a practice page served with extra fields of this file's own answers
(their mistakes built from known wrong formulas), typed like the others. A page opened from file://
keeps its answers over a reload too.
How the checks reach the page: on each page, one field of each kind (number, vector, expression) is
typed into with the keyboard (a key event per character, then Enter), and its verdict checked; every
other text goes through the page's own Enter handler too (its value set, a keydown Enter dispatched
on the field), but all of a page's texts in one call to the browser (a round trip per text, 80 to 220
a page, cost 0.5-2.7 s of a page's 7-12 s; its page loads cost most of the rest).
The time from key press to verdict of the typed checks is recorded, not asserted (a shared 2-core
machine makes timed assertions flaky; the project measures speed, it does not test it): median, p95 and
max go into _build/practice-timing.json (merged from every pytest-xdist worker, conftest.py) and are
printed, next to the target of 50 ms, beside the page's own time for every check (data-check-ms).
"""
from __future__ import annotations

import functools
import json
import math
import re

import pytest
import sympy as sp

import numpy as np

from helpers.grading.check import check as py_check
from helpers.grading.check import parse, spellings
from helpers.publish.pages import answer_field, page_answer_json
from helpers.exercises import generate
from helpers.exercises.variant import Variant
from helpers.grading.answer import Answer, Mistake, expression_answer, number_answer, plain, vector_answer
from helpers.grading.mistakes import with_mistakes
from test_book_pages import LOAD_TIMEOUT_MS, fail_with_screenshot, open_page, served_problems
from test_widths import WIDTHS, fits_its_column
from webtest import BOOK_HTML, PRACTICE_TIMING as RECORD, one_practice_page_per_family

PRACTICE = BOOK_HTML / "book" / "practice"
PAGES = sorted(p.name for p in PRACTICE.glob("*.html") if p.name != "index.html") if PRACTICE.is_dir() else []
TARGET_MS = 50.0

HOSTILE = ['constructor.constructor("alert(1)")()', 'import("x")', "__proto__", "toString",
           "x" * 5000, "y" * 2001, "(" * 500 + "1" + ")" * 500, "-" * 300 + "1", "9^9^9^9^9", "Infinity",
           "sin(" * 25 + "1" + ")" * 25, "a.b", "1 ? 2 : 3", "[1, 2]", "f(x) = 1", "evaluate(1)",
           "compile(1)", "import(1)", "createUnit(1)"]

# The page's own Enter handler on each (field index, text): the field's value set, a keydown Enter
# dispatched on it (what the page listens to), the verdict read back; a whole page's texts in one call.
CHECK_ALL = """(cases) => {
  const fields = [...document.querySelectorAll('.r2-answer[data-answer]')];
  return cases.map(([i, text]) => {
    const field = fields[i], input = field.querySelector('.r2-answer-input');
    input.value = text;
    const t0 = performance.now();
    input.dispatchEvent(new KeyboardEvent('keydown', {key: 'Enter', bubbles: true}));
    const ms = performance.now() - t0;
    return {message: field.querySelector('.r2-answer-feedback').textContent,
            verdict: field.getAttribute('data-verdict'), ms: ms,
            checkMs: parseFloat(field.getAttribute('data-check-ms')),
            mistake: field.getAttribute('data-mistake') || ''};
  });
}"""

# Each field's Answer JSON and how many labels its input has, in one call.
FIELDS = """() => [...document.querySelectorAll('.r2-answer[data-answer]')].map(f => ({
  answer: f.getAttribute('data-answer'), labels: f.querySelector('input').labels.length}))"""

# Key to verdict of real typing: a capturing listener on the window sees the Enter first, one in the
# bubbling phase after the field's own handler has shown the verdict (the check runs in that handler).
KEY_CLOCK = """() => {
  if (window.__r2KeyClock) return;
  window.__r2KeyClock = [];
  let t0 = null;
  window.addEventListener('keydown', e => { if (e.key === 'Enter') t0 = performance.now(); }, true);
  window.addEventListener('keydown', e => {
    if (e.key === 'Enter' && t0 !== null) { window.__r2KeyClock.push(performance.now() - t0); t0 = null; }
  }, false);
}"""

READ_FIELD = """([i]) => {
  const field = document.querySelectorAll('.r2-answer[data-answer]')[i];
  return {message: field.querySelector('.r2-answer-feedback').textContent,
          verdict: field.getAttribute('data-verdict'), ms: window.__r2KeyClock.pop(),
          checkMs: parseFloat(field.getAttribute('data-check-ms')),
          mistake: field.getAttribute('data-mistake') || ''};
}"""


def answer_of(data: dict, expression: str | None = None) -> Answer:
    """The page's Answer JSON as an Answer (the expression's text, absent from the page, given apart)."""
    d = dict(data)
    d["variables"] = tuple(d["variables"])
    d["points"] = tuple(d["points"])
    d["values"] = tuple(d["values"])
    d["shape"] = tuple(d.get("shape", ()))
    d["expression"] = expression if expression is not None else ("0" if d["kind"] == "expression" else None)
    d["mistakes"] = tuple(Mistake(m["name"], m["message"], tuple(m["value"]) if isinstance(m["value"], list)
                                  else m["value"], tuple(m["values"])) for m in d.get("mistakes", ()))
    if isinstance(d["value"], list):
        d["value"] = tuple(d["value"])
    return Answer(**d)


@functools.lru_cache(maxsize=None)
def generated(page: str) -> Variant:
    """The variant of a practice page, regenerated by Python from its family and seed (ex1-101.html)."""
    family, seed = re.fullmatch(r"(.+)-(\d+)\.html", page).groups()
    return generate(family, int(seed))


def canonical(d: dict) -> str:
    return json.dumps(d, sort_keys=True)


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
    # wrong by sympy, independently of the checkers under test: far from the stored value at a point
    # (a value that differs proves the formulas differ; sympy's simplify took a third of this test's time)
    symbols = sorted(expr.free_symbols | set().union(*(c.free_symbols for c in candidates)), key=str)
    wrong = [plain(c) for c in candidates if far_at_a_point(c, symbols, a)]
    return wrong[:2]


def far_at_a_point(candidate: sp.Expr, symbols, a: Answer) -> bool:
    """``candidate`` evaluated by sympy at one of the answer's points is 10 tolerances from its value."""
    f = sp.lambdify(symbols, candidate, modules="math")
    for point, value in zip(a.points, a.values):
        try:
            x = float(f(*(point[str(s)] for s in symbols)))
        except (KeyError, ValueError, ZeroDivisionError):
            continue
        if math.isfinite(x) and abs(x - value) > 10 * (a.atol + a.rtol * abs(value)):
            return True
    return False


def four_digits(x: float) -> str:
    """``x`` rounded to its own 4th significant digit, with a decimal point, as every statement asks (the
    digits rule is per entry: ``helpers.grading.check``)."""
    place = math.floor(math.log10(abs(x))) - 3 if x != 0 else -4
    return f"{x:.{max(1, -place)}f}"


def implicit_text(expr: sp.Expr, rename: dict[str, str]) -> str:
    """``expr`` with products written as math.js reads them without '*' (factors side by side, sums and
    rationals in brackets) and the names spelled otherwise (``rename``): an input form of issue 18."""
    def p(e) -> str:
        if e.is_Symbol:
            return rename.get(e.name, e.name)
        if e.is_Rational and not e.is_Integer:
            return f"({e.p}/{e.q})"
        if e.is_Number:
            return f"({plain(e)})" if e < 0 else plain(e)
        if e.is_Add:
            return "(" + " + ".join(p(t) for t in e.args) + ")"
        if e.is_Mul:
            coeff, rest = e.as_coeff_mul()
            factors = ([] if coeff == 1 else ["(-1)" if coeff == -1 else p(coeff)]) + [p(f) for f in rest]
            return " ".join(factors)
        if e.is_Pow:
            base = p(e.base)
            base = base if (e.base.is_Symbol or base.startswith("(")) else f"({base})"
            return f"{base}^({p(e.exp)})"
        if e.is_Function:
            return f"{FUNCTION_NAMES.get(type(e).__name__, type(e).__name__)}({p(e.args[0])})"
        if e == sp.pi:
            return "pi"
        return f"({plain(e)})"
    return p(expr)


FUNCTION_NAMES = {"Abs": "abs"}


def other_spellings(variables) -> dict[str, str]:
    return {v: spellings(v)[-1] for v in variables if spellings(v)}


def form_cases(a: Answer) -> list[tuple[str, str | None, str | None]]:
    """(text, verdict, mistake) of issue 18's input forms, 4 significant digits, a decimal comma, the mistakes."""
    cases: list[tuple[str, str | None, str | None]] = []
    comma = lambda t: re.sub(r"(\d)\.(\d)", r"\1,\2", t)  # noqa: E731
    if a.kind == "number":
        v = float(a.value)
        if a.unit:
            cases.append((f"{v!r} {a.unit}", "correct", ""))
        cases.append((four_digits(v), "correct", ""))
        if re.search(r"\d\.\d", repr(v)):
            cases.append((comma(repr(v)), "cannot read", "decimal_comma"))
        for m in a.mistakes:
            cases.append((repr(float(m.value)), "not correct", m.name))
        if v != 0 and not a.mistakes:
            cases.append((repr(-v), "not correct", "sign"))
    elif a.kind == "vector":
        value = [float(x) for x in a.value]
        entries = [repr(x) for x in value]
        cases.append(("[" + " ".join(entries) + "]", "correct", ""))
        if len(a.shape) != 2:  # for a matrix ";" ends a row: its forms are below
            cases.append(("; ".join(entries) + (f" {a.unit}" if a.unit else ""), "correct", ""))
        cases.append((", ".join(four_digits(x) for x in value), "correct", ""))
        if any(re.search(r"\d\.\d", e) for e in entries):
            cases.append((", ".join(comma(e) for e in entries), "cannot read", "decimal_comma"))
        if len(a.shape) == 2:
            r, c = a.shape
            rows = [entries[i * c:(i + 1) * c] for i in range(r)]
            cases.append(("[" + ", ".join("[" + ", ".join(row) + "]" for row in rows) + "]", "correct", ""))
            cases.append(("; ".join(" ".join(row) for row in rows), "correct", ""))
            columns = [entries[i * c + j] for j in range(c) for i in range(r)]
            if columns != entries:
                cases.append((", ".join(columns), "not correct", None))
        for m in a.mistakes:
            cases.append((", ".join(repr(float(x)) for x in m.value), "not correct", m.name))
        if any(value) and not a.mistakes:
            cases.append((", ".join(repr(-x) for x in value), "not correct", "sign"))
    else:
        expr = parse(a.expression, a.variables).sympy().doit()
        cases.append((implicit_text(expr, other_spellings(a.variables)), "correct", ""))
        floats = expr.atoms(sp.Float)
        if floats:
            rounded = expr.xreplace({f: sp.Float(float(f"{float(f):.4g}"), 4) for f in floats})
            cases.append((plain(rounded), "correct", ""))
        cases.append((f"0,5*({a.expression})", "cannot read", "decimal_comma"))
        if any(a.values) and not a.mistakes:
            cases.append((f"-({a.expression})", "not correct", "sign"))
    return cases


def malformed_texts(a: Answer) -> list[str]:
    base = correct_text(a)
    return [f"({base}", f"{base} *", "2 # 3"]


@pytest.mark.skipif(not PAGES, reason=f"no practice pages in {PRACTICE}: build the book (make book)")
def test_every_practice_page_is_checked():
    """The pages checked below are the part's pages, one per family and seed of helpers.publish.pages.SEEDS
    (so that no page goes unchecked, whichever worker of pytest-xdist checks which)."""
    from helpers.publish.pages import SEEDS

    assert PAGES == sorted(f"{family}-{seed}.html" for family, seeds in SEEDS.items() for seed in seeds)


# The first page of each family (ex1-101.html, ...): the part of the check that is the template's, not
# the variant's, is made on these only (see the module docstring).
FIRST_OF_FAMILY = {p.rsplit("/", 1)[-1] for p in one_practice_page_per_family([f"book/practice/{n}" for n in PAGES])}
#: The pages whose every field is typed into (the first TYPED_PER_FAMILY of each family). Every page is loaded,
#: measured and checked as served, and its fields' data compared with the Python answers; the verdicts of
#: the page's checker on every family's numbers, vectors and mistakes, for 20 seeds each, are compared
#: with Python's under node (tests/grading_truth.py), so typing into the other pages' fields, which run the
#: same script on the same kinds of data, added about 2 s a page and nothing of their own.
TYPED_PER_FAMILY = 3
TYPED = {name for family in sorted({n.split("-")[0] for n in PAGES})
         for name in sorted((n for n in PAGES if n.split("-")[0] == family), key=lambda n: int(n.split("-")[1].split(".")[0]))[:TYPED_PER_FAMILY]}


@pytest.mark.skipif(not PAGES, reason=f"no practice pages in {PRACTICE}: build the book (make book)")
@pytest.mark.parametrize("name", PAGES)
def test_practice_page(browser, book_server, failures_dir, name):
    # opened on the phone: the page fits its column there (test_widths' check, in this page load), and
    # passes test_book_pages' checks of a served page (axe-core aside: on the first page of a family)
    context, page, guard, problems = open_page(browser, f"{book_server.url}/book/practice/{name}", book_server.url,
                                               viewport=WIDTHS["phone-390"])
    try:
        fits_its_column(page, f"book/practice/{name}", "phone-390", failures_dir)
        found = served_problems(page, guard, problems)
        if found:
            fail_with_screenshot(page, f"book/practice/{name}", found, failures_dir / f"practice-{name}-served.png")
        page.wait_for_selector("html[data-r2-practice=ready]", timeout=LOAD_TIMEOUT_MS)
        fields = page.evaluate(FIELDS)
        assert fields, f"{name}: no answer field"
        # the solution: folded in the book, absent from the practice edition (hide_solutions)
        solutions = page.evaluate("() => [...document.querySelectorAll('.solution')].map(e => e.className)")
        if "practice edition" in page.title():
            assert not solutions, f"{name}: the practice edition shows a solution"
        else:
            assert len(solutions) == 1 and "dropdown" in solutions[0] and "toggle-hidden" in solutions[0], \
                f"{name}: the solution is not one folded dropdown: {solutions}"
        variant = generated(name)
        assert len(fields) == len(variant.answers), f"{name}: {len(fields)} fields, {len(variant.answers)} answers"
        planned = []
        for i, (field, stored) in enumerate(zip(fields, variant.answers)):
            data = json.loads(field["answer"])
            assert "expression" not in data, f"{name} {stored.name}: the page holds the correct expression"
            assert canonical(data) == canonical(page_answer_json(stored)), f"{name} {stored.name}: not the Python answer"
            a = stored
            assert field["labels"] == 1, f"{a.name}: no label"
            if name not in TYPED:
                continue
            cases = [(correct_text(a), "correct", "")] + [(t, "not correct", None) for t in perturbed_texts(a)]
            cases += form_cases(a)
            cases += [(t, "cannot read", None) for t in malformed_texts(a)]
            if i == 0:
                cases += [(t, None, None) for t in HOSTILE]
            planned += [(i, a, *case) for case in cases]
        mismatches = run_cases(page, planned, name) if planned else []
        # the page's verdicts, messages and mistake names are exactly Python's
        assert not mismatches, "\n".join(mismatches)
        # the keyboard alone: Tab to the button, Space checks
        first = page.query_selector(".r2-answer[data-answer]")
        first.query_selector("input").fill(correct_text(variant.answers[0]))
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
        if name in FIRST_OF_FAMILY:
            the_template_in_a_window(page, variant, guard, problems, book_server, failures_dir, name)
        RECORD["pages"].append([name, len(fields)])
    except Exception:
        page.screenshot(path=str(failures_dir / f"practice-{name}.png"), full_page=True)
        raise
    finally:
        context.close()


def the_template_in_a_window(page, variant: Variant, guard, problems: list[str], book_server, failures_dir, name):
    """What the first page of a family gets besides: every answer right, then a reload in a 1300 px window
    restores them (localStorage); that load fits its column (test_widths' window-1300) and passes the
    served checks with axe-core; the Practice index counts the exercise solved, until its button clears it."""
    typed = answer_all(page, variant)
    page.set_viewport_size({"width": WIDTHS["window-1300"][0], "height": WIDTHS["window-1300"][1]})
    page.reload(wait_until="load")
    assert_restored(page, typed, name)
    fits_its_column(page, f"book/practice/{name}", "window-1300", failures_dir)
    found = served_problems(page, guard, problems, axe=True)
    if found:
        fail_with_screenshot(page, f"book/practice/{name}", found, failures_dir / f"practice-{name}-window.png")
    page.goto(f"{book_server.url}/book/practice/index.html", wait_until="load")
    assert_progress(page, variant.family, 1)
    page.click(".r2-progress-clear")
    assert_progress(page, variant.family, 0)
    assert page.evaluate("() => Object.keys(localStorage).filter(k => k.startsWith('r2-practice:')).length") == 0
    assert not guard.blocked, f"requests to other hosts: {guard.blocked}"
    assert not problems, "\n".join(problems)


def keyboard_cases(planned) -> set[int]:
    """Which of ``planned`` are typed with the keyboard: for each kind of field on the page (number,
    vector, expression), the shortest text that is a right answer (a key event per character: a
    600-character formula typed took 9 s, and the key-to-verdict time is the Enter's, whatever the text)."""
    first: dict[str, int] = {}
    for k, (i, a, text, verdict, mistake) in enumerate(planned):
        if verdict == "correct" and (a.kind not in first or len(text) < len(planned[first[a.kind]][2])):
            first[a.kind] = k
    return set(first.values())


def type_by_keyboard(page, i: int, text: str) -> dict:
    """Types ``text`` into field ``i`` a key at a time, presses Enter; the verdict and the key-to-verdict
    time (KEY_CLOCK). A check slower than the target is timed twice more (Enter again): on this shared
    2-core machine a single slow run is the scheduler's (or a GC pause), the fastest of three is the check's."""
    page.evaluate(KEY_CLOCK)
    field = page.locator(".r2-answer[data-answer]").nth(i)
    field.locator(".r2-answer-input").fill("")
    field.locator(".r2-answer-input").press_sequentially(text)
    field.locator(".r2-answer-input").press("Enter")
    got = page.evaluate(READ_FIELD, [i])
    assert got["ms"] is not None, f"field {i}: the Enter typed reached no listener"
    best = got["ms"]
    for _ in range(2 if best >= TARGET_MS else 0):
        field.locator(".r2-answer-input").press("Enter")
        best = min(best, page.evaluate(READ_FIELD, [i])["ms"])
    got["best"] = best
    return got


def run_cases(page, planned, name: str) -> list[str]:
    """Checks each planned (field index, Answer, text, verdict, mistake) in the page: one field of each
    kind typed with the keyboard, the others through the page's Enter handler in one call. Asserts the
    Python verdict and mistake name expected, and returns where the page's message or verdict differs
    from Python's."""
    typed = keyboard_cases(planned)
    assert {planned[k][1].kind for k in typed} == {a.kind for _, a, *_ in planned}, f"{name}: a kind is never typed"
    results: dict[int, dict] = {}
    for k in sorted(typed):
        results[k] = got = type_by_keyboard(page, planned[k][0], planned[k][2])
        RECORD["key_to_verdict_ms"].append(got["ms"])
        RECORD["best_of_3_ms"].append(got["best"])
        RECORD["slowest"].append([got["ms"], name, planned[k][2][:40]])
    rest = [k for k in range(len(planned)) if k not in typed]
    for k, got in zip(rest, page.evaluate(CHECK_ALL, [[planned[k][0], planned[k][2]] for k in rest])):
        results[k] = got
        RECORD["dispatch_ms"].append(got["ms"])
    mismatches = []
    for k, (i, a, text, verdict, mistake) in enumerate(planned):
        got = results[k]
        RECORD["check_ms"].append(got["checkMs"])
        expected = py_check(a, text)
        if verdict is not None:
            assert expected.verdict == verdict, f"{a.name}: Python says {expected.message!r} to {text[:80]!r}"
        else:
            assert expected.verdict != "correct"
        if mistake is not None:
            assert expected.mistake == mistake, f"{a.name}: Python names {expected.mistake!r} for {text[:80]!r}"
        if got["message"] != expected.message or got["verdict"] != expected.verdict or got["mistake"] != expected.mistake:
            how = "typed" if k in typed else "sent"
            mismatches.append(f"{a.name} {text[:60]!r} ({how}): page {got['message']!r}, Python {expected.message!r}")
    return mismatches


def answer_all(page, variant: Variant) -> list[str]:
    """Answers every field of the page right (its Enter handler, one call); returns the texts."""
    typed = [correct_text(a) for a in variant.answers]
    for a, got in zip(variant.answers, page.evaluate(CHECK_ALL, list(enumerate(typed)))):
        assert got["verdict"] == "correct", f"{a.name}: {got['message']}"
    return typed


def assert_restored(page, typed: list[str], name: str) -> None:
    page.wait_for_selector("html[data-r2-practice=ready]", timeout=LOAD_TIMEOUT_MS)
    page.wait_for_function("n => [...document.querySelectorAll('.r2-answer[data-answer]')]"
                           ".every(f => f.getAttribute('data-verdict') === 'correct')", arg=len(typed),
                           timeout=LOAD_TIMEOUT_MS)
    values = page.evaluate("() => [...document.querySelectorAll('.r2-answer-input')].map(i => i.value)")
    assert values == typed, f"{name}: the answers typed were not restored after a reload"


def assert_progress(page, family: str, solved: int) -> None:
    page.wait_for_selector(".r2-progress[data-r2-progress=ready]", timeout=LOAD_TIMEOUT_MS)
    item = page.query_selector(f".r2-progress-kind[data-kind={family}]")
    assert item is not None, f"the index shows no progress for {family}"
    assert item.get_attribute("data-solved") == str(solved)
    assert item.query_selector(".r2-progress-count").text_content() == str(solved)
    assert page.query_selector(".r2-progress-clear").text_content().strip()  # a named button


# ---------------------------------------------------------------------------------------------------
# A synthesized page: this file's own answers, with mistakes built from known wrong formulas
# ---------------------------------------------------------------------------------------------------
def synthetic_fields() -> list[tuple[Answer, list[tuple[str, str, str]]]]:
    """Answers of the issue's examples with their mistakes, and (text, verdict, mistake) to type."""
    q2, q3, qd1, m2, m3, d_c3, a3 = sp.symbols("q2 q3 qd1 m2 m3 d_c3 a3")
    rng = np.random.default_rng(18)
    force = with_mistakes(number_answer("F", "F", -4.5, "N"), ("half", "this is half of F", -2.25))
    qd_h = [0.2013, 0.2961, -1.2174, 0.3998]
    qd = with_mistakes(vector_answer("qd", r"\dot q", [0.1659, 0.3372, -1.0973, 0.4254], "rad/s"),
                       ("qd_H", "this is q̇_H, the command without the feedback term", qd_h))
    J = np.array([[1.53, 1.38, 0.2], [-0.68, 0.5, 1.1]])
    jac = vector_answer("J", "J", J, matrix=True)
    angle = number_answer("alpha", r"\alpha", math.pi / 6, "rad")
    T = m3 * (d_c3 - q3) ** 2 + (m2 + m3) * q2 ** 2 + m3 * q2 * qd1
    no_square = m3 * (d_c3 - q3) + (m2 + m3) * q2 ** 2 + m3 * q2 * qd1
    a3_for_dc3 = T.subs(d_c3, a3)
    energy = with_mistakes(expression_answer("T", "T", T, rng, variables=[m2, m3, d_c3, a3, q2, q3, qd1]),
                           ("no_square", "the square of (d_c3 - q3) is missing", no_square),
                           ("a3", "a_3 is used in place of d_c3", a3_for_dc3))
    return [
        (force, [("-4.5 N", "correct", ""), ("-4.50", "correct", ""), ("-2.25 N", "not correct", "half"),
                 ("-2.25", "not correct", "half"), ("4.5", "not correct", "sign"), ("-4,5", "cannot read", "decimal_comma"),
                 ("-4.5 m", "not correct", "unit"), ("-4.6", "not correct", ""), ("-4.7 N", "not correct", "")]),
        (qd, [("[0.1659 0.3372 -1.0973 0.4254]", "correct", ""), ("0.1659; 0.3372; -1.0973; 0.4254", "correct", ""),
              ("(0.1659, 0.3372, -1.097, 0.4254) rad/s", "correct", ""),
              ("(0.166, 0.337, -1.10, 0.425) rad/s", "not correct", "digits"),
              ("0,1659, 0,3372, -1,0973, 0,4254", "cannot read", "decimal_comma"),
              (", ".join(map(str, qd_h)), "not correct", "qd_H"),
              ("-0.1659 -0.3372 1.0973 -0.4254", "not correct", "sign"),
              ("0.1659 0.3372 1.0973 0.4254", "not correct", "one_entry"),
              ("0.17, 0.34, -1.1, 0.43", "not correct", "digits")]),
        (jac, [("[[1.53, 1.38, 0.2], [-0.68, 0.5, 1.1]]", "correct", ""), ("1.53 1.38 0.2; -0.68 0.5 1.1", "correct", ""),
               ("1.53, -0.68, 1.38, 0.5, 0.2, 1.1", "not correct", "transposed"),
               ("[[1.53, -0.68], [1.38, 0.5], [0.2, 1.1]]", "not correct", "transposed")]),
        (angle, [("0.5236", "correct", ""), ("30", "not correct", "degrees"), ("30 deg", "not correct", "degrees"),
                 ("0.52", "not correct", "digits")]),
        (energy, [("m3(d_c3 - q3)^2 + (m2 + m3)q2^2 + m3 q2 qd1", "correct", ""),
                  ("m_3 (dc3 - q3)^2 + (m_2 + m_3) q2^2 + m3 q2 dq1", "correct", ""),
                  ("m3*(d_c3-q3)**2 + (m2+m3)*q2^2 + m3*q2*q1dot", "correct", ""),
                  (plain(no_square), "not correct", "no_square"), (implicit_text(no_square, {}), "not correct", "no_square"),
                  (plain(a3_for_dc3), "not correct", "a3"), (f"-({plain(T)})", "not correct", "sign"),
                  ("m3(d_c3 - q3)^2", "not correct", "")]),
    ]


@pytest.mark.skipif(not PAGES, reason="no practice pages")
def test_synthesized_page_names_the_mistakes(browser, book_server):
    """A practice page served with extra fields (this file's answers): each mistake typed gets its
    message, the same as Python's."""
    fields_html = []
    specs = synthetic_fields()
    fake = Variant("synth", 1, "synthesized", {}, "", "", tuple(a for a, _ in specs), ())
    fields_html = "\n".join(answer_field(fake, a) for a, _ in specs)
    url = f"{book_server.url}/book/practice/{PAGES[0]}"
    original = (PRACTICE / PAGES[0]).read_text(encoding="utf-8")
    assert '<div class="r2-answers">' in original
    body = original.replace('<div class="r2-answers">', '<div class="r2-answers">\n' + fields_html, 1)
    context, page, guard, problems = open_page(browser, f"{book_server.url}/book/practice/index.html", book_server.url)
    try:
        page.route(url + "?synthesized", lambda route: route.fulfill(status=200, content_type="text/html", body=body))
        page.goto(url + "?synthesized", wait_until="load", timeout=LOAD_TIMEOUT_MS)
        page.wait_for_selector("html[data-r2-practice=ready]", timeout=LOAD_TIMEOUT_MS)
        names = page.evaluate("() => [...document.querySelectorAll('.r2-answer[data-answer]')]"
                              ".map(f => f.getAttribute('data-page') + '/' + f.getAttribute('data-name'))")
        planned = [(names.index(f"synth-1/{a.name}"), a, *case) for a, cases in specs for case in cases]
        mismatches = run_cases(page, planned, "synthesized")
        assert not mismatches, "\n".join(mismatches)
        assert not guard.blocked and not problems, (guard.blocked, problems)
    finally:
        context.close()


@pytest.mark.skipif(not PAGES, reason="no practice pages")
@pytest.mark.parametrize("family", sorted({p.split("-")[0] for p in PAGES}))
def test_answers_survive_a_reload_from_file(browser, family):
    """Opened from the disk (file://), the first page of each family keeps its answers over a reload."""
    name = next(p for p in PAGES if p.startswith(family + "-"))
    context, page, guard, problems = open_page(browser, (PRACTICE / name).as_uri(), None)
    try:
        page.wait_for_selector("html[data-r2-practice=ready]", timeout=LOAD_TIMEOUT_MS)
        typed = answer_all(page, generated(name))
        page.reload(wait_until="load")
        assert_restored(page, typed, name)
        assert not problems, "\n".join(problems)
    finally:
        context.close()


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
