"""Typical mistakes stored beside an answer (helpers.exercises.variant.with_mistakes)."""
import math

import numpy as np
import pytest
import sympy as sp

from helpers.grading.answer import Answer, expression_answer, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes


def test_a_vector_mistake_is_stored_with_its_message():
    a = with_mistakes(vector_answer("e", r"\boldsymbol e", [0.25, -0.5], "m"),
                      ("sign_e", "the sign of e is flipped", [-0.25, 0.5]))
    (m,) = a.mistakes
    assert (m.name, m.message, m.value) == ("sign_e", "the sign of e is flipped", (-0.25, 0.5))
    assert a.to_json()["mistakes"] == [{"name": "sign_e", "message": "the sign of e is flipped",
                                        "value": [-0.25, 0.5], "values": []}]


def test_a_mistake_equal_to_the_right_answer_or_an_earlier_one_is_dropped():
    # e = 0 has the same value with either sign; then two mistakes that coincide with each other.
    a = with_mistakes(vector_answer("e", "e", [0.0, 0.0]), ("sign_e", "flipped", [-0.0, 0.0]))
    assert a.mistakes == ()
    b = with_mistakes(number_answer("x", "x", 2.0), ("half", "halved", 1.0), ("minus_one", "one less", 1.0 + 1e-9))
    assert [m.name for m in b.mistakes] == ["half"]


def test_an_expression_mistake_is_its_value_at_the_answers_points():
    q2, m3 = sp.symbols("q2 m3")
    a = expression_answer("M22", "M_{22}", m3 * sp.cos(q2) ** 2, np.random.default_rng(1))
    a = with_mistakes(a, ("sin_for_cos", "sin where cos belongs", m3 * sp.sin(q2) ** 2))
    (m,) = a.mistakes
    expected = [p["m3"] * math.sin(p["q2"]) ** 2 for p in a.points]
    assert m.value is None and np.allclose(m.values, expected, rtol=0, atol=1e-12)


def test_a_matrix_keeps_its_shape_and_a_wrong_mistake_is_refused():
    J = vector_answer("J", "J", [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], matrix=True)
    assert J.shape == (2, 3) and J.value == (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    J = with_mistakes(J, ("column_by_column", "J typed column by column",
                          np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]).T))
    assert J.mistakes[0].value == (1.0, 4.0, 2.0, 5.0, 3.0, 6.0)
    with pytest.raises(ValueError, match="'J'.*'short'.*2 entries"):
        with_mistakes(J, ("short", "too short", [1.0, 2.0]))
    with pytest.raises(ValueError, match="'J'.*'column_by_column' declared twice"):
        with_mistakes(J, ("column_by_column", "again", np.zeros(6)))
    with pytest.raises(ValueError, match="shape"):
        Answer("K", "K", "vector", value=(1.0, 2.0, 3.0), shape=(2, 2))
    q2 = sp.Symbol("q2")
    e = expression_answer("y", "y", sp.cos(q2), np.random.default_rng(0))
    with pytest.raises(ValueError, match="'y'.*'other'.*q3"):
        with_mistakes(e, ("other", "uses q3", sp.Symbol("q3")))
