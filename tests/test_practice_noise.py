"""Rounding noise in an expression answer is snapped to zero (variant.snap_noise, in plain and expression_answer)."""
import re

import numpy as np
import sympy as sp

from helpers.exercises import generate
from helpers.grading.answer import expression_answer, plain

theta1, theta2 = sp.symbols("theta1 theta2")
# no float printed with an exponent below -9: such a coefficient is noise next to the data
NOISE_TEXT = re.compile(r"\d(\.\d+)?e-(1\d|[2-9]\d)")


def test_a_float_coefficient_of_rounding_size_is_dropped_from_the_text():
    expr = sp.Float(-1.8e-16) * theta2 + sp.Float(24.27975) * theta1 + sp.Rational(1, 2) * theta1 ** 2
    assert "theta2" not in plain(expr)
    assert plain(expr) == plain(sp.Float(24.27975) * theta1 + sp.Rational(1, 2) * theta1 ** 2)


def test_a_small_coefficient_that_is_data_is_kept():
    # relative to the expression's numbers: 1e-6 next to 2 is a coefficient, not noise; exact numbers stay
    expr = sp.Float(1e-6) * theta2 + 2 * theta1 + sp.Rational(1, 10 ** 20) * theta1 ** 2
    text = plain(expr)
    assert "theta2" in text and "theta1^2" in text


def test_expression_answer_drops_the_noise_term_and_its_variable_count():
    expr = sp.Float(-1.8e-16) * theta2 + 3 * theta1
    a = expression_answer("V", "V", expr, np.random.default_rng(0), variables=[theta1, theta2])
    assert "theta2" not in a.expression and a.variables == ("theta1", "theta2")
    assert all(abs(v - 3 * p["theta1"]) <= 1e-12 for p, v in zip(a.points, a.values))


def test_ex3_seed_16_V_has_no_noise_term():
    v = generate("ex3", 16)
    for a in v.answers:
        if a.kind == "expression":
            assert not NOISE_TEXT.search(a.expression), (a.name, a.expression)
    assert "e-16" not in v.solution
