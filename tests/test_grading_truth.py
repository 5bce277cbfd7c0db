"""One grading truth for numbers (issue 29): the rules the page, ``grade`` and the Moodle bank share,
on answers written out by hand; and a check that every family's test file runs the cross test of
tests/grading_truth.py (page under node, ``grade`` and a Cloze reading of the bank agree on every typed
number of its first 20 variants).
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from helpers.exercises import MODULES
from helpers.grading.answer import number_answer, vector_answer
from helpers.grading.check import check
from helpers.grading.mistakes import with_mistakes
from helpers.publish import moodle as M

TESTS = Path(__file__).resolve().parent


def test_every_family_runs_the_cross_test_on_its_own_variants():
    """For each registered family, a test file that generates that family's variants and hands them to
    ``assert_one_grading_truth`` (so the 20 seeds per family are the family's own fifty-seed fixture)."""
    covered = {}
    for path in TESTS.glob("test_*.py"):
        text = path.read_text()
        if "assert_one_grading_truth(" not in text:
            continue
        for key in re.findall(r"""generate(?:_timed)?\(["'](ex\d+)["']""", text):
            covered.setdefault(key, path.name)
    missing = sorted(set(MODULES) - set(covered))
    assert not missing, f"families without the cross test: {missing}"
    assert len(covered) >= 15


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
