"""The Python checker of typed answers (helpers.practice.check): verdicts, messages, hostile input.

Expected values come from ``math`` directly, not from the checker's own evaluation.
"""
from __future__ import annotations

import math
import time

import numpy as np
import pytest
import sympy as sp

from helpers.practice.check import MAX_DEPTH, MAX_LENGTH, check, fmt, parse, ReadError
from helpers.practice.variant import expression_answer, number_answer, vector_answer

q2, q3 = sp.symbols("q2 q3")
m3, d_c3, I_c3z = sp.symbols("m3 d_c3 I_c3z", positive=True)


@pytest.fixture(scope="module")
def inertia():
    """M33 of the exam's 3R: I_c3z + m3 d_c3^2, plus a c3 term so that the shorthand matters."""
    expr = I_c3z + m3 * d_c3 ** 2 + 2 * m3 * d_c3 * sp.cos(q3)
    return expression_answer("M33", "M_{33}", expr, np.random.default_rng(5), variables=[I_c3z, d_c3, m3, q3])


@pytest.fixture(scope="module")
def sine_sum():
    return expression_answer("y", "y", sp.sin(q2) + 2 * sp.sin(q2 + q3), np.random.default_rng(6))


@pytest.mark.parametrize("typed", [
    "I_c3z + m3*d_c3^2 + 2*m3*d_c3*cos(q3)",
    "I_c3z + m3*d_c3**2 + 2*m3*d_c3*c3",
    "m3*(d_c3^2 + 2*d_c3*c3) + I_c3z",
    "  I_c3z+m3*d_c3*d_c3+2*c3*d_c3*m3 ",
    "I_c3z + m3*d_c3^2 + 2*m3*d_c3*sin(q3 + pi/2)",
])
def test_equivalent_forms_are_correct(inertia, typed):
    assert check(inertia, typed).message == "correct"


def test_shorthand_of_a_sum(sine_sum):
    assert check(sine_sum, "s2 + 2*s23").correct
    assert check(sine_sum, "sin(q2) + 2*sin(q3 + q2)").correct
    assert not check(sine_sum, "s2 + 2*s3").correct


@pytest.mark.parametrize("typed", [
    "I_c3z + m3*d_c3^2 + 3*m3*d_c3*c3",      # a coefficient changed
    "I_c3z + m3*d_c3^2",                      # a term dropped
    "I_c3z + m3*d_c3 + 2*m3*d_c3*c3",         # a power dropped
])
def test_wrong_forms_name_the_point_and_both_values(inertia, typed):
    fb = check(inertia, typed)
    assert fb.verdict == "not correct"
    p = inertia.points[0]
    expected = p["I_c3z"] + p["m3"] * p["d_c3"] ** 2 + 2 * p["m3"] * p["d_c3"] * math.cos(p["q3"])
    assert f"the correct value is {fmt(expected)}" in fb.message
    assert f"q3 = {fmt(p['q3'])}" in fb.message and fb.message.startswith("not correct: at I_c3z = ")


def test_wrong_value_is_the_typed_expression_at_that_point(inertia):
    p = inertia.points[0]
    got = p["I_c3z"] + p["m3"] * p["d_c3"] ** 2
    assert f"your answer is {fmt(got)} and" in check(inertia, "I_c3z + m3*d_c3^2").message


def test_unknown_symbol_lists_the_allowed_ones(inertia):
    fb = check(inertia, "I_c3z + m2*d_c3^2")
    assert fb.verdict == "unknown symbol"
    assert fb.message.startswith("unknown symbol m2: the answer may use I_c3z, d_c3, m3, q3, the shorthands c3, s3, pi")


@pytest.mark.parametrize("typed, reason, position", [
    ("m3 +", "the formula ends too early", 5),
    ("2 3", "this is not a formula here", 3),
    ("m3*(d_c3", "a bracket is not closed", 4),
    ("(m3 + (d_c3)", "a bracket is not closed", 1),
    ("m3)", "')' closes no bracket", 3),
    ("m3 # 2", "'#' is not part of a formula", 4),
    ("sin q3", "sin needs its argument in brackets", 5),
    ("1,", None, None),
])
def test_cannot_read_names_the_position(inertia, typed, reason, position):
    fb = check(inertia, typed)
    assert fb.verdict == "cannot read"
    assert fb.message.startswith("cannot read this: ")
    if reason:
        assert fb.message == f"cannot read this: {reason} at character {position}"


def test_number_and_vector_tolerance():
    a = number_answer("x", "x", 2.0, rtol=1e-3, atol=1e-4)
    assert check(a, "2.0019").correct and check(a, "4/2").correct and check(a, "sqrt(4)").correct
    assert check(a, "2.0031").message == "not correct: outside the tolerance of the answer"
    v = vector_answer("p", "p", [1.0, -0.5, math.pi])
    assert check(v, "1, -0.5, pi").correct and check(v, "[1, -1/2, 3.14159]").correct
    assert check(v, "(1, -0.5, 3.1416)").correct
    assert check(v, "1, -0.5").message == "not correct: the answer has 3 entries, you gave 2"
    assert check(v, "1, 0.5, pi").message == "not correct: entry 2 is wrong; the others are right"
    assert check(v, "1, , pi").message == "cannot read this: entry 2 is empty at character 3"
    assert check(v, "1, q2, pi").verdict == "unknown symbol"


HOSTILE = [
    'constructor.constructor("alert(1)")()',
    'import("x")',
    "__import__('os').system('ls')",
    "__proto__",
    "().__class__.__bases__[0].__subclasses__()",
    "lambda: 1",
    "[x for x in ()]",
    "q3.real",
    "globals()",
    "exec('1')",
    "eval",
    "open",
    "9^9^9^9^9^9",
    "10**10**10**10",
    "(" * 200 + "1" + ")" * 200,
    "-" * 10_000 + "1",
    "1+" * 5_000 + "1",
    "x" * 100_000,
    "sin(" * 25 + "q3" + ")" * 25,
    "\x00",
    "1\n+2",
    "ｍ3",
    "1e999999",
    "9" * 300,
]


@pytest.mark.parametrize("typed", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_input_gives_a_clean_verdict_fast(inertia, typed):
    start = time.perf_counter()
    fb = check(inertia, typed)
    assert time.perf_counter() - start < 0.5
    assert fb.verdict in ("cannot read", "unknown symbol", "not correct")
    assert not fb.correct


def test_limits_are_reported():
    with pytest.raises(ReadError, match=f"longer than {MAX_LENGTH}"):
        parse("1" * (MAX_LENGTH + 1))
    with pytest.raises(ReadError, match=f"more than {MAX_DEPTH} nested"):
        parse("(" * (MAX_DEPTH + 1) + "1" + ")" * (MAX_DEPTH + 1))


def test_parse_maps_to_sympy():
    f = parse("m3*d_c3^2 + c23", ["m3", "d_c3", "q2", "q3"])
    expected = sp.Symbol("m3") * sp.Symbol("d_c3") ** 2 + sp.cos(q2 + q3)
    assert sp.simplify(f.sympy().doit() - expected) == 0
    assert f.value({"m3": 2, "d_c3": 0.5, "q2": 0.1, "q3": 0.2}) == pytest.approx(0.5 + math.cos(0.3), abs=1e-15)


@pytest.mark.parametrize("x, text", [(0, "0"), (1, "1"), (0.5, "0.5"), (-2.771581496796, "-2.77158"),
                                     (1234567, "1.23457e6"), (1.23456789e-7, "1.23457e-7"),
                                     (0.000123456, "0.000123456"), (100, "100"), (0.1 + 0.2, "0.3")])
def test_fmt(x, text):
    assert fmt(x) == text
