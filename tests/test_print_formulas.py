"""Every printed formula of the generated exams whole and legible (issue 19, item 5).

The statement and solution pages of a few exam seeds are opened in Chromium with print styles at the A4
text width (``helpers.publish.pdf.open_offline``, as the PDFs are printed) and every formula MathJax
typeset is measured (``formula_boxes``): none may stick out of the text column (on paper it is cut, as
exam 2025's T_4 was after a "+") or be scaled below 85 % of the text size (T_3 was at 64 %). The seeds:
2025, the exam of the issue; 2026, whose ex1 has link velocities too wide for a line; 2028, whose ex2
command needs the fit-to-column scaling. The book's pages are measured in tests/book/test_book_pdf.py.
"""
import pytest

from helpers.publish import exam as E
from helpers.publish.pdf import browser, formula_boxes, open_offline
from helpers.publish.render import MIN_MATH_SCALE

SEEDS = (2025, 2026, 2028)


@pytest.fixture(scope="module")
def printed_pages(tmp_path_factory):
    """(page name, formulas measured as printed) for the statement and the solution of each seed."""
    measured = []
    with browser() as chromium:
        for seed in SEEDS:
            out = tmp_path_factory.mktemp(f"exam{seed}")
            paths = E.write(E.make_exam(seed), out, pdf=False)
            for name in ("statement", "solution"):
                problems = []
                page = open_offline(chromium, paths[name], problems)
                assert not problems, problems
                measured.append((f"{seed}/{name}", formula_boxes(page)))
                page.close()
    return measured


def test_every_formula_fits_the_a4_text_column(printed_pages):
    for name, boxes in printed_pages:
        assert len(boxes) > 100, f"{name}: only {len(boxes)} formulas typeset"
        column = boxes[0]["column"]
        assert column == pytest.approx((210 - 2 * 16) / 25.4 * 96, abs=2)  # the page is laid out at A4's text width
        wide = [(round(b["width"]), b["tex"][:80]) for b in boxes if b["overflow"] > 0.5]
        assert not wide, f"{name}: formulas wider than the {column:.0f} px column: {wide}"


def test_no_formula_is_scaled_below_85_percent_of_the_text(printed_pages):
    for name, boxes in printed_pages:
        small = [(round(b["scale"], 2), b["tex"][:80]) for b in boxes if b["scale"] < MIN_MATH_SCALE]
        assert not small, f"{name}: formulas below {MIN_MATH_SCALE:.0%} of the text size: {small}"


def test_exam_2025s_kinetic_energies_are_broken_into_lines(printed_pages):
    """The two formulas of the issue, T_3 and T_4 of exercise 1, are now aligned blocks of whole terms."""
    boxes = dict(printed_pages)["2025/solution"]
    T = {b["tex"].split("&=")[0].replace(r"\begin{aligned}", "").strip(): b for b in boxes if "aligned" in b["tex"]}
    assert {"T_{3}", "T_{4}"} <= set(T)
    for b in (T["T_{3}"], T["T_{4}"]):
        assert b["tex"].count(r"\\") >= 2 and b["overflow"] == 0
