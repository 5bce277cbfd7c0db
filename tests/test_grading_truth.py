"""One grading truth for numbers (issue 29): the page's checker (r2-practice.js under node), ``grade``
(``check`` on the answer read back from its key JSON) and the Moodle bank (each subquestion's
value:tolerance parsed back from the Cloze text and graded with Moodle's own nominal interval) give the
same verdict on every number and vector answer of every family, typed to 4 significant digits, to 3,
and with one unit off in the 4th digit; and every stored mistake, typed to 4 digits, is named on the
page and in ``grade`` and gets 0 % in Moodle.

The typed texts are made here with Python's own formatting and decimal arithmetic (``f"{x:.3e}"``),
not with the checker's helpers; the expected tolerances below are written out by hand.
"""
from __future__ import annotations

import json
import shutil
import subprocess
from decimal import Decimal
from pathlib import Path

import pytest

from helpers.exercises import MODULES, generate
from helpers.grading.answer import number_answer, vector_answer
from helpers.grading.check import check
from helpers.grading.mistakes import with_mistakes
from helpers.publish import moodle as M
from helpers.publish.grade import answer_from_json
from helpers.publish.pages import page_answer_json

ROOT = Path(__file__).resolve().parents[1]
MATHJS = ROOT / "assets" / "node_modules" / "mathjs"
NODE = shutil.which("node")
SEEDS = (1, 2, 3)


def typed(x: float, digits: int, bump: int = 0) -> str:
    """``x`` rounded to ``digits`` significant digits (e-notation, so every digit counts), moved by
    ``bump`` units of its last digit."""
    text = f"{float(x):.{digits - 1}e}"
    if not bump:
        return text
    mantissa, exponent = text.split("e")
    m = Decimal(mantissa) + bump * Decimal(1).scaleb(-(digits - 1))
    return f"{m}e{exponent}"


def moodle_verdict(a, texts: list[str]) -> tuple[bool, list[tuple[float, str]]]:
    """Moodle's grading of the answer's subquestions (as the bank writes them) on the typed entries."""
    html, count = M.answer_html(a)
    subquestions = M.read_subquestions(html)
    assert len(subquestions) == count == len(texts)
    results = [M.moodle_grade(alts, float(t)) for alts, t in zip(subquestions, texts)]
    return all(f == 1.0 for f, _ in results), results


def entries(a):
    return list(a.value) if isinstance(a.value, tuple) else [a.value]


@pytest.fixture(scope="module")
def variants():
    return [generate(f, s) for f in MODULES for s in SEEDS]


@pytest.mark.skipif(NODE is None or not MATHJS.is_dir(), reason="node or assets/node_modules/mathjs missing (make vendor)")
def test_page_grade_and_moodle_agree_on_every_number(variants):
    cases = []          # (family, answer, entry texts, what it is)
    for v in variants:
        for a in v.answers:
            if a.kind == "expression":
                continue
            values = entries(a)
            for what, digits, bump in (("4 digits", 4, 0), ("3 digits", 3, 0), ("4 digits +1", 4, 1),
                                       ("4 digits -1", 4, -1)):
                cases.append((v.family, a, [typed(x, digits, bump) for x in values], what, None))
            for m in a.mistakes:
                wrong = list(m.value) if isinstance(m.value, tuple) else [m.value]
                cases.append((v.family, a, [typed(x, 4) for x in wrong], "mistake", m))
    request = [{"answer": page_answer_json(a), "text": ", ".join(t)} for _, a, t, _, _ in cases]
    out = subprocess.run([NODE, str(ROOT / "tests" / "practice_check_node.js"), str(ROOT / "assets" / "static" / "r2-practice.js"),
                          str(MATHJS)], input=json.dumps(request), capture_output=True, text=True, timeout=300, check=True)
    page = json.loads(out.stdout)
    differ, verdicts = [], set()
    for (family, a, texts, what, m), p in zip(cases, page):
        graded = check(answer_from_json(json.loads(json.dumps(a.to_json()))), ", ".join(texts))
        moodle_ok, results = moodle_verdict(a, texts)
        verdicts.add((what, graded.correct))
        if (graded.verdict, graded.message, graded.mistake) != (p["verdict"], p["message"], p["mistake"]):
            differ.append(f"{family} {a.name} {what} {texts}: grade {graded.message!r}, page {p['message']!r}")
        elif graded.correct != moodle_ok:
            differ.append(f"{family} {a.name} {what} {texts}: page/grade {graded.message!r}, Moodle {results}")
        elif m is not None:
            names = {x.name for x in a.mistakes}
            messages = {x.message for x in a.mistakes}
            if graded.correct or graded.mistake not in names:
                differ.append(f"{family} {a.name} mistake {m.name} {texts}: page/grade {graded.message!r}")
            elif not any(f == 0.0 and fb in messages for f, fb in results):
                differ.append(f"{family} {a.name} mistake {m.name} {texts}: Moodle shows no mistake: {results}")
    assert not differ, f"{len(differ)} of {len(cases)} disagree:\n" + "\n".join(differ[:15])
    # the cases reach both verdicts: 4 digits right, 3 digits mostly not
    assert ("4 digits", True) in verdicts and ("3 digits", False) in verdicts and ("mistake", False) in verdicts
    assert len(cases) > 1000


def test_moodle_tolerance_is_the_pages_for_4_digits():
    """1.1 units of the 4th significant digit, written by hand; a 0 gets its zero tolerance."""
    a = vector_answer("tau", r"\tau", [-0.435369, 27.279608, 0.0], "N m")
    assert a.atol == pytest.approx(0.011)                      # 0 among entries of size 27: 1.1 units of 0.01
    alts = M.read_subquestions(M.answer_html(a)[0])
    assert [x[0]["tolerance"] for x in alts] == [0.00011, 0.011, 0.011]
    assert [x[0]["value_text"] for x in alts] == ["-0.435369", "27.279608", "0"]
    n = number_answer("r2", "r_2", 0.0, "m/s", scale=0.2345)    # a zero answer at the scale of xd2
    assert M.read_subquestions(M.answer_html(n)[0])[0][0]["tolerance"] == 0.00011
    assert check(n, "0.0001").correct and not check(n, "0.0002").correct
    big = number_answer("K", "K", 27279.6)
    assert M.read_subquestions(M.answer_html(big)[0])[0][0]["tolerance"] == 11.0
    html = M.answer_html(a)[0]
    assert "rtol" not in html and "atol" not in html


def test_moodle_uses_its_own_interval():
    """Moodle adds 1e-14 to a nominal tolerance (MDL-3225): a response exactly at the edge is inside."""
    alts = [{"fraction": 1.0, "value": 2.5, "tolerance": 0.0011, "feedback": "correct"}]
    assert M.moodle_grade(alts, 2.5011)[0] == 1.0
    assert M.moodle_grade(alts, 2.5012)[0] == 0.0


def test_a_mistake_inside_the_right_tolerance_is_not_written():
    """Moodle takes the first match, so a 0 % alternative inside the right answer's interval is never
    shown: the bank leaves it out, entry by entry (the stored mistake differs in its 2nd entry only)."""
    a = with_mistakes(vector_answer("v", "v", [1.2345, 2.0]), ("half", "the second entry is halved", [1.2345, 1.0]))
    first, second = M.read_subquestions(M.answer_html(a)[0])
    assert len(first) == 1 and [x["value"] for x in second] == [2.0, 1.0]
    assert second[1]["fraction"] == 0.0 and second[1]["feedback"] == "the second entry is halved"


def test_expression_in_moodle_follows_the_number_rule(variants):
    """An expression asked at its first point gets the number rule's tolerance for that value."""
    seen = 0
    for v in variants:
        for a in v.answers:
            if a.kind != "expression" or a.values[0] == 0:
                continue
            (alts,) = M.read_subquestions(M.answer_html(a)[0])
            value = a.values[0]
            exponent = Decimal(repr(abs(value))).adjusted()
            assert alts[0]["tolerance"] == float(f"11e{exponent - 4}"), (v.family, a.name)
            seen += 1
    assert seen > 20


@pytest.mark.parametrize("family", [f for f in MODULES])
def test_every_statement_asks_for_4_significant_digits(variants, family):
    for v in variants:
        if v.family == family:
            assert "4 significant digits" in v.statement, (family, v.seed)
