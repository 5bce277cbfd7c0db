"""One grading truth for numbers (issue 29), checked on a family's own variants: the page's checker
(r2-practice.js under node), ``grade`` (``check`` on the answer read back from its key JSON) and the
Moodle bank (each subquestion's value:tolerance parsed back from the Cloze text and graded with Moodle's
own nominal interval) give the same verdict on every number and vector answer, typed to 4 significant
digits, to 3, and with one unit off in the 4th digit; every stored mistake, typed to 4 digits, is named
on the page and in ``grade`` and gets 0 % in Moodle; and an expression asked in Moodle at a point gets the
number rule's tolerance for its value.

Each family's test file calls ``assert_one_grading_truth`` on the first ``TRUTH_SEEDS`` variants of its
fifty-seed fixture, so that no variant is generated twice (tests/test_grading_truth.py checks that every
family does). The typed texts are made here with Python's own formatting and decimal arithmetic
(``f"{x:.3e}"``), not with the checker's helpers.
"""
from __future__ import annotations

import json
import shutil
import subprocess
from decimal import Decimal
from pathlib import Path

import pytest

from helpers.grading.check import check
from helpers.publish import moodle as M
from helpers.publish.grade import answer_from_json
from helpers.publish.pages import page_answer_json

ROOT = Path(__file__).resolve().parents[1]
MATHJS = ROOT / "assets" / "node_modules" / "mathjs"
NODE = shutil.which("node")
TRUTH_SEEDS = 20  # variants of each family, as issue 29 asks
TYPINGS = (("4 digits", 4, 0), ("3 digits", 3, 0), ("4 digits +1", 4, 1), ("4 digits -1", 4, -1))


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


def entries(value) -> list:
    return list(value) if isinstance(value, tuple) else [value]


def page_verdicts(cases: list) -> list[dict]:
    """The page's checker on each (answer, typed texts): r2-practice.js under node, in one process."""
    request = [{"answer": page_answer_json(a), "text": ", ".join(t)} for _, a, t, _, _ in cases]
    out = subprocess.run([NODE, str(ROOT / "tests" / "practice_check_node.js"), str(ROOT / "assets" / "static" / "r2-practice.js"),
                          str(MATHJS)], input=json.dumps(request), capture_output=True, text=True, timeout=300, check=True)
    return json.loads(out.stdout)


def number_cases(variants) -> list:
    """(family, answer, entry texts, what, mistake or None) for every number and vector answer."""
    cases = []
    for v in variants:
        for a in v.answers:
            if a.kind == "expression":
                continue
            for what, digits, bump in TYPINGS:
                cases.append((v.family, a, [typed(x, digits, bump) for x in entries(a.value)], what, None))
            for m in a.mistakes:
                cases.append((v.family, a, [typed(x, 4) for x in entries(m.value)], "mistake", m))
    return cases


def disagreements(cases: list, page: list[dict]) -> tuple[list[str], set]:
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
            if graded.correct or graded.mistake not in {x.name for x in a.mistakes}:
                differ.append(f"{family} {a.name} mistake {m.name} {texts}: page/grade {graded.message!r}")
            elif not any(f == 0.0 and fb in {x.message for x in a.mistakes} for f, fb in results):
                differ.append(f"{family} {a.name} mistake {m.name} {texts}: Moodle shows no mistake: {results}")
    return differ, verdicts


def expression_tolerances_differ(variants) -> list[str]:
    """Expressions asked in Moodle at their first point: the tolerance must be 1.1 units of the value's
    4th significant digit (written out here from the rule, with decimal arithmetic)."""
    differ = []
    for v in variants:
        for a in v.answers:
            if a.kind != "expression" or a.values[0] == 0:
                continue
            (alts,) = M.read_subquestions(M.answer_html(a)[0])
            exponent = Decimal(repr(abs(a.values[0]))).adjusted()
            if alts[0]["tolerance"] != float(f"11e{exponent - 4}"):
                differ.append(f"{v.family} seed {v.seed} {a.name}: Moodle tolerance {alts[0]['tolerance']}")
    return differ


def assert_one_grading_truth(variants) -> None:
    """The page, ``grade`` and Moodle agree on every typed number of these variants (see the module's
    docstring): every answer typed to 4 digits right, every stored mistake wrong and named."""
    variants = list(variants.values()) if isinstance(variants, dict) else list(variants)
    if NODE is None or not MATHJS.is_dir():
        pytest.skip("node or assets/node_modules/mathjs missing (make vendor)")
    assert len(variants) >= TRUTH_SEEDS and len({v.family for v in variants}) == 1
    cases = number_cases(variants)
    differ, verdicts = disagreements(cases, page_verdicts(cases))
    differ += expression_tolerances_differ(variants)
    assert not differ, f"{len(differ)} of {len(cases)} disagree:\n" + "\n".join(differ[:15])
    # every answer typed to 4 digits is right: the typings reach that verdict (3 digits may be right too,
    # where a value has no more than 3, as ex1's coefficient counts)
    assert ("4 digits", True) in verdicts and ("4 digits", False) not in verdicts, sorted(verdicts)
    if any(m for _, _, _, _, m in cases):
        assert ("mistake", False) in verdicts
