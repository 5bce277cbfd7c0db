"""The practice notebook's panel (helpers.panels.practice), its callbacks run without a kernel."""
from __future__ import annotations


import pytest

from helpers.panels.practice import PracticePanel, available_families, markdown_html


@pytest.fixture
def panel():
    return PracticePanel("demo", 1) if available_families() == ["demo"] else PracticePanel()


def test_new_variant_moves_to_the_next_seed_and_redraws(panel):
    first = panel.variant
    panel.new_button.click()
    assert panel.seed.value == first.seed + 1 and panel.variant.seed == first.seed + 1
    assert panel.variant.statement != first.statement
    assert len(panel.fields_box.children) == len(panel.variant.answers)
    assert panel.figure.value[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_typed_answer_gets_the_feedback_of_the_checker(panel):
    a = next(a for a in panel.variant.answers if a.kind == "expression")
    field = panel.field(a.name)
    assert field.check(a.expression).message == "correct"
    assert "correct" in field.feedback.value and 'aria-live="polite"' in field.feedback.value
    wrong = field.check(f"2*({a.expression})")
    assert wrong.verdict == "not correct" and wrong.message.startswith("not correct: at ")
    assert field.check("(").message.startswith("cannot read this:")
    assert field.check('constructor.constructor("alert(1)")()').verdict == "cannot read"


def test_number_field_with_the_enter_key_path(panel):
    a = next(a for a in panel.variant.answers if a.kind == "number")
    field = panel.field(a.name)
    field.text.value = repr(a.value)          # what Enter does in a Text with continuous_update=False
    assert field.last.correct
    field.text.value = repr(a.value * 1.5 + 1)
    assert field.last.verdict == "not correct"


def test_statement_math_stays_tex():
    out = markdown_html("at $\\boldsymbol q = (1, 2)$ and\n\n$$M_{11} = a < b$$\n")
    assert "\\(\\boldsymbol q = (1, 2)\\)" in out and "\\[M_{11} = a &lt; b\\]" in out  # MathJax's delimiters


def test_unknown_answer_name_is_named(panel):
    with pytest.raises(ValueError, match="no answer 'nope'"):
        panel.field("nope")
